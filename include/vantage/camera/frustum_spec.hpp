#pragma once
/// A frustum camera described the way a user states one: a preset (or the defaults), and any of
/// sensor size, image size, focal length and pixel pitch given on top of it. The missing one of
/// sensor / image / pitch follows from the other two (sensor = image × pitch), so that a camera
/// sheet's "5472 x 3648 px, 2.41 µm" is enough.
#include <array>
#include <optional>
#include <string>

#include "vantage/camera/frustum.hpp"

namespace vantage::camera {

struct FrustumSpec {
  std::string preset;                              ///< camera_presets() name; empty: FrustumCamera{}'s defaults
  std::optional<std::array<double, 2>> sensor_mm;  ///< width x height, long side first, mm
  std::optional<std::array<double, 2>> image_px;   ///< width x height, long side first, pixels (rounded)
  std::optional<double> focal_mm;                  ///< replaces the preset's lens
  std::optional<double> pixel_pitch_um;            ///< with image_px and no sensor: the sensor; with neither: the image
  bool portrait = false;                           ///< long side along the image's `up` as flown
};

/// The camera `spec` describes, validated (FrustumCamera::validate's errors; camera_preset's for
/// an unknown preset). Given sensor and image win over the pitch. O(1).
FrustumCamera make_frustum(const FrustumSpec& spec);

}  // namespace vantage::camera
