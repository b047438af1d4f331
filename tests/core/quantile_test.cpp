#include "vantage/core/quantile.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

using vantage::median_index;
using vantage::nearest_rank_index;
using vantage::select_in_place;

// Nearest rank in integers: the least rank r (1-based) with r / n ≥ 95 / 100.
TEST(Quantile, NearestRankMatchesTheIntegerDefinition) {
  for (std::size_t n = 1; n <= 200000; ++n) {
    const std::size_t rank = (95 * n + 99) / 100;
    ASSERT_EQ(nearest_rank_index(n, 0.95), rank - 1) << n;
    ASSERT_EQ(nearest_rank_index(n, 1.0), n - 1) << n;
  }
  EXPECT_EQ(nearest_rank_index(100, 0.95), 94u);  // the 95th of 100
  EXPECT_EQ(nearest_rank_index(12, 0.95), 11u);   // 11.4 → the 12th
  EXPECT_EQ(nearest_rank_index(1, 0.95), 0u);
}

TEST(Quantile, SelectionGivesTheSortedValue) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  for (std::size_t n : {1u, 2u, 12u, 19u, 20u, 31u, 1000u}) {
    std::vector<double> v(n);
    for (auto& x : v) x = u(rng);
    std::vector<double> sorted = v;
    std::sort(sorted.begin(), sorted.end());
    std::vector<double> a = v, b = v;
    EXPECT_EQ(select_in_place(a, nearest_rank_index(n, 0.95)), sorted[nearest_rank_index(n, 0.95)]) << n;
    EXPECT_EQ(select_in_place(b, median_index(n)), sorted[n / 2]) << n;
    // At least 95 % of the values are ≤ the p95, fewer than 95 % are < it.
    const double p95 = sorted[nearest_rank_index(n, 0.95)];
    const auto le = std::count_if(v.begin(), v.end(), [&](double x) { return x <= p95; });
    const auto lt = std::count_if(v.begin(), v.end(), [&](double x) { return x < p95; });
    EXPECT_GE(100 * le, static_cast<std::int64_t>(95 * n)) << n;
    EXPECT_LT(100 * lt, static_cast<std::int64_t>(95 * n)) << n;
  }
}
