#include "vantage/camera/frustum_spec.hpp"

#include <cmath>

namespace vantage::camera {

FrustumCamera make_frustum(const FrustumSpec& spec) {
  FrustumCamera f = spec.preset.empty() ? FrustumCamera{} : camera_preset(spec.preset);
  if (spec.sensor_mm) f.sensor_width_mm = (*spec.sensor_mm)[0], f.sensor_height_mm = (*spec.sensor_mm)[1];
  if (spec.image_px) {
    const auto [w, h] = *spec.image_px;
    f.image_width_px = static_cast<int>(std::lround(w)), f.image_height_px = static_cast<int>(std::lround(h));
    // Image size × pixel pitch gives the sensor when it is not given (the unrounded sizes).
    if (!spec.sensor_mm && spec.pixel_pitch_um)
      f.sensor_width_mm = w * *spec.pixel_pitch_um * 1e-3, f.sensor_height_mm = h * *spec.pixel_pitch_um * 1e-3;
  } else if (spec.pixel_pitch_um) {
    f.image_width_px = static_cast<int>(std::lround(f.sensor_width_mm / (*spec.pixel_pitch_um * 1e-3)));
    f.image_height_px = static_cast<int>(std::lround(f.sensor_height_mm / (*spec.pixel_pitch_um * 1e-3)));
  }
  if (spec.focal_mm) f.focal_mm = *spec.focal_mm;
  f.portrait = spec.portrait;
  f.validate();
  return f;
}

}  // namespace vantage::camera
