#include "vantage/report/html_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <filesystem>
#include <sstream>
#include <vector>

#include "vantage/core/error.hpp"
#include "vantage/io/atomic_file.hpp"
#include "vantage/report/coverage_json.hpp"
#include "vantage/report/fill_gaps_json.hpp"
#include "vantage/report/optimize_json.hpp"
#include "vantage/report/tour_json.hpp"
#include "vantage/report/trajectory_json.hpp"
#include "vantage/report/waypoints_json.hpp"

namespace vantage::report {
namespace fs = std::filesystem;

namespace {

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

// "–" for a figure that is not there (0 samples, a key an older file lacks).
std::string num(double v, const char* spec = "{:.4g}") { return std::isfinite(v) ? fmt::format(fmt::runtime(spec), v) : "–"; }
std::string pct(double fraction) { return fmt::format("{:.2f} %", 100.0 * fraction); }

std::string img(const fs::path& rel) {
  return "<a href=\"" + escape(rel.generic_string()) + "\"><img src=\"" + escape(rel.generic_string()) +
         "\" loading=\"lazy\"></a>";
}

void images(std::ostream& o, const fs::path& abs_dir, const fs::path& rel_dir, std::initializer_list<const char*> names) {
  for (const char* png : names)
    if (fs::exists(abs_dir / png)) o << img(rel_dir / png);
}

void audit_section(std::ostream& o, const AuditSummary& a) {
  o << "<table><tr><th>coverage</th><td>" << pct(a.coverage) << "</td></tr>"
    << "<tr><th>covered / target</th><td>" << num(a.covered_area_m2, "{:.0f}") << " / " << num(a.target_area_m2, "{:.0f}")
    << " m²</td></tr>"
    << "<tr><th>cameras</th><td>" << a.cameras << " (" << escape(a.mode) << ")</td></tr>"
    << "<tr><th>samples</th><td>" << a.samples << " at " << num(a.resolution_m) << " m</td></tr>"
    << "<tr><th>best GSD median / p95</th><td>" << num(a.gsd_median_cm, "{:.2f}") << " / " << num(a.gsd_p95_cm, "{:.2f}")
    << " cm</td></tr>"
    << "<tr><th>holes</th><td>" << a.hole_count << "</td></tr>";
  if (a.legs > 0) o << "<tr><th>unsafe legs</th><td>" << a.unsafe_legs << " of " << a.legs << "</td></tr>";
  o << "<tr><th>rays / time</th><td>" << a.rays_cast << " in " << num(a.seconds, "{:.2f}") << " s</td></tr></table>\n";
}

void optimize_section(std::ostream& o, const OptimizeSummary& s) {
  o << "<table><tr><th></th><th>coverage</th><th>mean height above surface</th><th>mean GSD</th></tr>";
  auto row = [&](const std::string& name, const PlanFigures& r) {
    o << "<tr><th>" << escape(name) << "</th><td>" << pct(r.coverage) << "</td><td>"
      << num(r.mean_height_above_surface_m, "{:.1f}") << " m</td><td>" << num(r.mean_gsd_cm, "{:.2f}") << " cm</td></tr>";
  };
  row("before", s.before);
  row("after", s.after);
  for (const auto& [name, r] : s.baselines) row("baseline: " + name, r);
  o << "</table><p>" << s.evaluations << " coverage evaluations in " << num(s.seconds, "{:.2f}") << " s</p>\n";
}

void waypoints_section(std::ostream& o, const WaypointsRecord& w) {
  o << "<table><tr><th>method</th><td>" << escape(w.method.empty() ? "?" : w.method) << "</td></tr><tr><th>waypoints</th><td>"
    << w.count << "</td></tr><tr><th>bound</th><td>" << (w.bound ? num(*w.bound, "{:.0f}") : "–")
    << "</td></tr><tr><th>audited coverage</th><td>" << pct(w.coverage) << "</td></tr><tr><th>time</th><td>"
    << num(w.seconds, "{:.2f}") << " s</td></tr></table>\n";
}

void fill_gaps_section(std::ostream& o, const FillGapsRecord& f) {
  o << "<table><tr><th>waypoints</th><td>" << f.count_before << " + " << f.added
    << " added</td></tr><tr><th>audited coverage</th><td>" << pct(f.coverage_before) << " &rarr; " << pct(f.coverage)
    << "</td></tr><tr><th>route length</th><td>" << num(f.route_length_before_m, "{:.0f}") << " &rarr; "
    << num(f.route_length_m, "{:.0f}") << " m</td></tr></table>\n";
}

void tour_section(std::ostream& o, const TourRecord& t) {
  o << "<table><tr><th>method</th><td>" << escape(t.method) << (t.uavs > 1 ? fmt::format(", {} UAVs", t.uavs) : "")
    << "</td></tr><tr><th>waypoints</th><td>" << t.count << (t.closed ? " (closed loop)" : " (open path)")
    << "</td></tr><tr><th>length</th><td>" << num(t.length_m, "{:.0f}") << " m (" << num(t.straight_m, "{:.0f}")
    << " m straight, " << num(t.arc_m, "{:.0f}") << " m of turns at ρ = " << num(t.turn_radius_m, "{:g}")
    << " m)</td></tr><tr><th>flight time</th><td>" << num(t.flight_time_s, "{:.0f}") << " s at " << num(t.speed_mps, "{:g}")
    << " m/s</td></tr><tr><th>sharp turns</th><td>" << t.sharp_turns << " of " << t.turns << "</td></tr>";
  if (t.coverage) o << "<tr><th>coverage of the flown path</th><td>" << pct(*t.coverage) << "</td></tr>";
  o << "</table>\n";
  if (t.comparison.empty()) return;
  o << "<table><tr><th>method</th><th>flight time (s)</th><th>length (m)</th><th>straight (m)</th><th>arcs (m)</th>"
    << "<th>sharp turns</th><th>compute (s)</th></tr>";
  for (const auto& c : t.comparison)
    o << "<tr><td>" << escape(c.method) << "</td><td>" << num(c.flight_time_s, "{:.1f}") << "</td><td>"
      << num(c.length_m, "{:.0f}") << "</td><td>" << num(c.straight_m, "{:.0f}") << "</td><td>" << num(c.arc_m, "{:.0f}")
      << "</td><td>" << c.sharp_turns << "</td><td>" << num(c.seconds, "{:.3f}") << "</td></tr>";
  o << "</table>\n";
}

void trajectory_section(std::ostream& o, const TrajectoryRecord& t) {
  o << "<table><tr><th>method</th><td>" << escape(t.method) << "</td></tr><tr><th>waypoints</th><td>" << t.count
    << (t.periodic ? " (periodic loop)" : " (closed, from rest to rest)") << "</td></tr><tr><th>time</th><td>"
    << num(t.time_s, "{:.1f}") << " s for " << num(t.length_m, "{:.0f}") << " m (mean " << num(t.mean_speed_mps, "{:.2f}")
    << " m/s, limits " << num(t.v_hor, "{:g}") << " / " << num(t.v_ver, "{:g}") << " m/s)</td></tr><tr><th>clearance</th><td>"
    << num(t.min_clearance_m, "{:.2f}") << " m least (required " << num(t.clearance_m, "{:g}") << " m), "
    << t.clearance_violations.size() << " curve(s) closer</td></tr>";
  if (t.coverage) o << "<tr><th>coverage of the flown path</th><td>" << pct(*t.coverage) << "</td></tr>";
  o << "</table>\n";
  if (t.comparison.empty()) return;
  o << "<table><tr><th>method</th><th>time (s)</th><th>length (m)</th><th>mean speed (m/s)</th><th>sharp turns</th>"
    << "<th>coverage</th><th>clearance violations</th></tr>";
  for (const auto& c : t.comparison)
    o << "<tr><td>" << escape(c.method) << "</td><td>" << num(c.time_s, "{:.1f}") << "</td><td>" << num(c.length_m, "{:.0f}")
      << "</td><td>" << num(c.mean_speed_mps, "{:.2f}") << "</td><td>" << c.sharp_turns << "</td><td>"
      << (c.coverage ? pct(*c.coverage) : "–") << "</td><td>" << c.clearance_violations << "</td></tr>";
  o << "</table>\n";
}

bool is_result(const std::string& name) {
  return name == "coverage.json" || name == "optimize.json" || name == "waypoints.json" || name == "fill_gaps.json" ||
         name == "tour.json" || name == "trajectory.json";
}

const char* result_kind(const std::string& name) {
  if (name == "coverage.json") return "audit";
  if (name == "optimize.json") return "altitude optimisation";
  if (name == "fill_gaps.json") return "gaps filled";
  if (name == "tour.json") return "fixed-wing tour";
  if (name == "trajectory.json") return "multirotor trajectory";
  return "waypoint plan";
}

}  // namespace

std::size_t write_html_report(const std::string& dir, const std::string& title) {
  if (!fs::is_directory(dir)) throw_io_error(dir, "no such directory");
  std::vector<fs::path> results;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const auto name = e.path().filename().string();
    if (e.is_regular_file() && is_result(name)) results.push_back(e.path());
  }
  if (results.empty()) throw_input_error(dir, 0, "no coverage.json, optimize.json, waypoints.json, fill_gaps.json, tour.json or trajectory.json under it");
  std::sort(results.begin(), results.end());
  std::ostringstream o;
  o << "<!doctype html><html><head><meta charset=\"utf-8\"><title>" << escape(title) << "</title><style>"
    << "body{font-family:sans-serif;margin:2em;max-width:1400px}h2{border-bottom:1px solid #ccc;margin-top:2em}"
    << "table{border-collapse:collapse;margin:0.5em 0}th,td{padding:2px 10px;text-align:left}th{color:#555}"
    << "img{max-width:680px;margin:4px;border:1px solid #ddd}</style></head><body><h1>" << escape(title) << "</h1>\n";
  for (const auto& p : results) {
    const fs::path rel = fs::relative(p.parent_path(), dir);
    const fs::path abs = p.parent_path();
    const std::string name = p.filename().string();
    const std::string file = p.string();
    o << "<h2>" << escape(rel.generic_string()) << " — " << result_kind(name) << "</h2>\n";
    // Image links are relative to index.html, so the folder can be moved or served as is.
    if (name == "coverage.json") {
      audit_section(o, read_coverage_json(file));
      images(o, abs, rel, {"coverage.png"});
    } else if (name == "optimize.json") {
      optimize_section(o, read_optimize_json(file));
      images(o, abs, rel, {"before.png", "after.png"});
    } else if (name == "waypoints.json") {
      waypoints_section(o, read_waypoints_json(file));
      images(o, abs, rel, {"coverage.png"});
    } else if (name == "fill_gaps.json") {
      fill_gaps_section(o, read_fill_gaps_json(file));
      images(o, abs, rel, {"coverage.png"});
    } else if (name == "tour.json") {
      tour_section(o, read_tour_json(file));
      images(o, abs, rel, {"tour.png"});
    } else if (name == "trajectory.json") {
      trajectory_section(o, read_trajectory_json(file));
      images(o, abs, rel, {"trajectory.png"});
    }
  }
  o << "</body></html>\n";
  io::write_file_atomically((fs::path(dir) / "index.html").string(), [&](std::ostream& out) { out << o.str(); });
  return results.size();
}

}  // namespace vantage::report
