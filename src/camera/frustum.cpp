#include "vantage/camera/frustum.hpp"

#include <algorithm>
#include <cmath>

#include "vantage/core/error.hpp"

namespace vantage::camera {

namespace {
constexpr double kDeg = M_PI / 180.0;
// Sensors whose pixels differ by more than this between the two axes are a typing error
// (13.2x8.8 with 3648x5472 swapped), not a real anamorphic camera.
constexpr double kSquarePixelTolerance = 0.05;

bool positive(double v) { return v > 0.0 && std::isfinite(v); }

double normalised_heading(double deg) {
  double h = std::fmod(deg, 360.0);
  if (h < 0.0) h += 360.0;
  return h;
}
}  // namespace

CameraAxes axes_of(const Pose& pose) {
  const double psi = pose.attitude.yaw_deg * kDeg, theta = pose.attitude.pitch_deg * kDeg, phi = pose.attitude.roll_deg * kDeg;
  const Vec3 heading(std::sin(psi), std::cos(psi), 0.0);
  const Vec3 right0(std::cos(psi), -std::sin(psi), 0.0);  // heading turned 90° clockwise
  CameraAxes a;
  a.position = pose.position;
  a.forward = std::cos(theta) * heading + std::sin(theta) * Vec3::UnitZ();
  const Vec3 up0 = right0.cross(a.forward);
  a.right = std::cos(phi) * right0 - std::sin(phi) * up0;
  a.up = std::sin(phi) * right0 + std::cos(phi) * up0;
  return a;
}

void FrustumCamera::validate() const {
  if (!positive(sensor_width_mm) || !positive(sensor_height_mm))
    throw_usage_error("`sensor` must be WxH in positive millimetres (e.g. 13.2x8.8)");
  if (!positive(focal_mm)) throw_usage_error("`focal_mm` must be a positive number of millimetres");
  if (image_width_px <= 0 || image_height_px <= 0) throw_usage_error("`image` must be WxH in positive pixels (e.g. 5472x3648)");
  const double pw = sensor_width_mm / image_width_px, ph = sensor_height_mm / image_height_px;
  if (std::fabs(pw - ph) > kSquarePixelTolerance * std::max(pw, ph))
    throw_usage_error("`sensor` and `image` give non-square pixels (" + std::to_string(pw * 1000.0) + " x " +
                      std::to_string(ph * 1000.0) + " µm); give both as width x height, long side first");
}

double FrustumCamera::tan_corner() const { return std::hypot(tan_half_right(), tan_half_up()); }

bool FrustumCamera::contains(const CameraAxes& a, const Vec3& s) const {
  const Vec3 d = s - a.position;
  const double df = d.dot(a.forward);
  if (!(df > 0.0)) return false;
  return std::fabs(d.dot(a.right)) <= df * tan_half_right() && std::fabs(d.dot(a.up)) <= df * tan_half_up();
}

std::array<Vec3, 4> FrustumCamera::corner_rays(const CameraAxes& a) const {
  const double tr = tan_half_right(), tu = tan_half_up();
  return {(a.forward - tr * a.right + tu * a.up).normalized(), (a.forward + tr * a.right + tu * a.up).normalized(),
          (a.forward + tr * a.right - tu * a.up).normalized(), (a.forward - tr * a.right - tu * a.up).normalized()};
}

std::optional<std::array<Vec3, 4>> FrustumCamera::footprint_on_plane(const CameraAxes& a, double plane_z) const {
  std::array<Vec3, 4> out;
  const auto rays = corner_rays(a);
  for (int k = 0; k < 4; ++k) {
    const double t = (plane_z - a.position.z()) / rays[k].z();
    if (!(t > 0.0) || !std::isfinite(t)) return std::nullopt;
    out[k] = a.position + t * rays[k];
  }
  return out;
}

std::optional<std::array<double, 4>> FrustumCamera::xy_bound(const CameraAxes& a, double zlo, double zhi) const {
  // The frustum is the cone over its four corner rays. Cut by the slab it is bounded only when
  // every ray leaves the slab (all point down, or all up); its vertices are then the apex (if
  // inside the slab) and the rays' crossings of the two planes, so their XY box bounds it.
  const auto rays = corner_rays(a);
  int down = 0, up = 0;
  for (const auto& r : rays) down += r.z()<0.0, up += r.z()> 0.0;
  if (down != 4 && up != 4) return std::nullopt;
  const double zc = a.position.z();
  std::array<double, 4> b{INFINITY, INFINITY, -INFINITY, -INFINITY};
  auto add = [&](const Vec3& p) {
    b[0] = std::min(b[0], p.x()), b[1] = std::min(b[1], p.y()), b[2] = std::max(b[2], p.x()), b[3] = std::max(b[3], p.y());
  };
  const bool looking_down = down == 4;
  if (looking_down ? zc < zlo : zc > zhi) return b;  // the slab is behind the camera: empty
  if (zc >= zlo && zc <= zhi) add(a.position);
  for (const auto& r : rays)
    for (const double z : {zlo, zhi}) {
      const double t = (z - zc) / r.z();
      if (t > 0.0) add(a.position + t * r);
    }
  return b;
}

double FrustumCamera::gsd_cm(const CameraAxes& a, const Vec3& s, const Vec3& n) const {
  const Vec3 d = s - a.position;
  const double df = d.dot(a.forward), facing = -n.dot(d);
  if (!(df > 0.0) || !(facing > 0.0)) return INFINITY;
  // A pixel's solid angle is (pitch/f)²·cos³θ; at range R on a surface tilted by i it covers
  // that · R² / cos i, which is (pitch/f)² · df³ / facing (df = R cos θ, facing = R cos i).
  const double k = pixel_pitch_um() * 1e-6 / (focal_mm * 1e-3);
  return k * std::sqrt(df * df * df / facing) * 100.0;
}

const std::vector<CameraPreset>& camera_presets() {
  // Values from the manufacturers' published specifications (README "Camera presets").
  static const std::vector<CameraPreset> presets = {
      {"phantom4pro", "DJI Phantom 4 Pro / P4 RTK, 1\" 20 MP, 8.8 mm", {13.2, 8.8, 8.8, 5472, 3648, false}},
      {"phantom4", "DJI Phantom 4, 1/2.3\" 12 MP, 3.61 mm", {6.17, 4.55, 3.61, 4000, 3000, false}},
      {"mavic3e", "DJI Mavic 3 Enterprise wide, 4/3\" 20 MP, 12.29 mm", {17.3, 13.0, 12.29, 5280, 3956, false}},
      {"p1-35", "DJI Zenmuse P1, full frame 45 MP, 35 mm lens", {35.9, 24.0, 35.0, 8192, 5460, false}},
      {"rx1rii", "Sony RX1R II (senseFly eBee X S.O.D.A. class), full frame 42 MP, 35 mm", {35.9, 24.0, 35.0, 7952, 5304, false}},
  };
  return presets;
}

const FrustumCamera& camera_preset(const std::string& name) {
  std::string names;
  for (const auto& p : camera_presets()) {
    if (p.name == name) return p.camera;
    names += (names.empty() ? "" : ", ") + p.name;
  }
  throw_usage_error("`camera_preset` '" + name + "' is unknown; presets: " + names);
}

void AttitudeOverrides::validate() const {
  if (heading != "plan" && heading != "along-track" && heading != "fixed")
    throw_usage_error("`heading` must be along-track or fixed DEG");
  if (heading == "fixed" && !std::isfinite(fixed_heading_deg)) throw_usage_error("`heading` fixed needs a finite DEG");
  if (gimbal_pitch_deg && !(*gimbal_pitch_deg >= -90.0 && *gimbal_pitch_deg <= 90.0))
    throw_usage_error("`gimbal_pitch` must be between -90 (nadir) and 90 degrees");
}

std::vector<PoseRecord> resolve_attitudes(const std::vector<Waypoint>& wps, const AttitudeOverrides& o, bool closed) {
  const std::size_t n = wps.size();
  // Heading of the leg leaving waypoint k (the incoming one for the last of an open route);
  // nullopt for a vertical or zero-length leg.
  auto leg_heading = [&](std::size_t k) -> std::optional<double> {
    if (n < 2) return std::nullopt;
    std::size_t from = k, to = k + 1;
    if (to == n) {
      if (closed) to = 0;
      else from = k - 1, to = k;
    }
    const Vec2 d = wps[to].position.head<2>() - wps[from].position.head<2>();
    if (d.norm() < 1e-9) return std::nullopt;
    return normalised_heading(std::atan2(d.x(), d.y()) / kDeg);
  };
  std::vector<PoseRecord> out(n);
  const auto plan_source = [](const std::string& s) { return s.empty() ? std::string("plan") : "plan:" + s; };
  double last_track = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    PoseRecord& r = out[k];
    const auto track = leg_heading(k);
    if (track) last_track = *track;
    const bool plan_yaw = wps[k].yaw_deg && std::isfinite(*wps[k].yaw_deg);
    if (o.heading == "fixed") {
      r.attitude.yaw_deg = normalised_heading(o.fixed_heading_deg), r.yaw_source = "fixed";
    } else if (o.heading == "plan" && plan_yaw) {
      r.attitude.yaw_deg = normalised_heading(*wps[k].yaw_deg), r.yaw_source = plan_source(wps[k].yaw_source);
    } else if (track || k > 0) {
      r.attitude.yaw_deg = last_track, r.yaw_source = "along-track";
    } else {
      r.attitude.yaw_deg = 0.0, r.yaw_source = "default";
    }
    const bool plan_pitch = wps[k].pitch_deg && std::isfinite(*wps[k].pitch_deg);
    if (o.gimbal_pitch_deg) r.attitude.pitch_deg = *o.gimbal_pitch_deg, r.pitch_source = "--gimbal-pitch";
    else if (plan_pitch) r.attitude.pitch_deg = *wps[k].pitch_deg, r.pitch_source = plan_source(wps[k].pitch_source);
    else r.attitude.pitch_deg = -90.0, r.pitch_source = "default";
    const bool plan_roll = wps[k].roll_deg && std::isfinite(*wps[k].roll_deg);
    r.attitude.roll_deg = plan_roll ? *wps[k].roll_deg : 0.0;
    r.roll_source = plan_roll ? plan_source(wps[k].roll_source) : "default";
  }
  return out;
}

}  // namespace vantage::camera
