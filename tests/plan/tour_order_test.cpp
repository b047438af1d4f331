// The flight order of generated waypoints: a permutation, optimal where the answer is obvious,
// the library's one ETSP solver's open path, flown from the end nearer the south-west corner.
#include <gtest/gtest.h>

#include <algorithm>

#include "vantage/core/rng.hpp"
#include "vantage/plan/fill_gaps.hpp"
#include "vantage/plan/tour/etsp.hpp"
#include "vantage/plan/tour_order.hpp"

using vantage::Rng;
using vantage::Vec3;

namespace {
std::vector<Vec3> in_order(const std::vector<Vec3>& p, const std::vector<std::size_t>& order) {
  std::vector<Vec3> out;
  for (auto k : order) out.push_back(p[k]);
  return out;
}
}  // namespace

TEST(TourOrder, PointsOnALineAreVisitedAlongIt) {
  const std::vector<Vec3> p{{30, 0, 5}, {10, 0, 5}, {0, 0, 5}, {40, 0, 5}, {20, 0, 5}};
  const auto order = vantage::plan::short_tour_order(p);
  EXPECT_EQ(order, (std::vector<std::size_t>{2, 1, 4, 0, 3}));
  EXPECT_DOUBLE_EQ(vantage::plan::route_length(in_order(p, order), false), 40.0);
}

TEST(TourOrder, ShuffledGridBecomesAnOpenTourOfMinimalLength) {
  // A 6 x 6 grid, 10 m apart: any open tour has at least 35 legs of 10 m.
  std::vector<Vec3> p;
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i < 6; ++i) p.emplace_back(10.0 * i, 10.0 * j, 50.0);
  // Fisher–Yates with the project's Rng (std::shuffle's draws are implementation-defined).
  Rng rng(3);
  for (std::size_t k = p.size() - 1; k > 0; --k) std::swap(p[k], p[rng.below(k + 1)]);
  const auto order = vantage::plan::short_tour_order(p);
  std::vector<std::size_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 0; k < sorted.size(); ++k) ASSERT_EQ(sorted[k], k);
  const double len = vantage::plan::route_length(in_order(p, order), false);
  EXPECT_GE(len, 350.0 - 1e-9);
  // The ETSP search on a grid: within 3 % of the optimum (the shuffled order is ~7x; the nearest
  // neighbour + 2-opt order this replaced was only held to 10 %).
  EXPECT_LE(len, 360.0) << len;
  EXPECT_EQ(vantage::plan::short_tour_order(p), order) << "deterministic";
}

TEST(TourOrder, IsTheOpenEtspPathFromItsSouthWestEnd) {
  // 300 random points: the order has the length of etsp_tour's open path (the one solver) and
  // starts at whichever of its two ends is nearer the corner of the bounds.
  Rng rng(11);
  std::vector<Vec3> p;
  std::vector<vantage::Vec2> xy;
  for (int k = 0; k < 300; ++k) {
    p.emplace_back(rng.uniform(100, 900), rng.uniform(-400, 400), 60.0);
    xy.emplace_back(p.back().x(), p.back().y());
  }
  const auto order = vantage::plan::short_tour_order(p);
  vantage::plan::tour::EtspOptions open;
  open.closed = false;
  const auto etsp = vantage::plan::tour::etsp_tour(xy, open);
  EXPECT_NEAR(vantage::plan::route_length(in_order(p, order), false), etsp.length_m, 1e-6 * etsp.length_m);
  vantage::Vec2 corner = xy[0];
  for (const auto& q : xy) corner = corner.cwiseMin(q);
  const auto d = [&](std::size_t k) { return (xy[k] - corner).norm(); };
  EXPECT_TRUE(order.front() == etsp.order.front() || order.front() == etsp.order.back());
  EXPECT_LE(d(order.front()), d(order.back()));
  // A cancelled budget still gives a permutation (the search's order so far).
  const vantage::Budget cancelled = vantage::Budget::cancellable();
  cancelled.cancel();
  std::vector<std::size_t> cut = vantage::plan::short_tour_order(p, cancelled);
  std::sort(cut.begin(), cut.end());
  for (std::size_t k = 0; k < cut.size(); ++k) ASSERT_EQ(cut[k], k);
}
