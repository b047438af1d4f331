#include "report/map_sidecar.hpp"

#include <filesystem>

#include "json_file.hpp"
#include "json_stream.hpp"
#include "vantage/coverage/metrics.hpp"
#include "vantage/io/atomic_file.hpp"

namespace vantage::report::detail {

void put_sidecar_holes(nlohmann::ordered_json& j, const coverage::Target& target, const std::vector<std::uint32_t>& count) {
  const auto found = coverage::find_holes(target, count);
  auto& holes = j["holes"] = nlohmann::ordered_json::array();
  // The ten largest, as coverage.json lists them.
  for (std::size_t k = 0; k < found.size() && k < 10; ++k)
    holes.push_back({{"area_m2", found[k].area_m2}, {"centroid", {found[k].centroid.x(), found[k].centroid.y()}}});
  j["hole_count"] = found.size();
}

void write_map_sidecar(const std::string& path, const std::string& /*png_path*/, const HeatmapInput& in, const HeatmapLayout& L) {
  const coverage::Target& t = *in.target;
  using nlohmann::ordered_json;
  nlohmann::ordered_json legend = ordered_json::array();
  for (const LegendRow& r : L.legend) {
    ordered_json row;
    row["text"] = r.text;
    row["value"] = r.value;
    row["heading"] = r.symbol == LegendSymbol::kNone;
    if (r.symbol != LegendSymbol::kNone) row["swatch_px"] = {r.swatch.x, r.swatch.y, r.swatch.width, r.swatch.height};
    legend.push_back(std::move(row));
  }
  // The largest never-seen regions, as coverage.json lists them, so that every map the report
  // shows (plans, tours, optimize) marks its holes, not only the audit's.
  ordered_json holes;
  put_sidecar_holes(holes, t, in.count);
  // Streamed: a waypoint record at a time (a million-waypoint plan's map has a million of them).
  io::write_file_atomically(path, [&](std::ostream& os) {
    JsonObjectStream j(os);
    j.put("title", in.title);
    j.put("canvas_px", {L.canvas.width, L.canvas.height});
    // Map rectangle in image pixels and the input-frame extent it shows (north up): x0 at its left
    // edge, y1 at its top edge.
    j.put("map_px", {L.map.x, L.map.y, L.map.width, L.map.height});
    j.put("extent", {t.x0, t.y0, t.x0 + t.nx * t.resolution_m, t.y0 + t.ny * t.resolution_m});
    j.put("legend", legend);
    j.begin_array("waypoints");
    for (std::size_t i = 0; i < in.waypoints.size(); ++i)
      j.element({{"number", i + 1},
                 {"x", in.waypoints[i].x()},
                 {"y", in.waypoints[i].y()},
                 {"z", in.waypoints[i].z()},
                 {"added", i < in.waypoint_added.size() && in.waypoint_added[i] != 0}});
    j.end_array();
    j.begin_array("markers");
    for (const MapMarker& m : in.warnings) j.element({{"x", m.xy.x()}, {"y", m.xy.y()}, {"label", m.label}});
    j.end_array();
    for (const auto& [key, value] : holes.items()) j.put(key, value);
    j.finish();
  });
}

}  // namespace vantage::report::detail
