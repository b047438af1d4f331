#include "vantage/camera/cone.hpp"

#include "vantage/core/error.hpp"

namespace vantage::camera {

void ConeCamera::validate() const {
  if (!(fov_deg > 0.0 && fov_deg < 180.0))
    throw_usage_error("`camera_fov` must be between 0 and 180 degrees (exclusive), got " + std::to_string(fov_deg));
}

void Optics::validate() const {
  if (!(pixel_pitch_um > 0.0) || !std::isfinite(pixel_pitch_um))
    throw_usage_error("`pixel_pitch` must be a positive number of micrometres");
  if (!(focal_mm > 0.0) || !std::isfinite(focal_mm)) throw_usage_error("`focal_mm` must be a positive number of millimetres");
}

}  // namespace vantage::camera
