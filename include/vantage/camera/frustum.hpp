#pragma once
/// A real (pinhole) camera: a rectangular sensor behind a lens, posed by heading, gimbal pitch
/// and roll. Where the cone (cone.hpp, the paper's eq. 6) sees a disc under the aircraft, the
/// frustum sees a rectangle at nadir and a trapezoid when tilted, and can look at facades.
///
/// Frames: local ENU (x east, y north, z up). The camera's axes are `forward` (the optical
/// axis), `right` (image +u) and `up` (image −v); the image's top edge points along `up`.
/// Pose: yaw = heading in degrees clockwise from north; pitch = gimbal pitch, 0 horizontal,
/// −90 straight down (nadir); roll in degrees, positive turns `right` downwards. At nadir with
/// yaw 0 the image's top points north and its width runs east–west.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "vantage/core/types.hpp"

namespace vantage::camera {

/// Orientation of a camera, degrees (see the file comment for the conventions).
struct Attitude {
  double yaw_deg = 0.0;      ///< heading, clockwise from north
  double pitch_deg = -90.0;  ///< gimbal pitch: 0 horizontal, −90 nadir
  double roll_deg = 0.0;     ///< positive: the image's right side goes down
};

/// A camera position with its orientation.
struct Pose {
  Vec3 position = Vec3::Zero();
  Attitude attitude;
};

/// The camera's orthonormal axes in the local frame at one pose.
struct CameraAxes {
  Vec3 position = Vec3::Zero();
  Vec3 forward = -Vec3::UnitZ();
  Vec3 right = Vec3::UnitX();
  Vec3 up = Vec3::UnitY();
};

/// The axes of a pose. O(1).
CameraAxes axes_of(const Pose& pose);

/// A rectangular-sensor pinhole camera.
struct FrustumCamera {
  double sensor_width_mm = 13.2;  ///< long side of the sensor
  double sensor_height_mm = 8.8;  ///< short side
  double focal_mm = 8.8;          ///< lens focal length
  int image_width_px = 5472;      ///< pixels along the long side
  int image_height_px = 3648;     ///< pixels along the short side
  bool portrait = false;          ///< long side along the image's `up` instead of `right`

  /// Throws a usage error naming --sensor, --focal or --image for a non-positive or non-finite
  /// value, or for pixels that are not square within 5 % (width/px vs height/px).
  void validate() const;
  /// Pixel pitch, µm: the sensor's long side over its pixels.
  double pixel_pitch_um() const { return sensor_width_mm / image_width_px * 1000.0; }
  /// tan of the half angle across `right` (the image's width as flown).
  double tan_half_right() const { return 0.5 * (portrait ? sensor_height_mm : sensor_width_mm) / focal_mm; }
  /// tan of the half angle across `up`.
  double tan_half_up() const { return 0.5 * (portrait ? sensor_width_mm : sensor_height_mm) / focal_mm; }
  /// Image size as flown (width along `right`, height along `up`), pixels.
  int columns() const { return portrait ? image_height_px : image_width_px; }
  int rows() const { return portrait ? image_width_px : image_height_px; }
  /// Tangent of the angle between the optical axis and a corner ray.
  double tan_corner() const;

  /// True when s lies inside the frustum (in front of the lens, both half angles). O(1).
  bool contains(const CameraAxes& axes, const Vec3& s) const;
  /// The four corner rays (unit), top-left, top-right, bottom-right, bottom-left. O(1).
  std::array<Vec3, 4> corner_rays(const CameraAxes& axes) const;
  /// The footprint on the horizontal plane z = `plane_z`: the four corners where the corner rays
  /// meet it, in corner_rays' order; nullopt when a corner ray does not reach the plane (the
  /// horizon is in view, or the plane is above the camera). O(1).
  std::optional<std::array<Vec3, 4>> footprint_on_plane(const CameraAxes& axes, double plane_z) const;
  /// A conservative XY box holding every point of the frustum with zlo ≤ z ≤ zhi (the culling
  /// bound of the kernel): min x, min y, max x, max y; nullopt when that part of the frustum is
  /// unbounded (some view direction is horizontal or points away from the slab's far side). O(1).
  std::optional<std::array<double, 4>> xy_bound(const CameraAxes& axes, double zlo, double zhi) const;
  /// Ground sample distance, cm, at surface point s with unit normal n: the side of the square
  /// of equal area to one pixel's footprint on the surface, (pitch/f)·R·cos^1.5(θ)/cos^0.5(i),
  /// θ the angle off the optical axis and i the incidence. Exact on a plane (= h·pitch/f at
  /// nadir everywhere). Infinity when s is behind the camera or the surface faces away. O(1).
  double gsd_cm(const CameraAxes& axes, const Vec3& s, const Vec3& n) const;
};

/// A named camera of the presets table (README "Camera presets" gives each value's source).
struct CameraPreset {
  std::string name;
  std::string description;
  FrustumCamera camera;
};

/// The presets table, in README order.
const std::vector<CameraPreset>& camera_presets();
/// The preset named `name`; throws a usage error naming --camera-preset and listing the names.
const FrustumCamera& camera_preset(const std::string& name);

/// Where a camera's heading and gimbal pitch come from.
struct AttitudeOverrides {
  std::string heading = "plan";            ///< "plan" (the waypoint's yaw, else along-track), "along-track" or "fixed"
  double fixed_heading_deg = 0.0;          ///< with heading == "fixed"
  std::optional<double> gimbal_pitch_deg;  ///< replaces every waypoint's pitch when set
  /// Throws a usage error naming --heading or --gimbal-pitch when out of range.
  void validate() const;
};

/// A resolved attitude and where each angle came from: "plan:<what>" (the plan's command, column
/// or rule: "plan:CONDITION_YAW", "plan:gimbalpitchangle", "plan:transect"; "plan" when the
/// waypoint names no source), "along-track", "fixed", "--gimbal-pitch" or "default".
struct PoseRecord {
  Attitude attitude;
  std::string yaw_source;
  std::string pitch_source;
  std::string roll_source;
};

/// The attitude of each waypoint: yaw from the plan (a finite yaw_deg) unless --heading says
/// otherwise, else along the track (towards the next waypoint; the last looks along its
/// incoming leg; `closed` joins the last to the first); pitch from --gimbal-pitch, else the
/// plan, else −90 (nadir); roll from the plan, else 0. O(waypoints).
std::vector<PoseRecord> resolve_attitudes(const std::vector<Waypoint>& waypoints, const AttitudeOverrides& overrides,
                                          bool closed = false);

}  // namespace vantage::camera
