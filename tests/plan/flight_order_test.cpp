// The flight order of generated waypoints: a permutation, optimal where the answer is obvious.
#include <gtest/gtest.h>

#include <algorithm>

#include "vantage/core/rng.hpp"
#include "vantage/plan/fill_gaps.hpp"
#include "vantage/plan/flight_order.hpp"

using vantage::Rng;
using vantage::Vec3;

namespace {
std::vector<Vec3> in_order(const std::vector<Vec3>& p, const std::vector<std::size_t>& order) {
  std::vector<Vec3> out;
  for (auto k : order) out.push_back(p[k]);
  return out;
}
}  // namespace

TEST(FlightOrder, PointsOnALineAreVisitedAlongIt) {
  const std::vector<Vec3> p{{30, 0, 5}, {10, 0, 5}, {0, 0, 5}, {40, 0, 5}, {20, 0, 5}};
  const auto order = vantage::plan::flight_order(p);
  EXPECT_EQ(order, (std::vector<std::size_t>{2, 1, 4, 0, 3}));
  EXPECT_DOUBLE_EQ(vantage::plan::route_length(in_order(p, order), false), 40.0);
}

TEST(FlightOrder, ShuffledGridBecomesAnOpenTourOfMinimalLength) {
  // A 6 x 6 grid, 10 m apart: any open tour has at least 35 legs of 10 m.
  std::vector<Vec3> p;
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i < 6; ++i) p.emplace_back(10.0 * i, 10.0 * j, 50.0);
  // Fisher–Yates with the project's Rng (std::shuffle's draws are implementation-defined).
  Rng rng(3);
  for (std::size_t k = p.size() - 1; k > 0; --k) std::swap(p[k], p[rng.below(k + 1)]);
  const auto order = vantage::plan::flight_order(p);
  std::vector<std::size_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 0; k < sorted.size(); ++k) ASSERT_EQ(sorted[k], k);
  const double len = vantage::plan::route_length(in_order(p, order), false);
  EXPECT_GE(len, 350.0 - 1e-9);
  // The ETSP open path on a grid: within 3 % of the optimum (the shuffled order is ~7x; the
  // nearest neighbour + 2-opt order it replaced was allowed 10 %).
  EXPECT_LE(len, 360.0) << len;
  EXPECT_EQ(vantage::plan::flight_order(p), order) << "deterministic";
  // Flown from the end nearer the south-west corner (0, 0); a path's ends need not be corners.
  EXPECT_LE(p[order.front()].head<2>().norm(), p[order.back()].head<2>().norm());
}

TEST(FlightOrder, APermutationOfTheInputGivesTheSamePath) {
  // 60 random points: the path depends on the set only, so every shuffle flies the same points
  // in the same sequence.
  Rng rng(11);
  std::vector<Vec3> p;
  for (int k = 0; k < 60; ++k) p.emplace_back(rng.uniform(0, 500), rng.uniform(0, 300), rng.uniform(20, 60));
  const std::vector<Vec3> ref = in_order(p, vantage::plan::flight_order(p));
  for (int s = 0; s < 4; ++s) {
    for (std::size_t k = p.size() - 1; k > 0; --k) std::swap(p[k], p[rng.below(k + 1)]);
    EXPECT_EQ(in_order(p, vantage::plan::flight_order(p)), ref) << "shuffle " << s;
  }
}
