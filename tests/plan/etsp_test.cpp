// The ETSP order: a permutation, optimal where the optimum is known in closed form, within a few
// per cent of TSPLIB's proven optima, deterministic.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "vantage/core/error.hpp"
#include "vantage/core/rng.hpp"
#include "vantage/io/tsplib.hpp"
#include "vantage/plan/tour/etsp.hpp"

using vantage::Rng;
using vantage::Vec2;
using namespace vantage::plan::tour;

namespace {

void shuffle(std::vector<Vec2>& p, std::uint64_t seed) {
  Rng rng(seed);  // Fisher–Yates with the project's Rng (std::shuffle's draws vary)
  for (std::size_t k = p.size() - 1; k > 0; --k) std::swap(p[k], p[rng.below(k + 1)]);
}

bool is_permutation(std::vector<std::size_t> order, std::size_t n) {
  std::sort(order.begin(), order.end());
  for (std::size_t k = 0; k < order.size(); ++k)
    if (order[k] != k) return false;
  return order.size() == n;
}

const std::string kTsplib = std::string(VANTAGE_SHARED_DATA) + "/tsplib";

}  // namespace

TEST(Etsp, PointsOnACircleAreTouredAsTheInscribedPolygon) {
  // The convex polygon is the unique optimal tour of points in convex position.
  const int n = 40;
  const double r = 100.0;
  std::vector<Vec2> p;
  for (int k = 0; k < n; ++k) p.emplace_back(r * std::cos(2 * M_PI * k / n), r * std::sin(2 * M_PI * k / n));
  shuffle(p, 7);
  const EtspTour t = etsp_tour(p);
  ASSERT_TRUE(is_permutation(t.order, p.size()));
  EXPECT_EQ(t.order.front(), 0u);
  EXPECT_NEAR(t.length_m, n * 2 * r * std::sin(M_PI / n), 1e-9);
  EXPECT_NEAR(t.length_m, tour_length(p, t.order, true), 1e-9);
}

TEST(Etsp, GridToursUseOnlyUnitLegs) {
  // 3 × 4 points 10 m apart: a closed tour needs 12 legs of at least 10 m and one of exactly
  // 12 × 10 m exists (an even number of points); an open path needs 11.
  std::vector<Vec2> p;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 4; ++i) p.emplace_back(10.0 * i, 10.0 * j);
  shuffle(p, 3);
  EXPECT_NEAR(etsp_tour(p).length_m, 120.0, 1e-9);
  EtspOptions open;
  open.closed = false;
  const EtspTour t = etsp_tour(p, open);
  ASSERT_TRUE(is_permutation(t.order, p.size()));
  EXPECT_NEAR(t.length_m, 110.0, 1e-9);
  EXPECT_NEAR(t.length_m, tour_length(p, t.order, false), 1e-9);
}

TEST(Etsp, OpenPathOnALineRunsEndToEnd) {
  std::vector<Vec2> p;
  for (int i = 0; i < 30; ++i) p.emplace_back(3.0 * i, 0.5 * i);
  shuffle(p, 1);
  EtspOptions open;
  open.closed = false;
  const EtspTour t = etsp_tour(p, open);
  EXPECT_NEAR(t.length_m, 29 * std::hypot(3.0, 0.5), 1e-9);
  const double y0 = p[t.order.front()].y(), y1 = p[t.order.back()].y();
  EXPECT_NEAR(std::min(y0, y1), 0.0, 1e-12);
  EXPECT_NEAR(std::max(y0, y1), 14.5, 1e-12);
}

TEST(Etsp, SmallInputsAreExactAndDeterministic) {
  EXPECT_TRUE(etsp_tour({}).order.empty());
  EXPECT_EQ(etsp_tour({Vec2(1, 1)}).order, std::vector<std::size_t>{0});
  EXPECT_NEAR(etsp_tour({Vec2(0, 0), Vec2(3, 4)}).length_m, 5.0, 1e-12);  // no way back for 2 points
  // Four corners given crosswise: the exact search uncrosses them.
  EXPECT_NEAR(etsp_tour({Vec2(0, 0), Vec2(1, 1), Vec2(1, 0), Vec2(0, 1)}).length_m, 4.0, 1e-12);
  Rng rng(9);
  std::vector<Vec2> p;
  for (int i = 0; i < 300; ++i) p.emplace_back(rng.uniform(0, 1000), rng.uniform(0, 1000));
  const EtspTour a = etsp_tour(p), b = etsp_tour(p);
  EXPECT_EQ(a.order, b.order);
  ASSERT_TRUE(is_permutation(a.order, p.size()));
  EtspOptions none;
  none.kicks = 0;
  EXPECT_LE(a.length_m, etsp_tour(p, none).length_m);
}

TEST(Etsp, BadInputIsAnError) {
  EXPECT_THROW(etsp_tour({Vec2(0, 0), Vec2(NAN, 1), Vec2(2, 2)}), vantage::Error);
  EtspOptions bad;
  bad.neighbours = 1;
  EXPECT_THROW(etsp_tour({Vec2(0, 0), Vec2(1, 1)}, bad), vantage::Error);
}

TEST(Etsp, TsplibInstancesWithinFivePercentOfTheOptimum) {
  if (!std::filesystem::exists(kTsplib + "/optima.txt")) GTEST_SKIP() << "shared data absent";
  const auto optima = vantage::io::read_tsplib_optima(kTsplib + "/optima.txt");
  for (const char* name : {"eil51", "berlin52"}) {
    const vantage::io::TsplibInstance inst = vantage::io::read_tsplib(kTsplib + "/" + name + ".tsp");
    EXPECT_EQ(inst.name, name);
    const std::vector<Vec2>& pts = inst.points;
    ASSERT_TRUE(optima.count(name)) << name;
    const EtspTour t = etsp_tour(pts);
    ASSERT_TRUE(is_permutation(t.order, pts.size()));
    const long len = vantage::io::tsplib_length(pts, t.order);
    EXPECT_GE(len, optima.at(name)) << name;  // a proven optimum: never beaten
    EXPECT_LE(len, 1.05 * optima.at(name)) << name;
  }
}
