// Return to home (climb-then-return) against a building on the way home.
#include "vantage/coverage/return_to_home.hpp"

#include <gtest/gtest.h>

#include "support/scenes.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/parallel.hpp"
#include "vantage/coverage/sampling.hpp"

using namespace vantage;

namespace {

// Flat ground over [-50, 350] x [-100, 100], home at the origin, a 30 m building x ∈ [100, 120],
// y ∈ [−10, 10] on the way home from a leg at x = 200, y ∈ [−20, 20], flown at 20 m: every line
// home from that leg crosses x = 100 … 120 at |y| ≤ 20·120/200 = 12 … 10 — through the roof.
scene::Scene building_scene() {
  auto mesh = vantage::testing::plane_mesh(-50, -200, 400, 8);
  vantage::testing::add_box(mesh, Vec3(100, -10, 0), Vec3(120, 10, 30));
  scene::Scene s;
  s.add_mesh(std::move(mesh));
  s.commit();
  return s;
}

const std::vector<Vec3> kLeg = {{200, -18, 20}, {200, 18, 20}};

}  // namespace

TEST(ReturnToHome, BuildingHigherThanTheReturnAltitudeIsUnsafe) {
  const auto scene = building_scene();
  coverage::RthSettings s;
  s.altitude_m = 25.0;
  s.clearance_m = 5.0;
  const auto rth = coverage::return_to_home(scene, kLeg, false, Vec3(0, 0, 0), s);
  EXPECT_EQ(rth.samples, 37u);
  EXPECT_EQ(rth.unsafe_samples, rth.samples);
  EXPECT_DOUBLE_EQ(rth.unsafe_share, 1.0);
  // The roof is flat: the line home must pass 5 m over it.
  EXPECT_DOUBLE_EQ(rth.worst.safe_rth_altitude_m, 35.0);
  EXPECT_DOUBLE_EQ(rth.worst.return_z, 25.0);
  EXPECT_TRUE(rth.worst.unsafe);
  EXPECT_DOUBLE_EQ(rth.min_safe_rth_altitude_m, 35.0);
  // Just under it still unsafe; at it and above, every return is safe.
  s.altitude_m = 34.9;
  EXPECT_EQ(coverage::return_to_home(scene, kLeg, false, Vec3(0, 0, 0), s).unsafe_samples, 37u);
  for (double h : {35.0, 40.0}) {
    s.altitude_m = h;
    const auto safe = coverage::return_to_home(scene, kLeg, false, Vec3(0, 0, 0), s);
    EXPECT_EQ(safe.unsafe_samples, 0u) << h;
    EXPECT_DOUBLE_EQ(safe.unsafe_share, 0.0);
    EXPECT_DOUBLE_EQ(safe.min_safe_rth_altitude_m, 35.0);  // a property of the route, not of H
  }
}

TEST(ReturnToHome, ALegThatMissesTheBuildingNeedsOnlyTheGroundClearance) {
  const auto scene = building_scene();
  coverage::RthSettings s;
  s.altitude_m = 10.0;
  // From y = 60 … 100 at x = 200 the line home passes x = 100 … 120 at y ≥ 30: clear of the roof
  // by more than 5 m horizontally; the ground needs 5 m.
  const auto rth = coverage::return_to_home(scene, {{200, 60, 20}, {200, 100, 20}}, false, Vec3(0, 0, 0), s);
  EXPECT_EQ(rth.unsafe_samples, 0u);
  EXPECT_DOUBLE_EQ(rth.min_safe_rth_altitude_m, 0.0);  // flying home at its own 20 m clears everything
  EXPECT_DOUBLE_EQ(rth.worst.required_z, 5.0);
}

TEST(ReturnToHome, AnOverhangStopsTheClimb) {
  auto mesh = vantage::testing::plane_mesh(-50, -50, 300, 4);
  vantage::testing::add_box(mesh, Vec3(180, -30, 25), Vec3(220, 30, 27));  // a canopy over the leg
  scene::Scene scene;
  scene.add_mesh(std::move(mesh));
  scene.commit();
  coverage::RthSettings s;
  s.altitude_m = 40.0;
  const auto rth = coverage::return_to_home(scene, kLeg, false, Vec3(0, 0, 0), s);
  EXPECT_EQ(rth.unsafe_samples, rth.samples);
  EXPECT_TRUE(rth.worst.climb_blocked);
}

TEST(ReturnToHome, BadSettingsAreUsageErrors) {
  coverage::RthSettings s;
  s.altitude_m = 0.0;
  EXPECT_THROW(s.validate(), Error);
  s.altitude_m = -5.0;
  EXPECT_THROW(s.validate(), Error);
  EXPECT_THROW(coverage::parse_rth_behaviour("loiter"), Error);
  EXPECT_EQ(coverage::parse_rth_behaviour("climb-then-return"), coverage::RthBehaviour::kClimbThenReturn);
}

// The audit's raster (here over a corner of the site only: the rest is traced) gives the same
// answer as the return's own raster, on one thread and two.
TEST(ReturnToHome, ReusingTheAuditRasterGivesTheSameAnswer) {
  const auto scene = building_scene();
  coverage::SamplingOptions so;
  so.resolution_m = 1.0;
  geometry::MultiPolygon corner;
  corner.polygons.push_back({{Vec2(0, -50), Vec2(150, -50), Vec2(150, 50), Vec2(0, 50)}, {}});
  so.area = corner;
  const coverage::Target target = coverage::build_raster_target(scene, so);
  ASSERT_TRUE(target.is_raster());
  coverage::RthSettings s;
  s.altitude_m = 25.0;
  coverage::ReturnToHome own, reused, reused2;
  own = coverage::return_to_home(scene, kLeg, false, Vec3(0, 0, 0), s);
  {
    ThreadLimit one(1);
    reused = coverage::return_to_home(scene, kLeg, false, Vec3(0, 0, 0), s, &target);
  }
  reused2 = coverage::return_to_home(scene, kLeg, false, Vec3(0, 0, 0), s, &target);
  EXPECT_DOUBLE_EQ(reused.min_safe_rth_altitude_m, 35.0);
  EXPECT_EQ(reused.unsafe_samples, own.unsafe_samples);
  EXPECT_DOUBLE_EQ(reused.unsafe_share, own.unsafe_share);
  EXPECT_EQ(reused.min_safe_rth_altitude_m, reused2.min_safe_rth_altitude_m);
  EXPECT_EQ(reused.unsafe_share, reused2.unsafe_share);
}

// The height bound skips the exact raised cells where the aircraft flies above the bound all the
// way home: the same record as raising every cell, over the building case (every sample exact),
// a high route (every sample bounded) and one in between.
TEST(ReturnToHome, HeightBoundGivesTheSameAnswer) {
  const auto scene = building_scene();
  for (const std::vector<Vec3>& route : {kLeg, std::vector<Vec3>{{200, -18, 60}, {200, 18, 60}},
                                         std::vector<Vec3>{{200, -60, 20}, {200, 60, 40}, {300, 60, 40}}}) {
    coverage::RthSettings s;
    s.altitude_m = 25.0;
    const auto bounded = coverage::return_to_home(scene, route, false, Vec3(0, 0, 0), s);
    s.height_bound = false;
    const auto all = coverage::return_to_home(scene, route, false, Vec3(0, 0, 0), s);
    EXPECT_EQ(bounded.samples, all.samples);
    EXPECT_EQ(bounded.unsafe_samples, all.unsafe_samples);
    EXPECT_EQ(bounded.unsafe_share, all.unsafe_share);
    EXPECT_EQ(bounded.min_safe_rth_altitude_m, all.min_safe_rth_altitude_m);
    EXPECT_EQ(bounded.worst.at, all.worst.at);
    EXPECT_EQ(bounded.worst.required_z, all.worst.required_z);
    EXPECT_EQ(bounded.worst.safe_rth_altitude_m, all.worst.safe_rth_altitude_m);
    ASSERT_EQ(bounded.unsafe.size(), all.unsafe.size());
    for (std::size_t k = 0; k < all.unsafe.size(); ++k) EXPECT_EQ(bounded.unsafe[k].required_z, all.unsafe[k].required_z);
  }
}
