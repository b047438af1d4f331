// Dubins tours through δ-neighbourhoods (DTSPN): the DP over candidate poses in each waypoint's
// disc. Checked against dp_headings (δ = 0 and never longer), against closed-form tours (a
// stadium through two discs, a square), against brute force over the same candidates, and for
// staying within δ.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numeric>

#include "vantage/core/error.hpp"
#include "vantage/core/rng.hpp"
#include "vantage/plan/tour/headings.hpp"

using namespace vantage;
using namespace vantage::plan::tour;

namespace {

std::vector<std::size_t> identity(std::size_t n) {
  std::vector<std::size_t> o(n);
  std::iota(o.begin(), o.end(), 0);
  return o;
}

std::vector<Vec2> random_points(Rng& rng, std::size_t n, double side) {
  std::vector<Vec2> p;
  for (std::size_t k = 0; k < n; ++k) p.emplace_back(rng.uniform(0, side), rng.uniform(0, side));
  return p;
}

double max_offset(const std::vector<Vec2>& pts, const NeighbourhoodTour& t) {
  double worst = 0.0;
  for (std::size_t k = 0; k < t.order.size(); ++k)
    worst = std::max(worst, std::hypot(t.poses[k].x - pts[t.order[k]].x(), t.poses[k].y - pts[t.order[k]].y()));
  return worst;
}

}  // namespace

TEST(Neighbourhoods, ZeroDeltaIsExactlyTheHeadingDp) {
  Rng rng(11);
  for (std::size_t n : {2, 5, 9})
    for (bool closed : {false, true}) {
      const auto pts = random_points(rng, n, 500.0);
      const HeadedTour dp = dp_headings(pts, identity(n), 40.0, 8, closed);
      const NeighbourhoodTour nb = dp_neighbourhoods(pts, identity(n), 40.0, 8, 0.0, 8, closed);
      EXPECT_EQ(nb.length_m, dp.length_m);
      EXPECT_TRUE(nb.exact);
      ASSERT_EQ(nb.poses.size(), n);
      for (std::size_t k = 0; k < n; ++k) {
        EXPECT_EQ(nb.poses[k].x, pts[k].x());
        EXPECT_EQ(nb.poses[k].y, pts[k].y());
        EXPECT_EQ(nb.poses[k].theta, dp.theta[k]);
      }
    }
}

TEST(Neighbourhoods, NeverLongerThanTheHeadingDpAndWithinDelta) {
  Rng rng(5);
  for (int trial = 0; trial < 8; ++trial) {
    const std::size_t n = 3 + static_cast<std::size_t>(trial);
    const auto pts = random_points(rng, n, 600.0);
    for (bool closed : {false, true})
      for (double delta : {5.0, 40.0}) {
        const HeadedTour dp = dp_headings(pts, identity(n), 50.0, 8, closed);
        const NeighbourhoodTour nb = dp_neighbourhoods(pts, identity(n), 50.0, 8, delta, 6, closed);
        EXPECT_LE(nb.length_m, dp.length_m) << "n " << n << " closed " << closed << " delta " << delta;
        EXPECT_LE(max_offset(pts, nb), delta * (1 + 1e-12));
        EXPECT_EQ(nb.order, identity(n));
        // The reported length is the poses' Dubins legs, recomputed independently.
        EXPECT_NEAR(nb.length_m, dubins_tour_length(nb, 50.0, closed), 1e-9 * nb.length_m);
      }
  }
}

TEST(Neighbourhoods, TwoDiscsAreLoopedByTheStadiumBetweenTheirNearSides) {
  // The shortest closed curve of curvature ≤ 1/ρ through two points D ≥ 2ρ apart is the
  // stadium with the points at its ends: 2(D − 2ρ) + 2πρ. With discs of radius δ the ends move
  // inwards by δ each, D → D − 2δ: each of the two straight legs is 2δ shorter. The DP has the
  // candidates for both (the headings ±90° and the boundary samples at 0 and 180°).
  const double d = 1000.0, rho = 50.0, delta = 30.0;
  const std::vector<Vec2> pts{{0, 0}, {d, 0}};
  const HeadedTour dp = dp_headings(pts, identity(2), rho, 16, true);
  EXPECT_NEAR(dp.length_m, 2 * (d - 2 * rho) + 2 * M_PI * rho, 1e-6);
  const NeighbourhoodTour nb = dp_neighbourhoods(pts, identity(2), rho, 16, delta, 8, true);
  EXPECT_NEAR(nb.length_m, 2 * (d - 2 * delta - 2 * rho) + 2 * M_PI * rho, 1e-6);
  EXPECT_NEAR(dp.length_m - nb.length_m, 4 * delta, 1e-6);
  EXPECT_LE(max_offset(pts, nb), delta * (1 + 1e-12));
}

TEST(Neighbourhoods, SquareCornersAreCutByTheDiscsDiagonalPoints) {
  // Bounds for the loop through discs of radius δ at the corners of a square of side S, in
  // order. Below: every Dubins leg is at least its chord, and the shortest closed polygon with
  // a vertex in each disc has them at the discs' inner diagonal points (the perimeter is convex
  // in the vertices, the discs are convex, and the symmetric point meets the optimality
  // conditions), so length ≥ 4(S − √2·δ). Above: those diagonal points are candidates (the
  // boundary sample at 45° of 8) with the uniform headings, so the DP is no longer than the
  // heading DP on the square shrunk to side S − √2·δ — nor than the heading DP on the square.
  const double side = 5000.0, rho = 20.0, delta = 25.0;
  const std::vector<Vec2> pts{{0, 0}, {side, 0}, {side, side}, {0, side}};
  const NeighbourhoodTour nb = dp_neighbourhoods(pts, identity(4), rho, 16, delta, 8, true);
  const double inner = side - std::sqrt(2.0) * delta, o = (side - inner) / 2;
  const std::vector<Vec2> shrunk{{o, o}, {side - o, o}, {side - o, side - o}, {o, side - o}};
  EXPECT_GE(nb.length_m, 4 * inner);
  EXPECT_LE(nb.length_m, dp_headings(shrunk, identity(4), rho, 16, true).length_m + 1e-6);
  EXPECT_LE(nb.length_m, dp_headings(pts, identity(4), rho, 16, true).length_m);
  EXPECT_LE(max_offset(pts, nb), delta * (1 + 1e-12));
  EXPECT_TRUE(nb.exact);
}

TEST(Neighbourhoods, BothSearchesMatchBruteForceOverTheSameCandidates) {
  // Every combination of the candidates (rebuilt here from the documented rule) for 4 waypoints:
  // the DP, which skips the pairs its lower bounds rule out, and the closed search's bounds must
  // find the same optimum, and the closed one must say it is exact.
  const double rho = 30.0, delta = 15.0;
  const int headings = 2, samples = 3;
  Rng rng(3);
  for (int trial = 0; trial < 4; ++trial) {
    const bool closed = trial % 2 == 1;
    const auto pts = random_points(rng, 4, 200.0);
    const std::size_t n = pts.size();
    std::vector<std::vector<Pose2>> cand(n);
    for (std::size_t k = 0; k < n; ++k) {
      const Vec2 c = pts[k], next = pts[(k + 1) % n], prev = pts[(k + n - 1) % n];
      for (int b = -1; b < samples; ++b) {
        const double phi = 2 * M_PI * b / samples;
        const Vec2 p = b < 0 ? c : Vec2(c + delta * Vec2(std::cos(phi), std::sin(phi)));
        for (int h = 0; h < headings; ++h) cand[k].push_back({p.x(), p.y(), 2 * M_PI * h / headings});
        if (closed || k + 1 < n) cand[k].push_back({p.x(), p.y(), std::atan2(next.y() - p.y(), next.x() - p.x())});
        if (closed || k > 0) cand[k].push_back({p.x(), p.y(), std::atan2(p.y() - prev.y(), p.x() - prev.x())});
      }
    }
    double brute = std::numeric_limits<double>::infinity();
    for (const Pose2& a : cand[0])
      for (const Pose2& b : cand[1])
        for (const Pose2& c : cand[2])
          for (const Pose2& d : cand[3])
            brute = std::min(brute, dubins_length(a, b, rho) + dubins_length(b, c, rho) + dubins_length(c, d, rho) +
                                        (closed ? dubins_length(d, a, rho) : 0.0));
    const NeighbourhoodTour nb = dp_neighbourhoods(pts, identity(n), rho, headings, delta, samples, closed);
    EXPECT_TRUE(nb.exact);
    EXPECT_NEAR(nb.length_m, brute, 1e-9 * brute);
  }
}

TEST(Neighbourhoods, PointsMuchCloserThanDeltaStayWithinTheirDiscs) {
  // Waypoints 1 m apart, δ = 10 m, ρ = 50 m: the discs overlap and every candidate lies in
  // several of them, but each pose must stay within δ of its own waypoint. A closed curve turns
  // through 2π, which takes at least 2πρ of length at curvature ≤ 1/ρ.
  const double rho = 50.0, delta = 10.0;
  const std::vector<Vec2> pts{{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 2}};
  for (bool closed : {false, true}) {
    const NeighbourhoodTour nb = dp_neighbourhoods(pts, identity(pts.size()), rho, 16, delta, 8, closed);
    EXPECT_LE(max_offset(pts, nb), delta * (1 + 1e-12));
    EXPECT_LE(nb.length_m, dp_headings(pts, identity(pts.size()), rho, 16, closed).length_m);
    if (closed) {
      EXPECT_GE(nb.length_m, 2 * M_PI * rho - 1e-6);
    }
  }
}

TEST(Neighbourhoods, BadInputIsRefused) {
  const std::vector<Vec2> pts{{0, 0}, {100, 0}};
  auto message = [&](double delta, int samples, int headings) {
    try {
      dp_neighbourhoods(pts, identity(2), 10.0, headings, delta, samples, true);
    } catch (const Error& e) {
      EXPECT_EQ(e.category(), ErrorCategory::kUsage);
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(-1.0, 8, 16), "`delta` must be ≥ 0 metres");
  EXPECT_EQ(message(NAN, 8, 16), "`delta` must be ≥ 0 metres");
  EXPECT_EQ(message(5.0, 0, 16), "`boundary_samples` must be at least 1");
  EXPECT_EQ(message(5.0, 8, 0), "`headings` must be at least 1");
  EXPECT_NO_THROW(dp_neighbourhoods(pts, identity(2), 10.0, 16, 0.0, 0, true));  // no samples needed at δ = 0
  EXPECT_THROW(dp_neighbourhoods(pts, {0}, 10.0, 16, 5.0, 8, true), Error);
}
