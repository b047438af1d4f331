#include "vantage/scene/leg_clearance.hpp"

#include <gtest/gtest.h>

#include "support/scenes.hpp"

using namespace vantage;
using vantage::testing::add_box;
using vantage::testing::plane_mesh;

TEST(LegClearance, BuildingBetweenWaypointsIsFoundAndCleanLegMeasured) {
  auto mesh = plane_mesh(0, 0, 200, 4);
  add_box(mesh, Vec3(90, 40, 0), Vec3(110, 160, 40));  // a 40 m block across the first leg
  scene::Scene s;
  s.add_mesh(mesh);
  s.commit();
  // Leg 0: at 30 m through the block (both ends are clear of it). Leg 1: at 30 m beside it,
  // 10 m from its +y face at the closest. Leg 2: back over open ground at 25 m.
  const std::vector<Vec3> wps = {{20, 100, 30}, {180, 100, 30}, {180, 170, 30}, {20, 180, 25}};
  const auto legs = scene::leg_clearances(s, wps, false, 1.0, 500.0);
  ASSERT_EQ(legs.size(), 3u);
  EXPECT_TRUE(legs[0].intersects);
  EXPECT_DOUBLE_EQ(legs[0].min_clearance_m, 0.0);
  EXPECT_NEAR(legs[0].at.x(), 90.0, 0.05);  // where it enters the block
  EXPECT_FALSE(legs[1].intersects);
  // Leg 1 runs along x = 180 from y 100 to 170, 70 m from the block's +x face at x = 110 and
  // 30 m above the ground: the ground is nearest.
  EXPECT_NEAR(legs[1].min_clearance_m, 30.0, 1e-3);
  // Leg 2 from (180,170,30) to (20,180,25): nearest is the block's top edge at y = 160, x ≤ 110,
  // or the ground at 25 m at the end. Independent check with the analytic distance to the box.
  double best = INFINITY;
  for (int k = 0; k <= 100000; ++k) {
    const Vec3 p = wps[2] + (wps[3] - wps[2]) * (k / 100000.0);
    const Vec3 q(std::clamp(p.x(), 90.0, 110.0), std::clamp(p.y(), 40.0, 160.0), std::clamp(p.z(), 0.0, 40.0));
    best = std::min({best, (p - q).norm(), p.z()});
  }
  EXPECT_NEAR(legs[2].min_clearance_m, best, 1e-3);
  EXPECT_FALSE(legs[2].intersects);
}

TEST(LegClearance, ClosedRouteAddsTheReturnLeg) {
  scene::Scene s;
  s.add_mesh(plane_mesh(0, 0, 100, 2));
  s.commit();
  const auto legs = scene::leg_clearances(s, {{10, 10, 20}, {90, 10, 20}, {50, 90, 8}}, true, 1.0, 500.0);
  ASSERT_EQ(legs.size(), 3u);
  EXPECT_EQ(legs[2].from, 2u);
  EXPECT_EQ(legs[2].to, 0u);
  EXPECT_NEAR(legs[1].min_clearance_m, 8.0, 1e-6);  // the low end of leg 1
  EXPECT_NEAR(legs[2].min_clearance_m, 8.0, 1e-6);
  EXPECT_NEAR(legs[0].min_clearance_m, 20.0, 1e-6);
}
