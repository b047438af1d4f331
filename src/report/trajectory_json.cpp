#include "vantage/report/trajectory_json.hpp"

#include "json_file.hpp"
#include "result_readers.hpp"
#include "sight_json.hpp"

namespace vantage::report {

using nlohmann::json;
using nlohmann::ordered_json;

namespace {

using R = TrajectoryRecord;
const std::vector<detail::Key<R>> kKeys = {
    {"vehicle", &R::vehicle},
    {"method", &R::method},
    {"status", &R::status},
    {"requested_method", &R::requested_method},
    {"auto_summary", &R::auto_summary},
    {"periodic", &R::periodic},
    {"count", &R::count},
    {"uavs", &R::uavs},
    {"fleet", &R::fleet},
    {"delta_m", &R::delta_m},
    {"seed", &R::seed},
    {"length_m", &R::length_m},
    {"time_s", &R::time_s},
    {"mean_speed_mps", &R::mean_speed_mps},
    {"max_speed_mps", &R::max_speed_mps},
    {"slowest_uav", &R::slowest_uav},
    {"turns", &R::turns},
    {"sharp_turns", &R::sharp_turns},
    {"clearance_m", &R::clearance_m},
    {"min_clearance_m", &R::min_clearance_m},
    {"vias", &R::vias},
    {"coverage", &R::coverage},
    {"coverage_of", &R::coverage_of},
    {"covered_area_m2", &R::covered_area_m2},
    {"target_area_m2", &R::target_area_m2},
    {"along_track_m", &R::along_track_m},
    {"cameras", &R::cameras},
    {"seconds", &R::seconds},
    {"clearance_seconds", &R::clearance_seconds},
    {"total_seconds", &R::total_seconds},
    {"order", &R::order},
    {"inputs", &R::inputs},
    {"warnings", &R::warnings},
};

const std::vector<detail::Key<R>> kLimitKeys = {
    {"v_hor", &R::v_hor}, {"v_ver", &R::v_ver}, {"a_hor", &R::a_hor}, {"a_ver", &R::a_ver}};

using C = TrajectoryComparisonRow;
const std::vector<detail::Key<C>> kComparisonKeys = {
    {"method", &C::method},
    {"time_s", &C::time_s},
    {"length_m", &C::length_m},
    {"mean_speed_mps", &C::mean_speed_mps},
    {"max_speed_mps", &C::max_speed_mps},
    {"waypoints", &C::waypoints},
    {"sharp_turns", &C::sharp_turns},
    {"clearance_violations", &C::clearance_violations},
    {"coverage", &C::coverage},
    {"seconds", &C::seconds},
    {"chosen", &C::chosen},
    {"behind_s", &C::behind_s},
    {"note", &C::note},
};

using A = TrajectoryAircraftRow;
const std::vector<detail::Key<A>> kAircraftKeys = {
    {"uav", &A::uav},           {"count", &A::count},       {"length_m", &A::length_m}, {"time_s", &A::time_s},
    {"offset_s", &A::offset_s}, {"coverage", &A::coverage}, {"order", &A::order},
};

ordered_json point(const Vec3& p) { return ordered_json::array({p.x(), p.y(), p.z()}); }

Vec3 read_point(const json& j, const std::string& path, const char* key) {
  if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() || !j[2].is_number())
    throw_input_error(path, 0, std::string("key \"") + key + "\" holds a point that is not [x, y, z]");
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

// An array of rows, each an object of `keys`.
template <class Row>
ordered_json rows_json(const std::vector<Row>& rows, const std::vector<detail::Key<Row>>& keys) {
  ordered_json out = ordered_json::array();
  for (const auto& r : rows) {
    ordered_json o;
    detail::put_keys(o, r, keys);
    out.push_back(o);
  }
  return out;
}

template <class Row>
std::vector<Row> read_rows(const json& j, const char* name, const std::vector<detail::Key<Row>>& keys, const std::string& path) {
  std::vector<Row> out;
  if (j.contains(name) && j[name].is_array())
    for (const auto& o : j[name]) {
      Row r;
      detail::get_keys(o, r, keys, path);
      out.push_back(r);
    }
  return out;
}

}  // namespace

void write_trajectory_json(const std::string& path, const TrajectoryRecord& r, const coverage::LineOfSight* los,
                           const coverage::ReturnToHome* rth) {
  ordered_json j;
  detail::put_keys(j, r, kKeys);
  ordered_json limits;
  detail::put_keys(limits, r, kLimitKeys);
  j["limits"] = limits;
  j["curve_time_s"] = r.curve_time_s;
  ordered_json visits = ordered_json::array();
  for (const Vec3& v : r.visits) visits.push_back(point(v));
  j["visits"] = visits;
  ordered_json bad = ordered_json::array();
  for (const auto& v : r.clearance_violations)
    bad.push_back({{"curve", v.curve},
                   {"min_clearance_m", v.min_clearance_m},
                   {"at", point(v.at)},
                   {"intersects", v.intersects},
                   {"waypoint_too_close", v.waypoint_too_close}});
  j["clearance_violations"] = bad;
  j["comparison"] = rows_json(r.comparison, kComparisonKeys);
  j["aircraft"] = rows_json(r.aircraft, kAircraftKeys);
  detail::put_path_sight(j, los, rth);
  detail::write_json_file(path, j);
}

TrajectoryRecord trajectory_record_from_json(const nlohmann::json& j, const std::string& path) {
  TrajectoryRecord r;
  detail::get_keys(j, r, kKeys, path);
  if (j.contains("limits")) detail::get_keys(j["limits"], r, kLimitKeys, path);
  r.curve_time_s = detail::field(j, "curve_time_s", r.curve_time_s, path);
  if (j.contains("visits") && j["visits"].is_array())
    for (const auto& v : j["visits"]) r.visits.push_back(read_point(v, path, "visits"));
  if (j.contains("clearance_violations") && j["clearance_violations"].is_array())
    for (const auto& v : j["clearance_violations"])
      r.clearance_violations.push_back(
          {detail::field(v, "curve", std::size_t(0), path), detail::field(v, "min_clearance_m", 0.0, path),
           v.contains("at") ? read_point(v["at"], path, "at") : Vec3::Zero(), detail::field(v, "intersects", false, path),
           detail::field(v, "waypoint_too_close", false, path)});
  r.comparison = read_rows(j, "comparison", kComparisonKeys, path);
  r.aircraft = read_rows(j, "aircraft", kAircraftKeys, path);
  return r;
}

TrajectoryRecord read_trajectory_json(const std::string& path) {
  return trajectory_record_from_json(detail::read_json_file(path), path);
}

}  // namespace vantage::report
