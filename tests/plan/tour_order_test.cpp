// The flight order of generated waypoints: a permutation, optimal where the answer is obvious.
#include <gtest/gtest.h>

#include <algorithm>

#include "vantage/core/rng.hpp"
#include "vantage/plan/fill_gaps.hpp"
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
  // Nearest neighbour + 2-opt on a grid: within 10 % of the optimum (the shuffled order is ~7x).
  EXPECT_LE(len, 385.0) << len;
  EXPECT_EQ(vantage::plan::short_tour_order(p), order) << "deterministic";
}
