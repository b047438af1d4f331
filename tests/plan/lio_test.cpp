// LIO on the Bézier chain: the starting chain follows the chord bisectors, the
// optimisation never makes E(Γ) worse and does better on a random loop; G1 and
// the joints stay where they are.
#include "vantage/plan/trajectory/lio.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "trajectory_support.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/rng.hpp"
#include "vantage/plan/trajectory/som.hpp"

using namespace vantage;
using namespace vantage::plan::trajectory;

namespace {} // namespace

TEST(Lio, InitialChainFollowsTheChordBisectors) {
  const std::vector<Vec3> v = {Vec3(0, 0, 0), Vec3(30, 0, 0), Vec3(30, 30, 0),
                               Vec3(0, 30, 0)};
  const BezierChain c = initial_chain(v, true);
  ASSERT_EQ(c.curves(), 4u);
  // At (30, 0): chords +x then +y, the bisector points at 45°; tangents a third
  // of the chords.
  EXPECT_NEAR(c.joints[1].theta, M_PI / 4, 1e-12);
  EXPECT_NEAR(c.joints[1].psi, 0.0, 1e-12);
  EXPECT_NEAR(c.joints[1].l_in, 10.0, 1e-12);
  EXPECT_NEAR(c.joints[1].l_out, 10.0, 1e-12);
  // An open chain starts and ends along its chords; a steep climb is clamped to
  // 60°.
  const BezierChain o =
      initial_chain({Vec3(0, 0, 0), Vec3(1, 0, 10), Vec3(2, 0, 10)}, false);
  EXPECT_EQ(o.curves(), 2u);
  EXPECT_NEAR(o.joints[0].psi, M_PI / 3, 1e-12);
  EXPECT_NEAR(o.joints[2].theta, 0.0, 1e-12);
  EXPECT_NEAR(o.joints[2].psi, 0.0, 1e-12);
  // A loop of two turns across the chord instead of reversing on it.
  const BezierChain two = initial_chain({Vec3(0, 0, 0), Vec3(10, 0, 0)}, true);
  EXPECT_NEAR(std::abs(std::cos(two.joints[0].theta)), 0.0, 1e-12);
}

TEST(Lio, NeverSlowerAndFasterOnARandomLoop) {
  const VehicleLimits lim;
  for (std::uint64_t seed : {1u, 2u}) {
    const std::vector<Vec3> pts = test::random_points(seed, 10, 200, 40);
    SomParams sp;
    sp.seed = seed;
    const SomTour tour = som_tour(pts, sp);
    const BezierChain start = initial_chain(tour.visit, true);
    for (bool periodic : {false, true}) {
      const double before = travel_time(start, lim, periodic);
      LioParams lp;
      lp.sweeps = 2;
      const BezierChain opt = optimise_chain(start, lim, periodic, lp);
      const double after = travel_time(opt, lim, periodic);
      EXPECT_LE(after, before) << "seed " << seed;
      EXPECT_LT(after, 0.97 * before)
          << "seed " << seed << ": LIO should save a few per cent";
      RecordProperty("lio_" + std::to_string(seed) + (periodic ? "p" : "r"),
                     std::to_string(before) + " -> " + std::to_string(after));
      ASSERT_EQ(opt.joints.size(), start.joints.size());
      for (std::size_t i = 0; i < opt.joints.size(); ++i) {
        EXPECT_EQ(opt.joints[i].p, start.joints[i].p)
            << "LIO moves tangents, not joints";
        EXPECT_LE(std::abs(opt.joints[i].psi), M_PI / 3 + 1e-12);
      }
      // The bounds on the tangent lengths: within [0.05, 1] of the chords.
      for (std::size_t k = 0; k < opt.curves(); ++k) {
        const std::size_t e = opt.end_joint(k);
        const double chord = (opt.joints[e].p - opt.joints[k].p).norm();
        EXPECT_LE(opt.joints[k].l_out, chord * (1 + 1e-9));
        EXPECT_GE(opt.joints[k].l_out, 0.05 * chord * (1 - 1e-9));
        EXPECT_LE(opt.joints[e].l_in, chord * (1 + 1e-9));
      }
    }
  }
}

TEST(Lio, AStraightLineStaysAsFastAsItWas) {
  // Collinear joints with tangents along the line: the chain is already the
  // straight leg (the fastest path); LIO must not make it worse.
  const VehicleLimits lim;
  const BezierChain start =
      initial_chain({Vec3(0, 0, 20), Vec3(50, 0, 20), Vec3(100, 0, 20)}, false);
  const double before = travel_time(start, lim, false);
  EXPECT_NEAR(before, 100.0 / 10 + 10.0 / 3, 1e-6);
  const BezierChain opt = optimise_chain(start, lim, false, {});
  EXPECT_LE(travel_time(opt, lim, false), before);
  EXPECT_THROW(optimise_chain(start, lim, false, LioParams{-1, 60, 0.5}),
               Error);
}

TEST(Lio, DuplicateVisitsGiveAFiniteTimeAndAStop) {
  // Two waypoints at one place (or δ-spheres that touch): a zero-length curve,
  // flown through at rest.
  const VehicleLimits lim;
  const std::vector<Vec3> v = {Vec3(0, 0, 10), Vec3(40, 0, 10), Vec3(40, 0, 10),
                               Vec3(40, 40, 10)};
  const BezierChain c = initial_chain(v, true);
  const double t = travel_time(c, lim, true);
  EXPECT_TRUE(std::isfinite(t));
  EXPECT_GT(t, 0.0);
  EXPECT_EQ(joint_speeds(c, lim, true)[1], 0.0);
  const BezierChain o = optimise_chain(c, lim, true, {});
  EXPECT_LE(travel_time(o, lim, true), t);
  const SomTour tour = som_tour(v, {});
  EXPECT_EQ(tour.order.size(), 4u);
}
