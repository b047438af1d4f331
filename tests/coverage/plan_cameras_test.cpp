// The cameras a plan fires (coverage/plan_cameras.hpp) and the frustum a user describes
// (camera/frustum_spec.hpp), checked against hand-computed positions and an independent count
// of the cone's footprints on a plane.
#include "vantage/coverage/plan_cameras.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "support/scenes.hpp"
#include "vantage/camera/frustum_spec.hpp"
#include "vantage/core/error.hpp"
#include "vantage/coverage/sampling.hpp"
#include "vantage/io/flight_plan.hpp"
#include "vantage/io/plan_resolve.hpp"

using namespace vantage;
using namespace vantage::coverage;

namespace {

io::PlanItem local_wp(double x, double y, double z) {
  io::PlanItem w;
  w.position = io::PositionKind::kLocal;
  w.frame = io::AltitudeFrame::kLocal;
  w.x_m = x, w.y_m = y, w.altitude_m = z;
  w.mav_command = 16;
  w.mav_params = {0, 0, 0, NAN, 0, 0, 0};
  w.source_location = "item " + std::to_string(static_cast<int>(x));
  return w;
}

io::PlanItem trigger(double distance_m) {
  io::PlanItem c;
  c.mav_command = 206;
  c.mav_frame = 2;
  c.mav_params = {distance_m, 0, distance_m > 0 ? 1.0 : 0.0, 0, 0, 0, 0};
  c.source_location = "item 206";
  return c;
}

// One transect along y = 50 at z = 50 from x = 0 to 100 (with 10 m run-ins), a distance trigger
// of 25 m from its entry to its exit when `with_trigger`: photos at x = 0, 25, 50, 75, 100.
site::LoadedPlan transect(bool with_trigger) {
  io::FlightPlan fp;
  fp.source_path = "transect.plan";
  fp.items.push_back(local_wp(-10, 50, 50));
  fp.items.push_back(local_wp(0, 50, 50));
  if (with_trigger) fp.items.push_back(trigger(25));
  fp.items.push_back(local_wp(100, 50, 50));
  if (with_trigger) fp.items.push_back(trigger(0));
  fp.items.push_back(local_wp(110, 50, 50));
  site::LoadedPlan p;
  p.waypoints = io::resolve_plan(fp, nullptr, {}, &p.report);
  p.plan = fp;
  p.source = fp.source_path;
  return p;
}

// Expects `call` to throw a vantage::Error of `category` whose message contains `part`.
template <class F>
void expect_throws(F&& call, ErrorCategory category, const char* part) {
  try {
    call();
    ADD_FAILURE() << "no exception; expected " << part;
  } catch (const Error& e) {
    EXPECT_EQ(e.category(), category) << e.what();
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

geometry::MultiPolygon square(double lo, double hi) {
  geometry::Polygon poly;
  poly.outer = {{lo, lo}, {hi, lo}, {hi, hi}, {lo, hi}};
  return geometry::MultiPolygon{{poly}};
}

}  // namespace

TEST(PlanCameras, TriggerPlanFiresItsEventsByDefault) {
  const PlanCameras c = plan_cameras(transect(true), {});
  EXPECT_EQ(c.model, "events");
  EXPECT_NE(c.reason.find("camera triggers"), std::string::npos) << c.reason;
  ASSERT_EQ(c.positions.size(), 5u);
  ASSERT_EQ(c.posed.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_NEAR(c.positions[k].x(), 25.0 * double(k), 1e-9) << k;
    EXPECT_NEAR(c.positions[k].y(), 50.0, 1e-9);
    EXPECT_NEAR(c.posed[k].position.z(), 50.0, 1e-9);
    EXPECT_EQ(c.sources[k], "distance");
    EXPECT_EQ(c.items[k], "item 206");
  }
  EXPECT_EQ(c.counts.at("distance"), 5u);
  EXPECT_EQ(camera_counts_text(c.counts), "distance 5");
  EXPECT_FALSE(c.video_step_m);
  EXPECT_FALSE(c.video());
}

TEST(PlanCameras, WaypointsAndAlongTrackAreChosenOnRequest) {
  CameraChoice at_waypoints;
  at_waypoints.model = "waypoints";
  const PlanCameras w = plan_cameras(transect(true), at_waypoints);
  EXPECT_EQ(w.reason, "--cameras waypoints");
  ASSERT_EQ(w.positions.size(), 4u);
  EXPECT_TRUE(w.posed.empty());
  EXPECT_EQ(w.items[1], "item 0");
  EXPECT_EQ(w.counts.at("waypoint"), 4u);
  ASSERT_EQ(w.posed_cameras().size(), 4u);
  EXPECT_EQ(w.posed_cameras()[3].position, Vec3(110, 50, 50));

  CameraChoice along;
  along.model = "along-track";
  along.along_track_m = 30.0;
  const PlanCameras a = plan_cameras(transect(false), along);
  EXPECT_TRUE(a.video());
  ASSERT_GE(a.positions.size(), 5u);  // 120 m of track at most 30 m apart
  EXPECT_EQ(a.positions.front(), Vec3(-10, 50, 50));
  EXPECT_EQ(a.positions.back(), Vec3(110, 50, 50));
  for (std::size_t k = 1; k < a.positions.size(); ++k) EXPECT_LE((a.positions[k] - a.positions[k - 1]).norm(), 30.0 + 1e-9);
  EXPECT_EQ(a.counts.at("along_track"), a.positions.size());
}

TEST(PlanCameras, PlanWithoutTriggersDefaultsToWaypointsAndRefusesEvents) {
  const PlanCameras c = plan_cameras(transect(false), {});
  EXPECT_EQ(c.model, "waypoints");
  EXPECT_NE(c.reason.find("no camera trigger"), std::string::npos);
  CameraChoice events;
  events.model = "events";
  expect_throws([&] { plan_cameras(transect(false), events); }, ErrorCategory::kInput, "transect.plan");
}

TEST(PlanCameras, ChoiceValidationNamesTheProblem) {
  CameraChoice c;
  c.model = "along-track";
  expect_throws([&] { c.validate(); }, ErrorCategory::kUsage, "STEP");
  c.along_track_m = -1.0;
  expect_throws([&] { c.validate(); }, ErrorCategory::kUsage, "STEP");
  c.model = "waypoints";
  c.along_track_m = 5.0;
  expect_throws([&] { c.validate(); }, ErrorCategory::kUsage, "contradicts");
  c.model = "fisheye";
  c.along_track_m.reset();
  expect_throws([&] { c.validate(); }, ErrorCategory::kUsage, "--cameras must be");
  c.model = "";
  c.speed_mps = 0.0;
  expect_throws([&] { c.validate(); }, ErrorCategory::kUsage, "--speed");
}

TEST(PlanCameras, AuditAsFlownCountsTheFootprintsOfTheTriggers) {
  site::Site site;
  site.scene.add_mesh(vantage::testing::plane_mesh(0, 0, 100, 4));
  site.scene.commit();
  SamplingOptions sampling;
  sampling.area = square(0, 100);
  sampling.resolution_m = 1.0;
  const Target target = build_raster_target(site.scene, sampling);
  AuditSettings settings;  // the 90° cone: each photo sees a disc of radius 50 m on z = 0
  const PlanAudit flown = audit_plan_as_flown(site, target, transect(true), {}, settings);
  ASSERT_EQ(flown.audit.cameras.size(), 5u);
  // Independently: the area of the samples within 50 m (horizontally) of a photo.
  double seen_m2 = 0.0;
  for (std::size_t s = 0; s < target.size(); ++s) {
    bool seen = false;
    for (const Vec3& p : flown.cameras.positions) seen = seen || std::hypot(target.x[s] - p.x(), target.y[s] - p.y()) <= 50.0;
    if (seen) seen_m2 += target.area_m2[s];
  }
  EXPECT_NEAR(flown.audit.metrics.covered_area_m2, seen_m2, 1e-6);
  // In closed form: the square less 16 slivers under the discs' arcs between neighbouring photos,
  // each ∫₀^12.5 (50 − √(2500 − t²)) dt = 625 − (6.25·√2343.75 + 1250·asin 0.25) ≈ 6.57 m²; the
  // 1 m raster resolves the slivers only to within a few cells each.
  const double sliver_m2 = 625.0 - (6.25 * std::sqrt(2343.75) + 1250.0 * std::asin(0.25));
  EXPECT_NEAR(seen_m2, 100.0 * 100.0 - 16.0 * sliver_m2, 40.0);
  EXPECT_FALSE(flown.audit.video);
  EXPECT_EQ(flown.audit.waypoints.size(), 4u);  // the plan's legs, not the photos'
}

TEST(PlanCameras, CamerasFarOffTheAreaAreWarnedAbout) {
  const geometry::MultiPolygon area = square(0, 100);
  EXPECT_FALSE(cameras_off_area(area, {}));
  EXPECT_FALSE(cameras_off_area(area, {Vec3(1000, 1000, 50), Vec3(150, 50, 50)}));
  const auto w = cameras_off_area(area, {Vec3(5000, 5000, 50), Vec3(5100, 5000, 50)});
  ASSERT_TRUE(w);
  EXPECT_NE(w->find("all 2 cameras lie far off"), std::string::npos) << *w;
}

TEST(PlanCameras, CameraCalcOrientationPosesTheFrustumOnly) {
  site::LoadedPlan plan = transect(false);
  plan.plan->camera_portrait = true;
  plan.plan->camera_portrait_source = "survey.plan";
  VisibilityOptions cone;
  EXPECT_FALSE(adopt_plan_orientation(cone, plan));
  VisibilityOptions vis;
  use_frustum(vis, camera::FrustumCamera{});
  const auto line = adopt_plan_orientation(vis, plan);
  ASSERT_TRUE(line);
  EXPECT_EQ(*line, "camera: portrait (CameraCalc.Landscape of survey.plan)");
  EXPECT_TRUE(vis.frustum->portrait);
}

TEST(FrustumSpec, MissingSizeFollowsFromThePixelPitch) {
  camera::FrustumSpec image_and_pitch;
  image_and_pitch.image_px = {{6000, 4000}};
  image_and_pitch.pixel_pitch_um = 3.9;
  const camera::FrustumCamera a = camera::make_frustum(image_and_pitch);
  EXPECT_NEAR(a.sensor_width_mm, 23.4, 1e-12);
  EXPECT_NEAR(a.sensor_height_mm, 15.6, 1e-12);
  EXPECT_NEAR(a.pixel_pitch_um(), 3.9, 1e-12);

  camera::FrustumSpec sensor_and_pitch;
  sensor_and_pitch.sensor_mm = {{13.2, 8.8}};
  sensor_and_pitch.pixel_pitch_um = 2.2;
  sensor_and_pitch.focal_mm = 12.0;
  sensor_and_pitch.portrait = true;
  const camera::FrustumCamera b = camera::make_frustum(sensor_and_pitch);
  EXPECT_EQ(b.image_width_px, 6000);  // 13.2 mm / 2.2 µm
  EXPECT_EQ(b.image_height_px, 4000);
  EXPECT_EQ(b.focal_mm, 12.0);
  EXPECT_TRUE(b.portrait);

  camera::FrustumSpec bad;
  bad.preset = "no-such-camera";
  expect_throws([&] { (void)camera::make_frustum(bad); }, ErrorCategory::kUsage, "--camera-preset");
}
