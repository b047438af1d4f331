#include "vantage/coverage/revisit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "support/scenes.hpp"
#include "vantage/coverage/sampling.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/parallel.hpp"

using namespace vantage;
using namespace vantage::coverage;
using vantage::testing::plane_mesh;

namespace {

// One camera circling at constant speed over a plane: centre (50, 50), radius R, height h,
// a 90° cone (footprint radius r = h), `n` positions evenly in time over the period.
struct Circle {
  scene::Scene scene;
  Target target;
  VisibilityOptions options;
  static constexpr double R = 20.0, h = 10.0, r = 10.0, period = 120.0;
  Circle() {
    scene.add_mesh(plane_mesh(0, 0, 100, 4));
    scene.commit();
    SamplingOptions so;
    so.resolution_m = 1.0;
    target = build_raster_target(scene, so);
    options.cone.fov_deg = 90.0;
  }
  TimedRoute route(int n, double offset_s) const {
    TimedRoute t;
    t.period_s = period;
    t.offset_s = offset_s;
    for (int i = 0; i < n; ++i) {
      const double phi = 2.0 * M_PI * i / n;
      t.positions.emplace_back(50.0 + R * std::cos(phi), 50.0 + R * std::sin(phi), h);
      t.times_s.push_back(period * i / n);
    }
    return t;
  }
  // Time a sample at distance d from the centre spends in the footprint per period, or −1 when
  // the closed form is at a boundary (always or never in view, or within a step of either).
  static double dwell_s(double d) {
    if (d < 1e-9) return -1.0;
    const double c = (R * R + d * d - r * r) / (2.0 * R * d);
    if (c <= -0.98 || c >= 0.98) return -1.0;
    return period * 2.0 * std::acos(c) / (2.0 * M_PI);
  }
};

TEST(Revisit, CircleMatchesPeriodMinusDwell) {
  const Circle c;
  const VisibilityKernel kernel(c.scene, c.target, c.options);
  const int n = 720;
  const double step = Circle::period / n;
  RevisitSettings settings;
  settings.horizon_s = 3.0 * Circle::period;
  settings.continuous_s = 1.5 * step;
  for (int k : {1, 2, 3}) {
    std::vector<TimedRoute> routes;
    for (int a = 0; a < k; ++a) routes.push_back(c.route(n, a * Circle::period / k));
    const RevisitResult res = revisit(kernel, routes, settings);
    int checked = 0;
    double worst = 0.0;
    for (std::size_t s = 0; s < c.target.size(); ++s) {
      const double d = std::hypot(c.target.x[s] - 50.0, c.target.y[s] - 50.0);
      const double dwell = Circle::dwell_s(d);
      if (d > Circle::R + Circle::r + 1.0) {
        EXPECT_TRUE(std::isinf(res.revisit_s[s])) << s;
      }
      if (dwell < 0.0 || dwell > Circle::period / k - 2.0 * step) continue;
      // Observations are `step` apart: the gap from the last sight before the footprint leaves
      // to the first after it returns exceeds the time out of view by 0 to 2 steps (one at each
      // end), i.e. it is P/K − dwell + one step, to one step.
      const double expected = Circle::period / k - dwell + step;
      EXPECT_NEAR(res.revisit_s[s], expected, step + 1e-3) << "K " << k << " d " << d;
      worst = std::max(worst, std::abs(res.revisit_s[s] - expected) / step);
      // Visits repeat every P/K: the single aircraft's period over K.
      EXPECT_NEAR(res.mean_gap_s[s] + dwell - step, Circle::period / k, step + 1e-3);
      ++checked;
    }
    EXPECT_GT(checked, 300) << k;
    std::printf("revisit on the circle, %d aircraft: %d samples, worst |gap - (P/K - dwell + step)| = %.2f steps\n", k, checked,
                worst);
  }
}

TEST(Revisit, SameOnOneAndManyThreads) {
  const Circle c;
  const VisibilityKernel kernel(c.scene, c.target, c.options);
  RevisitSettings settings;
  settings.horizon_s = 200.0;  // not a multiple of the period: the wrap gap differs per sample
  settings.continuous_s = 1.0;
  const std::vector<TimedRoute> routes{c.route(300, 0.0), c.route(200, 17.0)};
  RevisitResult one;
  {
    ThreadLimit limit(1);
    one = revisit(kernel, routes, settings);
  }
  const RevisitResult many = revisit(kernel, routes, settings);
  EXPECT_EQ(one.revisit_s, many.revisit_s);
  EXPECT_EQ(one.mean_gap_s, many.mean_gap_s);
  EXPECT_EQ(one.observations, many.observations);
  const RevisitSummary s = summarize_revisit(c.target, many);
  EXPECT_GT(s.seen_share, 0.0);
  EXPECT_LE(s.p50_s, s.p95_s);
  EXPECT_LE(s.p95_s, s.max_s);
  EXPECT_LE(s.max_s, settings.horizon_s);
  EXPECT_NEAR(revisited_within_share(c.target, many, 1e9), s.seen_share, 1e-12);
}

TEST(Revisit, BadHorizonIsAUsageError) {
  const Circle c;
  const VisibilityKernel kernel(c.scene, c.target, c.options);
  RevisitSettings settings;
  settings.horizon_s = 0.0;
  try {
    revisit(kernel, {c.route(10, 0.0)}, settings);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.category(), ErrorCategory::kUsage);
    EXPECT_NE(std::string(e.what()).find("`horizon_s`"), std::string::npos);
  }
}

}  // namespace
