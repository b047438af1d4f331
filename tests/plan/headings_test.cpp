// Headings of a Dubins tour for a fixed order: the alternating algorithm and the DP baseline.
#include "vantage/plan/tour/headings.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "vantage/core/error.hpp"
#include "vantage/core/rng.hpp"

using namespace vantage;
using namespace vantage::plan::tour;

namespace {
std::vector<std::size_t> identity(std::size_t n) {
  std::vector<std::size_t> o(n);
  std::iota(o.begin(), o.end(), 0);
  return o;
}
}  // namespace

TEST(Headings, DpIsNeverLongerThanAlternatingOnTheSameOrder) {
  Rng rng(7);
  for (int trial = 0; trial < 12; ++trial) {
    const std::size_t n = 3 + static_cast<std::size_t>(trial);
    std::vector<Vec2> pts;
    for (std::size_t k = 0; k < n; ++k) pts.emplace_back(rng.uniform(0, 600), rng.uniform(0, 600));
    for (bool closed : {false, true})
      for (int headings : {4, 16}) {
        const auto order = identity(n);
        const HeadedTour aa = alternating_headings(pts, order, 50.0, closed);
        const HeadedTour dp = dp_headings(pts, order, 50.0, headings, closed);
        EXPECT_LE(dp.length_m, aa.length_m + 1e-9) << "n " << n << " closed " << closed << " headings " << headings;
        // The reported lengths are the legs' Dubins lengths, recomputed independently.
        EXPECT_NEAR(dp.length_m, dubins_tour_length(pts, dp, 50.0, closed), 1e-9 * dp.length_m);
        EXPECT_NEAR(aa.length_m, dubins_tour_length(pts, aa, 50.0, closed), 1e-9 * aa.length_m);
      }
  }
}

TEST(Headings, AlternatingLegsAreStraightEveryOtherLeg) {
  const std::vector<Vec2> pts{{0, 0}, {300, 0}, {300, 300}, {0, 300}};
  const HeadedTour aa = alternating_headings(pts, identity(4), 20.0, true);
  // Legs 0→1 and 2→3 are straight: their Dubins length is the distance.
  EXPECT_NEAR(shortest_dubins_path({0, 0, aa.theta[0]}, {300, 0, aa.theta[1]}, 20.0).length(), 300.0, 1e-9);
  EXPECT_NEAR(shortest_dubins_path({300, 300, aa.theta[2]}, {0, 300, aa.theta[3]}, 20.0).length(), 300.0, 1e-9);
}

TEST(Headings, SquareMuchLargerThanTheTurnRadiusFliesAboutItsPerimeter) {
  const double side = 10'000.0, rho = 10.0;
  const std::vector<Vec2> pts{{0, 0}, {side, 0}, {side, side}, {0, side}};
  const HeadedTour dp = dp_headings(pts, identity(4), rho, 16, true);
  const double perimeter = 4 * side;
  EXPECT_GE(dp.length_m, perimeter - 1e-6);  // a Dubins leg is never shorter than the chord
  // Four quarter turns at most cost a few ρ each.
  EXPECT_LT(dp.length_m - perimeter, 4 * 2 * M_PI * rho);
  EXPECT_LT(dp.length_m / perimeter - 1.0, 1e-2);
}

TEST(Headings, PointsCloserThanTwoRadiiCostAtLeastAFullTurn) {
  // A closed curve turns through 2π in all; at curvature ≤ 1/ρ that takes at least 2πρ of
  // length, far more than the 2ρ perimeter of this square of side ρ/2.
  const double rho = 40.0;
  const std::vector<Vec2> pts{{0, 0}, {rho / 2, 0}, {rho / 2, rho / 2}, {0, rho / 2}};
  const HeadedTour dp = dp_headings(pts, identity(4), rho, 16, true);
  EXPECT_GE(dp.length_m, 2 * M_PI * rho - 1e-6);
  EXPECT_LT(dp.length_m, 4 * (2 * M_PI * rho + rho));  // each leg at most a loop and the chord
}

TEST(Headings, BadInputIsRefused) {
  const std::vector<Vec2> pts{{0, 0}, {10, 0}};
  EXPECT_THROW(alternating_headings(pts, identity(2), 0.0, true), Error);
  EXPECT_THROW(dp_headings(pts, identity(2), 5.0, 0, true), Error);
  EXPECT_THROW(dp_headings(pts, {0}, 5.0, 8, true), Error);
}
