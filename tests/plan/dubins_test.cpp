// Dubins paths: the sampled path ends at the target, the optimum is each of the six words
// somewhere, and the length matches closed-form cases, the known bounds and (when installed) OMPL.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "vantage/core/error.hpp"
#include "vantage/core/rng.hpp"
#include "vantage/plan/tour/dubins.hpp"

#ifdef VANTAGE_HAVE_OMPL
#include <ompl/base/spaces/DubinsStateSpace.h>
#endif

using vantage::Rng;
using namespace vantage::plan::tour;

namespace {

double angle_gap(double a, double b) {
  const double d = std::remainder(a - b, 2.0 * M_PI);
  return std::abs(d);
}

// A random pair: half of them within a few ρ (where the CCC words live), half far apart.
struct Pair {
  Pose2 a, b;
  double rho;
};
Pair random_pair(Rng& rng, std::size_t k) {
  Pair p;
  p.rho = rng.uniform(0.5, 20.0);
  const double reach = (k % 2 == 0 ? 3.0 : 30.0) * p.rho;
  p.a = {rng.uniform(-reach, reach), rng.uniform(-reach, reach), rng.uniform(-M_PI, 3.0 * M_PI)};
  p.b = {rng.uniform(-reach, reach), rng.uniform(-reach, reach), rng.uniform(-M_PI, 3.0 * M_PI)};
  return p;
}

}  // namespace

TEST(Dubins, SampledPathEndsAtTheTargetAndEveryWordIsOptimalSomewhere) {
  Rng rng(11);
  std::array<int, 6> seen{};
  for (std::size_t k = 0; k < 10000; ++k) {
    const Pair pr = random_pair(rng, k);
    const DubinsPath path = shortest_dubins_path(pr.a, pr.b, pr.rho);
    ++seen[static_cast<int>(path.word)];
    EXPECT_NEAR(path.length(), dubins_length(pr.a, pr.b, pr.rho), 1e-12 * (1.0 + path.length()));
    for (double seg : path.segment_m) {
      EXPECT_GE(seg, 0.0);
      EXPECT_LT(seg, 2.0 * M_PI * pr.rho + path.length());
    }
    const auto samples = path.sample(0.37 * pr.rho);
    ASSERT_GE(samples.size(), 2u);
    const Pose2 end = samples.back().pose;
    const Pose2 at = path.point_at(path.length());
    for (const Pose2& e : {end, at}) {
      ASSERT_NEAR(e.x, pr.b.x, 1e-6) << k << " " << to_string(path.word);
      ASSERT_NEAR(e.y, pr.b.y, 1e-6) << k << " " << to_string(path.word);
      ASSERT_LT(angle_gap(e.theta, pr.b.theta), 1e-6) << k << " " << to_string(path.word);
    }
    EXPECT_DOUBLE_EQ(samples.back().s, path.length());
    EXPECT_NEAR(samples.front().pose.x, pr.a.x, 1e-12 * (1 + std::abs(pr.a.x)));
    // Consecutive samples are at most one step apart along the path, so at most that far in XY.
    for (std::size_t i = 1; i < samples.size(); ++i) {
      const double chord = std::hypot(samples[i].pose.x - samples[i - 1].pose.x, samples[i].pose.y - samples[i - 1].pose.y);
      ASSERT_LE(chord, samples[i].s - samples[i - 1].s + 1e-9);
    }
  }
  for (int w = 0; w < 6; ++w) EXPECT_GT(seen[w], 10) << to_string(static_cast<DubinsWord>(w)) << " never optimal";
}

TEST(Dubins, StraightAheadIsTheEuclideanDistance) {
  const double th = 0.7;
  const Pose2 a{1.0, 2.0, th}, b{1.0 + 100.0 * std::cos(th), 2.0 + 100.0 * std::sin(th), th};
  const DubinsPath path = shortest_dubins_path(a, b, 10.0);
  EXPECT_NEAR(path.length(), 100.0, 1e-9);
  EXPECT_NEAR(path.segment_m[1], 100.0, 1e-9);
  EXPECT_EQ(segment_kinds(path.word)[1], SegmentKind::kStraight);
  for (const DubinsSample& s : path.sample(7.0)) EXPECT_FALSE(s.on_arc() && s.s > 0.0 && s.s < 100.0 - 1e-9);
}

TEST(Dubins, UTurnInPlaceIsSevenThirdsPiRho) {
  // Same point, heading reversed: CSC needs two 3π/2 arcs and 2ρ straight ((3π + 2)ρ), the CCC
  // word turns 60°, −300°, 60°: 7π/3·ρ, shorter.
  const double rho = 4.0;
  const DubinsPath path = shortest_dubins_path({5, -3, 1.0}, {5, -3, 1.0 + M_PI}, rho);
  EXPECT_NEAR(path.length(), 7.0 * M_PI / 3.0 * rho, 1e-9);
  EXPECT_TRUE(path.word == DubinsWord::kRLR || path.word == DubinsWord::kLRL) << to_string(path.word);
  EXPECT_NEAR(path.segment_m[0], M_PI / 3.0 * rho, 1e-9);
  EXPECT_NEAR(path.segment_m[1], 5.0 * M_PI / 3.0 * rho, 1e-9);
}

TEST(Dubins, FarPairsLieBetweenTheEuclideanDistanceAndItsKnownBound) {
  // Savla, Frazzoli & Bullo, "Traveling salesperson problems for the Dubins vehicle" (IEEE TAC
  // 2008): for ‖b − a‖ ≥ 4ρ the Dubins length is at most ‖b − a‖ + κπρ with κ < 2.658; no path
  // is shorter than the straight line.
  Rng rng(5);
  double worst = 0.0;
  for (int k = 0; k < 10000; ++k) {
    const double rho = rng.uniform(1.0, 10.0);
    const double dist = rng.uniform(4.0, 200.0) * rho, dir = rng.uniform(0.0, 2.0 * M_PI);
    const Pose2 a{rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(0, 2 * M_PI)};
    const Pose2 b{a.x + dist * std::cos(dir), a.y + dist * std::sin(dir), rng.uniform(0, 2 * M_PI)};
    const double len = dubins_length(a, b, rho);
    EXPECT_GE(len, dist - 1e-9);
    EXPECT_LE(len, dist + 2.658 * M_PI * rho);
    worst = std::max(worst, (len - dist) / (M_PI * rho));
  }
  // Headings pointing away from each other cost two half-turns: about 2πρ over the distance,
  // which the sample must come near for the upper bound to mean something (κ ≈ 2.657 itself is
  // reached only near ‖b − a‖ = 4ρ).
  EXPECT_GT(worst, 1.9) << "the sample never came near the worst case; the bound was not exercised";
}

TEST(Dubins, BadRadiusOrStepIsAnError) {
  EXPECT_THROW(dubins_length({}, {1, 0, 0}, 0.0), vantage::Error);
  EXPECT_THROW(shortest_dubins_path({}, {1, 0, 0}, -1.0), vantage::Error);
  EXPECT_THROW(shortest_dubins_path({}, {1, 0, 0}, NAN), vantage::Error);
  EXPECT_THROW(shortest_dubins_path({}, {1, 0, 0}, 1.0).sample(0.0), vantage::Error);
}

TEST(Dubins, LengthsEqualOmplsDubinsStateSpace) {
#ifndef VANTAGE_HAVE_OMPL
  GTEST_SKIP() << "OMPL not found at configure time";
#else
  Rng rng(2024);
  for (std::size_t k = 0; k < 100000; ++k) {
    const Pair pr = random_pair(rng, k);
    ompl::base::DubinsStateSpace space(pr.rho);
    ompl::base::State* s1 = space.allocState();
    ompl::base::State* s2 = space.allocState();
    s1->as<ompl::base::SE2StateSpace::StateType>()->setXY(pr.a.x, pr.a.y);
    s1->as<ompl::base::SE2StateSpace::StateType>()->setYaw(pr.a.theta);
    s2->as<ompl::base::SE2StateSpace::StateType>()->setXY(pr.b.x, pr.b.y);
    s2->as<ompl::base::SE2StateSpace::StateType>()->setYaw(pr.b.theta);
    const double theirs = space.distance(s1, s2);
    space.freeState(s1);
    space.freeState(s2);
    ASSERT_NEAR(dubins_length(pr.a, pr.b, pr.rho), theirs, 1e-9 * theirs) << k;
  }
#endif
}
