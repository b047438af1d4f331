// Line of sight through a tour: the flown Dubins path, densified, cut back into the tour's legs.
#include "vantage/plan/flown_path.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "support/scenes.hpp"

using namespace vantage;
namespace tour = plan::tour;

// An open tour heading north along x = 100: (100, −100) → (100, 100) → (100, 140), passed
// heading north (straight Dubins legs), densified every 5 m. The wall x ∈ [20, 21], |y| ≤ 10,
// 10 m high, hides (100, y, 20) from the eye at (0, 0, 1.8) for |y| < 50 (line_of_sight_test):
// the first leg is half in sight, the lost stretch [50, 150] m along it; the second all.
TEST(FlownPath, WallShadowOverATourLeg) {
  auto mesh = vantage::testing::plane_mesh(-50, -200, 400, 8);
  vantage::testing::add_box(mesh, Vec3(20, -10, 0), Vec3(21, 10, 10));
  scene::Scene scene;
  scene.add_mesh(std::move(mesh));
  scene.commit();
  const double north = M_PI / 2;
  const tour::Tour t =
      tour::make_tour("test", {0, 1, 2}, {{100, -100, north}, {100, 100, north}, {100, 140, north}}, 30.0, false);
  const std::vector<double> z = {20, 20, 20};
  const auto path = tour::densify(t, z, 5.0);
  const coverage::FlownPath f = plan::tour_flown_path(t, path);
  ASSERT_EQ(f.leg_ends.size(), 2u);
  EXPECT_EQ(f.leg_ends[1], std::make_pair(std::size_t(1), std::size_t(2)));
  EXPECT_EQ(f.segment_leg.size(), path.size() - 1);
  const auto pilot = coverage::observer_at(scene, 0, 0, 1.8, "pilot", "--pilot");
  const auto los = coverage::line_of_sight_along(scene, {f}, {pilot}, {}, coverage::LineOfSightSettings{});
  ASSERT_EQ(los.legs.size(), 2u);
  EXPECT_NEAR(los.legs[0].length_m, 200.0, 1e-6);
  EXPECT_NEAR(los.legs[0].los_share, 0.5, 0.02 / 200);
  ASSERT_EQ(los.legs[0].lost.size(), 1u);
  EXPECT_NEAR(los.legs[0].lost[0].first, 50.0, 0.01);
  EXPECT_NEAR(los.legs[0].lost[0].second, 150.0, 0.01);
  EXPECT_NEAR(los.legs[1].length_m, 40.0, 1e-6);
  EXPECT_DOUBLE_EQ(los.legs[1].los_share, 1.0);
  EXPECT_EQ(los.legs_with_loss, 1u);
}
