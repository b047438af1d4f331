#include "vantage/report/paper_page.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <sstream>
#include <utility>
#include <vector>

#include "json_file.hpp"
#include "vantage/core/error.hpp"
#include "vantage/io/atomic_file.hpp"
#include "vantage/report/tour_json.hpp"
#include "vantage/report/trajectory_json.hpp"

namespace vantage::report {
namespace fs = std::filesystem;

namespace {

// The paper's printed figures (reference values, not results): Table 1 (execution times of the
// tour methods, s), Table 2 (execution times, single UAV, s) and Table 3 (mean speed m/s,
// minimum coverage time s) of Sec. 3.3.
struct PaperTour {
  const char* ours;   // our method name
  const char* paper;  // the paper's
  double seconds;
};
constexpr PaperTour kTable1[] = {{"spiral", "SA", 3.21}, {"alternating", "AA", 3.69},     {"ga", "GA", 10.36},
                                 {"gwo", "GWO", 16.14},  {"csa", "Proposed (CSA)", 4.84}, {"dp", "—", -1.0}};
struct PaperTrajectory {
  const char* ours;
  const char* paper;
  double exec_s, speed_single, time_single, speed_multi, time_multi;
};
constexpr PaperTrajectory kTables23[] = {{"tos", "TOS", 3.48, 6.5, 22.2, 5.1, 7.4},
                                         {"3daa", "3DAA", 4.74, 6.5, 13.6, 6.5, 8.7},
                                         {"ea", "EA", 5.30, 6.6, 12.5, 6.8, 6.5},
                                         {"som", "Proposed (SOM + LIO)", 5.14, 6.8, 7.9, 6.8, 4.2}};
constexpr double kPaperRevisitDrop = 0.47;  // Sec. 3.3.2: "reduced by about 47 %"

std::string f1(double v) { return fmt::format("{:.1f}", v); }
std::string pct(double v) { return fmt::format("{:.2f} %", 100.0 * v); }
std::string link_img(const std::string& rel) {
  return "<a href=\"" + rel + "\"><img src=\"" + rel + "\" alt=\"" + rel + "\"></a>";
}

struct FleetSummary {
  std::size_t uavs = 1;
  std::string mode;
  double mean_gap_s = 0.0, revisit_mean_s = 0.0, longest_period_s = 0.0;
  std::optional<double> min_separation_m;
};

std::optional<FleetSummary> read_fleet(const fs::path& file) {
  if (!fs::exists(file)) return std::nullopt;
  const std::string path = file.string();
  const auto j = detail::read_json_file(path);
  FleetSummary f;
  f.uavs = detail::field<std::size_t>(j, "uavs", 1, path);
  f.mode = detail::field<std::string>(j, "mode", "", path);
  f.mean_gap_s = detail::field<double>(j, "mean_gap_s", 0.0, path);
  if (j.contains("revisit_s") && j["revisit_s"].is_object())
    f.revisit_mean_s = detail::field<double>(j["revisit_s"], "mean", 0.0, path);
  f.min_separation_m = detail::optional_number(j, "min_separation_m", path);
  if (j.contains("aircraft") && j["aircraft"].is_array())
    for (const auto& a : j["aircraft"])
      f.longest_period_s = std::max(f.longest_period_s, detail::field<double>(a, "period_s", 0.0, path));
  return f;
}

void missing(std::ostream& o, const fs::path& rel) {
  o << "<p class=\"missing\">not run: " << rel.generic_string() << " is missing (scripts/paper.sh writes it)</p>\n";
}

bool table1(std::ostream& o, const fs::path& dir) {
  o << "<h2>Sec. 2.3.1 — one area of 700 × 900 m, fixed-wing tours (Table 1)</h2>\n";
  const fs::path rel = "table1/2-tour";
  if (!fs::exists(dir / rel / "tour.json")) return missing(o, rel / "tour.json"), false;
  const TourRecord t = read_tour_json((dir / rel / "tour.json").string());
  o << "<p>" << t.count << " lattice waypoints at 120 m (90° cone), turning radius " << t.turn_radius_m << " m, " << t.speed_mps
    << " m/s, closed loop. The paper compares execution times (its machine) and, in words, length and "
       "sharp turns: CSA shorter than SA and GWO, fewer sharp turns than AA and GA.</p>\n"
    << "<table><tr><th>method</th><th>paper</th><th>paper time (s)</th><th>our time (s)</th><th>length (m)</th>"
       "<th>sharp turns</th><th>flight time (s)</th></tr>\n";
  const TourComparisonRow* csa = nullptr;
  for (const auto& r : t.comparison)
    if (r.method == "csa") csa = &r;
  for (const auto& p : kTable1)
    for (const auto& r : t.comparison)
      if (r.method == p.ours)
        o << "<tr><td>" << r.method << "</td><td>" << p.paper << "</td><td>"
          << (p.seconds > 0 ? fmt::format("{:.2f}", p.seconds) : "—") << "</td><td>" << fmt::format("{:.3f}", r.seconds)
          << "</td><td>" << f1(r.length_m) << "</td><td>" << r.sharp_turns << "</td><td>" << f1(r.flight_time_s)
          << "</td></tr>\n";
  o << "</table>\n";
  if (csa) {
    o << "<ul>";
    for (const auto& r : t.comparison) {
      if (r.method == "spiral" || r.method == "gwo")
        o << "<li>CSA shorter than " << (r.method == "spiral" ? "SA" : "GWO") << ": "
          << (csa->length_m < r.length_m ? "yes" : "<b>no</b>") << " ("
          << fmt::format("{:+.1f} %", 100.0 * (csa->length_m / r.length_m - 1.0)) << ")</li>";
      if (r.method == "alternating" || r.method == "ga")
        o << "<li>CSA fewer sharp turns than " << r.method << ": " << (csa->sharp_turns < r.sharp_turns ? "yes" : "<b>no</b>")
          << " (" << csa->sharp_turns << " vs " << r.sharp_turns << ")</li>";
    }
    o << "</ul>\n";
  }
  o << link_img((rel / "tour.png").generic_string()) << "\n";
  return true;
}

bool disjoint(std::ostream& o, const fs::path& dir) {
  o << "<h2>Sec. 2.3.2 — two disjoint areas in 600 × 600 m: one UAV per area against one UAV</h2>\n";
  const fs::path one = "disjoint/2-tour-1uav", two = "disjoint/2-tour-2uav";
  if (!fs::exists(dir / one / "tour.json") || !fs::exists(dir / two / "tour.json"))
    return missing(o, "disjoint/2-tour-{1,2}uav/tour.json"), false;
  o << "<p>The paper shows the paths (Fig. 6) and no figures; ours: CSA with the areas as clusters.</p>\n"
    << "<table><tr><th>UAVs</th><th>aircraft: length (m), loop (s)</th><th>mean gap between visits (s)</th>"
       "<th>mean revisit interval (s)</th></tr>\n";
  for (const auto& rel : {one, two}) {
    const TourRecord t = read_tour_json((dir / rel / "tour.json").string());
    const auto f = read_fleet(dir / rel / "fleet.json");
    std::string per;
    for (const auto& a : t.aircraft) per += fmt::format("UAV {}: {:.0f} m, {:.1f} s; ", a.uav, a.length_m, a.flight_time_s);
    if (t.aircraft.empty()) per = fmt::format("{:.0f} m, {:.1f} s", t.length_m, t.flight_time_s);
    o << "<tr><td>" << t.uavs << "</td><td>" << per << "</td><td>" << (f ? f1(f->mean_gap_s) : "—") << "</td><td>"
      << (f ? f1(f->revisit_mean_s) : "—") << "</td></tr>\n";
  }
  o << "</table>\n" << link_img((one / "tour.png").generic_string()) << link_img((two / "tour.png").generic_string()) << "\n";
  return true;
}

// Returns the least and largest ratio of our loop time to the paper's coverage time.
std::pair<double, double> trajectory_table(std::ostream& o, const TrajectoryRecord& t, const char* limits) {
  std::pair<double, double> ratio{INFINITY, 0.0};
  o << "<h3>" << limits << " (v_hor " << t.v_hor << " m/s, v_ver " << t.v_ver << " m/s)</h3>\n"
    << "<table><tr><th>method</th><th>paper</th><th>paper exec (s)</th><th>our exec (s)</th><th>paper speed (m/s)</th>"
       "<th>our mean speed (m/s)</th><th>paper coverage time (s)</th><th>our loop time (s)</th><th>length (m)</th>"
       "<th>sharp turns</th><th>coverage of the flown path</th></tr>\n";
  for (const auto& p : kTables23)
    for (const auto& r : t.comparison)
      if (r.method == p.ours) {
        ratio = {std::min(ratio.first, r.time_s / p.time_single), std::max(ratio.second, r.time_s / p.time_single)};
        o << "<tr><td>" << r.method << "</td><td>" << p.paper << "</td><td>" << fmt::format("{:.2f}", p.exec_s) << "</td><td>"
          << fmt::format("{:.3f}", r.seconds) << "</td><td>" << f1(p.speed_single) << "</td><td>"
          << fmt::format("{:.2f}", r.mean_speed_mps) << "</td><td>" << f1(p.time_single) << "</td><td>" << f1(r.time_s)
          << "</td><td>" << f1(r.length_m) << "</td><td>" << r.sharp_turns << "</td><td>" << (r.coverage ? pct(*r.coverage) : "—")
          << "</td></tr>\n";
      }
  o << "</table>\n";
  return ratio;
}

bool scene(std::ostream& o, const fs::path& dir, std::size_t& runs) {
  o << "<h2>Sec. 3.3 — the 20 × 20 m scene with three prisms, multirotor trajectories (Tables 2–3)</h2>\n";
  bool any = false;
  std::pair<double, double> table4_ratio{0.0, 0.0};
  for (const auto& [rel, name] : {std::pair<const char*, const char*>{"scene/2-table4", "The paper's Table 4 limits"},
                                  {"scene/3-realistic", "Realistic limits"}}) {
    if (!fs::exists(dir / rel / "trajectory.json")) {
      missing(o, fs::path(rel) / "trajectory.json");
      continue;
    }
    const auto ratio = trajectory_table(o, read_trajectory_json((dir / rel / "trajectory.json").string()), name);
    if (!any) table4_ratio = ratio;
    o << link_img((fs::path(rel) / "trajectory.png").generic_string()) << "\n";
    any = true;
    ++runs;
  }
  o << "<p class=\"caveat\">The paper's Table 3 mean speeds (6.5–6.8 m/s) exceed its own Table 4 limits "
       "(v_hor = 1.2 m/s, v_ver = 0.5 m/s), so its times cannot be reproduced as printed: under the Table 4 limits our "
    << (table4_ratio.second > 0.0
            ? fmt::format("loops take {:.1f}–{:.1f}× its coverage times", table4_ratio.first, table4_ratio.second)
            : std::string("loops are slower than its coverage times"))
    << ", and the same comparison under realistic limits is shown beside them. Its execution times are of another "
       "machine and implementation.</p>\n";
  o << "<h3>Sec. 3.3.2 — one UAV against two and three (Table 4 limits, flying loops)</h3>\n";
  const auto base = read_fleet(dir / "scene/4-1uav/fleet.json");
  if (!base) return missing(o, "scene/4-1uav/fleet.json"), any;
  o << "<table><tr><th>run</th><th>UAVs</th><th>longest loop (s)</th><th>least separation (m)</th>"
       "<th>mean gap between visits (s; 0 = always in view)</th><th>vs one UAV</th><th>mean revisit interval (s)</th><th>vs one "
       "UAV</th>"
       "<th>paper</th></tr>\n";
  for (const char* rel : {"scene/4-1uav", "scene/5-2uav-spaced", "scene/5-2uav-partition", "scene/6-3uav-partition"}) {
    const auto f = read_fleet(dir / rel / "fleet.json");
    if (!f) {
      o << "<tr><td>" << rel << "</td><td colspan=\"8\">not run</td></tr>\n";
      continue;
    }
    ++runs;
    const bool first = f->uavs == 1;
    auto change = [&](double v, double b) {
      return first || b <= 0.0 ? std::string("—") : fmt::format("{:+.0f} %", 100.0 * (v / b - 1.0));
    };
    const std::string paper = first ? "—"
                              : f->uavs == 2
                                  ? fmt::format("about {:+.0f} % (mean time between observations)", -100.0 * kPaperRevisitDrop)
                                  : "not given (three paths leave overlaps uncovered)";
    o << "<tr><td>" << rel << "</td><td>" << f->uavs << " " << f->mode << "</td><td>" << f1(f->longest_period_s) << "</td><td>"
      << (f->min_separation_m ? f1(*f->min_separation_m) : "—") << "</td><td>" << f1(f->mean_gap_s) << "</td><td>"
      << change(f->mean_gap_s, base->mean_gap_s) << "</td><td>" << f1(f->revisit_mean_s) << "</td><td>"
      << change(f->revisit_mean_s, base->revisit_mean_s) << "</td><td>" << paper << "</td></tr>\n";
  }
  o << "</table>\n";
  for (const char* rel : {"scene/5-2uav-spaced", "scene/5-2uav-partition"})
    if (fs::exists(dir / rel / "revisit.png")) o << link_img((fs::path(rel) / "revisit.png").generic_string());
  o << "\n";
  return true;
}

}  // namespace

std::size_t write_paper_page(const std::string& dir) {
  if (!fs::is_directory(dir)) throw_io_error(dir, "is not a directory");
  std::ostringstream body;
  std::size_t runs = 0;
  runs += table1(body, dir) ? 1 : 0;
  runs += disjoint(body, dir) ? 2 : 0;
  scene(body, dir, runs);
  if (runs == 0) throw_input_error(dir, 0, "holds none of the paper's runs (run scripts/paper.sh first)");
  io::write_file_atomically((fs::path(dir) / "index.html").string(), [&](std::ostream& o) {
    o << "<!doctype html><html><head><meta charset=\"utf-8\"><title>vantage: the paper's comparisons</title><style>"
         "body{font:15px/1.45 system-ui,sans-serif;max-width:1200px;margin:2em auto;padding:0 1em;color:#222}"
         "table{border-collapse:collapse;margin:.6em 0}td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}"
         "th{background:#f2f2f2}td:first-child,th:first-child{text-align:left}img{max-width:48%;margin:4px;border:1px solid #ddd}"
         ".caveat{background:#fff6e0;padding:.5em .8em;border-left:4px solid #e0a000}.missing{color:#a00}"
         "</style></head><body><h1>The paper's comparisons, reproduced</h1>"
         "<p>Each section runs the paper's scene with every method and puts the paper's printed figures beside ours. "
         "Times in the paper's columns are of its machine.</p>\n"
      << body.str() << "</body></html>\n";
  });
  return runs;
}

}  // namespace vantage::report
