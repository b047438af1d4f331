// The HTML report's section of planned waypoints (waypoints.json): coverage and area per waypoint.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "report_page.hpp"
#include "vantage/report/svg_plot.hpp"

namespace vantage::report::detail {

namespace {

class WaypointsSection final : public Section {
 public:
  Verdict verdict(const Page& page, const Result& r) const override {
    const WaypointsRecord& w = r.as<WaypointsRecord>();
    std::vector<std::string> parts;
    bool ok = true;
    coverage_part(w.coverage, page.target_for(r), parts, ok);
    parts.push_back(fmt::format("{} waypoints, status {}", w.count, w.status));
    return verdict_of(ok, parts);
  }

  std::vector<Tile> tiles(const Page& page, const Result& r) const override {
    const WaypointsRecord& w = r.as<WaypointsRecord>();
    std::vector<Tile> t;
    t.push_back(coverage_tile("coverage", w.coverage, "coverage", page.target_for(r)));
    t.push_back({"waypoints", std::to_string(w.count), "count", double(w.count), 0, w.method});
    t.push_back({"route", fixed(w.route_length_m, 0) + " m", "route_length_m", w.route_length_m, 0, ""});
    t.push_back({"holes", std::to_string(w.hole_count), "hole_count", double(w.hole_count), 0, ""});
    return t;
  }

  Figures figures(const Page&, const Result& r) const override {
    Figures f;
    f.coverage = r.as<WaypointsRecord>().coverage;
    return f;
  }

  // The methods that aim at a coverage (greedy, art-gallery …) name it in their details.
  double own_target(const Result& r) const override {
    for (const auto& [key, value] : r.as<WaypointsRecord>().detail_numbers)
      if (key == "target_coverage") return value;
    return NAN;
  }

  std::string body(Page& page, const Result& r) const override {
    const json& j = r.j;
    std::ostringstream o;
    o << page.map(r, "coverage.png", {}, "coverage of the planned waypoints");
    const std::vector<WaypointRow>& wps = r.as<WaypointsRecord>().waypoints;
    std::vector<WaypointArea> bars;
    for (std::size_t i = 0; i < wps.size(); ++i) bars.push_back({i + 1, wps[i].seen_area_m2, wps[i].unique_area_m2});
    o << page.per_waypoint_chart(bars, "waypoints");
    std::vector<std::vector<Cell>> rows;
    for (std::size_t i = 0; i < wps.size(); ++i)
      rows.push_back({Cell::number(double(i + 1), 0), Cell::number(wps[i].position.x(), 1), Cell::number(wps[i].position.y(), 1),
                      Cell::number(wps[i].position.z(), 1), Cell::number(wps[i].seen_area_m2, 0, "m²"),
                      Cell::number(wps[i].unique_area_m2, 0, "m²")});
    if (!rows.empty())
      o << "<h4>Waypoints</h4>" << table_html({"#", "x", "y", "z", "seen", "unique"}, rows, "sortable waypoints");
    o << page.file_links(r, {"waypoints.csv", "waypoints.json"});
    o << page.parameters_and_inputs(j, {"method", "status", "bound", "bound_kind", "zmin_m", "zmax_m", "seed", "resolution_m",
                                        "samples", "camera", "details"});
    return o.str();
  }
};

}  // namespace

const Section& waypoints_section() {
  static const WaypointsSection section;
  return section;
}

}  // namespace vantage::report::detail
