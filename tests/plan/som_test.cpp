// Algorithm 2's SOM tour: every waypoint visited once, within δ, p₁ exactly,
// deterministic for a seed, and the natural order on points of a circle.
#include "vantage/plan/trajectory/som.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "trajectory_support.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/rng.hpp"

using namespace vantage;
using namespace vantage::plan::trajectory;

namespace {

void expect_valid(const std::vector<Vec3> &pts, const SomTour &t,
                  double delta) {
  ASSERT_EQ(t.order.size(), pts.size());
  ASSERT_EQ(t.visit.size(), pts.size());
  EXPECT_EQ(t.order[0], 0u);
  std::vector<std::size_t> sorted = t.order;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i)
    ASSERT_EQ(sorted[i], i) << "order is a permutation";
  EXPECT_EQ(t.visit[0], pts[0]) << "p1 exactly";
  for (std::size_t k = 0; k < pts.size(); ++k)
    EXPECT_LE((t.visit[k] - pts[t.order[k]]).norm(), delta * (1 + 1e-9))
        << "visit " << k;
}

double loop_length(const std::vector<Vec3> &v) {
  double len = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i)
    len += (v[(i + 1) % v.size()] - v[i]).norm();
  return len;
}

} // namespace

TEST(Som, VisitsEveryWaypointWithinDeltaAndP1Exactly) {
  const std::vector<Vec3> pts = test::random_points(11, 40, 400, 60);
  for (double delta : {0.0, 5.0, 25.0}) {
    SomParams prm;
    prm.delta_m = delta;
    const SomTour t = som_tour(pts, prm);
    expect_valid(pts, t, delta);
    EXPECT_GE(t.epochs, 1);
    EXPECT_LE(t.epochs, prm.max_epochs);
  }
  // A larger δ lets the loop cut corners: not longer than the δ = 0 loop by
  // more than noise.
  SomParams p0, p25;
  p25.delta_m = 25.0;
  EXPECT_LT(loop_length(som_tour(pts, p25).visit),
            loop_length(som_tour(pts, p0).visit));
}

TEST(Som, DeterministicForASeed) {
  const std::vector<Vec3> pts = test::random_points(4, 30, 300, 40);
  SomParams a;
  a.delta_m = 3.0;
  a.seed = 17;
  const SomTour t1 = som_tour(pts, a), t2 = som_tour(pts, a);
  EXPECT_EQ(t1.order, t2.order);
  for (std::size_t k = 0; k < t1.visit.size(); ++k)
    EXPECT_EQ(t1.visit[k], t2.visit[k]);
  // Other seeds give valid tours too.
  for (std::uint64_t s : {2u, 3u, 99u}) {
    a.seed = s;
    expect_valid(pts, som_tour(pts, a), 3.0);
  }
}

TEST(Som, PointsOnACircleAreVisitedAroundIt) {
  const int n = 24;
  Rng rng(5);
  // Circle points in a shuffled input order (p1 is one of them), with a little
  // height variation.
  std::vector<int> slot(n);
  for (int i = 0; i < n; ++i)
    slot[i] = i;
  for (int i = n - 1; i > 0; --i)
    std::swap(slot[i], slot[rng.below(static_cast<std::size_t>(i) + 1)]);
  std::vector<Vec3> pts;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * slot[i] / n;
    pts.emplace_back(100 * std::cos(a), 100 * std::sin(a),
                     30 + 2 * std::sin(3 * a));
  }
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    SomParams prm;
    prm.seed = seed;
    const SomTour t = som_tour(pts, prm);
    expect_valid(pts, t, 0.0);
    // Consecutive visits are neighbours on the circle, all in one direction.
    const int dir = (slot[t.order[1]] - slot[t.order[0]] + n) % n;
    EXPECT_TRUE(dir == 1 || dir == n - 1) << "seed " << seed;
    for (int k = 0; k < n; ++k)
      EXPECT_EQ((slot[t.order[(k + 1) % n]] - slot[t.order[k]] + n) % n, dir)
          << "seed " << seed << " step " << k;
  }
}

TEST(Som, SmallInputsAndBadParams) {
  EXPECT_TRUE(som_tour({}, {}).order.empty());
  const SomTour one = som_tour({Vec3(1, 2, 3)}, {});
  EXPECT_EQ(one.order, std::vector<std::size_t>{0});
  const SomTour three =
      som_tour({Vec3(0, 0, 0), Vec3(10, 0, 0), Vec3(0, 10, 0)}, {});
  expect_valid({Vec3(0, 0, 0), Vec3(10, 0, 0), Vec3(0, 10, 0)}, three, 0.0);
  SomParams bad;
  bad.delta_m = -1;
  try {
    som_tour({Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY()}, bad);
    ADD_FAILURE() << "negative delta accepted";
  } catch (const Error &e) {
    EXPECT_EQ(e.exit_code(), 1);
    EXPECT_NE(std::string(e.what()).find("`delta`"), std::string::npos);
  }
  EXPECT_THROW(som_tour({Vec3::Zero(), Vec3(NAN, 0, 0), Vec3::UnitY()}, {}),
               Error);
}
