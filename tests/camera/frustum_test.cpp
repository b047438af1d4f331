#include "vantage/camera/frustum.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "vantage/core/error.hpp"
#include "vantage/core/rng.hpp"

using namespace vantage;
using namespace vantage::camera;

namespace {

constexpr double kDeg = M_PI / 180.0;

// The 1" 20 MP camera: 13.2 x 8.8 mm, 8.8 mm lens, 5472 x 3648 px (square 2.41 µm pixels).
FrustumCamera one_inch() { return FrustumCamera{}; }

Pose pose_at(const Vec3& p, double yaw, double pitch, double roll = 0.0) { return Pose{p, Attitude{yaw, pitch, roll}}; }

// Shoelace area of a quadrilateral's XY projection.
double quad_area(const std::array<Vec3, 4>& q) {
  double a = 0;
  for (int k = 0; k < 4; ++k) a += q[k].x() * q[(k + 1) % 4].y() - q[(k + 1) % 4].x() * q[k].y();
  return 0.5 * std::fabs(a);
}

// Independent projection: world-from-camera as rotation matrices (yaw about −z, pitch about the
// right axis, roll about the optical axis), then the pinhole in pixels.
bool projects_inside(const FrustumCamera& cam, const Pose& pose, const Vec3& s) {
  const Eigen::Matrix3d m = (Eigen::AngleAxisd(-pose.attitude.yaw_deg * kDeg, Vec3::UnitZ()) *
                             Eigen::AngleAxisd(pose.attitude.pitch_deg * kDeg, Vec3::UnitX()) *
                             Eigen::AngleAxisd(pose.attitude.roll_deg * kDeg, Vec3::UnitY()))
                                .toRotationMatrix();
  const Vec3 c = m.transpose() * (s - pose.position);  // x right, y forward, z up
  if (!(c.y() > 0)) return false;
  const double f_px = cam.focal_mm / (cam.pixel_pitch_um() * 1e-3);
  const double u = cam.columns() / 2.0 + f_px * c.x() / c.y();
  const double v = cam.rows() / 2.0 - f_px * c.z() / c.y();
  return u >= 0 && u <= cam.columns() && v >= 0 && v <= cam.rows();
}

}  // namespace

TEST(Frustum, NadirFootprintIsTheSensorScaledByHeightOverFocal) {
  const FrustumCamera cam = one_inch();
  const double h = 100.0;
  const auto fp = cam.footprint_on_plane(axes_of(pose_at({10, 20, h}, 0, -90)), 0.0);
  ASSERT_TRUE(fp.has_value());
  const double w = 13.2 * h / 8.8, d = 8.8 * h / 8.8;  // 150 m east-west, 100 m north-south
  EXPECT_NEAR(quad_area(*fp), w * d, 0.01 * w * d);
  for (const auto& c : *fp) {
    EXPECT_NEAR(std::fabs(c.x() - 10), w / 2, 1e-6);
    EXPECT_NEAR(std::fabs(c.y() - 20), d / 2, 1e-6);
  }
  // Portrait: the long side runs north-south.
  FrustumCamera p = cam;
  p.portrait = true;
  const auto fq = p.footprint_on_plane(axes_of(pose_at({0, 0, h}, 0, -90)), 0.0);
  ASSERT_TRUE(fq.has_value());
  EXPECT_NEAR(std::fabs((*fq)[0].x()), d / 2, 1e-6);
  EXPECT_NEAR(std::fabs((*fq)[0].y()), w / 2, 1e-6);
}

TEST(Frustum, PitchMinus45GivesTheAnalyticTrapezoid) {
  const FrustumCamera cam = one_inch();
  const double h = 80.0;
  const auto fp = cam.footprint_on_plane(axes_of(pose_at({0, 0, h}, 0, -45)), 0.0);
  ASSERT_TRUE(fp.has_value());
  // In the vertical plane through the optical axis the image's half height subtends β; the far
  // edge is 45° + β from straight down, the near edge 45° − β; each edge's half width is
  // tan(half right) times its depth along the optical axis, h·cos β / cos(45° ± β).
  const double beta = std::atan(cam.tan_half_up()), tr = cam.tan_half_right();
  const double y_far = h * std::tan(45 * kDeg + beta), y_near = h * std::tan(45 * kDeg - beta);
  const double hw_far = tr * h * std::cos(beta) / std::cos(45 * kDeg + beta);
  const double hw_near = tr * h * std::cos(beta) / std::cos(45 * kDeg - beta);
  // Corner order: top-left, top-right (far edge), bottom-right, bottom-left (near edge).
  EXPECT_NEAR((*fp)[0].x(), -hw_far, 1e-6);
  EXPECT_NEAR((*fp)[0].y(), y_far, 1e-6);
  EXPECT_NEAR((*fp)[1].x(), hw_far, 1e-6);
  EXPECT_NEAR((*fp)[2].x(), hw_near, 1e-6);
  EXPECT_NEAR((*fp)[2].y(), y_near, 1e-6);
  EXPECT_NEAR((*fp)[3].x(), -hw_near, 1e-6);
  const double area = (hw_far + hw_near) * (y_far - y_near);
  EXPECT_NEAR(quad_area(*fp), area, 1e-6 * area);
}

TEST(Frustum, YawRotatesTheFootprintClockwise) {
  const FrustumCamera cam = one_inch();
  const auto north = cam.footprint_on_plane(axes_of(pose_at({0, 0, 50}, 0, -45)), 0.0);
  const auto east = cam.footprint_on_plane(axes_of(pose_at({0, 0, 50}, 90, -45)), 0.0);
  const auto sw = cam.footprint_on_plane(axes_of(pose_at({0, 0, 50}, 225, -45)), 0.0);
  ASSERT_TRUE(north && east && sw);
  for (int k = 0; k < 4; ++k) {
    // Clockwise by 90°: (x, y) -> (y, -x).
    EXPECT_NEAR((*east)[k].x(), (*north)[k].y(), 1e-9);
    EXPECT_NEAR((*east)[k].y(), -(*north)[k].x(), 1e-9);
    const double a = -225 * kDeg;  // clockwise 225° is counter-clockwise −225°
    EXPECT_NEAR((*sw)[k].x(), std::cos(a) * (*north)[k].x() - std::sin(a) * (*north)[k].y(), 1e-9);
    EXPECT_NEAR((*sw)[k].y(), std::sin(a) * (*north)[k].x() + std::cos(a) * (*north)[k].y(), 1e-9);
  }
  // Looking at the horizon there is no footprint on the ground.
  EXPECT_FALSE(cam.footprint_on_plane(axes_of(pose_at({0, 0, 50}, 0, -10)), 0.0).has_value());
}

TEST(Frustum, InclusionAgreesWithProjectionIntoTheImage) {
  const FrustumCamera cam = one_inch();
  Rng rng(14);
  int inside = 0, disagree = 0;
  constexpr int kSamples = 100'000;
  Pose pose;
  CameraAxes axes;
  for (int k = 0; k < kSamples; ++k) {
    if (k % 100 == 0) {
      pose = pose_at({rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(20, 120)}, rng.uniform(0, 360),
                     rng.uniform(-90, 10), rng.uniform(-20, 20));
      axes = axes_of(pose);
    }
    const Vec3 s(rng.uniform(-200, 200), rng.uniform(-200, 200), rng.uniform(-10, 60));
    const bool a = cam.contains(axes, s), b = projects_inside(cam, pose, s);
    inside += a;
    disagree += a != b;
  }
  EXPECT_EQ(disagree, 0);
  EXPECT_GT(inside, kSamples / 50);  // the test exercises both answers
}

TEST(Frustum, FootprintBoundHoldsEveryIncludedSample) {
  const FrustumCamera cam = one_inch();
  Rng rng(7);
  int checked = 0, outside = 0, unbounded = 0;
  for (int c = 0; c < 400; ++c) {
    const Pose pose = pose_at({rng.uniform(-20, 20), rng.uniform(-20, 20), rng.uniform(5, 100)}, rng.uniform(0, 360),
                              rng.uniform(-90, 0), rng.uniform(-15, 15));
    const CameraAxes axes = axes_of(pose);
    const double zlo = 0, zhi = 40;
    const auto box = cam.xy_bound(axes, zlo, zhi);
    if (!box) {
      ++unbounded;
      continue;
    }
    for (int k = 0; k < 500; ++k) {
      const Vec3 s(rng.uniform(-400, 400), rng.uniform(-400, 400), rng.uniform(zlo, zhi));
      if (!cam.contains(axes, s)) continue;
      ++checked;
      outside += s.x() < (*box)[0] - 1e-9 || s.y() < (*box)[1] - 1e-9 || s.x() > (*box)[2] + 1e-9 || s.y() > (*box)[3] + 1e-9;
    }
  }
  EXPECT_EQ(outside, 0);
  EXPECT_GT(checked, 1000);
  EXPECT_GT(unbounded, 0);  // near-horizontal views are reported unbounded, not clipped
}

TEST(Frustum, GsdIsHeightTimesPitchOverFocalEverywhereOnANadirPlane) {
  const FrustumCamera cam = one_inch();
  const CameraAxes a = axes_of(pose_at({0, 0, 100}, 30, -90));
  const double expect_cm = 100.0 * cam.pixel_pitch_um() * 1e-6 / (cam.focal_mm * 1e-3) * 100.0;
  EXPECT_NEAR(cam.gsd_cm(a, {0, 0, 0}, Vec3::UnitZ()), expect_cm, 1e-9);
  EXPECT_NEAR(cam.gsd_cm(a, {40, -25, 0}, Vec3::UnitZ()), expect_cm, 1e-9);
  // A wall seen head-on at 30 m: 30·pitch/f.
  const CameraAxes w = axes_of(pose_at({0, 0, 10}, 0, 0));
  EXPECT_NEAR(cam.gsd_cm(w, {0, 30, 10}, -Vec3::UnitY()), 30.0 * expect_cm / 100.0, 1e-9);
  EXPECT_TRUE(std::isinf(cam.gsd_cm(w, {0, 30, 10}, Vec3::UnitY())));  // faces away
}

TEST(Frustum, ValidateNamesTheOption) {
  FrustumCamera c = one_inch();
  c.focal_mm = 0;
  EXPECT_THROW(c.validate(), Error);
  c = one_inch();
  std::swap(c.image_width_px, c.image_height_px);
  try {
    c.validate();
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("`sensor`"), std::string::npos);
  }
  EXPECT_THROW(camera_preset("nope"), Error);
  for (const auto& p : camera_presets()) EXPECT_NO_THROW(p.camera.validate()) << p.name;
}

TEST(Frustum, AttitudesFromPlanTrackAndOverrides) {
  std::vector<Waypoint> w(4);
  w[0].position = {0, 0, 50};
  w[1].position = {100, 0, 50};
  w[2].position = {100, 100, 50};
  w[3].position = {100, 100, 80};  // vertical climb: keeps the last track heading
  w[1].yaw_deg = 10.0;
  w[2].pitch_deg = -60.0;
  auto r = resolve_attitudes(w, {});
  EXPECT_DOUBLE_EQ(r[0].attitude.yaw_deg, 90.0);
  EXPECT_EQ(r[0].yaw_source, "along-track");
  EXPECT_DOUBLE_EQ(r[1].attitude.yaw_deg, 10.0);
  EXPECT_EQ(r[1].yaw_source, "plan");
  EXPECT_DOUBLE_EQ(r[2].attitude.yaw_deg, 0.0);
  EXPECT_DOUBLE_EQ(r[2].attitude.pitch_deg, -60.0);
  EXPECT_EQ(r[2].pitch_source, "plan");
  EXPECT_DOUBLE_EQ(r[3].attitude.yaw_deg, 0.0);
  EXPECT_DOUBLE_EQ(r[3].attitude.pitch_deg, -90.0);
  AttitudeOverrides o;
  o.heading = "along-track";
  o.gimbal_pitch_deg = -45.0;
  r = resolve_attitudes(w, o);
  EXPECT_DOUBLE_EQ(r[1].attitude.yaw_deg, 0.0);
  EXPECT_DOUBLE_EQ(r[2].attitude.pitch_deg, -45.0);
  EXPECT_EQ(r[2].pitch_source, "--gimbal-pitch");
  o.heading = "fixed";
  o.fixed_heading_deg = -90.0;
  r = resolve_attitudes(w, o);
  EXPECT_DOUBLE_EQ(r[0].attitude.yaw_deg, 270.0);
  o.gimbal_pitch_deg = -95.0;
  EXPECT_THROW(o.validate(), Error);
}
