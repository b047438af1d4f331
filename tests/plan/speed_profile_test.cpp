// The speed profile of the multirotor trajectory (paper Sec. 3.2.2): analytic
// rest-to-rest times on straight legs, and every limit checked sample by sample
// (and by finite differences) on random curvy chains, rest-to-rest and
// periodic.
#include "vantage/plan/trajectory/speed_profile.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "trajectory_support.hpp"
#include "vantage/core/error.hpp"

using namespace vantage;
using namespace vantage::plan::trajectory;

namespace {

/// Rest-to-rest time over a straight distance L at speed cap v and acceleration
/// a: trapezoid when L ≥ v²/a, triangle otherwise.
double rest_to_rest(double len, double v, double a) {
  if (len >= v * v / a)
    return len / v + v / a;
  return 2.0 * std::sqrt(len / a);
}

} // namespace

TEST(SpeedProfile, LimitsValidateNamingTheOption) {
  EXPECT_NO_THROW(VehicleLimits{}.validate());
  const VehicleLimits p = VehicleLimits::paper();
  EXPECT_EQ(p.a_ver, 0.5);
  EXPECT_EQ(p.a_hor, 1.2);
  EXPECT_EQ(p.v_ver, 0.5);
  EXPECT_EQ(p.v_hor, 1.2);
  const auto message = [](VehicleLimits l) {
    try {
      l.validate();
    } catch (const Error &e) {
      EXPECT_EQ(e.exit_code(), 1);
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message({0.0, 3, 3, 2}).find("`v_hor`"), std::string::npos);
  EXPECT_NE(message({10, -1, 3, 2}).find("`v_ver`"), std::string::npos);
  EXPECT_NE(message({10, 3, NAN, 2}).find("`a_hor`"), std::string::npos);
  EXPECT_NE(message({10, 3, 3, INFINITY}).find("`a_ver`"), std::string::npos);
  const BezierChain leg =
      test::straight_leg(Vec3::Zero(), Vec3::UnitX(), 10, 1.0 / 3, 1.0 / 3);
  EXPECT_THROW(travel_time(leg, {}, true), Error)
      << "periodic needs a closed chain";
  EXPECT_THROW(travel_time(leg, {}, false, 0.0), Error);
}

TEST(SpeedProfile, StraightLevelLegIsTheAnalyticTrapezoidAndTriangle) {
  const VehicleLimits lim; // 10 m/s, 3 m/s²: v²/a = 33.3 m
  for (double len : {100.0, 20.0, 33.0, 34.0, 500.0}) {
    for (auto shares : {std::pair{1.0 / 3, 1.0 / 3}, std::pair{0.1, 0.6}}) {
      const BezierChain leg = test::straight_leg(
          Vec3(5, -3, 20), Vec3::UnitX(), len, shares.first, shares.second);
      const double want = rest_to_rest(len, lim.v_hor, lim.a_hor);
      const SpeedProfile prof = speed_profile(leg, lim, false);
      EXPECT_NEAR(prof.time_s, want, 1e-6) << "L = " << len;
      EXPECT_NEAR(travel_time(leg, lim, false), want, 1e-6) << "L = " << len;
      EXPECT_NEAR(prof.length_m, len, 1e-9 * len);
      EXPECT_EQ(prof.samples.front().speed, 0.0);
      EXPECT_EQ(prof.samples.back().speed, 0.0);
      EXPECT_NEAR(prof.samples.back().t, want, 1e-6);
      EXPECT_LE(prof.max_speed(), lim.v_hor * (1 + 1e-12));
      ASSERT_EQ(prof.curve_time_s.size(), 1u);
      EXPECT_NEAR(prof.curve_time_s[0], want, 1e-6);
    }
  }
  // The paper's limits on the 20 m leg of its scene: v²/a = 1.2 m, trapezoid.
  const BezierChain leg =
      test::straight_leg(Vec3::Zero(), Vec3::UnitY(), 20.0, 1.0 / 3, 1.0 / 3);
  EXPECT_NEAR(travel_time(leg, VehicleLimits::paper(), false), 20.0 / 1.2 + 1.0,
              1e-6);
}

TEST(SpeedProfile, VerticalClimbUsesTheVerticalLimits) {
  const VehicleLimits lim; // v_ver 3 m/s, a_ver 2 m/s²: v²/a = 4.5 m
  for (double h : {30.0, 3.0}) {
    const BezierChain up =
        test::straight_leg(Vec3(0, 0, 10), Vec3::UnitZ(), h, 1.0 / 3, 1.0 / 3);
    EXPECT_NEAR(travel_time(up, lim, false),
                rest_to_rest(h, lim.v_ver, lim.a_ver), 1e-6)
        << h;
    const BezierChain down =
        test::straight_leg(Vec3(0, 0, 50), -Vec3::UnitZ(), h, 0.2, 0.5);
    const SpeedProfile prof = speed_profile(down, lim, false);
    EXPECT_NEAR(prof.time_s, rest_to_rest(h, lim.v_ver, lim.a_ver), 1e-6) << h;
    for (const ProfileSample &s : prof.samples)
      EXPECT_LE(std::abs(s.v.z()), lim.v_ver * (1 + 1e-12));
  }
}

TEST(SpeedProfile, FortyFiveDegreeClimbRespectsBothComponentLimits) {
  const VehicleLimits lim;
  const Vec3 dir =
      Vec3(1, 1, std::sqrt(2.0)).normalized(); // 45° climb heading north-east
  const double c = std::sqrt(0.5);
  // Along the leg: v ≤ min(v_hor, v_ver)/c = 3/c, s̈ ≤ min(a_hor, a_ver)/c =
  // 2/c.
  const double v = std::min(lim.v_hor, lim.v_ver) / c,
               a = std::min(lim.a_hor, lim.a_ver) / c;
  for (double len : {60.0, 4.0}) {
    const BezierChain leg =
        test::straight_leg(Vec3::Zero(), dir, len, 1.0 / 3, 1.0 / 3);
    const SpeedProfile prof = speed_profile(leg, lim, false);
    EXPECT_NEAR(prof.time_s, rest_to_rest(len, v, a), 1e-6) << len;
    double top_z = 0.0;
    for (const ProfileSample &s : prof.samples) {
      EXPECT_LE(s.v.head<2>().norm(), lim.v_hor * (1 + 1e-9));
      EXPECT_LE(std::abs(s.v.z()), lim.v_ver * (1 + 1e-9));
      EXPECT_LE(std::abs(s.tangential_acc) * c, lim.a_ver * (1 + 1e-9));
      top_z = std::max(top_z, std::abs(s.v.z()));
    }
    if (len > 10) {
      EXPECT_NEAR(top_z, lim.v_ver, 1e-9) << "the vertical limit binds";
    }
  }
}

namespace {

struct Worst {
  double v_h = 0, v_z = 0, lat = 0, a_h = 0, a_z = 0, tan_h = 0, tan_z = 0;
};

/// Checks every sample of `prof` on `chain` against `lim` with independent
/// geometry (the chain's own derivatives at the sample's curve and parameter),
/// and the accelerations between consecutive samples by finite differences of
/// the velocity vectors. Returns the worst ratios.
Worst check_profile(const BezierChain &chain, const SpeedProfile &prof,
                    const VehicleLimits &lim) {
  Worst w;
  for (std::size_t i = 0; i < prof.samples.size(); ++i) {
    const ProfileSample &s = prof.samples[i];
    const Vec3 d1 = chain.derivative(s.curve, s.param),
               d2 = chain.second_derivative(s.curve, s.param);
    EXPECT_LE((chain.point(s.curve, s.param) - s.p).norm(), 1e-9);
    EXPECT_LE((s.v - s.speed * d1.normalized()).norm(), 1e-9 * (1 + s.speed));
    w.v_h = std::max(w.v_h, s.v.head<2>().norm() / lim.v_hor);
    w.v_z = std::max(w.v_z, std::abs(s.v.z()) / lim.v_ver);
    // v_h²·κ_h with κ_h the curvature of the ground track, from the XY
    // derivatives.
    const double kappa_h = std::abs(d1.x() * d2.y() - d1.y() * d2.x()) /
                           std::pow(d1.head<2>().squaredNorm(), 1.5);
    if (std::isfinite(kappa_h))
      w.lat =
          std::max(w.lat, s.v.head<2>().squaredNorm() * kappa_h / lim.a_hor);
    if (i + 1 < prof.samples.size()) {
      const ProfileSample &n = prof.samples[i + 1];
      const double dt = n.t - s.t;
      EXPECT_GT(dt, 0.0);
      const Vec3 acc = (n.v - s.v) / dt;
      w.a_h = std::max(w.a_h, acc.head<2>().norm() / lim.a_hor);
      w.a_z = std::max(w.a_z, std::abs(acc.z()) / lim.a_ver);
      // The tangential part alone, projected on the tangent's components.
      const double tan = (n.speed - s.speed) / dt;
      const Vec3 t = d1.normalized();
      w.tan_h =
          std::max(w.tan_h, std::abs(tan) * t.head<2>().norm() / lim.a_hor);
      w.tan_z = std::max(w.tan_z, std::abs(tan * t.z()) / lim.a_ver);
      EXPECT_NEAR(n.s - s.s, (n.p - s.p).norm(), 0.01 * (n.s - s.s) + 1e-9)
          << "pieces are short arcs";
    }
  }
  return w;
}

} // namespace

TEST(SpeedProfile, EverySampleOfACurvyLoopRespectsTheLimits) {
  const VehicleLimits lim;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const BezierChain chain = test::random_curvy_chain(seed, 10, 150, 40);
    for (bool periodic : {false, true}) {
      const SpeedProfile prof = speed_profile(chain, lim, periodic);
      ASSERT_GT(prof.samples.size(), 100u);
      const SpeedProfile raw = speed_profile(chain, lim, periodic, 0.25, false);
      const Worst w = check_profile(chain, prof, lim);
      EXPECT_LE(w.v_h, 1 + 1e-9);
      EXPECT_LE(w.v_z, 1 + 1e-9);
      EXPECT_LE(w.lat, 1 + 1e-6);
      // Finite differences over pieces of ≤ 0.25 m (issue 35: the certified
      // profile keeps the velocity vectors' within the limits; the uncertified
      // one went up to 1.05 here).
      EXPECT_LE(w.tan_h, 1.02);  // the speed change alone, projected: as before
      EXPECT_LE(w.tan_z, 1.02);
      EXPECT_LE(w.a_h, 1.0 + 1e-6);
      EXPECT_LE(w.a_z, 1.0 + 1e-6);
      EXPECT_GT(std::max(w.v_h, w.v_z), 0.5)
          << "the loop is flown at speed somewhere";
      EXPECT_GT(w.lat, 0.5) << "the curves bind the speed somewhere";
      RecordProperty(
          "worst_" + std::to_string(seed) + (periodic ? "p" : "r"),
          std::to_string(std::max({w.a_h, w.a_z, w.tan_h, w.tan_z})));
      EXPECT_EQ(prof.samples.front().s, 0.0);
      EXPECT_NEAR(prof.samples.back().s, prof.length_m, 1e-9);
      EXPECT_LE((prof.samples.back().p - chain.joints[0].p).norm(), 1e-9);
      EXPECT_NEAR(prof.length_m, chain.total_length(), 1e-5 * prof.length_m);
      double sum = 0.0;
      for (double t : prof.curve_time_s)
        sum += t;
      EXPECT_NEAR(sum, prof.time_s, 1e-9 * prof.time_s);
      // E(Γ) of the optimisers is the uncertified profile's time, a lower
      // bound of the certified one within a few per cent (issue 35 changed this
      // from an equality).
      EXPECT_NEAR(travel_time(chain, lim, periodic, 0.25), raw.time_s,
                  1e-12 * raw.time_s);
      EXPECT_LE(raw.time_s, prof.time_s * (1 + 1e-12));
      EXPECT_GE(raw.time_s, 0.95 * prof.time_s);
      if (periodic) {
        EXPECT_EQ(prof.samples.front().speed, prof.samples.back().speed);
        EXPECT_GT(prof.samples.front().speed, 0.0);
        EXPECT_LT(prof.time_s, speed_profile(chain, lim, false).time_s)
            << "no stop at p1 is faster";
      } else {
        EXPECT_EQ(prof.samples.front().speed, 0.0);
        EXPECT_EQ(prof.samples.back().speed, 0.0);
      }
    }
  }
}

TEST(SpeedProfile, CoarserSamplingConvergesToTheSameTime) {
  const BezierChain chain = test::random_curvy_chain(5, 8, 120, 30);
  const double fine = travel_time(chain, {}, false, 0.05);
  EXPECT_NEAR(travel_time(chain, {}, false, 0.25), fine, 2e-3 * fine);
  EXPECT_NEAR(travel_time(chain, {}, false, 0.5), fine, 5e-3 * fine);
}

TEST(SpeedProfile, WindowTimeAndJointSpeedsAgreeWithTheWholeProfile) {
  const VehicleLimits lim;
  const BezierChain chain = test::random_curvy_chain(9, 7, 150, 30);
  const SpeedProfile prof = speed_profile(chain, lim, false, 0.5, false);
  const std::vector<double> js = joint_speeds(chain, lim, false, 0.5);
  ASSERT_EQ(js.size(), 7u);
  EXPECT_EQ(js[0], 0.0);
  // The window of curves 2 and 3 between the profile's own speeds at joints 2
  // and 4 is flown as in the whole profile.
  const double w = window_time(chain, lim, 2, 2, js[2], js[4], 0.5);
  EXPECT_NEAR(w, prof.curve_time_s[2] + prof.curve_time_s[3], 1e-9 * w);
  // Wrapping around the loop: curves 6 and 0, through p₁, on the periodic
  // profile (the rest-to-rest one stops at p₁, which a window through it does
  // not know).
  const SpeedProfile loop = speed_profile(chain, lim, true, 0.5, false);
  const std::vector<double> jl = joint_speeds(chain, lim, true, 0.5);
  EXPECT_GT(jl[0], 0.0);
  const double wrap = window_time(chain, lim, 6, 2, jl[6], jl[1], 0.5);
  EXPECT_NEAR(wrap, loop.curve_time_s[6] + loop.curve_time_s[0], 1e-9 * wrap);
  // All curves from rest to rest is the whole E(Γ).
  EXPECT_NEAR(window_time(chain, lim, 0, 7, 0, 0, 0.5),
              travel_time(chain, lim, false, 0.5), 1e-12);
}
