// The HTML report's section of a fleet on persistent surveillance (fleet.json): aircraft and revisit intervals.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "report_page.hpp"
#include "vantage/report/svg_plot.hpp"

namespace vantage::report::detail {

namespace {

class FleetSection final : public Section {
 public:
  Verdict verdict(const Page&, const Result& r) const override {
    const FleetRecord& f = r.as<FleetRecord>();
    std::vector<std::string> parts;
    parts.push_back(fmt::format("{} UAV{} ({}), revisit p95 {} s, max {} s", f.uavs, f.uavs == 1 ? "" : "s", f.mode,
                                fixed(f.revisit.p95_s, 1), fixed(f.revisit.max_s, 1)));
    if (!f.revisit_within_s) return {0, parts.front() + "; " + percent(f.revisit.seen_share) + " seen"};
    const double share = f.revisited_within_share.value_or(NAN);
    parts.push_back(fmt::format("{} revisited within {} s", percent(share), fixed(*f.revisit_within_s, 0)));
    return verdict_of(share >= 1.0, parts);
  }

  std::vector<Tile> tiles(const Page&, const Result& r) const override {
    const FleetRecord& f = r.as<FleetRecord>();
    std::vector<Tile> t;
    t.push_back({"aircraft", std::to_string(f.uavs), "uavs", double(f.uavs), 0, f.mode});
    t.push_back({"revisit p95", fixed(f.revisit.p95_s, 1) + " s", "revisit_s.p95", f.revisit.p95_s, 0,
                 "median " + fixed(f.revisit.p50_s, 1) + " s"});
    t.push_back({"revisit max", fixed(f.revisit.max_s, 1) + " s", "revisit_s.max", f.revisit.max_s, 0, ""});
    t.push_back({"seen", percent(f.revisit.seen_share), "seen_share", f.revisit.seen_share, 0, ""});
    return t;
  }

  Figures figures(const Page&, const Result&) const override { return {}; }

  std::string body(Page& page, const Result& r) const override {
    const json& j = r.j;
    std::ostringstream o;
    o << page.map(r, "revisit.png", {}, "revisit interval per cell");
    o << histogram_plot(j.value("revisit_histogram_s", json()), "revisit", "s",
                        "Revisit interval (longest gap between observations) of the seen area",
                        "revisit interval, s (lower edge of each bin)", 560);
    std::vector<std::vector<Cell>> rows;
    for (const FleetAircraftRecord& a : r.as<FleetRecord>().aircraft)
      rows.push_back({Cell::number(double(a.uav), 0), Cell::number(double(a.waypoints.size()), 0),
                      Cell::number(a.length_m, 0, "m"), Cell::number(a.period_s, 1, "s"),
                      Cell::number(a.start_offset_s, 1, "s")});
    if (!rows.empty())
      o << "<h4>Aircraft</h4>"
        << table_html({"UAV", "waypoints", "loop length", "period", "start offset"}, rows, "sortable aircraft");
    json params = j;
    params.erase("aircraft");
    params.erase("revisit_histogram_s");
    o << "<h4>Figures</h4>" << parameters_html(params);
    return o.str();
  }
};

}  // namespace

const Section& fleet_section() {
  static const FleetSection section;
  return section;
}

}  // namespace vantage::report::detail
