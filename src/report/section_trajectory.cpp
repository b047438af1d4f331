// The HTML report's section of a multirotor trajectory (trajectory.json): clearance, time, profiles.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "report_page.hpp"
#include "sight_html.hpp"
#include "vantage/report/svg_plot.hpp"

namespace vantage::report::detail {

namespace {

class TrajectorySection final : public Section {
 public:
  Verdict verdict(const Page& page, const Result& r) const override {
    const TrajectoryRecord& tr = r.as<TrajectoryRecord>();
    std::vector<std::string> parts;
    const std::size_t bad = tr.clearance_violations.size();
    bool ok = bad == 0;
    parts.push_back(fmt::format("least clearance {} m (required {} m), {} curve{} closer", fixed(tr.min_clearance_m, 2),
                                fixed(tr.clearance_m, 1), bad, bad == 1 ? "" : "s"));
    parts.push_back(fmt::format("{} s for {} m", fixed(tr.time_s, 1), fixed(tr.length_m, 0)));
    if (tr.coverage) coverage_part(*tr.coverage, page.target_for(r), parts, ok);
    sight_verdict(r.j, r.j.value("sight_legs", json::array()).size(), parts, ok);
    return verdict_of(ok, parts);
  }

  std::vector<Tile> tiles(const Page& page, const Result& r) const override {
    const TrajectoryRecord& tr = r.as<TrajectoryRecord>();
    std::vector<Tile> t;
    t.push_back({"time", fixed(tr.time_s, 1) + " s", "time_s", tr.time_s, 0, "mean " + fixed(tr.mean_speed_mps, 2) + " m/s"});
    t.push_back({"length", fixed(tr.length_m, 0) + " m", "length_m", tr.length_m, 0, ""});
    t.push_back({"least clearance", fixed(tr.min_clearance_m, 2) + " m", "min_clearance_m", tr.min_clearance_m,
                 tr.min_clearance_m >= tr.clearance_m ? 1 : -1, "required " + fixed(tr.clearance_m, 1) + " m"});
    t.push_back({"sharp turns", std::to_string(tr.sharp_turns), "sharp_turns", double(tr.sharp_turns), 0,
                 "of " + std::to_string(tr.turns)});
    if (tr.coverage) t.push_back(coverage_tile("coverage of the flown path", *tr.coverage, "coverage", page.target_for(r)));
    sight_tiles(r.j, t);
    return t;
  }

  Figures figures(const Page&, const Result& r) const override {
    const TrajectoryRecord& tr = r.as<TrajectoryRecord>();
    Figures f;
    f.min_clearance_m = tr.min_clearance_m;
    f.clearance_m = tr.clearance_m;
    return f;
  }

  std::string body(Page& page, const Result& r) const override {
    const json& j = r.j;
    std::ostringstream o;
    std::vector<MapMark> marks;
    std::vector<std::vector<Cell>> rows;
    for (const ClearanceViolationRow& v : r.as<TrajectoryRecord>().clearance_violations) {
      const double x = v.at.x(), y = v.at.y(), z = v.at.z();
      marks.push_back({x,
                       y,
                       "!",
                       "unsafe",
                       fmt::format("curve {} too close", v.curve + 1),
                       {fmt::format("clearance {} m", fixed(v.min_clearance_m, 2))}});
      rows.push_back({Cell::number(double(v.curve + 1), 0), Cell::number(v.min_clearance_m, 2, "m"),
                      Cell::text(fmt::format("{}, {}, {}", fixed(x, 1), fixed(y, 1), fixed(z, 1))),
                      Cell::text(v.intersects ? "yes" : "no")});
    }
    o << page.map(r, "trajectory.png", marks, "the flown trajectory, coloured by speed");
    const Csv csv = read_csv(r.dir / "trajectory.csv");
    const int cx = csv.column("x"), cy = csv.column("y"), cz = csv.column("z"), cv = csv.column("speed");
    if (cx >= 0 && cy >= 0 && cz >= 0) {
      SvgSeries a{"altitude", {}, {}, false, true, {}}, v{"speed", {}, {}, false, true, {}};
      double s = 0.0;
      for (std::size_t i = 0; i < csv.rows.size(); ++i) {
        const auto& row = csv.rows[i];
        if (i > 0) {
          const auto& p = csv.rows[i - 1];
          s += std::sqrt(std::pow(row[std::size_t(cx)] - p[std::size_t(cx)], 2) +
                         std::pow(row[std::size_t(cy)] - p[std::size_t(cy)], 2) +
                         std::pow(row[std::size_t(cz)] - p[std::size_t(cz)], 2));
        }
        a.x.push_back(s), a.y.push_back(row[std::size_t(cz)]);
        v.x.push_back(s), v.y.push_back(cv >= 0 ? row[std::size_t(cv)] : NAN);
      }
      thin(a), thin(v);
      o << profile_plots({a}, {v});
    }
    o << "<h4>Curves closer than the clearance</h4>"
      << (rows.empty() ? std::string("<p>none</p>")
                       : table_html({"curve", "clearance", "closest at x, y, z", "through a surface"}, rows, "sortable legs"));
    o << sight_html(j, "sight_legs");
    o << comparison_table(j.value("comparison", json::array()));
    o << page.file_links(r, {"trajectory.csv", "trajectory.json", "compare.csv", "compare.md"});
    o << page.parameters_and_inputs(
        j, {"vehicle", "method", "periodic", "count", "delta_m", "seed", "clearance_m", "along_track_m", "seconds", "limits"});
    return o.str();
  }
};

}  // namespace

const Section& trajectory_section() {
  static const TrajectorySection section;
  return section;
}

}  // namespace vantage::report::detail
