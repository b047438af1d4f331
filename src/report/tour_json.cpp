#include "vantage/report/tour_json.hpp"

#include "json_file.hpp"
#include "result_readers.hpp"
#include "sight_json.hpp"

namespace vantage::report {

using nlohmann::json;
using nlohmann::ordered_json;

namespace {

using R = TourRecord;
const std::vector<detail::Key<R>> kKeys = {
    {"vehicle", &R::vehicle},
    {"method", &R::method},
    {"status", &R::status},
    {"closed", &R::closed},
    {"count", &R::count},
    {"turn_radius_m", &R::turn_radius_m},
    {"speed_mps", &R::speed_mps},
    {"delta_m", &R::delta_m},
    {"headings", &R::headings},
    {"seed", &R::seed},
    {"length_m", &R::length_m},
    {"straight_m", &R::straight_m},
    {"arc_m", &R::arc_m},
    {"turns", &R::turns},
    {"sharp_turns", &R::sharp_turns},
    {"flight_time_s", &R::flight_time_s},
    {"time_s", &R::flight_time_s},
    {"seconds", &R::seconds},
    {"total_seconds", &R::total_seconds},
    {"etsp_length_m", &R::etsp_length_m},
    {"lower_bound_m", &R::lower_bound_m},
    {"coverage", &R::coverage},
    {"coverage_of", &R::coverage_of},
    {"covered_area_m2", &R::covered_area_m2},
    {"target_area_m2", &R::target_area_m2},
    {"along_track_m", &R::along_track_m},
    {"cameras", &R::cameras},
    {"unsafe_legs", &R::unsafe_legs},
    {"step_m", &R::step_m},
    {"path_points", &R::path_points},
    {"uavs", &R::uavs},
    {"inputs", &R::inputs},
    {"warnings", &R::warnings},
    {"note", &R::note},
};

using C = TourComparisonRow;
const std::vector<detail::Key<C>> kComparisonKeys = {
    {"method", &C::method}, {"length_m", &C::length_m},       {"straight_m", &C::straight_m},       {"arc_m", &C::arc_m},
    {"turns", &C::turns},   {"sharp_turns", &C::sharp_turns}, {"flight_time_s", &C::flight_time_s}, {"seconds", &C::seconds},
};

using A = TourAircraftRow;
const std::vector<detail::Key<A>> kAircraftKeys = {
    {"uav", &A::uav},
    {"count", &A::count},
    {"length_m", &A::length_m},
    {"straight_m", &A::straight_m},
    {"arc_m", &A::arc_m},
    {"turns", &A::turns},
    {"sharp_turns", &A::sharp_turns},
    {"flight_time_s", &A::flight_time_s},
    {"time_s", &A::flight_time_s},
    {"coverage", &A::coverage},
};

// The lists of one aircraft's tour, into `j` (its own object, or the top level for one UAV).
void put_lists(ordered_json& j, const TourAircraftRow& a) {
  j["order"] = a.order;
  j["headings_deg"] = a.headings_deg;
  ordered_json passes = ordered_json::array();
  for (const Vec2& p : a.passes) passes.push_back({p.x(), p.y()});
  j["passes"] = passes;
  ordered_json legs = ordered_json::array();
  for (const TourLegRow& l : a.legs) legs.push_back({{"word", l.word}, {"length_m", l.length_m}});
  j["legs"] = legs;
}

TourAircraftRow read_aircraft(const json& j, const std::string& path) {
  TourAircraftRow a;
  detail::get_keys(j, a, kAircraftKeys, path);
  a.order = detail::field(j, "order", a.order, path);
  a.headings_deg = detail::field(j, "headings_deg", a.headings_deg, path);
  for (const auto& p : detail::field(j, "passes", std::vector<std::vector<double>>{}, path)) {
    if (p.size() != 2) throw_input_error(path, 0, "key \"passes\" holds a point that is not [x, y]");
    a.passes.emplace_back(p[0], p[1]);
  }
  if (j.contains("legs") && j["legs"].is_array())
    for (const auto& l : j["legs"])
      a.legs.push_back({detail::field(l, "word", std::string(), path), detail::field(l, "length_m", 0.0, path)});
  return a;
}

}  // namespace

void write_tour_json(const std::string& path, const TourRecord& r, const coverage::LineOfSight* los,
                     const coverage::ReturnToHome* rth) {
  ordered_json j;
  detail::put_keys(j, r, kKeys);
  if (r.aircraft.size() == 1) put_lists(j, r.aircraft[0]);
  ordered_json aircraft = ordered_json::array();
  for (const TourAircraftRow& a : r.aircraft) {
    ordered_json row;
    detail::put_keys(row, a, kAircraftKeys);
    put_lists(row, a);
    aircraft.push_back(row);
  }
  j["aircraft"] = aircraft;
  ordered_json cmp = ordered_json::array();
  for (const TourComparisonRow& c : r.comparison) {
    ordered_json row;
    detail::put_keys(row, c, kComparisonKeys);
    cmp.push_back(row);
  }
  j["comparison"] = cmp;
  detail::put_path_sight(j, los, rth);
  detail::write_json_file(path, j);
}

TourRecord tour_record_from_json(const nlohmann::json& j, const std::string& path) {
  TourRecord r;
  detail::get_keys(j, r, kKeys, path);
  if (j.contains("aircraft") && j["aircraft"].is_array())
    for (const auto& a : j["aircraft"]) r.aircraft.push_back(read_aircraft(a, path));
  if (j.contains("comparison") && j["comparison"].is_array())
    for (const auto& c : j["comparison"]) {
      TourComparisonRow row;
      detail::get_keys(c, row, kComparisonKeys, path);
      r.comparison.push_back(row);
    }
  return r;
}

TourRecord read_tour_json(const std::string& path) { return tour_record_from_json(detail::read_json_file(path), path); }

}  // namespace vantage::report
