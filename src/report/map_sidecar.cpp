#include "report/map_sidecar.hpp"

#include <filesystem>

#include "json_file.hpp"
#include "vantage/coverage/metrics.hpp"

namespace vantage::report::detail {

void put_sidecar_holes(nlohmann::ordered_json& j, const coverage::Target& target, const std::vector<std::uint32_t>& count) {
  const auto found = coverage::find_holes(target, count);
  auto& holes = j["holes"] = nlohmann::ordered_json::array();
  // The ten largest, as coverage.json lists them.
  for (std::size_t k = 0; k < found.size() && k < 10; ++k)
    holes.push_back({{"area_m2", found[k].area_m2}, {"centroid", {found[k].centroid.x(), found[k].centroid.y()}}});
  j["hole_count"] = found.size();
}

void write_map_sidecar(const std::string& path, const std::string& /*png_path*/, const HeatmapInput& in,
                       const HeatmapLayout& L) {
  const coverage::Target& t = *in.target;
  nlohmann::ordered_json j;
  j["title"] = in.title;
  j["canvas_px"] = {L.canvas.width, L.canvas.height};
  // Map rectangle in image pixels and the input-frame extent it shows (north up): x0 at its left
  // edge, y1 at its top edge.
  j["map_px"] = {L.map.x, L.map.y, L.map.width, L.map.height};
  j["extent"] = {t.x0, t.y0, t.x0 + t.nx * t.resolution_m, t.y0 + t.ny * t.resolution_m};
  auto& legend = j["legend"] = nlohmann::ordered_json::array();
  for (const LegendRow& r : L.legend) {
    nlohmann::ordered_json row;
    row["text"] = r.text;
    row["value"] = r.value;
    row["heading"] = r.symbol == LegendSymbol::kNone;
    if (r.symbol != LegendSymbol::kNone)
      row["swatch_px"] = {r.swatch.x, r.swatch.y, r.swatch.width, r.swatch.height};
    legend.push_back(std::move(row));
  }
  auto& wps = j["waypoints"] = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < in.waypoints.size(); ++i)
    wps.push_back({{"number", i + 1},
                   {"x", in.waypoints[i].x()},
                   {"y", in.waypoints[i].y()},
                   {"z", in.waypoints[i].z()},
                   {"added", i < in.waypoint_added.size() && in.waypoint_added[i] != 0}});
  auto& markers = j["markers"] = nlohmann::ordered_json::array();
  for (const MapMarker& m : in.warnings) markers.push_back({{"x", m.xy.x()}, {"y", m.xy.y()}, {"label", m.label}});
  // The largest never-seen regions, as coverage.json lists them, so that every map the report
  // shows (plans, tours, optimize) marks its holes, not only the audit's.
  put_sidecar_holes(j, t, in.count);
  write_json_file(path, j);
}

}  // namespace vantage::report::detail
