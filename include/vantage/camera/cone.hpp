#pragma once
/// The paper's downward-looking cone camera (eq. 3 and 6): from p = (x, y, z) it sees a surface
/// point s with z_s < z when the horizontal distance is at most R(z_s) = (z − z_s)·tan(α/2).
#include <cmath>

#include "vantage/core/types.hpp"

namespace vantage::camera {

struct ConeCamera {
  double fov_deg = 90.0;  ///< full cone angle α in degrees, 0 < α < 180

  /// Throws a usage error naming --camera-fov when α is out of (0, 180).
  void validate() const;
  /// tan(α/2): the footprint radius per metre of height. The one place the FOV becomes a slope.
  double tan_half() const { return std::tan(0.5 * fov_deg * M_PI / 180.0); }
  /// Footprint radius R on a surface `height_m` below the camera (eq. 6); 0 when height ≤ 0.
  double footprint_radius(double height_m) const { return height_m > 0.0 ? height_m * tan_half() : 0.0; }
  /// Eq. 6 inverted: the height above a surface at which the footprint reaches `radius_m`
  /// horizontally (radius_m / tan(α/2)).
  double height_for_radius(double radius_m) const { return radius_m / tan_half(); }
  /// True when s lies inside the cone of a camera at p.
  bool contains(const Vec3& p, const Vec3& s) const {
    const double dz = p.z() - s.z();
    if (!(dz > 0.0)) return false;
    const double r = dz * tan_half();
    return (p.head<2>() - s.head<2>()).squaredNorm() <= r * r;
  }
};

/// Camera optics for ground sample distance: GSD = range · pixel_pitch / focal_length.
struct Optics {
  double pixel_pitch_um = 2.41;  ///< default: 1-inch 20 MP sensor (DJI Phantom 4 Pro class)
  double focal_mm = 8.8;         ///< default: that camera's lens
  void validate() const;
  /// GSD in centimetres at slant range `range_m`.
  double gsd_cm(double range_m) const { return range_m * pixel_pitch_um * 1e-6 / (focal_mm * 1e-3) * 100.0; }
  /// Slant range at which GSD equals gsd_cm.
  double range_for_gsd_m(double gsd) const { return gsd / 100.0 * (focal_mm * 1e-3) / (pixel_pitch_um * 1e-6); }
};

}  // namespace vantage::camera
