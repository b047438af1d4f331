#include "vantage/report/camera_record.hpp"

#include <cmath>

namespace vantage::report {

CameraRecord camera_record(const coverage::VisibilityOptions& o) {
  CameraRecord c;
  c.fov_deg = o.cone.fov_deg;
  if (std::isfinite(o.max_range_m)) c.max_range_m = o.max_range_m;
  if (std::isfinite(o.max_gsd_cm)) c.max_gsd_cm = o.max_gsd_cm;
  c.max_incidence_deg = o.max_incidence_deg;
  return c;
}

}  // namespace vantage::report
