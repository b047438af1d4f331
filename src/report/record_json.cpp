#include "record_json.hpp"

namespace vantage::report::detail {

nlohmann::ordered_json camera_json(const CameraRecord& c) {
  return {{"fov_deg", c.fov_deg},
          {"max_range_m", or_null(c.max_range_m)},
          {"max_gsd_cm", or_null(c.max_gsd_cm)},
          {"max_incidence_deg", c.max_incidence_deg}};
}

CameraRecord camera_from_json(const nlohmann::json& j, const std::string& path) {
  CameraRecord c;
  if (!j.is_object()) return c;
  c.fov_deg = field(j, "fov_deg", c.fov_deg, path);
  c.max_range_m = optional_number(j, "max_range_m", path);
  c.max_gsd_cm = optional_number(j, "max_gsd_cm", path);
  c.max_incidence_deg = field(j, "max_incidence_deg", c.max_incidence_deg, path);
  return c;
}

}  // namespace vantage::report::detail
