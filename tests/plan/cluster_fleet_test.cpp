// Clusters of waypoints shared among several fixed-wing aircraft, min–max on tour length.
#include "vantage/plan/tour/cluster_fleet.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "vantage/core/error.hpp"
#include "vantage/core/rng.hpp"

using namespace vantage;
using namespace vantage::plan::tour;

namespace {

// `n` seeded points in a square of side `size` around `c`.
void blob(std::vector<Vec2>& pts, std::vector<int>& labels, const Vec2& c, int n, double size, int label, Rng& rng) {
  for (int k = 0; k < n; ++k) {
    pts.push_back(c + Vec2(rng.uniform(-size / 2, size / 2), rng.uniform(-size / 2, size / 2)));
    labels.push_back(label);
  }
}

// Every waypoint is flown by exactly one aircraft.
void expect_partition(const ClusterFleet& f, std::size_t n) {
  std::vector<int> seen(n, 0);
  for (const auto& a : f.aircraft)
    for (std::size_t k : a.planned.tour.order) ++seen.at(k);
  for (std::size_t k = 0; k < n; ++k) EXPECT_EQ(seen[k], 1) << "waypoint " << k;
}

TourParams params(const std::string& method) {
  TourParams p;
  p.method = method;
  p.turn_radius_m = 40.0;
  p.headings = 8;
  return p;
}

}  // namespace

TEST(ClusterFleet, TwoDistantAreasGetOneAircraftEach) {
  Rng rng(11);
  std::vector<Vec2> pts;
  std::vector<int> labels;
  blob(pts, labels, {0, 0}, 8, 600, 0, rng);
  blob(pts, labels, {6000, 0}, 8, 600, 1, rng);
  TourParams p = params("dp");
  p.cluster_of = labels;
  const ClusterFleet f = plan_cluster_fleet(pts, 2, p);
  ASSERT_EQ(f.aircraft.size(), 2u);
  expect_partition(f, pts.size());
  for (const auto& a : f.aircraft) {
    ASSERT_EQ(a.clusters.size(), 1u);
    for (std::size_t k : a.planned.tour.order) EXPECT_EQ(labels[k], labels[a.planned.tour.order[0]]);
  }
  // Each loop stays in its area; one aircraft flying both would cross the 6 km twice.
  const PlannedTour one = plan_tour(pts, p);
  EXPECT_LT(f.longest_m, one.tour.length_m() - 2.0 * 5000.0);
}

TEST(ClusterFleet, AssignmentIsTheBestOfAllPartitionsOfThreeAreas) {
  Rng rng(5);
  std::vector<Vec2> pts;
  std::vector<int> labels;
  blob(pts, labels, {0, 0}, 10, 900, 0, rng);
  blob(pts, labels, {3000, 0}, 5, 500, 1, rng);
  blob(pts, labels, {0, 3000}, 4, 400, 2, rng);
  TourParams p = params("csa");
  p.cluster_of = labels;
  const ClusterFleet f = plan_cluster_fleet(pts, 2, p);
  expect_partition(f, pts.size());
  // Brute force over the three ways of splitting three clusters between two aircraft, each
  // share planned alone (the same plan_tour call the fleet makes).
  auto share = [&](std::vector<int> cl) {
    std::vector<Vec2> sub;
    std::vector<int> lab;
    for (std::size_t k = 0; k < pts.size(); ++k)
      if (std::find(cl.begin(), cl.end(), labels[k]) != cl.end()) sub.push_back(pts[k]), lab.push_back(labels[k]);
    TourParams q = p;
    // Same compact labels as the fleet: first appearance order.
    std::vector<int> map(3, -1);
    int next = 0;
    for (int& l : lab) l = map[std::size_t(l)] >= 0 ? map[std::size_t(l)] : (map[std::size_t(l)] = next++);
    q.cluster_of = lab;
    return plan_tour(sub, q).tour.length_m();
  };
  double best = INFINITY;
  for (int alone = 0; alone < 3; ++alone) {
    std::vector<int> rest;
    for (int c = 0; c < 3; ++c)
      if (c != alone) rest.push_back(c);
    best = std::min(best, std::max(share({alone}), share(rest)));
  }
  EXPECT_NEAR(f.longest_m, best, 1e-6 * best);
}

TEST(ClusterFleet, KMeansWhenTheAreaHasNoParts) {
  Rng rng(2);
  std::vector<Vec2> pts;
  std::vector<int> labels;
  blob(pts, labels, {0, 0}, 24, 3000, 0, rng);
  const TourParams p = params("dp");
  const ClusterFleet f = plan_cluster_fleet(pts, 3, p);
  ASSERT_EQ(f.aircraft.size(), 3u);
  expect_partition(f, pts.size());
  const double single = plan_tour(pts, p).tour.length_m();
  EXPECT_LT(f.longest_m, single);
  // Same seed, same fleet.
  const ClusterFleet g = plan_cluster_fleet(pts, 3, p);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(f.aircraft[k].planned.tour.order, g.aircraft[k].planned.tour.order);
}

TEST(ClusterFleet, OneWaypointPerAircraftLoitersOnACircle) {
  const std::vector<Vec2> pts = {{0, 0}, {1000, 0}};
  const ClusterFleet f = plan_cluster_fleet(pts, 2, params("dp"));
  ASSERT_EQ(f.aircraft.size(), 2u);
  for (const auto& a : f.aircraft) {
    EXPECT_NEAR(a.planned.tour.length_m(), 2.0 * M_PI * 40.0, 1e-9);
    const TourMetrics m = tour_metrics(a.planned.tour, 10.0);
    EXPECT_EQ(m.turns, 1);
    // The circle comes back to its waypoint.
    const Pose2 end = a.planned.tour.legs[0].point_at(a.planned.tour.length_m());
    EXPECT_NEAR(std::hypot(end.x - pts[a.planned.tour.order[0]].x(), end.y - pts[a.planned.tour.order[0]].y()), 0.0, 1e-6);
  }
}

TEST(ClusterFleet, BadCounts) {
  const std::vector<Vec2> pts = {{0, 0}, {1000, 0}, {0, 1000}};
  EXPECT_THROW(plan_cluster_fleet(pts, 0, params("dp")), Error);
  EXPECT_THROW(plan_cluster_fleet(pts, 4, params("dp")), Error);
}
