#include "vantage/report/html_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <numeric>
#include <sstream>
#include <vector>

#include "html_page.hpp"
#include "json_file.hpp"
#include "sha256.hpp"
#include "sight_html.hpp"
#include "viewer_js.hpp"
#include "vantage/core/error.hpp"
#include "vantage/io/atomic_file.hpp"
#include "vantage/report/svg_plot.hpp"

namespace vantage::report {

void HtmlReportOptions::validate() const {
  if (target_coverage && !(*target_coverage > 0.0 && *target_coverage <= 1.0))
    throw_usage_error("`target_coverage` must be in (0, 1]");
  if (!(hole_area_m2 >= 0.0) || !std::isfinite(hole_area_m2)) throw_usage_error("`hole_area_m2` must be a finite area ≥ 0 m²");
}

namespace {

namespace fs = std::filesystem;
using detail::Cell;
using detail::fixed;
using detail::jnum;
using detail::json;
using detail::jstr;
using detail::MapMark;
using detail::percent;
using detail::Tile;

// The share of a plan's waypoints marked as "adding least" in the per-waypoint chart: the
// candidates a crew lead would move or drop first (at least one).
constexpr double kLeastAddingShare = 0.125;
// Most waypoints a page lists one by one (map markers, table rows, chart bars): a plan of a
// million waypoints made a page of hundreds of MB that no browser opens, and its building took
// several KB per waypoint (issue 33). Above it the page says how many it left out; every
// waypoint stays in the result file.
constexpr std::size_t kMaxListedWaypoints = 2000;
// Longest series a profile plot draws: more points than pixels only make the page heavy.
constexpr std::size_t kMaxProfilePoints = 700;
// Default coverage a result is judged against when no file names a target.
constexpr double kDefaultTarget = 0.95;

struct Verdict {
  int state = 0;  // 1 good, -1 needs action, 0 information only
  std::string text;
};

struct Result {
  fs::path file;     // the result file
  std::string name;  // its file name
  fs::path dir;      // its folder
  std::string rel;   // folder relative to the report root ("." for the root)
  json j;
  std::map<std::string, std::size_t> listed_of;  // coverage.json: arrays cut while parsing (per waypoint, legs), their full sizes
  std::string anchor;
  Verdict verdict;
};

// A leg of coverage.json the page shows: unsafe (or not saying it is safe), or with line-of-sight
// figures. The others are only counted.
bool leg_shown(const json& leg) {
  if (!leg.is_object() || leg.contains("los_share") || leg.contains("fresnel_share")) return true;
  const auto unsafe = leg.find("unsafe");
  return unsafe == leg.end() || !unsafe->is_boolean() || unsafe->get<bool>();
}

// coverage.json as the page needs it: the per-waypoint and per-camera arrays cut to their first
// kMaxListedWaypoints entries and the legs to those it shows (leg_shown) while parsing (the
// others are discarded as they are read), so the page's memory does not grow with the plan;
// `sizes` gets each cut array's full length. (Discarding also keeps the parse linear: nlohmann's
// callback parser scans the parent array at the end of every object it keeps.)
json read_coverage_for_page(const std::string& path, std::map<std::string, std::size_t>& sizes) {
  std::ifstream in(path);
  if (!in) throw_io_error(path, "cannot open");
  std::string key;  // the top-level key last seen
  bool counting = false, legs = false;
  std::size_t count = 0;
  const json::parser_callback_t cut = [&](int depth, json::parse_event_t event, json& parsed) {
    using E = json::parse_event_t;
    if (depth == 1 && event == E::key) key = parsed.get<std::string>();
    if (depth == 1 && event == E::array_start)
      counting = key == "waypoints" || key == "camera_positions" || key == "camera_poses", legs = key == "legs", count = 0;
    if (depth == 1 && event == E::array_end && (counting || legs)) counting = legs = false, sizes[key] = count;
    if ((counting || legs) && depth == 2 && (event == E::object_end || event == E::array_end || event == E::value)) {
      ++count;
      return counting ? count <= kMaxListedWaypoints : leg_shown(parsed);
    }
    return true;
  };
  try {
    return json::parse(in, cut);
  } catch (const json::parse_error&) {
    throw_input_error(path, 0, "malformed JSON");
  }
}

const char* kind_of(const std::string& name) {
  if (name == "coverage.json") return "audit";
  if (name == "optimize.json") return "optimize";
  if (name == "waypoints.json") return "plan waypoints";
  if (name == "fill_gaps.json") return "fill-gaps";
  if (name == "tour.json") return "tour";
  if (name == "trajectory.json") return "trajectory";
  if (name == "fleet.json") return "fleet";
  return "";
}

// Order of the sections within one folder: the result first, its fleet after it.
int rank_of(const std::string& name) {
  static const std::vector<std::string> order = {"coverage.json", "optimize.json", "waypoints.json", "fill_gaps.json",
                                                 "tour.json",     "trajectory.json", "fleet.json"};
  return int(std::find(order.begin(), order.end(), name) - order.begin());
}

std::string h(const std::string& s) { return xml_escape(s); }

json optional_json(const fs::path& p) {
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) return nullptr;
  return detail::read_json_file(p.string());
}

// A heatmap's .map.json sidecar (null when absent); without its "waypoints" unless `waypoints`.
json sidecar_json(const fs::path& p, bool waypoints) {
  std::error_code ec;
  if (waypoints || !fs::is_regular_file(p, ec)) return optional_json(p);
  std::ifstream in(p);
  if (!in) throw_io_error(p.string(), "cannot open");
  const json::parser_callback_t drop = [](int depth, json::parse_event_t event, json& parsed) {
    return !(depth == 1 && event == json::parse_event_t::key && parsed == "waypoints");
  };
  try {
    return json::parse(in, drop);
  } catch (const json::parse_error&) {
    throw_input_error(p.string(), 0, "malformed JSON");
  }
}

// A CSV as rows of named columns (the result CSVs: a header line, numbers). Empty when absent.
struct Csv {
  std::vector<std::string> head;
  std::vector<std::vector<double>> rows;
  int column(const std::string& name) const {
    const auto it = std::find(head.begin(), head.end(), name);
    return it == head.end() ? -1 : int(it - head.begin());
  }
};

Csv read_csv(const fs::path& p) {
  Csv c;
  std::ifstream in(p);
  if (!in) return c;
  std::string line;
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    std::string cell;
    while (std::getline(ss, cell, ',')) out.push_back(cell);
    return out;
  };
  if (!std::getline(in, line)) return c;
  c.head = split(line);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<double> row;
    for (const auto& cell : split(line)) {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      row.push_back(end != cell.c_str() ? v : NAN);  // text columns (segment, …) read as NaN
    }
    c.rows.push_back(std::move(row));
  }
  return c;
}

class Report {
 public:
  Report(fs::path root, fs::path page, const HtmlReportOptions& options)
      : root_(std::move(root)), page_(std::move(page)), options_(options), assets_(page_.parent_path(), options.single_file) {}

  std::string run(std::vector<Result>& results);

 private:
  // Sections.
  std::string audit(const Result& r);
  std::string optimize(const Result& r);
  std::string waypoints(const Result& r);
  std::string fill_gaps(const Result& r);
  std::string tour(const Result& r);
  std::string trajectory(const Result& r);
  std::string fleet(const Result& r);

  Verdict judge(const Result& r) const;
  double target_for(const Result& r) const;
  std::vector<Tile> tiles_for(const Result& r) const;
  std::vector<Tile> summary_tiles(const std::vector<Result>& results) const;
  std::string inputs(const json& list);
  std::string parameters_and_inputs(const json& j, std::initializer_list<const char*> keys);
  std::string map(const Result& r, const std::string& png, const std::vector<MapMark>& marks, const std::string& caption);
  std::string per_waypoint_chart(const json& wps, const std::string& id);
  std::vector<std::array<double, 3>> added_waypoints(const Result& fill) const;
  const Result* sibling(const Result& r, const std::string& name) const;
  std::string file_links(const Result& r, const std::vector<std::string>& names) const;

  fs::path root_, page_;
  HtmlReportOptions options_;
  detail::Assets assets_;
  const std::vector<Result>* all_ = nullptr;
  std::map<std::string, std::string> sha_;  // canonical input path → SHA-256
};

const Result* Report::sibling(const Result& r, const std::string& name) const {
  for (const auto& o : *all_)
    if (o.name == name && o.dir.parent_path() == r.dir.parent_path()) return &o;
  return nullptr;
}

double Report::target_for(const Result& r) const {
  if (options_.target_coverage) return *options_.target_coverage;
  auto own = [](const Result& x) -> double {
    if (x.name == "optimize.json" && x.j.contains("parameters")) return jnum(x.j["parameters"], "target_coverage");
    if (x.name == "fill_gaps.json") return jnum(x.j, "target_coverage");
    if (x.name == "waypoints.json" && x.j.contains("details")) return jnum(x.j["details"], "target_coverage");
    return NAN;
  };
  if (const double t = own(r); std::isfinite(t) && t > 0) return t;
  // An audit has no target of its own: the one the crew asked of the same site's plans.
  for (const char* n : {"optimize.json", "waypoints.json", "fill_gaps.json"})
    if (const Result* s = sibling(r, n))
      if (const double t = own(*s); std::isfinite(t) && t > 0) return t;
  return kDefaultTarget;
}

std::size_t count_big_holes(const json& holes, double area_m2) {
  std::size_t n = 0;
  if (holes.is_array())
    for (const auto& hole : holes) n += jnum(hole, "area_m2") >= area_m2;
  return n;
}

// An audit's number of legs: its "legs" hold only those the page shows (read_coverage_for_page).
std::size_t leg_count(const Result& r) {
  if (const auto n = r.listed_of.find("legs"); n != r.listed_of.end()) return n->second;
  return r.j.contains("legs") && r.j["legs"].is_array() ? r.j["legs"].size() : 0;
}

Verdict Report::judge(const Result& r) const {
  const json& j = r.j;
  const double target = target_for(r);
  std::vector<std::string> parts;
  bool ok = true;
  auto coverage_part = [&](double c) {
    if (!std::isfinite(c)) return;
    const bool met = c >= target;
    ok = ok && met;
    parts.push_back(fmt::format("coverage {} {} target {}", percent(c), met ? "≥" : "<", percent(target)));
  };
  if (r.name == "coverage.json") {
    coverage_part(jnum(j, "coverage"));
    if (j.contains("gsd_cm"))
      parts.push_back(fmt::format("worst GSD {} cm (p95), {} cm max", fixed(jnum(j["gsd_cm"], "p95"), 2),
                                  fixed(jnum(j["gsd_cm"], "max"), 2)));
    const double unsafe = jnum(j, "unsafe_legs");
    const std::size_t legs = leg_count(r);
    if (legs > 0) {
      ok = ok && !(unsafe > 0);
      parts.push_back(fmt::format("{} of {} legs unsafe", fixed(unsafe, 0), legs));
    }
    const std::size_t big = count_big_holes(j.value("holes", json::array()), options_.hole_area_m2);
    const std::size_t listed = j.contains("holes") && j["holes"].is_array() ? j["holes"].size() : 0;
    ok = ok && big == 0;
    parts.push_back(fmt::format("{}{} hole{} ≥ {} m² ({} in all)", big == listed && big > 0 ? "≥ " : "", big,
                                big == 1 ? "" : "s", fixed(options_.hole_area_m2, 0), fixed(jnum(j, "hole_count"), 0)));
    detail::sight_verdict(j, legs, parts, ok);
  } else if (r.name == "optimize.json") {
    if (j.contains("after")) coverage_part(jnum(j["after"], "coverage"));
    parts.push_back("status " + jstr(j, "status"));
    if (j.contains("before") && j.contains("after"))
      parts.push_back(fmt::format("mean GSD {} → {} cm", fixed(jnum(j["before"], "mean_gsd_cm"), 2),
                                  fixed(jnum(j["after"], "mean_gsd_cm"), 2)));
    const double viol = j.contains("after") ? jnum(j["after"], "constraint_violations") : NAN;
    if (viol > 0) ok = false, parts.push_back(fmt::format("{} constraint violations", fixed(viol, 0)));
  } else if (r.name == "waypoints.json") {
    coverage_part(jnum(j, "coverage"));
    parts.push_back(fmt::format("{} waypoints, status {}", fixed(jnum(j, "count"), 0), jstr(j, "status")));
  } else if (r.name == "fill_gaps.json") {
    coverage_part(jnum(j, "coverage"));
    parts.push_back(fmt::format("{} waypoints added to {}", fixed(jnum(j, "added"), 0), fixed(jnum(j, "count_before"), 0)));
  } else if (r.name == "tour.json") {
    const double unsafe = jnum(j, "unsafe_legs");
    if (std::isfinite(unsafe)) ok = ok && unsafe == 0, parts.push_back(fmt::format("{} unsafe legs", fixed(unsafe, 0)));
    parts.push_back(fmt::format("{} m, {} s; {} of {} turns sharp", fixed(jnum(j, "length_m"), 0),
                                fixed(jnum(j, "flight_time_s"), 0), fixed(jnum(j, "sharp_turns"), 0), fixed(jnum(j, "turns"), 0)));
    if (std::isfinite(jnum(j, "coverage"))) coverage_part(jnum(j, "coverage"));
  } else if (r.name == "trajectory.json") {
    const std::size_t bad = j.contains("clearance_violations") && j["clearance_violations"].is_array()
                                ? j["clearance_violations"].size()
                                : 0;
    ok = ok && bad == 0;
    parts.push_back(fmt::format("least clearance {} m (required {} m), {} curve{} closer", fixed(jnum(j, "min_clearance_m"), 2),
                                fixed(jnum(j, "clearance_m"), 1), bad, bad == 1 ? "" : "s"));
    parts.push_back(fmt::format("{} s for {} m", fixed(jnum(j, "time_s"), 1), fixed(jnum(j, "length_m"), 0)));
    if (std::isfinite(jnum(j, "coverage"))) coverage_part(jnum(j, "coverage"));
  } else if (r.name == "fleet.json") {
    const json rv = j.value("revisit_s", json::object());
    parts.push_back(fmt::format("{} UAV{} ({}), revisit p95 {} s, max {} s", fixed(jnum(j, "uavs"), 0),
                                jnum(j, "uavs") == 1 ? "" : "s", jstr(j, "mode"), fixed(jnum(rv, "p95"), 1),
                                fixed(jnum(rv, "max"), 1)));
    const double within = jnum(j, "revisit_within_s"), share = jnum(j, "revisited_within_share");
    if (std::isfinite(within)) {
      ok = ok && share >= 1.0;
      parts.push_back(fmt::format("{} revisited within {} s", percent(share), fixed(within, 0)));
    } else {
      return {0, parts.front() + "; " + percent(jnum(j, "seen_share")) + " seen"};
    }
  }
  std::string text;
  for (std::size_t k = 0; k < parts.size(); ++k) text += (k ? " · " : "") + parts[k];
  return {ok ? 1 : -1, text};
}

std::vector<Tile> Report::tiles_for(const Result& r) const {
  const json& j = r.j;
  std::vector<Tile> t;
  const double target = target_for(r);
  auto cov_tile = [&](const char* label, double c, const std::string& key) {
    t.push_back({label, percent(c), key, c, std::isfinite(c) ? (c >= target ? 1 : -1) : 0, "target " + percent(target)});
  };
  if (r.name == "coverage.json") {
    cov_tile("coverage", jnum(j, "coverage"), "coverage");
    t.push_back({"covered", fmt::format("{} m²", fixed(jnum(j, "covered_area_m2"), 0)), "covered_area_m2",
                 jnum(j, "covered_area_m2"), 0, "of " + fixed(jnum(j, "target_area_m2"), 0) + " m²"});
    if (j.contains("gsd_cm")) {
      t.push_back({"best GSD, median", fixed(jnum(j["gsd_cm"], "median"), 2) + " cm", "gsd_cm.median", jnum(j["gsd_cm"], "median"), 0, ""});
      t.push_back({"worst GSD (p95)", fixed(jnum(j["gsd_cm"], "p95"), 2) + " cm", "gsd_cm.p95", jnum(j["gsd_cm"], "p95"), 0,
                   "max " + fixed(jnum(j["gsd_cm"], "max"), 2) + " cm"});
    }
    const double holes = jnum(j, "hole_count");
    const double largest = j.contains("holes") && j["holes"].is_array() && !j["holes"].empty() ? jnum(j["holes"][0], "area_m2") : 0.0;
    t.push_back({"holes", fixed(holes, 0), "hole_count", holes, largest >= options_.hole_area_m2 ? -1 : 1,
                 "largest " + fixed(largest, 0) + " m²"});
    const double unsafe = jnum(j, "unsafe_legs");
    if (std::isfinite(unsafe))
      t.push_back({"unsafe legs", fixed(unsafe, 0), "unsafe_legs", unsafe, unsafe > 0 ? -1 : 1,
                   "clearance " + fixed(jnum(j, "clearance_m"), 1) + " m"});
    t.push_back({"cameras", fixed(jnum(j, "cameras"), 0), "cameras", jnum(j, "cameras"), 0, jstr(j, "mode")});
    detail::sight_tiles(j, t);
  } else if (r.name == "optimize.json") {
    const json b = j.value("before", json::object()), a = j.value("after", json::object());
    cov_tile("coverage after", jnum(a, "coverage"), "after.coverage");
    t.push_back({"coverage before", percent(jnum(b, "coverage")), "before.coverage", jnum(b, "coverage"), 0, ""});
    t.push_back({"mean GSD after", fixed(jnum(a, "mean_gsd_cm"), 2) + " cm", "after.mean_gsd_cm", jnum(a, "mean_gsd_cm"), 0,
                 "before " + fixed(jnum(b, "mean_gsd_cm"), 2) + " cm"});
    t.push_back({"mean height after", fixed(jnum(a, "mean_height_above_surface_m"), 1) + " m",
                 "after.mean_height_above_surface_m", jnum(a, "mean_height_above_surface_m"), 0,
                 "before " + fixed(jnum(b, "mean_height_above_surface_m"), 1) + " m"});
    t.push_back({"status", jstr(j, "status"), "", 0.0, 0, fixed(jnum(j, "evaluations"), 0) + " evaluations"});
  } else if (r.name == "waypoints.json") {
    cov_tile("coverage", jnum(j, "coverage"), "coverage");
    t.push_back({"waypoints", fixed(jnum(j, "count"), 0), "count", jnum(j, "count"), 0, jstr(j, "method")});
    t.push_back({"route", fixed(jnum(j, "route_length_m"), 0) + " m", "route_length_m", jnum(j, "route_length_m"), 0, ""});
    t.push_back({"holes", fixed(jnum(j, "hole_count"), 0), "hole_count", jnum(j, "hole_count"), 0, ""});
  } else if (r.name == "fill_gaps.json") {
    cov_tile("coverage", jnum(j, "coverage"), "coverage");
    t.push_back({"coverage before", percent(jnum(j, "coverage_before")), "coverage_before", jnum(j, "coverage_before"), 0, ""});
    t.push_back({"waypoints added", fixed(jnum(j, "added"), 0), "added", jnum(j, "added"), 0,
                 "to " + fixed(jnum(j, "count_before"), 0)});
    t.push_back({"route", fixed(jnum(j, "route_length_m"), 0) + " m", "route_length_m", jnum(j, "route_length_m"), 0,
                 "before " + fixed(jnum(j, "route_length_before_m"), 0) + " m"});
  } else if (r.name == "tour.json") {
    t.push_back({"flight time", fixed(jnum(j, "flight_time_s"), 0) + " s", "flight_time_s", jnum(j, "flight_time_s"), 0,
                 "at " + fixed(jnum(j, "speed_mps"), 1) + " m/s"});
    t.push_back({"length", fixed(jnum(j, "length_m"), 0) + " m", "length_m", jnum(j, "length_m"), 0,
                 fixed(jnum(j, "arc_m"), 0) + " m of turns"});
    t.push_back({"sharp turns", fixed(jnum(j, "sharp_turns"), 0), "sharp_turns", jnum(j, "sharp_turns"), 0,
                 "of " + fixed(jnum(j, "turns"), 0)});
    if (std::isfinite(jnum(j, "unsafe_legs")))
      t.push_back({"unsafe legs", fixed(jnum(j, "unsafe_legs"), 0), "unsafe_legs", jnum(j, "unsafe_legs"),
                   jnum(j, "unsafe_legs") > 0 ? -1 : 1, ""});
    if (std::isfinite(jnum(j, "coverage"))) cov_tile("coverage of the flown path", jnum(j, "coverage"), "coverage");
  } else if (r.name == "trajectory.json") {
    t.push_back({"time", fixed(jnum(j, "time_s"), 1) + " s", "time_s", jnum(j, "time_s"), 0,
                 "mean " + fixed(jnum(j, "mean_speed_mps"), 2) + " m/s"});
    t.push_back({"length", fixed(jnum(j, "length_m"), 0) + " m", "length_m", jnum(j, "length_m"), 0, ""});
    const double minc = jnum(j, "min_clearance_m"), req = jnum(j, "clearance_m");
    t.push_back({"least clearance", fixed(minc, 2) + " m", "min_clearance_m", minc, minc >= req ? 1 : -1,
                 "required " + fixed(req, 1) + " m"});
    t.push_back({"sharp turns", fixed(jnum(j, "sharp_turns"), 0), "sharp_turns", jnum(j, "sharp_turns"), 0,
                 "of " + fixed(jnum(j, "turns"), 0)});
    if (std::isfinite(jnum(j, "coverage"))) cov_tile("coverage of the flown path", jnum(j, "coverage"), "coverage");
  } else if (r.name == "fleet.json") {
    const json rv = j.value("revisit_s", json::object());
    t.push_back({"aircraft", fixed(jnum(j, "uavs"), 0), "uavs", jnum(j, "uavs"), 0, jstr(j, "mode")});
    t.push_back({"revisit p95", fixed(jnum(rv, "p95"), 1) + " s", "revisit_s.p95", jnum(rv, "p95"), 0,
                 "median " + fixed(jnum(rv, "p50"), 1) + " s"});
    t.push_back({"revisit max", fixed(jnum(rv, "max"), 1) + " s", "revisit_s.max", jnum(rv, "max"), 0, ""});
    t.push_back({"seen", percent(jnum(j, "seen_share")), "seen_share", jnum(j, "seen_share"), 0, ""});
  }
  return t;
}

// The folder's key figures, each the worst over its results (named under the value).
std::vector<Tile> Report::summary_tiles(const std::vector<Result>& results) const {
  std::vector<Tile> t;
  const auto problems = std::count_if(results.begin(), results.end(), [](const Result& r) { return r.verdict.state < 0; });
  t.push_back({"results", std::to_string(results.size()), "summary.results", double(results.size()), problems ? -1 : 1,
               fmt::format("{} need attention", problems)});
  const Result* low = nullptr;
  double low_c = INFINITY;
  const Result* worst = nullptr;
  double worst_gsd = -INFINITY, unsafe = 0.0, big_holes = 0.0, least_clearance = INFINITY;
  const Result* tight = nullptr;
  for (const auto& r : results) {
    double c = NAN;
    if (r.name == "coverage.json" || r.name == "waypoints.json" || r.name == "fill_gaps.json") c = jnum(r.j, "coverage");
    if (r.name == "optimize.json" && r.j.contains("after")) c = jnum(r.j["after"], "coverage");
    if (std::isfinite(c) && c < low_c) low_c = c, low = &r;
    if (r.name == "coverage.json") {
      const double g = r.j.contains("gsd_cm") ? jnum(r.j["gsd_cm"], "p95") : NAN;
      if (std::isfinite(g) && g > worst_gsd) worst_gsd = g, worst = &r;
      big_holes += double(count_big_holes(r.j.value("holes", json::array()), options_.hole_area_m2));
    }
    if ((r.name == "coverage.json" || r.name == "tour.json") && std::isfinite(jnum(r.j, "unsafe_legs")))
      unsafe += jnum(r.j, "unsafe_legs");
    if (r.name == "trajectory.json" && jnum(r.j, "min_clearance_m") < least_clearance)
      least_clearance = jnum(r.j, "min_clearance_m"), tight = &r;
  }
  auto where = [](const Result* r) { return r ? r->rel + " (" + kind_of(r->name) + ")" : std::string(); };
  if (low)
    t.push_back({"lowest coverage", percent(low_c), "summary.lowest_coverage", low_c, low_c >= target_for(*low) ? 1 : -1,
                 where(low)});
  if (worst)
    t.push_back({"worst GSD (p95)", fixed(worst_gsd, 2) + " cm", "summary.worst_gsd_p95_cm", worst_gsd, 0, where(worst)});
  t.push_back({"unsafe legs", fixed(unsafe, 0), "summary.unsafe_legs", unsafe, unsafe > 0 ? -1 : 1, "audits and tours"});
  t.push_back({"holes ≥ " + fixed(options_.hole_area_m2, 0) + " m²", fixed(big_holes, 0), "summary.big_holes", big_holes,
               big_holes > 0 ? -1 : 1, "of the 10 largest per audit"});
  if (tight)
    t.push_back({"least clearance", fixed(least_clearance, 2) + " m", "summary.least_clearance_m", least_clearance,
                 least_clearance >= jnum(tight->j, "clearance_m") ? 1 : -1, where(tight)});
  return t;
}

std::string Report::inputs(const json& list) {
  if (!list.is_array() || list.empty()) return "";
  std::vector<std::vector<Cell>> rows;
  for (const auto& e : list) {
    if (!e.is_string()) continue;
    const std::string name = e.get<std::string>();
    // Inputs are named as the command was given them (relative to where it ran): try that, the
    // report folder and the folders above it.
    fs::path found;
    std::error_code ec;
    std::vector<fs::path> tries = {fs::path(name)};
    for (fs::path d = fs::absolute(root_, ec); !d.empty(); d = d.parent_path()) {
      tries.push_back(d / name);
      if (d == d.parent_path()) break;
    }
    for (const auto& p : tries)
      if (fs::is_regular_file(p, ec)) {
        found = p;
        break;
      }
    if (found.empty()) {
      rows.push_back({Cell::text(name), Cell::text("–"), Cell::text("not found from here")});
      continue;
    }
    const std::string key = fs::weakly_canonical(found, ec).string();
    auto it = sha_.find(key);
    if (it == sha_.end()) it = sha_.emplace(key, detail::sha256_file_hex(found.string())).first;
    const double bytes = double(fs::file_size(found, ec));
    rows.push_back({Cell::text(name), Cell::number(bytes, 0, "B"), {"<code>" + it->second + "</code>", NAN}});
  }
  return "<h4>Inputs</h4>" + detail::table_html({"file", "size", "SHA-256"}, rows, "inputs");
}

// The run's parameters (the named keys of its file, nested objects flattened) and its inputs.
std::string Report::parameters_and_inputs(const json& j, std::initializer_list<const char*> keys) {
  json params = json::object();
  for (const char* k : keys)
    if (j.contains(k)) params[k] = j[k];
  return "<h4>Parameters</h4>" + detail::parameters_html(params) + inputs(j.value("inputs", json::array()));
}

std::string Report::map(const Result& r, const std::string& png, const std::vector<MapMark>& marks, const std::string& caption) {
  const fs::path file = r.dir / png;
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return "";
  // Holes too, unless the result marked its own (the audit's, from coverage.json): numbered
  // H1 … by area, with the nearest of the map's waypoints.
  const bool own_holes = std::any_of(marks.begin(), marks.end(), [](const MapMark& m) { return m.kind == "hole"; });
  // The sidecar's waypoints serve only those two: a map with markers of its own (an audit's) is
  // read without them (a plan's are several hundred bytes each in a DOM), and again with them
  // only when the sidecar has holes to mark that the result did not.
  const fs::path sidecar_file = fs::path(file).replace_extension(".map.json");
  json sidecar = sidecar_json(sidecar_file, marks.empty());
  if (!own_holes && !marks.empty() && sidecar.is_object() && sidecar.contains("holes") && sidecar["holes"].is_array() &&
      !sidecar["holes"].empty())
    sidecar = sidecar_json(sidecar_file, true);
  std::vector<MapMark> all = marks;
  // Without markers of its own a map still gets its numbered waypoints from the sidecar (in the
  // order the map numbers them: flight order for tours).
  if (all.empty() && sidecar.is_object() && sidecar.contains("waypoints"))
    for (const auto& w : sidecar["waypoints"]) {
      const std::string n = fixed(jnum(w, "number"), 0);
      const bool added = w.value("added", false);
      all.push_back({jnum(w, "x"), jnum(w, "y"), n, added ? "added" : "waypoint",
                     (added ? "added waypoint " : "waypoint ") + n,
                     {fmt::format("x {}, y {}, z {} m", fixed(jnum(w, "x"), 1), fixed(jnum(w, "y"), 1), fixed(jnum(w, "z"), 1))}});
    }
  if (!own_holes && sidecar.is_object() && sidecar.contains("holes") && sidecar["holes"].is_array()) {
    const json wps = sidecar.value("waypoints", json::array());
    const auto& holes = sidecar["holes"];
    for (std::size_t k = 0; k < holes.size(); ++k) {
      const json c = holes[k].value("centroid", json::array());
      if (c.size() < 2 || !c[0].is_number() || !c[1].is_number()) continue;
      const double x = c[0].get<double>(), y = c[1].get<double>();
      std::vector<std::string> info = {fmt::format("area {} m²", fixed(jnum(holes[k], "area_m2"), 0)),
                                       fmt::format("centroid {:.1f}, {:.1f}", x, y)};
      double best = INFINITY;
      std::string nearest;
      for (const auto& w : wps)
        if (const double d = std::hypot(jnum(w, "x") - x, jnum(w, "y") - y); d < best)
          best = d, nearest = fmt::format("nearest waypoint {} at {:.0f} m", fixed(jnum(w, "number"), 0), d);
      if (!nearest.empty()) info.push_back(nearest);
      all.push_back({x, y, "H" + std::to_string(k + 1), "hole", fmt::format("hole {} (rank by area)", k + 1), info});
    }
  }
  return detail::map_viewer_html(assets_, file, sidecar, all, r.anchor + "-" + fs::path(png).stem().string(), caption);
}

std::string Report::file_links(const Result& r, const std::vector<std::string>& names) const {
  std::string o;
  std::error_code ec;
  for (const auto& n : names)
    if (fs::is_regular_file(r.dir / n, ec)) o += (o.empty() ? "" : " · ") + assets_.link(r.dir / n, n);
  return o.empty() ? "" : "<p class=\"files\">files: " + o + "</p>\n";
}

// Seen and unique area per waypoint, sorted by unique area (largest first): the bars at the right
// end are the waypoints that add least, the first to move or drop.
std::string Report::per_waypoint_chart(const json& wps, const std::string& id) {
  if (!wps.is_array() || wps.empty()) return "";
  struct W {
    std::size_t number;
    double seen, unique;
  };
  std::vector<W> w;
  for (std::size_t i = 0; i < wps.size(); ++i) {
    const double seen = jnum(wps[i], "seen_area_m2"), unique = jnum(wps[i], "unique_area_m2");
    if (!std::isfinite(seen)) return "";
    const double idx = jnum(wps[i], "index");
    w.push_back({std::isfinite(idx) ? std::size_t(idx) + 1 : i + 1, seen, unique});
  }
  std::stable_sort(w.begin(), w.end(), [](const W& a, const W& b) { return a.unique > b.unique; });
  const std::size_t least = std::max<std::size_t>(1, std::size_t(std::ceil(kLeastAddingShare * double(w.size()))));
  // Ties with the last of them are marked too: which of equal waypoints to drop is no choice.
  const double mark_at_or_below = w[w.size() - least].unique;
  // A long plan: the largest and the smallest (the first to move or drop), not every bar.
  const std::size_t all = w.size();
  if (all > kMaxListedWaypoints)
    w.erase(w.begin() + static_cast<std::ptrdiff_t>(kMaxListedWaypoints / 2), w.end() - static_cast<std::ptrdiff_t>(kMaxListedWaypoints / 2));
  // Two charts in the same order: unique area is often a few per cent of the seen area and would
  // vanish inside its bar.
  std::vector<SvgBar> unique, seen;
  for (std::size_t k = 0; k < w.size(); ++k) {
    const bool marked = w[k].unique <= mark_at_or_below;
    const std::string tip = fmt::format("waypoint {}: unique {:.0f} m², seen {:.0f} m²{}", w[k].number, w[k].unique, w[k].seen,
                                        marked ? " (adds least: move or drop it first)" : "");
    unique.push_back({std::to_string(w[k].number), w[k].unique, -1.0, marked, tip});
    seen.push_back({std::to_string(w[k].number), w[k].seen, -1.0, marked, tip});
  }
  SvgChart c;
  c.title = all > w.size() ? fmt::format("Unique area per waypoint, the {0} largest and the {0} smallest of {1} (red: adds least)",
                                          w.size() / 2, all)
                           : std::string("Unique area per waypoint, largest first (red: adds least)");
  c.x_label = "waypoint";
  c.y_label = "m²";
  c.width_px = std::clamp(int(80 + 22 * w.size()), 560, 1300);
  c.value_format = "{:.0f}";
  SvgChart cs = c;
  cs.title = "Seen area per waypoint, same order";
  return "<div class=\"plots\"><div class=\"plot\" data-plot=\"" + h(id) + "-unique\">" + svg_bar_chart(unique, c) +
         "</div><div class=\"plot\" data-plot=\"" + h(id) + "-seen\">" + svg_bar_chart(seen, cs) + "</div></div>\n";
}

std::vector<std::array<double, 3>> Report::added_waypoints(const Result& fill) const {
  std::vector<std::array<double, 3>> out;
  const Csv csv = read_csv(fill.dir / "waypoints.csv");
  const int cx = csv.column("x"), cy = csv.column("y"), cz = csv.column("z");
  if (cx < 0 || cy < 0 || cz < 0 || !fill.j.contains("inserted_at")) return out;
  for (const auto& p : fill.j["inserted_at"]) {
    if (!p.is_number_unsigned()) continue;
    const std::size_t k = p.get<std::size_t>();
    if (k < csv.rows.size() && csv.rows[k].size() > std::size_t(std::max({cx, cy, cz})))
      out.push_back({csv.rows[k][std::size_t(cx)], csv.rows[k][std::size_t(cy)], csv.rows[k][std::size_t(cz)]});
  }
  return out;
}

// An area histogram of a result file ({"edges": […], "area_m2": […]}) as a bar chart; "" when absent.
std::string histogram_plot(const json& hist, const std::string& id, const std::string& unit, const std::string& title,
                           const std::string& x_label, int width_px) {
  if (!hist.is_object() || !hist.contains("edges") || !hist.contains("area_m2")) return "";
  const auto& edges = hist["edges"];
  const auto& area = hist["area_m2"];
  std::vector<SvgBar> bars;
  for (std::size_t k = 0; k + 1 < edges.size() && k < area.size(); ++k) {
    const double lo = edges[k].get<double>(), hi = edges[k + 1].get<double>(), a = area[k].get<double>();
    bars.push_back({fmt::format("{:g}", lo), a, -1.0, false, fmt::format("{:g}–{:g} {}: {:.0f} m²", lo, hi, unit, a)});
  }
  SvgChart c;
  c.title = title;
  c.x_label = x_label;
  c.y_label = "m²";
  c.value_format = "{:.0f}";
  c.width_px = width_px;
  return "<div class=\"plot\" data-plot=\"" + h(id) + "\">" + svg_bar_chart(bars, c) + "</div>";
}

std::string Report::audit(const Result& r) {
  const json& j = r.j;
  std::ostringstream o;
  // References, not copies: the waypoints of a long plan are most of the document.
  static const json kNone = json::array();
  const auto array_of = [&](const char* key) -> const json& { return j.contains(key) && j[key].is_array() ? j[key] : kNone; };
  const json& wps = array_of("waypoints");
  const json& holes = array_of("holes");
  const json& legs = array_of("legs");
  const std::size_t listed = std::min(wps.size(), kMaxListedWaypoints);
  // Map markers: waypoints (numbers), holes (H1 = largest), unsafe legs.
  std::vector<MapMark> marks;
  for (std::size_t i = 0; i < listed; ++i) {
    const auto& w = wps[i];
    marks.push_back({jnum(w, "x"), jnum(w, "y"), std::to_string(i + 1), "waypoint", fmt::format("waypoint {}", i + 1),
                     {fmt::format("x {}, y {}, z {} m", fixed(jnum(w, "x"), 1), fixed(jnum(w, "y"), 1), fixed(jnum(w, "z"), 1)),
                      "height: " + jstr(w, "altitude_reference"),
                      fmt::format("seen {} m², unique {} m²", fixed(jnum(w, "seen_area_m2"), 0), fixed(jnum(w, "unique_area_m2"), 0))}});
  }
  auto nearest = [&](double x, double y) {
    std::size_t best = 0;
    double d = INFINITY;
    for (std::size_t i = 0; i < wps.size(); ++i) {
      const double e = std::hypot(jnum(wps[i], "x") - x, jnum(wps[i], "y") - y);
      if (e < d) d = e, best = i;
    }
    return std::pair<std::size_t, double>{best, d};
  };
  const Result* fill = sibling(r, "fill_gaps.json");
  const std::vector<std::array<double, 3>> added = fill ? added_waypoints(*fill) : std::vector<std::array<double, 3>>{};
  std::vector<std::vector<Cell>> hole_rows;
  for (std::size_t k = 0; k < holes.size(); ++k) {
    const auto& hole = holes[k];
    if (!hole.contains("centroid") || !hole["centroid"].is_array() || hole["centroid"].size() < 2) continue;
    const double x = hole["centroid"][0].get<double>(), y = hole["centroid"][1].get<double>();
    const auto [wp, dist] = nearest(x, y);
    std::string suggestion = "–";
    if (!added.empty()) {
      std::size_t best = 0;
      for (std::size_t a = 1; a < added.size(); ++a)
        if (std::hypot(added[a][0] - x, added[a][1] - y) < std::hypot(added[best][0] - x, added[best][1] - y)) best = a;
      // Only an added waypoint nearer the hole than every waypoint of the plan is taken as the one
      // aimed at it; fill-gaps may have added its waypoints elsewhere (another plan, other holes).
      const double d_added = std::hypot(added[best][0] - x, added[best][1] - y);
      suggestion = wps.empty() || d_added < dist
                       ? fmt::format("({:.1f}, {:.1f}, {:.1f}), {:.0f} m away", added[best][0], added[best][1], added[best][2], d_added)
                       : "none nearer than waypoint " + std::to_string(wp + 1);
    }
    const double area = jnum(hole, "area_m2");
    marks.push_back({x, y, "H" + std::to_string(k + 1), "hole", fmt::format("hole {} (rank by area)", k + 1),
                     {fmt::format("area {} m²", fixed(area, 0)), fmt::format("centroid {:.1f}, {:.1f}", x, y),
                      wps.empty() ? "" : fmt::format("nearest waypoint {} at {:.0f} m", wp + 1, dist)}});
    hole_rows.push_back({Cell::number(double(k + 1), 0), Cell::number(area, 0, "m²"), Cell::text(fmt::format("{:.1f}, {:.1f}", x, y)),
                         wps.empty() ? Cell::text("–") : Cell::number(double(wp + 1), 0),
                         wps.empty() ? Cell::text("–") : Cell::number(dist, 0, "m"), Cell::text(suggestion)});
  }
  std::vector<std::vector<Cell>> leg_rows;
  for (const auto& l : legs) {
    if (!l.value("unsafe", false)) continue;
    const json at = l.value("at", json::array());
    const double x = at.size() > 0 ? at[0].get<double>() : NAN, y = at.size() > 1 ? at[1].get<double>() : NAN,
                 z = at.size() > 2 ? at[2].get<double>() : NAN;
    const double from = jnum(l, "from") + 1, to = jnum(l, "to") + 1;
    marks.push_back({x, y, "!", "unsafe", fmt::format("unsafe leg {} → {}", fixed(from, 0), fixed(to, 0)),
                     {fmt::format("clearance {} m", fixed(jnum(l, "min_clearance_m"), 1)),
                      l.value("intersects", false) ? "passes through a surface" : ""}});
    leg_rows.push_back({Cell::number(from, 0), Cell::number(to, 0), Cell::number(jnum(l, "min_clearance_m"), 2, "m"),
                        Cell::text(fmt::format("{}, {}, {}", fixed(x, 1), fixed(y, 1), fixed(z, 1))),
                        Cell::text(l.value("intersects", false) ? "yes" : "no")});
  }
  o << "<div class=\"two-col\"><div>";
  o << map(r, "coverage.png", marks, "coverage: how many cameras see each cell");
  o << "</div></div>";
  // Plots: multiplicity, best GSD, per waypoint.
  o << "<div class=\"plots\">";
  if (j.contains("multiplicity_histogram") && j["multiplicity_histogram"].is_array()) {
    std::vector<SvgBar> bars;
    const auto& mh = j["multiplicity_histogram"];
    for (std::size_t k = 0; k < mh.size(); ++k)
      bars.push_back({std::to_string(k), mh[k].get<double>(), -1.0, k == 0,
                      fmt::format("seen by {} camera{}: {:.0f} m²", k, k == 1 ? "" : "s", mh[k].get<double>())});
    SvgChart c;
    c.title = "Area by number of cameras that see it (red: never seen)";
    c.x_label = "cameras";
    c.y_label = "m²";
    c.value_format = "{:.0f}";
    c.width_px = 480;
    o << "<div class=\"plot\" data-plot=\"multiplicity\">" << svg_bar_chart(bars, c) << "</div>";
  }
  o << histogram_plot(j.value("gsd_histogram_cm", json()), "gsd", "cm", "Best GSD of each seen cell",
                      "best GSD, cm (lower edge of each bin)", 480);
  o << "</div>";
  o << per_waypoint_chart(wps, "waypoints");
  o << "<h4>Holes, largest first (" << fixed(jnum(j, "hole_count"), 0) << " in all)</h4>";
  if (hole_rows.empty()) o << "<p>none</p>";
  else
    o << detail::table_html({"hole", "area", "centroid x, y", "nearest waypoint", "distance",
                             fill ? "add a waypoint at (fill-gaps)" : "add a waypoint at (run plan fill-gaps)"},
                            hole_rows, "sortable holes");
  if (const std::size_t all_legs = leg_count(r); all_legs > 0) {
    o << "<h4>Unsafe legs (closer than " << fixed(jnum(j, "clearance_m"), 1) << " m to a surface)</h4>";
    if (leg_rows.empty()) o << "<p>none of " << all_legs << " legs</p>";
    else o << detail::table_html({"from", "to", "clearance", "closest at x, y, z", "through a surface"}, leg_rows, "sortable legs");
  }
  o << detail::sight_html(j);
  std::vector<std::vector<Cell>> wp_rows;
  for (std::size_t i = 0; i < listed; ++i) {
    const auto& w = wps[i];
    wp_rows.push_back({Cell::number(double(i + 1), 0), Cell::number(jnum(w, "x"), 1), Cell::number(jnum(w, "y"), 1),
                       Cell::number(jnum(w, "z"), 1), Cell::number(jnum(w, "seen_area_m2"), 0, "m²"),
                       Cell::number(jnum(w, "unique_area_m2"), 0, "m²"), Cell::text(jstr(w, "altitude_reference"))});
  }
  const auto total = r.listed_of.find("waypoints");
  if (total != r.listed_of.end() && total->second > listed)
    o << "<p>The map, the chart and the table show the first " << listed << " of " << total->second
      << " waypoints; coverage.json holds every one.</p>";
  if (!wp_rows.empty())
    o << "<h4>Waypoints (click a heading to sort)</h4>"
      << detail::table_html({"#", "x", "y", "z", "seen", "unique", "height"}, wp_rows, "sortable waypoints");
  o << parameters_and_inputs(j, {"resolution_m", "samples", "cameras", "mode", "along_track_step_m", "clearance_m", "triangles",
                                 "crs", "threads", "seconds", "rays_cast", "camera", "grid"});
  // Keys this page does not know yet (added by later versions) are still shown.
  static const std::vector<std::string> known = {
      "coverage", "covered_area_m2", "target_area_m2", "uncovered_area_m2", "samples", "covered_samples", "resolution_m",
      "grid", "cameras", "mode", "along_track_step_m", "rays_cast", "footprint_pairs", "cameras_below_surface",
      "multiplicity_histogram", "gsd_cm", "gsd_histogram_cm", "camera", "waypoints", "holes", "hole_count", "legs",
      "clearance_m", "unsafe_legs", "crs", "geographic_bounds", "triangles", "inputs", "warnings", "threads", "seconds",
      "trace_seconds", "line_of_sight", "rth"};
  json more = json::object();
  for (auto it = j.begin(); it != j.end(); ++it)
    if (std::find(known.begin(), known.end(), it.key()) == known.end()) more[it.key()] = it.value();
  if (!more.empty()) o << "<h4>More in coverage.json</h4>" << detail::parameters_html(more);
  return o.str();
}

std::string Report::optimize(const Result& r) {
  const json& j = r.j;
  std::ostringstream o;
  // Coverage against mean height for each plan the run evaluated.
  std::vector<std::pair<std::string, json>> plans;
  for (const char* k : {"before", "after"})
    if (j.contains(k)) plans.emplace_back(k, j[k]);
  if (j.contains("baselines") && j["baselines"].is_object())
    for (auto it = j["baselines"].begin(); it != j["baselines"].end(); ++it) plans.emplace_back(it.key(), it.value());
  std::vector<SvgSeries> series;
  for (const auto& [name, p] : plans)
    series.push_back({name, {jnum(p, "mean_height_above_surface_m")}, {100.0 * jnum(p, "coverage")}, true, false,
                      {fmt::format("{}: coverage {}, mean height {} m, mean GSD {} cm", name, percent(jnum(p, "coverage")),
                                   fixed(jnum(p, "mean_height_above_surface_m"), 1), fixed(jnum(p, "mean_gsd_cm"), 2))}});
  SvgChart c;
  c.title = "Coverage against mean height above the surface";
  c.x_label = "mean height above the surface, m";
  c.y_label = "coverage, %";
  c.width_px = 520;
  c.value_format = "{:.4g}";
  o << "<div class=\"plots\"><div class=\"plot\" data-plot=\"coverage-altitude\">" << svg_line_chart(series, c) << "</div>";
  // Heights per waypoint, before and after.
  if (j.contains("waypoints") && j["waypoints"].is_array() && !j["waypoints"].empty()) {
    SvgSeries before{"before", {}, {}, true, true, {}}, after{"after", {}, {}, true, true, {}};
    for (std::size_t i = 0; i < j["waypoints"].size(); ++i) {
      const auto& w = j["waypoints"][i];
      before.x.push_back(double(i + 1)), before.y.push_back(jnum(w, "height_before_m"));
      after.x.push_back(double(i + 1)), after.y.push_back(jnum(w, "height_after_m"));
    }
    SvgChart hc;
    hc.title = "Height above the surface per waypoint";
    hc.x_label = "waypoint";
    hc.y_label = "m";
    hc.width_px = 520;
    o << "<div class=\"plot\" data-plot=\"heights\">" << svg_line_chart({before, after}, hc) << "</div>";
  }
  o << "</div>";
  o << "<div class=\"maps-row\">" << map(r, "before.png", {}, "coverage before") << map(r, "after.png", {}, "coverage after")
    << "</div>";
  o << "<div class=\"maps-row\">" << map(r, "gsd_before.png", {}, "best GSD before")
    << map(r, "gsd_after.png", {}, "best GSD after") << "</div>";
  std::vector<std::vector<Cell>> rows;
  for (const auto& [name, p] : plans) {
    const json g = p.value("gsd_cm", json::object());
    rows.push_back({Cell::text(name), {h(percent(jnum(p, "coverage"))), jnum(p, "coverage")},
                    Cell::number(jnum(p, "mean_height_above_surface_m"), 1, "m"), Cell::number(jnum(p, "mean_gsd_cm"), 2, "cm"),
                    Cell::number(jnum(g, "p95"), 2, "cm"), Cell::number(jnum(p, "gsd_ratio"), 2),
                    Cell::number(jnum(p, "constraint_violations"), 0)});
  }
  o << "<h4>Plans compared</h4>"
    << detail::table_html({"plan", "coverage", "mean height", "mean GSD", "GSD p95", "worst/best GSD", "violations"}, rows,
                          "sortable plans");
  std::vector<std::vector<Cell>> wrows;
  for (std::size_t i = 0; j.contains("waypoints") && i < j["waypoints"].size(); ++i) {
    const auto& w = j["waypoints"][i];
    wrows.push_back({Cell::number(double(i + 1), 0), Cell::number(jnum(w, "x"), 1), Cell::number(jnum(w, "y"), 1),
                     Cell::number(jnum(w, "z_before"), 1), Cell::number(jnum(w, "z_after"), 1),
                     Cell::number(jnum(w, "height_after_m") - jnum(w, "height_before_m"), 1, "m")});
  }
  if (!wrows.empty())
    o << "<h4>Waypoints</h4>" << detail::table_html({"#", "x", "y", "z before", "z after", "change"}, wrows, "sortable waypoints");
  o << file_links(r, {"optimized.csv", "optimize.json"});
  o << "<h4>Parameters</h4>" << detail::parameters_html(j.value("parameters", json::object()));
  o << inputs(j.value("inputs", json::array()));
  return o.str();
}

std::string Report::waypoints(const Result& r) {
  const json& j = r.j;
  std::ostringstream o;
  o << map(r, "coverage.png", {}, "coverage of the planned waypoints");
  o << per_waypoint_chart(j.value("waypoints", json::array()), "waypoints");
  std::vector<std::vector<Cell>> rows;
  const json wps = j.value("waypoints", json::array());
  for (std::size_t i = 0; i < wps.size(); ++i)
    rows.push_back({Cell::number(double(i + 1), 0), Cell::number(jnum(wps[i], "x"), 1), Cell::number(jnum(wps[i], "y"), 1),
                    Cell::number(jnum(wps[i], "z"), 1), Cell::number(jnum(wps[i], "seen_area_m2"), 0, "m²"),
                    Cell::number(jnum(wps[i], "unique_area_m2"), 0, "m²")});
  if (!rows.empty())
    o << "<h4>Waypoints</h4>" << detail::table_html({"#", "x", "y", "z", "seen", "unique"}, rows, "sortable waypoints");
  o << file_links(r, {"waypoints.csv", "waypoints.json"});
  o << parameters_and_inputs(j, {"method", "status", "bound", "bound_kind", "zmin_m", "zmax_m", "seed", "resolution_m", "samples",
                                 "camera", "details"});
  return o.str();
}

std::string Report::fill_gaps(const Result& r) {
  const json& j = r.j;
  std::ostringstream o;
  o << map(r, "coverage.png", {}, "coverage with the added waypoints");
  const auto added = added_waypoints(r);
  std::vector<std::vector<Cell>> rows;
  const json at = j.value("inserted_at", json::array());
  for (std::size_t k = 0; k < added.size(); ++k)
    rows.push_back({Cell::number(k < at.size() ? at[k].get<double>() + 1 : NAN, 0), Cell::number(added[k][0], 1),
                    Cell::number(added[k][1], 1), Cell::number(added[k][2], 1)});
  o << "<h4>Add these waypoints (number = position in the new route)</h4>"
    << (rows.empty() ? std::string("<p>none</p>") : detail::table_html({"#", "x", "y", "z"}, rows, "sortable added"));
  o << file_links(r, {"waypoints.csv", "fill_gaps.json"});
  json params = j;
  params.erase("inputs");
  params.erase("inserted_at");
  o << "<h4>Parameters and figures</h4>" << detail::parameters_html(params);
  o << inputs(j.value("inputs", json::array()));
  return o.str();
}

// Thins a profile to at most kMaxProfilePoints, keeping the first and last.
void thin(SvgSeries& s) {
  if (s.x.size() <= kMaxProfilePoints) return;
  const std::size_t stride = (s.x.size() + kMaxProfilePoints - 1) / kMaxProfilePoints;
  SvgSeries t{s.name, {}, {}, s.points, s.line, {}};
  for (std::size_t i = 0; i < s.x.size(); i += stride) t.x.push_back(s.x[i]), t.y.push_back(s.y[i]);
  if (t.x.back() != s.x.back()) t.x.push_back(s.x.back()), t.y.push_back(s.y.back());
  s = std::move(t);
}

std::string profile_plots(const std::vector<SvgSeries>& altitude, const std::vector<SvgSeries>& speed) {
  std::ostringstream o;
  SvgChart a;
  a.title = "Altitude over distance";
  a.x_label = "distance along the path, m";
  a.y_label = "z, m";
  a.width_px = 620;
  SvgChart s = a;
  s.title = "Speed over distance";
  s.y_label = "m/s";
  s.y_from_zero = true;
  o << "<div class=\"plots\"><div class=\"plot\" data-plot=\"altitude\">" << svg_line_chart(altitude, a)
    << "</div><div class=\"plot\" data-plot=\"speed\">" << svg_line_chart(speed, s) << "</div></div>";
  return o.str();
}

std::string comparison_table(const json& cmp) {
  if (!cmp.is_array() || cmp.empty() || !cmp[0].is_object()) return "";
  std::vector<std::string> head;
  for (auto it = cmp[0].begin(); it != cmp[0].end(); ++it) head.push_back(it.key());
  std::vector<std::vector<Cell>> rows;
  for (const auto& row : cmp) {
    std::vector<Cell> cells;
    for (const auto& k : head) {
      const json v = row.value(k, json());
      cells.push_back(v.is_number() ? Cell::number(v.get<double>(), v.is_number_integer() ? 0 : 3)
                                    : Cell::text(v.is_string() ? v.get<std::string>() : v.dump()));
    }
    rows.push_back(std::move(cells));
  }
  return "<h4>Methods compared (same problem, same metrics)</h4>" + detail::table_html(head, rows, "sortable comparison");
}

std::string Report::tour(const Result& r) {
  const json& j = r.j;
  std::ostringstream o;
  o << map(r, "tour.png", {}, "the flown tour over the coverage");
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
      v.push_back({s.name, {s.x.front(), s.x.back()}, {jnum(j, "speed_mps"), jnum(j, "speed_mps")}, false, true, {}});
      a.push_back(std::move(s));
    }
    o << profile_plots(a, v);
  }
  o << comparison_table(j.value("comparison", json::array()));
  std::vector<std::vector<Cell>> rows;
  const json legs = j.value("legs", json::array());
  for (std::size_t k = 0; k < legs.size(); ++k)
    rows.push_back({Cell::number(double(k + 1), 0), Cell::text(jstr(legs[k], "word")),
                    Cell::number(jnum(legs[k], "length_m"), 1, "m")});
  if (!rows.empty()) o << "<h4>Legs (Dubins words)</h4>" << detail::table_html({"leg", "word", "length"}, rows, "sortable legs");
  o << file_links(r, {"tour.csv", "tour.json", "compare.csv", "compare.md"});
  o << parameters_and_inputs(j, {"vehicle", "method", "closed", "count", "turn_radius_m", "speed_mps", "delta_m", "headings", "seed",
                                 "uavs", "step_m", "along_track_m", "lower_bound_m", "etsp_length_m", "seconds"});
  return o.str();
}

std::string Report::trajectory(const Result& r) {
  const json& j = r.j;
  std::ostringstream o;
  std::vector<MapMark> marks;
  const json bad = j.value("clearance_violations", json::array());
  std::vector<std::vector<Cell>> rows;
  for (const auto& v : bad) {
    const json at = v.value("at", json::array());
    const double x = at.size() > 0 ? at[0].get<double>() : NAN, y = at.size() > 1 ? at[1].get<double>() : NAN,
                 z = at.size() > 2 ? at[2].get<double>() : NAN;
    marks.push_back({x, y, "!", "unsafe", fmt::format("curve {} too close", fixed(jnum(v, "curve") + 1, 0)),
                     {fmt::format("clearance {} m", fixed(jnum(v, "min_clearance_m"), 2))}});
    rows.push_back({Cell::number(jnum(v, "curve") + 1, 0), Cell::number(jnum(v, "min_clearance_m"), 2, "m"),
                    Cell::text(fmt::format("{}, {}, {}", fixed(x, 1), fixed(y, 1), fixed(z, 1))),
                    Cell::text(v.value("intersects", false) ? "yes" : "no")});
  }
  o << map(r, "trajectory.png", marks, "the flown trajectory, coloured by speed");
  const Csv csv = read_csv(r.dir / "trajectory.csv");
  const int cx = csv.column("x"), cy = csv.column("y"), cz = csv.column("z"), cv = csv.column("speed");
  if (cx >= 0 && cy >= 0 && cz >= 0) {
    SvgSeries a{"altitude", {}, {}, false, true, {}}, v{"speed", {}, {}, false, true, {}};
    double s = 0.0;
    for (std::size_t i = 0; i < csv.rows.size(); ++i) {
      const auto& row = csv.rows[i];
      if (i > 0) {
        const auto& p = csv.rows[i - 1];
        s += std::sqrt(std::pow(row[std::size_t(cx)] - p[std::size_t(cx)], 2) + std::pow(row[std::size_t(cy)] - p[std::size_t(cy)], 2) +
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
                     : detail::table_html({"curve", "clearance", "closest at x, y, z", "through a surface"}, rows, "sortable legs"));
  o << comparison_table(j.value("comparison", json::array()));
  o << file_links(r, {"trajectory.csv", "trajectory.json", "compare.csv", "compare.md"});
  o << parameters_and_inputs(j, {"vehicle", "method", "periodic", "count", "delta_m", "seed", "clearance_m", "along_track_m",
                                 "seconds", "limits"});
  return o.str();
}

std::string Report::fleet(const Result& r) {
  const json& j = r.j;
  std::ostringstream o;
  o << map(r, "revisit.png", {}, "revisit interval per cell");
  o << histogram_plot(j.value("revisit_histogram_s", json()), "revisit", "s",
                      "Revisit interval (longest gap between observations) of the seen area",
                      "revisit interval, s (lower edge of each bin)", 560);
  std::vector<std::vector<Cell>> rows;
  for (const auto& a : j.value("aircraft", json::array()))
    rows.push_back({Cell::number(jnum(a, "uav"), 0), Cell::number(double(a.value("waypoints", json::array()).size()), 0),
                    Cell::number(jnum(a, "length_m"), 0, "m"), Cell::number(jnum(a, "period_s"), 1, "s"),
                    Cell::number(jnum(a, "start_offset_s"), 1, "s")});
  if (!rows.empty())
    o << "<h4>Aircraft</h4>" << detail::table_html({"UAV", "waypoints", "loop length", "period", "start offset"}, rows, "sortable aircraft");
  json params = j;
  params.erase("aircraft");
  params.erase("revisit_histogram_s");
  o << "<h4>Figures</h4>" << detail::parameters_html(params);
  return o.str();
}

const char* kStyle =
    "body{font-family:system-ui,sans-serif;margin:0 auto;padding:1em 2em;max-width:1500px;color:#222}"
    "h1{margin:.2em 0}h2{border-bottom:2px solid #ccc;margin-top:2em;padding-bottom:.2em}h4{margin:1.2em 0 .4em}"
    ".verdicts{list-style:none;padding:0}.verdicts li{padding:3px 6px;margin:2px 0;border-left:6px solid #bbb}"
    ".verdicts li.good{border-color:#2ca02c}.verdicts li.bad{border-color:#d62728;background:#fff3f3}"
    ".badge{display:inline-block;min-width:4.5em;font-weight:bold}.good .badge{color:#1a7f1a}.bad .badge{color:#c01010}"
    ".tiles{display:flex;flex-wrap:wrap;gap:10px;margin:.6em 0}.tile{border:1px solid #ddd;border-radius:6px;padding:8px 12px;"
    "min-width:120px;background:#fafafa}.tile.good{border-color:#9fd49f;background:#f3fbf3}.tile.bad{border-color:#f0a0a0;"
    "background:#fff3f3}.tile-label{font-size:12px;color:#666}.tile-value{font-size:22px;font-weight:600}"
    ".tile-note{font-size:11px;color:#777}"
    "table{border-collapse:collapse;margin:.3em 0;font-size:13px}th,td{padding:2px 10px;text-align:left;border-bottom:1px solid #eee}"
    "td.num{text-align:right;font-variant-numeric:tabular-nums}table.sortable th{cursor:pointer;user-select:none}"
    "table.sortable th[data-sort=asc]::after{content:' \\25B2'}table.sortable th[data-sort=desc]::after{content:' \\25BC'}"
    "table.params td:first-child{color:#555}code{font-size:11px}"
    ".map-block{display:flex;gap:14px;margin:.6em 0;align-items:flex-start}.map-col{flex:1;min-width:0}"
    ".maps-row{display:flex;gap:10px;flex-wrap:wrap}.maps-row .map-block{flex:1 1 640px}"
    ".map-viewer{position:relative;height:600px;border:1px solid #bbb;background:#ececec;overflow:hidden}"
    ".mv-view{position:absolute;inset:0;cursor:grab;overflow:hidden}.mv-dragging{cursor:grabbing}"
    ".mv-inner{position:absolute;left:0;top:0;overflow:hidden;transform-origin:0 0}.mv-inner img{position:absolute;"
    "max-width:none}.mv-layer{position:absolute;inset:0;pointer-events:none}"
    ".mv-marker{position:absolute;transform:translate(-50%,-50%);pointer-events:auto;font:bold 11px sans-serif;"
    "padding:1px 4px;border-radius:9px;border:1px solid #000;background:#fff;cursor:pointer}"
    ".mv-crowded .mv-waypoint,.mv-crowded .mv-added{font-size:0;padding:3px;min-width:0}"
    ".mv-hole{background:#ffe0f0;border-color:#b0007a}.mv-added{background:#fff2b3;border-color:#a06000}.mv-unsafe{background:#d62728;color:#fff}"
    ".mv-popup{position:absolute;background:#fff;border:1px solid #888;padding:6px 8px;font-size:12px;"
    "box-shadow:0 2px 6px rgba(0,0,0,.3);z-index:5;max-width:320px}"
    ".mv-toolbar{display:flex;gap:6px;align-items:center;margin-bottom:3px}.mv-caption{font-weight:600;margin-right:auto}"
    ".mv-tools{display:flex;gap:4px;align-items:center}.mv-readout{font-size:12px;color:#555;min-width:12em}"
    ".map-legend{width:290px;font-size:13px}.legend-title{font-size:12px;color:#444;margin-bottom:6px}"
    ".legend-row{display:flex;align-items:center;gap:6px;margin:2px 0}.legend-heading{font-weight:600;margin-top:8px}"
    ".swatch{display:inline-block;flex:none}.swatch canvas{display:block}.legend-value{margin-left:auto;color:#555}"
    ".legend-help{font-size:11px;color:#777;margin-top:10px}.plain-image img{max-width:100%;border:1px solid #ddd}"
    ".plots{display:flex;flex-wrap:wrap;gap:12px}.plot svg{background:#fff;border:1px solid #eee}"
    ".files{font-size:13px}.warnings{background:#fff8e0;border-left:6px solid #e6a700;padding:4px 4px 4px 24px}";

}  // namespace

std::string Report::run(std::vector<Result>& results) {
  all_ = &results;
  for (auto& r : results) r.verdict = judge(r);
  std::ostringstream o;
  o << "<!doctype html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>" << h(options_.title)
    << "</title><meta name=\"viewport\" content=\"width=device-width\"><style>" << kStyle << "</style></head><body>\n<h1>"
    << h(options_.title) << "</h1>\n";
  // Summary first: the verdict line, the folder's worst figures, one verdict per result.
  const auto bad = std::count_if(results.begin(), results.end(), [](const Result& r) { return r.verdict.state < 0; });
  o << "<section id=\"summary\"><p class=\"verdict-line\" data-results=\"" << results.size() << "\" data-problems=\"" << bad
    << "\"><b>" << (bad == 0 ? "All results pass their checks" : fmt::format("{} of {} results need attention", bad, results.size()))
    << "</b> (coverage against target, worst GSD, unsafe legs, holes ≥ " << fixed(options_.hole_area_m2, 0) << " m²).</p>";
  o << detail::tiles_html(summary_tiles(results));
  o << "<ul class=\"verdicts\">";
  for (const auto& r : results)
    o << "<li class=\"" << (r.verdict.state > 0 ? "good" : r.verdict.state < 0 ? "bad" : "") << "\"><span class=\"badge\">"
      << (r.verdict.state > 0 ? "OK" : r.verdict.state < 0 ? "CHECK" : "INFO") << "</span> <a href=\"#" << h(r.anchor) << "\">"
      << h(r.rel) << " — " << kind_of(r.name) << "</a>: " << h(r.verdict.text) << "</li>";
  o << "</ul>";
  o << "</section>\n";
  for (const auto& r : results) {
    o << "<section class=\"result\" id=\"" << h(r.anchor) << "\" data-kind=\"" << kind_of(r.name) << "\" data-file=\""
      << h(fs::relative(r.file, root_).generic_string()) << "\"><h2>" << h(r.rel) << " — " << kind_of(r.name) << "</h2>";
    o << "<p class=\"verdict " << (r.verdict.state > 0 ? "good" : r.verdict.state < 0 ? "bad" : "") << "\"><b>"
      << (r.verdict.state > 0 ? "OK" : r.verdict.state < 0 ? "CHECK" : "INFO") << "</b> " << h(r.verdict.text) << "</p>";
    o << detail::tiles_html(tiles_for(r));
    if (r.j.contains("warnings") && r.j["warnings"].is_array() && !r.j["warnings"].empty()) {
      o << "<ul class=\"warnings\">";
      for (const auto& w : r.j["warnings"]) o << "<li>" << h(w.is_string() ? w.get<std::string>() : w.dump()) << "</li>";
      o << "</ul>";
    }
    if (r.name == "coverage.json") o << audit(r);
    else if (r.name == "optimize.json") o << optimize(r);
    else if (r.name == "waypoints.json") o << waypoints(r);
    else if (r.name == "fill_gaps.json") o << fill_gaps(r);
    else if (r.name == "tour.json") o << tour(r);
    else if (r.name == "trajectory.json") o << trajectory(r);
    else if (r.name == "fleet.json") o << fleet(r);
    o << "</section>\n";
  }
  std::string js = detail::kViewerJs;
  for (std::size_t p = 0; (p = js.find("</", p)) != std::string::npos; p += 3) js.replace(p, 2, "<\\/");
  o << "<script>" << js << "</script>\n</body></html>\n";
  return o.str();
}

std::size_t write_html_report(const std::string& dir, const HtmlReportOptions& options) {
  options.validate();
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw_io_error(dir, "no such directory");
  std::vector<Result> results;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const auto name = e.path().filename().string();
    // Staging folders of a command still running are not results yet.
    // (Below `dir` only: a command writes its own report over its staging folder.)
    if (fs::relative(e.path(), dir, ec).generic_string().find(".staging-") != std::string::npos) continue;
    if (!e.is_regular_file() || !*kind_of(name)) continue;
    Result r;
    r.file = e.path();
    r.name = name;
    r.dir = e.path().parent_path();
    r.rel = fs::relative(r.dir, dir).generic_string();
    // A result in DIR itself is named after the folder, not ".".
    if (r.rel == ".") r.rel = fs::absolute(r.dir, ec).lexically_normal().filename().string();
    if (r.rel.empty()) r.rel = fs::absolute(r.dir, ec).lexically_normal().parent_path().filename().string();
    results.push_back(std::move(r));
  }
  if (results.empty())
    throw_input_error(dir, 0, "no coverage.json, optimize.json, waypoints.json, fill_gaps.json, tour.json, trajectory.json or "
                              "fleet.json under it");
  std::sort(results.begin(), results.end(), [](const Result& a, const Result& b) {
    return a.dir != b.dir ? a.dir < b.dir : rank_of(a.name) < rank_of(b.name);
  });
  for (std::size_t k = 0; k < results.size(); ++k) {
    results[k].j = results[k].name == "coverage.json" ? read_coverage_for_page(results[k].file.string(), results[k].listed_of)
                                                       : detail::read_json_file(results[k].file.string());
    if (!results[k].j.is_object()) throw_input_error(results[k].file.string(), 0, "not a JSON object");
    results[k].anchor = fmt::format("r{}", k + 1);
  }
  const fs::path page = options.out.empty() ? fs::path(dir) / "index.html" : fs::path(options.out);
  Report report(fs::path(dir), fs::absolute(page, ec), options);
  const std::string html = report.run(results);
  if (page.has_parent_path()) io::ensure_directory(page.parent_path().string());
  io::write_file_atomically(page.string(), [&](std::ostream& out) { out << html; });
  return results.size();
}

std::size_t write_html_report(const std::string& dir, const std::string& title) {
  HtmlReportOptions options;
  options.title = title;
  return write_html_report(dir, options);
}

}  // namespace vantage::report
