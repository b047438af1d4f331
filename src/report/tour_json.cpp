#include "vantage/report/tour_json.hpp"

#include "json_file.hpp"

namespace vantage::report {

using nlohmann::json;
using nlohmann::ordered_json;

namespace {

using R = TourRecord;
const std::vector<detail::Key<R>> kKeys = {
    {"vehicle", &R::vehicle},
    {"method", &R::method},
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
    {"seconds", &R::seconds},
    {"total_seconds", &R::total_seconds},
    {"etsp_length_m", &R::etsp_length_m},
    {"lower_bound_m", &R::lower_bound_m},
    {"coverage", &R::coverage},
    {"covered_area_m2", &R::covered_area_m2},
    {"target_area_m2", &R::target_area_m2},
    {"along_track_m", &R::along_track_m},
    {"cameras", &R::cameras},
    {"unsafe_legs", &R::unsafe_legs},
    {"step_m", &R::step_m},
    {"path_points", &R::path_points},
    {"order", &R::order},
    {"inputs", &R::inputs},
    {"warnings", &R::warnings},
};

using C = TourComparisonRow;
const std::vector<detail::Key<C>> kComparisonKeys = {
    {"method", &C::method},   {"length_m", &C::length_m},       {"straight_m", &C::straight_m},
    {"arc_m", &C::arc_m},     {"turns", &C::turns},             {"sharp_turns", &C::sharp_turns},
    {"flight_time_s", &C::flight_time_s}, {"seconds", &C::seconds},
};

}  // namespace

void write_tour_json(const std::string& path, const TourRecord& r) {
  ordered_json j;
  detail::put_keys(j, r, kKeys);
  j["headings_deg"] = r.headings_deg;
  ordered_json passes = ordered_json::array();
  for (const Vec2& p : r.passes) passes.push_back({p.x(), p.y()});
  j["passes"] = passes;
  ordered_json legs = ordered_json::array();
  for (const TourLegRow& l : r.legs) legs.push_back({{"word", l.word}, {"length_m", l.length_m}});
  j["legs"] = legs;
  ordered_json cmp = ordered_json::array();
  for (const TourComparisonRow& c : r.comparison) {
    ordered_json row;
    detail::put_keys(row, c, kComparisonKeys);
    cmp.push_back(row);
  }
  j["comparison"] = cmp;
  detail::write_json_file(path, j);
}

TourRecord read_tour_json(const std::string& path) {
  const json j = detail::read_json_file(path);
  TourRecord r;
  detail::get_keys(j, r, kKeys, path);
  r.headings_deg = detail::field(j, "headings_deg", r.headings_deg, path);
  const auto passes = detail::field(j, "passes", std::vector<std::vector<double>>{}, path);
  for (const auto& p : passes) {
    if (p.size() != 2) throw_input_error(path, 0, "key \"passes\" holds a point that is not [x, y]");
    r.passes.emplace_back(p[0], p[1]);
  }
  if (j.contains("legs") && j["legs"].is_array())
    for (const auto& l : j["legs"])
      r.legs.push_back({detail::field(l, "word", std::string(), path), detail::field(l, "length_m", 0.0, path)});
  if (j.contains("comparison") && j["comparison"].is_array())
    for (const auto& c : j["comparison"]) {
      TourComparisonRow row;
      detail::get_keys(c, row, kComparisonKeys, path);
      r.comparison.push_back(row);
    }
  return r;
}

}  // namespace vantage::report
