// The tour model: legs from passing poses, metrics (straight, arcs, turns, sharp turns), the
// densified path and the straight-line waypoints for autopilots, checked against geometry.
#include "vantage/plan/tour/tour.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "vantage/core/error.hpp"
#include "vantage/core/rng.hpp"

using namespace vantage;
using namespace vantage::plan::tour;

namespace {

constexpr double kRho = 50.0;

// The square 0..side traversed counter-clockwise, each corner passed on the bisector of its two
// legs: every corner is a 90° left turn split over the two legs (LSL words).
Tour square_tour(double side) {
  const std::vector<Pose2> poses = {{0, 0, -M_PI / 4}, {side, 0, M_PI / 4}, {side, side, 3 * M_PI / 4},
                                    {0, side, -3 * M_PI / 4}};
  return make_tour("test", {0, 1, 2, 3}, poses, kRho, true);
}

double distance_to_polyline(const Vec2& p, const std::vector<PathPoint>& line) {
  double best = INFINITY;
  for (std::size_t k = 0; k + 1 < line.size(); ++k) {
    const Vec2 a = line[k].position.head<2>(), b = line[k + 1].position.head<2>();
    const Vec2 ab = b - a;
    const double t = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    best = std::min(best, (a + t * ab - p).norm());
  }
  return best;
}

}  // namespace

TEST(Tour, SquareWithBisectorHeadingsHasFourQuarterTurnsAndNoSharpOne) {
  const double side = 1000.0;
  const Tour t = square_tour(side);
  ASSERT_EQ(t.legs.size(), 4u);
  for (const auto& leg : t.legs) EXPECT_EQ(leg.word, DubinsWord::kLSL);
  const TourMetrics m = tour_metrics(t, 20.0);
  // Each leg: a 45° left arc, a straight shortened by ρ·sin45° at both ends, a 45° left arc.
  const double straight = 4.0 * (side - 2.0 * kRho * std::sin(M_PI / 4));
  EXPECT_NEAR(m.arc_m, 2.0 * M_PI * kRho, 1e-6);
  EXPECT_NEAR(m.straight_m, straight, 1e-6);
  EXPECT_NEAR(m.length_m, t.length_m(), 1e-9);
  EXPECT_NEAR(m.flight_time_s, m.length_m / 20.0, 1e-9);
  // The two 45° halves of each corner join across the waypoint into one 90° turn.
  EXPECT_EQ(m.turns, 4);
  EXPECT_EQ(m.sharp_turns, 0);
}

TEST(Tour, ThereAndBackCountsTwoUTurnsAsSharp) {
  // Both waypoints headed east: out straight, back by a U-turn, a straight and a U-turn.
  const Tour t = make_tour("test", {0, 1}, {{0, 0, 0}, {1000, 0, 0}}, kRho, true);
  const TourMetrics m = tour_metrics(t, 10.0);
  EXPECT_NEAR(m.length_m, 2000.0 + 2.0 * M_PI * kRho, 1e-6);
  EXPECT_NEAR(m.arc_m, 2.0 * M_PI * kRho, 1e-6);
  EXPECT_EQ(m.turns, 2);
  EXPECT_EQ(m.sharp_turns, 2);
}

TEST(Tour, OpenTourHasNoClosingLeg) {
  const Tour t = make_tour("test", {1, 0}, {{0, 0, 0}, {1000, 0, 0}}, kRho, false);
  ASSERT_EQ(t.legs.size(), 1u);
  EXPECT_NEAR(t.length_m(), 1000.0, 1e-9);
  const TourMetrics m = tour_metrics(t, 10.0);
  EXPECT_EQ(m.turns, 0);
  EXPECT_NEAR(m.straight_m, 1000.0, 1e-9);
}

TEST(Tour, DensifiedPathKeepsCurvatureBoundAndPassesEveryPose) {
  Rng rng(3);
  std::vector<Pose2> poses;
  std::vector<std::size_t> order;
  std::vector<double> z;
  for (std::size_t k = 0; k < 9; ++k) {
    poses.push_back({rng.uniform(0, 400), rng.uniform(0, 400), rng.uniform(0, 2 * M_PI)});
    order.push_back(8 - k);
    z.push_back(100.0 + 10.0 * double(k));
  }
  const Tour t = make_tour("test", order, poses, kRho, true);
  const double step = 2.0;
  const std::vector<PathPoint> path = densify(t, z, step);
  ASSERT_GT(path.size(), 10u);
  EXPECT_NEAR(path.back().s, t.length_m(), 1e-9);
  // Closed: the path ends where it starts.
  EXPECT_NEAR((path.back().position - path.front().position).head<2>().norm(), 0.0, 1e-6);
  for (std::size_t k = 1; k < path.size(); ++k) {
    const double ds = path[k].s - path[k - 1].s;
    ASSERT_GT(ds, 0.0);
    ASSERT_LE(ds, step + 1e-9);
    // Positions one step apart along the path are at most ds apart (no jumps).
    EXPECT_LE((path[k].position.head<2>() - path[k - 1].position.head<2>()).norm(), ds + 1e-9);
  }
  // Curvature from three consecutive positions (circumscribed circle): at most 1/ρ.
  for (std::size_t k = 1; k + 1 < path.size(); ++k) {
    const Vec2 a = path[k - 1].position.head<2>(), b = path[k].position.head<2>(), c = path[k + 1].position.head<2>();
    const double area2 = std::abs((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
    const double kappa = 2.0 * area2 / ((b - a).norm() * (c - b).norm() * (c - a).norm());
    EXPECT_LE(kappa, (1.0 + 1e-6) / kRho) << "at s = " << path[k].s;
  }
  // Every passing pose is a point of the path, at the waypoint's height.
  for (std::size_t k = 0; k < poses.size(); ++k) {
    double best = INFINITY, best_z = 0;
    for (const PathPoint& p : path) {
      const double d = std::hypot(p.position.x() - poses[k].x, p.position.y() - poses[k].y);
      if (d < best) best = d, best_z = p.position.z();
    }
    EXPECT_LT(best, 1e-6);
    EXPECT_NEAR(best_z, z[order[k]], 1e-6);
  }
}

TEST(Tour, FlyablePointsFollowTheArcsWithinTheChordError) {
  const Tour t = square_tour(600.0);
  const std::vector<double> z(4, 80.0);
  const std::vector<PathPoint> fine = densify(t, z, 0.25);
  const std::vector<PathPoint> fly = flyable_points(t, z, 15.0);
  // Chord error of 15° steps: ρ(1 − cos 7.5°); the densified path's points lie that close.
  const double sag = kRho * (1.0 - std::cos(7.5 * M_PI / 180.0));
  double worst = 0.0;
  for (const PathPoint& p : fine) worst = std::max(worst, distance_to_polyline(p.position.head<2>(), fly));
  EXPECT_LE(worst, sag + 1e-6);
  EXPECT_GT(worst, 0.3 * sag);  // the arcs are really approximated, not sampled finely
  // A 90° corner = two 45° arcs, 3 points each, plus the straight ends: 4·(3+3) arc points, 4 straight ends, the start.
  EXPECT_EQ(fly.size(), 4u * 7u + 1u);
  EXPECT_NEAR((fly.back().position - fly.front().position).norm(), 0.0, 1e-6);
}

TEST(Tour, CompassHeadings) {
  EXPECT_NEAR(compass_deg(0.0), 90.0, 1e-12);
  EXPECT_NEAR(compass_deg(M_PI / 2), 0.0, 1e-12);
  EXPECT_NEAR(compass_deg(M_PI), 270.0, 1e-12);
  EXPECT_NEAR(compass_deg(-M_PI / 2), 180.0, 1e-12);
  EXPECT_NEAR(compass_deg(M_PI / 4 + 4 * M_PI), 45.0, 1e-9);
}

TEST(Tour, BadInput) {
  const Tour t = square_tour(100.0);
  EXPECT_THROW(tour_metrics(t, 0.0), Error);
  EXPECT_THROW(tour_metrics(t, NAN), Error);
  EXPECT_THROW(densify(t, {0, 0, 0, 0}, 0.0), Error);
  EXPECT_THROW(densify(t, {0, 0, 0, 0}, 1e-9), Error);  // would be billions of points
  EXPECT_THROW(make_tour("x", std::vector<std::size_t>{0}, std::vector<Pose2>{{0, 0, 0}}, kRho, true), Error);
}
