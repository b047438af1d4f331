// Line of sight and return to home along flown paths: a densified path's segments merged back
// into the plan's legs give the answers of the straight legs.
#include "vantage/coverage/path_sight.hpp"

#include <gtest/gtest.h>

#include "support/scenes.hpp"
#include "vantage/core/error.hpp"

using namespace vantage;

namespace {

scene::Scene scene_with(const Vec3& lo, const Vec3& hi) {
  auto mesh = vantage::testing::plane_mesh(-50, -200, 400, 8);
  vantage::testing::add_box(mesh, lo, hi);
  scene::Scene s;
  s.add_mesh(std::move(mesh));
  s.commit();
  return s;
}

// Points every `step` metres from a to b (both included), appended to `f` in leg `leg`.
void add_leg(coverage::FlownPath& f, const Vec3& a, const Vec3& b, double step, std::size_t leg) {
  const int n = int(std::ceil((b - a).norm() / step));
  if (f.points.empty()) f.points.push_back(a);
  for (int k = 1; k <= n; ++k) {
    f.points.push_back(a + (b - a) * (double(k) / n));
    f.segment_leg.push_back(leg);
  }
}

}  // namespace

// The wall of line_of_sight_test (x ∈ [20, 21], |y| ≤ 10, 10 m) hides (100, y, 20) from the eye
// at (0, 0, 1.8) for |y| < 50: the leg y = −100 … 100, cut into 7 m pieces, still loses the
// middle 100 m as one stretch (the pieces' losses joined); the leg on to y = 140 sees all.
TEST(PathSight, SegmentsMergeIntoTheLegsAnalyticShadow) {
  const auto scene = scene_with({20, -10, 0}, {21, 10, 10});
  const auto pilot = coverage::observer_at(scene, 0, 0, 1.8, "pilot", "--pilot");
  coverage::FlownPath f;
  f.leg_ends = {{3, 5}, {5, 8}};
  add_leg(f, {100, -100, 20}, {100, 100, 20}, 7.0, 0);
  add_leg(f, {100, 100, 20}, {100, 140, 20}, 7.0, 1);
  coverage::FlownPath g;  // a second aircraft on the open side
  g.leg_ends = {{0, 1}};
  add_leg(g, {150, 80, 20}, {150, 110, 20}, 7.0, 0);  // past the wall: 80·20/150 > 10
  const auto los = coverage::line_of_sight_along(scene, {f, g}, {pilot}, {}, coverage::LineOfSightSettings{});
  ASSERT_EQ(los.legs.size(), 3u);
  EXPECT_EQ(los.legs[0].from, 3u);
  EXPECT_EQ(los.legs[0].to, 5u);
  EXPECT_NEAR(los.legs[0].length_m, 200.0, 1e-9);
  EXPECT_NEAR(los.legs[0].los_share, 0.5, 0.02 / 200);
  ASSERT_EQ(los.legs[0].lost.size(), 1u);
  EXPECT_NEAR(los.legs[0].lost[0].first, 50.0, 0.01);
  EXPECT_NEAR(los.legs[0].lost[0].second, 150.0, 0.01);
  EXPECT_DOUBLE_EQ(los.legs[1].los_share, 1.0);
  EXPECT_DOUBLE_EQ(los.legs[2].los_share, 1.0);
  EXPECT_EQ(los.legs_with_loss, 1u);
  EXPECT_NEAR(los.length_m, 270.0, 1e-9);
  EXPECT_NEAR(los.lost_length_m, 100.0, 0.02);
  EXPECT_NEAR(los.max_distance_m, std::hypot(150.0, 110.0), 1e-9);
}

// The building of return_to_home_test (x ∈ [100, 120], |y| ≤ 10, 30 m) on the way home from
// legs at x = 200, 20 m up: y = −18 … 18 (every line home through the roof), 18 … 60 (through it
// near its start only) and 60 … 100 (clear). The path's pieces (4 m, 6 m, 4 m) put the 1 m
// samples where the straight legs put theirs: the same unsafe share, worst leg and safe altitude
// (the roof + 5 m clearance = 35 m); nothing unsafe from the last leg; all safe at 35 m.
TEST(PathSight, ReturnToHomeOverABuildingAlongAPath) {
  const auto scene = scene_with({100, -10, 0}, {120, 10, 30});
  coverage::FlownPath f;
  f.leg_ends = {{0, 1}, {1, 2}, {2, 3}};
  add_leg(f, {200, -18, 20}, {200, 18, 20}, 4.0, 0);
  add_leg(f, {200, 18, 20}, {200, 60, 20}, 6.0, 1);
  add_leg(f, {200, 60, 20}, {200, 100, 20}, 4.0, 2);
  coverage::RthSettings s;
  s.altitude_m = 25.0;
  const auto rth = coverage::return_to_home_along(scene, {f}, Vec3(0, 0, 0), s);
  const auto straight =
      coverage::return_to_home(scene, {{200, -18, 20}, {200, 18, 20}, {200, 60, 20}, {200, 100, 20}}, false, Vec3(0, 0, 0), s);
  EXPECT_EQ(rth.samples, straight.samples);  // 1 + 36 + 42 + 40 either way
  EXPECT_NEAR(rth.unsafe_share, straight.unsafe_share, 1e-9);
  EXPECT_GT(rth.unsafe_share, 36.0 / 118.0);
  EXPECT_LT(rth.unsafe_share, 60.0 / 118.0);
  EXPECT_DOUBLE_EQ(rth.worst.safe_rth_altitude_m, 35.0);
  EXPECT_EQ(rth.worst.leg, straight.worst.leg);
  EXPECT_DOUBLE_EQ(rth.min_safe_rth_altitude_m, 35.0);
  for (const auto& u : rth.unsafe) EXPECT_LE(u.leg, 1u);
  s.altitude_m = 35.0;
  EXPECT_EQ(coverage::return_to_home_along(scene, {f}, Vec3(0, 0, 0), s).unsafe_samples, 0u);
}

TEST(PathSight, MismatchedLegsAreInternalErrors) {
  coverage::FlownPath f;
  f.points = {{0, 0, 10}, {10, 0, 10}, {20, 0, 10}};
  f.segment_leg = {0};
  f.leg_ends = {{0, 1}};
  EXPECT_THROW(f.validate(), Error);
  f.segment_leg = {1, 0};
  f.leg_ends = {{0, 1}, {1, 2}};
  EXPECT_THROW(f.validate(), Error);
  f.segment_leg = {0, 1};
  EXPECT_NO_THROW(f.validate());
}
