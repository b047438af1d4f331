#include "vantage/report/fill_gaps_json.hpp"

#include "record_json.hpp"
#include "result_readers.hpp"

namespace vantage::report {

namespace {

using R = FillGapsRecord;
const std::vector<detail::Key<R>> kKeys = {
    {"count_before", &R::count_before},
    {"added", &R::added},
    {"count", &R::count},
    {"coverage_before", &R::coverage_before},
    {"coverage", &R::coverage},
    {"target_coverage", &R::target_coverage},
    {"status", &R::status},
    {"reachable_coverage", &R::reachable_coverage},
    {"unreachable_area_m2", &R::unreachable_area_m2},
    {"missed_area_m2", &R::missed_area_m2},
    {"reach_rays", &R::reach_rays},
    {"reach_dmax_m", &R::reach_dmax_m},
    {"reach_zmin_m", &R::reach_zmin_m},
    {"reach_incidence_deg", &R::reach_incidence_deg},
    {"route_length_before_m", &R::route_length_before_m},
    {"route_length_m", &R::route_length_m},
    {"closed", &R::closed},
    {"candidates", &R::candidates},
    {"inserted_at", &R::inserted_at},
    {"objective", &R::objective},
    {"inputs", &R::inputs},
    {"seconds", &R::seconds},
};
const std::vector<detail::Key<R>> kReconKeys = {
    {"recon_target", &R::recon_target}, {"recon_dmax_m", &R::recon_dmax_m}, {"recon_share_before", &R::recon_share_before},
    {"recon_share", &R::recon_share},   {"recon_status", &R::recon_status},
};

}  // namespace

void write_fill_gaps_json(const std::string& path, const FillGapsRecord& r) {
  nlohmann::ordered_json j;
  detail::put_keys(j, r, kKeys);
  if (r.objective == "reconstructability") detail::put_keys(j, r, kReconKeys);
  j["camera"] = detail::camera_json(r.camera);
  detail::write_json_file(path, j);
}

FillGapsRecord fill_gaps_record_from_json(const nlohmann::json& j, const std::string& path) {
  FillGapsRecord r;
  detail::get_keys(j, r, kKeys, path);
  detail::get_keys(j, r, kReconKeys, path);
  if (j.contains("camera")) r.camera = detail::camera_from_json(j["camera"], path);
  return r;
}

FillGapsRecord read_fill_gaps_json(const std::string& path) {
  return fill_gaps_record_from_json(detail::read_json_file(path), path);
}

}  // namespace vantage::report
