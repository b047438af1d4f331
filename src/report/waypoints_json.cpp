#include "vantage/report/waypoints_json.hpp"

#include "record_json.hpp"
#include "result_readers.hpp"

namespace vantage::report {

using nlohmann::json;
using nlohmann::ordered_json;

namespace {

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

namespace {

using R = WaypointsRecord;
const std::vector<detail::Key<R>> kKeys = {
    {"count", &R::count},
    {"method", &R::method},
    {"bound", &R::bound},
    {"coverage", &R::coverage},
    {"covered_area_m2", &R::covered_area_m2},
    {"target_area_m2", &R::target_area_m2},
    {"uncovered_area_m2", &R::uncovered_area_m2},
    {"hole_count", &R::hole_count},
    {"route_length_m", &R::route_length_m},
    {"status", &R::status},
    {"seconds", &R::seconds},
    {"planning_seconds", &R::planning_seconds},
    {"samples", &R::samples},
    {"resolution_m", &R::resolution_m},
    {"zmin_m", &R::zmin_m},
    {"zmax_m", &R::zmax_m},
    {"seed", &R::seed},
    {"inputs", &R::inputs},
    {"obstacles", &R::obstacles},
    {"waypoints_below_surface", &R::waypoints_below_surface},
    {"warnings", &R::warnings},
};

using A = plan::AltitudeRefinement;
const std::vector<detail::Key<A>> kRefinementKeys = {
    {"status", &A::status},
    {"coverage_before", &A::coverage_before},
    {"target_coverage", &A::target_coverage},
    {"mean_height_before_m", &A::mean_height_before_m},
    {"mean_height_after_m", &A::mean_height_after_m},
    {"evaluations", &A::evaluations},
    {"seconds", &A::seconds},
};

}  // namespace

void write_waypoints_json(const std::string& path, const WaypointsRecord& r) {
  ordered_json j;
  detail::put_keys(j, r, kKeys);
  // Absent, not empty: only a method that stopped short says why; only a bound has a kind.
  j["bound_kind"] = r.bound_kind.empty() ? ordered_json(nullptr) : ordered_json(r.bound_kind);
  if (!r.status_message.empty()) j["status_message"] = r.status_message;
  j["camera"] = detail::camera_json(r.camera);
  j["altitude_optimizer"] = nullptr;
  if (r.altitude_optimizer) detail::put_keys(j["altitude_optimizer"], *r.altitude_optimizer, kRefinementKeys);
  j["details"] = details_json(r);
  j["waypoints"] = rows_json(r.waypoints);
  detail::write_json_file(path, j);
}

WaypointsRecord waypoints_record_from_json(const nlohmann::json& j, const std::string& path) {
  WaypointsRecord r;
  detail::get_keys(j, r, kKeys, path);
  r.bound_kind = detail::field(j, "bound_kind", r.bound_kind, path);
  r.status_message = detail::field(j, "status_message", r.status_message, path);
  if (j.contains("camera")) r.camera = detail::camera_from_json(j["camera"], path);
  if (j.contains("altitude_optimizer") && j["altitude_optimizer"].is_object()) {
    plan::AltitudeRefinement a;
    detail::get_keys(j["altitude_optimizer"], a, kRefinementKeys, path);
    r.altitude_optimizer = a;
  }
  if (j.contains("details")) read_details(j["details"], r);
  if (j.contains("waypoints")) r.waypoints = read_rows(j["waypoints"], path);
  return r;
}

WaypointsRecord read_waypoints_json(const std::string& path) {
  return waypoints_record_from_json(detail::read_json_file(path), path);
}

}  // namespace vantage::report
