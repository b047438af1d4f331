// The remedy of a coverage hole: nearest waypoint of the plan and the fill-gaps waypoint aimed at it.
#include "vantage/coverage/hole_remedy.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace vantage;
using namespace vantage::coverage;

TEST(HoleRemedy, NearestWaypointIsHorizontalAndTheFirstOfEquals) {
  // (3, 4) is 5 m from the origin whatever its height; (0, 5) and (5, 0) tie at 5 m from (0, 0).
  const std::vector<Vec3> wps = {Vec3(30, 40, 100), Vec3(3, 4, 500), Vec3(-3, -4, 0)};
  const auto n = nearest_in_xy(wps, Vec2(0, 0));
  ASSERT_TRUE(n);
  EXPECT_EQ(n->index, 1u);
  EXPECT_DOUBLE_EQ(n->distance_m, 5.0);
  EXPECT_FALSE(nearest_in_xy({}, Vec2(0, 0)));
}

TEST(HoleRemedy, AnAddedWaypointIsAimedAtTheHoleOnlyWhenNearerThanThePlans) {
  const std::vector<Vec3> wps = {Vec3(0, 0, 50), Vec3(100, 0, 50)};
  const std::vector<Vec3> added = {Vec3(60, 0, 40), Vec3(48, 3, 40)};
  const HoleRemedy near = hole_remedy(Vec2(50, 0), wps, added);
  ASSERT_TRUE(near.waypoint && near.added);
  EXPECT_EQ(near.waypoint->index, 0u);  // 50 m from both: the first
  EXPECT_DOUBLE_EQ(near.waypoint->distance_m, 50.0);
  EXPECT_EQ(near.added->index, 1u);
  EXPECT_NEAR(near.added->distance_m, std::hypot(2.0, 3.0), 1e-12);
  EXPECT_TRUE(near.aimed);
  const HoleRemedy far = hole_remedy(Vec2(98, 0), wps, added);  // waypoint 2 is 2 m away, the added ones 38 m
  EXPECT_EQ(far.waypoint->index, 1u);
  EXPECT_FALSE(far.aimed);
  EXPECT_TRUE(hole_remedy(Vec2(98, 0), {}, added).aimed);  // no plan waypoint to compare with
  EXPECT_FALSE(hole_remedy(Vec2(98, 0), wps, {}).added);
}
