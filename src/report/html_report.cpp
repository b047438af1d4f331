#include "vantage/report/html_report.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "vantage/core/error.hpp"
#include "vantage/io/atomic_file.hpp"

namespace vantage::report {
namespace fs = std::filesystem;
using nlohmann::json;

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

std::string num(const json& j, const char* key, const char* fmt = "%.4g") {
  if (!j.contains(key) || !j[key].is_number()) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, j[key].get<double>());
  return buf;
}

std::string pct(const json& j, const char* key) {
  if (!j.contains(key) || !j[key].is_number()) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f %%", 100.0 * j[key].get<double>());
  return buf;
}

std::string img(const fs::path& rel) {
  return "<a href=\"" + escape(rel.generic_string()) + "\"><img src=\"" + escape(rel.generic_string()) +
         "\" loading=\"lazy\"></a>";
}

void audit_section(std::ostream& o, const json& j, const fs::path& abs_dir, const fs::path& rel_dir) {
  o << "<table><tr><th>coverage</th><td>" << pct(j, "coverage") << "</td></tr>"
    << "<tr><th>covered / target</th><td>" << num(j, "covered_area_m2", "%.0f") << " / " << num(j, "target_area_m2", "%.0f")
    << " m²</td></tr>"
    << "<tr><th>cameras</th><td>" << num(j, "cameras", "%.0f") << " (" << escape(j.value("mode", "photo")) << ")</td></tr>"
    << "<tr><th>samples</th><td>" << num(j, "samples", "%.0f") << " at " << num(j, "resolution_m") << " m</td></tr>";
  if (j.contains("gsd_cm"))
    o << "<tr><th>best GSD median / p95</th><td>" << num(j["gsd_cm"], "median", "%.2f") << " / "
      << num(j["gsd_cm"], "p95", "%.2f") << " cm</td></tr>";
  o << "<tr><th>holes</th><td>" << num(j, "hole_count", "%.0f") << "</td></tr>";
  if (j.contains("unsafe_legs"))
    o << "<tr><th>unsafe legs</th><td>" << num(j, "unsafe_legs", "%.0f") << " of " << j.value("legs", json::array()).size()
      << "</td></tr>";
  o << "<tr><th>rays / time</th><td>" << num(j, "rays_cast", "%.0f") << " in " << num(j, "seconds", "%.2f") << " s</td></tr></table>\n";
  if (fs::exists(abs_dir / "coverage.png")) o << img(rel_dir / "coverage.png");
}

void optimize_section(std::ostream& o, const json& j, const fs::path& abs_dir, const fs::path& rel_dir) {
  o << "<table><tr><th></th><th>coverage</th><th>mean height above surface</th><th>mean GSD</th></tr>";
  auto row = [&](const std::string& name, const json& r) {
    o << "<tr><th>" << escape(name) << "</th><td>" << pct(r, "coverage") << "</td><td>"
      << num(r, "mean_height_above_surface_m", "%.1f") << " m</td><td>" << num(r, "mean_gsd_cm", "%.2f") << " cm</td></tr>";
  };
  if (j.contains("before")) row("before", j["before"]);
  if (j.contains("after")) row("after", j["after"]);
  if (j.contains("baselines"))
    for (const auto& [name, r] : j["baselines"].items()) row("baseline: " + name, r);
  o << "</table><p>" << num(j, "evaluations", "%.0f") << " coverage evaluations in " << num(j, "seconds", "%.2f") << " s</p>\n";
  for (const char* png : {"before.png", "after.png"})
    if (fs::exists(abs_dir / png)) o << img(rel_dir / png);
}

void waypoints_section(std::ostream& o, const json& j, const fs::path& abs_dir, const fs::path& rel_dir) {
  o << "<table><tr><th>method</th><td>" << escape(j.value("method", "?")) << "</td></tr><tr><th>waypoints</th><td>"
    << num(j, "count", "%.0f") << "</td></tr><tr><th>bound</th><td>" << num(j, "bound", "%.0f")
    << "</td></tr><tr><th>audited coverage</th><td>" << pct(j, "coverage") << "</td></tr><tr><th>time</th><td>"
    << num(j, "seconds", "%.2f") << " s</td></tr></table>\n";
  if (fs::exists(abs_dir / "coverage.png")) o << img(rel_dir / "coverage.png");
}

void fill_gaps_section(std::ostream& o, const json& j, const fs::path& abs_dir, const fs::path& rel_dir) {
  o << "<table><tr><th>waypoints</th><td>" << num(j, "count_before", "%.0f") << " + " << num(j, "added", "%.0f")
    << " added</td></tr><tr><th>audited coverage</th><td>" << pct(j, "coverage_before") << " &rarr; " << pct(j, "coverage")
    << "</td></tr><tr><th>route length</th><td>" << num(j, "route_length_before_m", "%.0f") << " &rarr; "
    << num(j, "route_length_m", "%.0f") << " m</td></tr></table>\n";
  if (fs::exists(abs_dir / "coverage.png")) o << img(rel_dir / "coverage.png");
}

bool is_result(const std::string& name) {
  return name == "coverage.json" || name == "optimize.json" || name == "waypoints.json" || name == "fill_gaps.json";
}

const char* result_kind(const std::string& name) {
  if (name == "coverage.json") return "audit";
  if (name == "optimize.json") return "altitude optimisation";
  if (name == "fill_gaps.json") return "gaps filled";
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
  if (results.empty()) throw_input_error(dir, 0, "no coverage.json, optimize.json, waypoints.json or fill_gaps.json under it");
  std::sort(results.begin(), results.end());
  std::ostringstream o;
  o << "<!doctype html><html><head><meta charset=\"utf-8\"><title>" << escape(title) << "</title><style>"
    << "body{font-family:sans-serif;margin:2em;max-width:1400px}h2{border-bottom:1px solid #ccc;margin-top:2em}"
    << "table{border-collapse:collapse;margin:0.5em 0}th,td{padding:2px 10px;text-align:left}th{color:#555}"
    << "img{max-width:680px;margin:4px;border:1px solid #ddd}</style></head><body><h1>" << escape(title) << "</h1>\n";
  for (const auto& p : results) {
    std::ifstream in(p);
    json j;
    try {
      j = json::parse(in);
    } catch (const json::parse_error&) {
      throw_input_error(p.string(), 0, "malformed JSON");
    }
    const fs::path rel = fs::relative(p.parent_path(), dir);
    const std::string name = p.filename().string();
    o << "<h2>" << escape(rel.generic_string()) << " — " << result_kind(name) << "</h2>\n";
    // Image links are relative to index.html, so the folder can be moved or served as is.
    if (name == "coverage.json") audit_section(o, j, p.parent_path(), rel);
    if (name == "optimize.json") optimize_section(o, j, p.parent_path(), rel);
    if (name == "waypoints.json") waypoints_section(o, j, p.parent_path(), rel);
    if (name == "fill_gaps.json") fill_gaps_section(o, j, p.parent_path(), rel);
  }
  o << "</body></html>\n";
  io::write_file_atomically((fs::path(dir) / "index.html").string(), [&](std::ostream& out) { out << o.str(); });
  return results.size();
}

}  // namespace vantage::report
