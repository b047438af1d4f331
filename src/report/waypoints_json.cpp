#include "vantage/report/waypoints_json.hpp"

#include "record_json.hpp"

namespace vantage::report {

using nlohmann::json;
using nlohmann::ordered_json;

namespace {

ordered_json optimizer_json(const std::optional<plan::AltitudeRefinement>& o) {
  if (!o) return nullptr;
  return {{"status", o->status},
          {"coverage_before", o->coverage_before},
          {"target_coverage", o->target_coverage},
          {"mean_height_before_m", o->mean_height_before_m},
          {"mean_height_after_m", o->mean_height_after_m},
          {"evaluations", o->evaluations},
          {"seconds", o->seconds}};
}

ordered_json details_json(const WaypointsRecord& r) {
  ordered_json d = ordered_json::object();
  for (const auto& [k, v] : r.detail_numbers) d[k] = v;
  for (const auto& [k, v] : r.detail_texts) d[k] = v;
  for (const auto& [k, v] : r.detail_lists) d[k] = v;
  return d;
}

ordered_json rows_json(const std::vector<WaypointRow>& rows) {
  ordered_json a = ordered_json::array();
  for (const auto& w : rows)
    a.push_back({{"x", w.position.x()},
                 {"y", w.position.y()},
                 {"z", w.position.z()},
                 {"seen_area_m2", w.seen_area_m2},
                 {"unique_area_m2", w.unique_area_m2}});
  return a;
}

void read_details(const json& d, WaypointsRecord& r) {
  if (!d.is_object()) return;
  for (const auto& [k, v] : d.items()) {
    if (v.is_number()) r.detail_numbers.emplace_back(k, v.get<double>());
    if (v.is_string()) r.detail_texts.emplace_back(k, v.get<std::string>());
    if (v.is_array()) {
      std::vector<double> list;
      for (const auto& x : v)
        if (x.is_number()) list.push_back(x.get<double>());
      r.detail_lists.emplace_back(k, list);
    }
  }
}

std::vector<WaypointRow> read_rows(const json& a, const std::string& path) {
  std::vector<WaypointRow> rows;
  if (!a.is_array()) return rows;
  using detail::field;
  for (const auto& w : a) {
    WaypointRow row;
    row.position = Vec3(field(w, "x", 0.0, path), field(w, "y", 0.0, path), field(w, "z", 0.0, path));
    row.seen_area_m2 = field(w, "seen_area_m2", 0.0, path);
    row.unique_area_m2 = field(w, "unique_area_m2", 0.0, path);
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

void write_waypoints_json(const std::string& path, const WaypointsRecord& r) {
  ordered_json j;
  j["count"] = r.count;
  j["method"] = r.method;
  j["bound"] = detail::or_null(r.bound);
  j["bound_kind"] = r.bound_kind.empty() ? ordered_json(nullptr) : ordered_json(r.bound_kind);
  j["coverage"] = r.coverage;
  j["covered_area_m2"] = r.covered_area_m2;
  j["target_area_m2"] = r.target_area_m2;
  j["uncovered_area_m2"] = r.uncovered_area_m2;
  j["hole_count"] = r.hole_count;
  j["route_length_m"] = r.route_length_m;
  j["status"] = r.status;
  if (!r.status_message.empty()) j["status_message"] = r.status_message;
  j["seconds"] = r.seconds;
  j["planning_seconds"] = r.planning_seconds;
  j["samples"] = r.samples;
  j["resolution_m"] = r.resolution_m;
  j["camera"] = detail::camera_json(r.camera);
  j["zmin_m"] = r.zmin_m;
  j["zmax_m"] = r.zmax_m;
  j["seed"] = r.seed;
  j["inputs"] = r.inputs;
  j["obstacles"] = r.obstacles;
  j["waypoints_below_surface"] = r.waypoints_below_surface;
  j["altitude_optimizer"] = optimizer_json(r.altitude_optimizer);
  j["details"] = details_json(r);
  j["warnings"] = r.warnings;
  j["waypoints"] = rows_json(r.waypoints);
  detail::write_json_file(path, j);
}

WaypointsRecord read_waypoints_json(const std::string& path) {
  const json j = detail::read_json_file(path);
  using detail::field;
  WaypointsRecord r;
  r.count = field(j, "count", r.count, path);
  r.method = field(j, "method", r.method, path);
  r.bound = detail::optional_number(j, "bound", path);
  r.bound_kind = field(j, "bound_kind", r.bound_kind, path);
  r.coverage = field(j, "coverage", r.coverage, path);
  r.covered_area_m2 = field(j, "covered_area_m2", r.covered_area_m2, path);
  r.target_area_m2 = field(j, "target_area_m2", r.target_area_m2, path);
  r.uncovered_area_m2 = field(j, "uncovered_area_m2", r.uncovered_area_m2, path);
  r.hole_count = field(j, "hole_count", r.hole_count, path);
  r.route_length_m = field(j, "route_length_m", r.route_length_m, path);
  r.status = field(j, "status", r.status, path);
  r.status_message = field(j, "status_message", r.status_message, path);
  r.seconds = field(j, "seconds", r.seconds, path);
  r.planning_seconds = field(j, "planning_seconds", r.planning_seconds, path);
  r.samples = field(j, "samples", r.samples, path);
  r.resolution_m = field(j, "resolution_m", r.resolution_m, path);
  if (j.contains("camera")) r.camera = detail::camera_from_json(j["camera"], path);
  r.zmin_m = field(j, "zmin_m", r.zmin_m, path);
  r.zmax_m = field(j, "zmax_m", r.zmax_m, path);
  r.seed = field(j, "seed", r.seed, path);
  r.inputs = field(j, "inputs", r.inputs, path);
  r.obstacles = field(j, "obstacles", r.obstacles, path);
  r.waypoints_below_surface = field(j, "waypoints_below_surface", r.waypoints_below_surface, path);
  if (j.contains("altitude_optimizer") && j["altitude_optimizer"].is_object()) {
    const json& o = j["altitude_optimizer"];
    plan::AltitudeRefinement a;
    a.status = field(o, "status", a.status, path);
    a.coverage_before = field(o, "coverage_before", a.coverage_before, path);
    a.target_coverage = field(o, "target_coverage", a.target_coverage, path);
    a.mean_height_before_m = field(o, "mean_height_before_m", a.mean_height_before_m, path);
    a.mean_height_after_m = field(o, "mean_height_after_m", a.mean_height_after_m, path);
    a.evaluations = field(o, "evaluations", a.evaluations, path);
    a.seconds = field(o, "seconds", a.seconds, path);
    r.altitude_optimizer = a;
  }
  if (j.contains("details")) read_details(j["details"], r);
  r.warnings = field(j, "warnings", r.warnings, path);
  if (j.contains("waypoints")) r.waypoints = read_rows(j["waypoints"], path);
  return r;
}

}  // namespace vantage::report
