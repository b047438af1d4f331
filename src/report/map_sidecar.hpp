#pragma once
// Private: the sidecar of a heatmap PNG (`coverage.png` → `coverage.map.json`) that lets the HTML
// report show the map in its zoomable viewer: where the map sits in the image, the raster extent
// it draws, the legend rows (text and swatch rectangle, so that the page shows the legend as
// text beside the map) and the numbered waypoints.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "report/heatmap_render.hpp"

namespace vantage::report::detail {

/// Writes to `path` the sidecar of the heatmap `png_path` rendered from `input` with `layout`,
/// atomically. O(legend + waypoints). Throws kIo naming the file.
/// Sets j["holes"] (the ten largest never-seen regions of `count` == 0, largest first: area_m2
/// and centroid in the input frame) and j["hole_count"] (all of them). O(raster cells).
void put_sidecar_holes(nlohmann::ordered_json& j, const coverage::Target& target, const std::vector<std::uint32_t>& count);

void write_map_sidecar(const std::string& path, const std::string& png_path, const HeatmapInput& input,
                       const HeatmapLayout& layout);

}  // namespace vantage::report::detail
