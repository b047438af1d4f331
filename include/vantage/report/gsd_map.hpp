#pragma once
/// GSD maps as PNG (OpenCV): each raster cell coloured by the best GSD it is seen at, on a colour
/// scale the caller fixes so that two maps (before / after) can be compared cell by cell.
#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "vantage/core/types.hpp"
#include "vantage/coverage/target.hpp"

namespace vantage::report {

/// The colour of cells whose value is not finite (never seen; reconstructability: under 2 views), RGB.
inline constexpr int kGsdMissingRgb[3] = {255, 0, 255};

struct GsdMapInput {
  const coverage::Target* target = nullptr;  ///< must be a raster target
  std::vector<float> best_gsd_cm;            ///< per sample; inf = never seen (size = target samples)
  std::vector<Vec3> waypoints;               ///< drawn as dots
  std::string title;
  double scale_lo_cm = 0.0, scale_hi_cm = 1.0;  ///< the colour bar's range; values outside are clamped
  int long_side_px = 1000;                      ///< map size (long side), ≥ 200
  /// Optional, per raster cell (0..1): the surface's relief under the colours, as on the heatmaps.
  std::optional<std::vector<float>> hillshade;
  // The same map of another per-sample quantity (reconstructability.png): its words, GSD's by default.
  std::string quantity = "GSD";                            ///< the colour bar's heading
  std::string unit = "cm";                                 ///< after each value ("" = none)
  std::string legend_heading = "best GSD (finest first)";  ///< the sidecar legend's first row
  std::string missing_label = "never seen";                ///< cells whose value is not finite (magenta)
};

/// The shared colour range of several plans' best GSDs: from the finest to the 99th-percentile
/// value over all of them (a few very oblique samples would otherwise flatten the scale).
/// O(samples log samples). Returns {0, 1} when nothing is seen.
std::pair<double, double> gsd_scale(std::initializer_list<std::span<const float>> best_gsd_cm);

/// Renders the map with a colour bar in cm, never-seen cells magenta, cells without a target
/// grey, and writes PNG atomically; when `map_json_path` is not empty, also the map's sidecar
/// there, as the coverage heatmap's (heatmap.hpp): map rectangle, extent, legend rows (four GSD
/// bins of the colour bar with their share of the target area, never seen, no target, each with
/// its swatch rectangle in the PNG), the numbered waypoints and the ten largest never-seen
/// regions (`holes`: area m², centroid in the input frame), which the HTML report's viewer
/// shows as clickable markers. Throws vantage::Error (kUsage for a non-raster target or a size
/// mismatch, kIo when a file cannot be written). O(pixels + samples).
void write_gsd_map(const std::string& path, const GsdMapInput& input, const std::string& map_json_path = "");

}  // namespace vantage::report
