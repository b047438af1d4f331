#include "vantage/plan/fleet/fleet.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "vantage/core/error.hpp"
#include "vantage/core/rng.hpp"

using namespace vantage;
using namespace vantage::plan::fleet;

namespace {

// A circle of radius R at height h, `n` positions evenly in time over `period`.
coverage::TimedRoute circle(double R, double period, int n) {
  coverage::TimedRoute r;
  r.period_s = period;
  for (int i = 0; i < n; ++i) {
    const double phi = 2.0 * M_PI * i / n;
    r.positions.emplace_back(R * std::cos(phi), R * std::sin(phi), 30.0);
    r.times_s.push_back(period * i / n);
  }
  return r;
}

TEST(Fleet, SpacedKeepsTheChordSeparationAtEveryTime) {
  const double R = 100.0, period = 60.0;
  for (int k : {2, 3, 5}) {
    const auto routes = spaced_routes(circle(R, period, 3600), k);
    ASSERT_EQ(routes.size(), static_cast<std::size_t>(k));
    EXPECT_NEAR(routes[1].offset_s, period / k, 1e-12);
    // Neighbours on the circle are 2π/K apart: the chord 2R·sin(π/K), less the polygon's sag.
    const double chord = 2.0 * R * std::sin(M_PI / k);
    const double stated = min_separation_m(routes, period, 0.05);
    EXPECT_NEAR(stated, chord, chord * 1e-3) << k;
    // Independently, at every time sample every pair is at least the stated separation.
    for (double t = 0.0; t < period; t += 0.05)
      for (int a = 0; a < k; ++a)
        for (int b = a + 1; b < k; ++b)
          EXPECT_GE((position_at(routes[a], t) - position_at(routes[b], t)).norm(), stated - 1e-9);
  }
}

TEST(Fleet, PositionAtInterpolatesAndWraps) {
  const auto r = circle(10.0, 4.0, 4);  // (10,0) at 0 s, (0,10) at 1 s, …
  EXPECT_NEAR((position_at(r, 0.5) - Vec3(5, 5, 30)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((position_at(r, 3.5) - Vec3(5, -5, 30)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((position_at(r, -0.5) - Vec3(5, -5, 30)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((position_at(r, 9.0) - Vec3(0, 10, 30)).norm(), 0.0, 1e-12);
}

TEST(Fleet, PartitionCoversEveryWaypointOnceAndBalances) {
  Rng rng(7);
  std::vector<Vec3> pts;
  // Two blobs of unequal size: a balanced split must move waypoints across.
  for (int i = 0; i < 45; ++i) pts.emplace_back(rng.uniform(0, 100), rng.uniform(0, 100), 20 + rng.uniform(0, 5));
  for (int i = 0; i < 15; ++i) pts.emplace_back(rng.uniform(400, 450), rng.uniform(0, 50), 20);
  const plan::trajectory::VehicleLimits lim;
  for (int k : {1, 2, 3, 4}) {
    const auto sets = partition_waypoints(pts, k, lim, 1, 2);
    ASSERT_EQ(sets.size(), static_cast<std::size_t>(k));
    std::vector<int> seen(pts.size(), 0);
    for (const auto& s : sets) {
      EXPECT_GE(s.size(), 2u);
      for (std::size_t i : s) ++seen[i];
    }
    for (std::size_t i = 0; i < pts.size(); ++i) EXPECT_EQ(seen[i], 1) << "k " << k << " waypoint " << i;
  }
  EXPECT_EQ(partition_waypoints(pts, 2, lim, 1, 2), partition_waypoints(pts, 2, lim, 1, 2));
}

TEST(Fleet, BadCountsAreUsageErrors) {
  const std::vector<Vec3> pts{{0, 0, 10}, {10, 0, 10}, {0, 10, 10}};
  const plan::trajectory::VehicleLimits lim;
  EXPECT_THROW(partition_waypoints(pts, 0, lim, 1), Error);
  EXPECT_THROW(partition_waypoints(pts, 4, lim, 1), Error);
  EXPECT_THROW(partition_waypoints(pts, 2, lim, 1, 2), Error);
  EXPECT_THROW(spaced_routes(circle(1, 1, 4), 0), Error);
  EXPECT_THROW(parse_fleet_mode("even"), Error);
}

}  // namespace
