// The HTML report's section of a fixed-wing tour (tour.json): length, turns, Dubins legs, profiles.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "report_page.hpp"
#include "sight_html.hpp"
#include "vantage/report/svg_plot.hpp"

namespace vantage::report::detail {

namespace {

class TourSection final : public Section {
 public:
  Verdict verdict(const Page& page, const Result& r) const override {
    const TourRecord& tour = r.as<TourRecord>();
    std::vector<std::string> parts;
    bool ok = tour.unsafe_legs == 0;
    parts.push_back(fmt::format("{} unsafe legs", tour.unsafe_legs));
    parts.push_back(fmt::format("{} m, {} s; {} of {} turns sharp", fixed(tour.length_m, 0), fixed(tour.flight_time_s, 0),
                                tour.sharp_turns, tour.turns));
    if (tour.coverage) coverage_part(*tour.coverage, page.target_for(r), parts, ok);
    sight_verdict(r.j, r.j.value("sight_legs", json::array()).size(), parts, ok);
    return verdict_of(ok, parts);
  }

  std::vector<Tile> tiles(const Page& page, const Result& r) const override {
    const TourRecord& tour = r.as<TourRecord>();
    std::vector<Tile> t;
    t.push_back({"flight time", fixed(tour.flight_time_s, 0) + " s", "flight_time_s", tour.flight_time_s, 0,
                 "at " + fixed(tour.speed_mps, 1) + " m/s"});
    t.push_back({"length", fixed(tour.length_m, 0) + " m", "length_m", tour.length_m, 0, fixed(tour.arc_m, 0) + " m of turns"});
    t.push_back({"sharp turns", std::to_string(tour.sharp_turns), "sharp_turns", double(tour.sharp_turns), 0,
                 "of " + std::to_string(tour.turns)});
    t.push_back({"unsafe legs", std::to_string(tour.unsafe_legs), "unsafe_legs", double(tour.unsafe_legs),
                 tour.unsafe_legs > 0 ? -1 : 1, ""});
    if (tour.coverage) t.push_back(coverage_tile("coverage of the flown path", *tour.coverage, "coverage", page.target_for(r)));
    sight_tiles(r.j, t);
    return t;
  }

  Figures figures(const Page&, const Result& r) const override {
    Figures f;
    f.unsafe_legs = double(r.as<TourRecord>().unsafe_legs);
    return f;
  }

  std::string body(Page& page, const Result& r) const override {
    const json& j = r.j;
    std::ostringstream o;
    o << page.map(r, "tour.png", {}, "the flown tour over the coverage");
    const Csv csv = read_csv(r.dir / "tour.csv");
    const int cu = csv.column("uav"), cs = csv.column("s"), cz = csv.column("z");
    if (cs >= 0 && cz >= 0) {
      std::map<int, SvgSeries> alt;
      for (const auto& row : csv.rows) {
        const int uav = cu >= 0 ? int(row[std::size_t(cu)]) : 1;
        auto& s = alt[uav];
        s.name = "UAV " + std::to_string(uav);
        s.x.push_back(row[std::size_t(cs)]), s.y.push_back(row[std::size_t(cz)]);
      }
      std::vector<SvgSeries> a, v;
      for (auto& [uav, s] : alt) {
        thin(s);
        // A fixed-wing tour is flown at one airspeed (tour.json speed_mps).
        const double speed = r.as<TourRecord>().speed_mps;
        v.push_back({s.name, {s.x.front(), s.x.back()}, {speed, speed}, false, true, {}});
        a.push_back(std::move(s));
      }
      o << profile_plots(a, v);
    }
    o << comparison_table(j.value("comparison", json::array()));
    std::vector<std::vector<Cell>> rows;
    // The Dubins words of a one-aircraft tour (a fleet's are per aircraft, in tour.json).
    const TourRecord& tour = r.as<TourRecord>();
    const std::vector<TourLegRow> none;
    const std::vector<TourLegRow>& legs = tour.aircraft.size() == 1 ? tour.aircraft.front().legs : none;
    for (std::size_t k = 0; k < legs.size(); ++k)
      rows.push_back({Cell::number(double(k + 1), 0), Cell::text(legs[k].word), Cell::number(legs[k].length_m, 1, "m")});
    if (!rows.empty()) o << "<h4>Legs (Dubins words)</h4>" << table_html({"leg", "word", "length"}, rows, "sortable legs");
    o << sight_html(j, "sight_legs");
    o << page.file_links(r, {"tour.csv", "tour.json", "compare.csv", "compare.md"});
    o << page.parameters_and_inputs(
        j, {"vehicle", "method", "closed", "count", "turn_radius_m", "speed_mps", "delta_m", "headings", "seed", "uavs", "step_m",
            "along_track_m", "lower_bound_m", "etsp_length_m", "seconds"});
    return o.str();
  }
};

}  // namespace

const Section& tour_section() {
  static const TourSection section;
  return section;
}

}  // namespace vantage::report::detail
