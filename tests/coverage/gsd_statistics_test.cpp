// The GSD order statistics by selection against their definition on the sorted values: the same
// element for the minimum, maximum, median (index n/2) and p95 (index ceil(0.95 n) − 1), for every
// size from 1 up, with ties, and the mean as an exact sum.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "vantage/core/rng.hpp"
#include "vantage/coverage/metrics.hpp"

using namespace vantage;

TEST(GsdStatistics, SelectionGivesTheSortedDefinition) {
  Rng rng(3);
  for (std::size_t n : {1u, 2u, 3u, 4u, 5u, 19u, 20u, 21u, 100u, 1001u, 65536u}) {
    for (int ties = 0; ties < 2; ++ties) {
      std::vector<float> g(n);
      for (auto& v : g) v = ties ? static_cast<float>(std::floor(rng.uniform(0, 8))) : static_cast<float>(rng.uniform(0.5, 9.0));
      std::vector<float> sorted = g;
      std::sort(sorted.begin(), sorted.end());
      coverage::CoverageMetrics m;
      coverage::set_gsd_statistics(g, m);
      SCOPED_TRACE(testing::Message() << "n " << n << " ties " << ties);
      EXPECT_EQ(m.gsd_min_cm, sorted.front());
      EXPECT_EQ(m.gsd_max_cm, sorted.back());
      EXPECT_EQ(m.gsd_median_cm, sorted[n / 2]);
      EXPECT_EQ(m.gsd_p95_cm, sorted[std::min(n - 1, static_cast<std::size_t>(std::ceil(0.95 * n)) - 1)]);
      double sum = 0;
      for (float v : sorted) sum += v;
      EXPECT_NEAR(m.gsd_mean_cm, sum / n, 1e-9 * sum);
    }
  }
}
