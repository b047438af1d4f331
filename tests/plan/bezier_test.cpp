// The Bézier chain of the multirotor trajectory (paper eq. 7–13): G1 joints,
// closed loops, arc lengths against fine polylines, curvature against circles.
#include "vantage/plan/trajectory/bezier.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "trajectory_support.hpp"

using namespace vantage;
using namespace vantage::plan::trajectory;

namespace {

double polyline_length(const BezierChain &c, std::size_t k, int n) {
  double sum = 0.0;
  Vec3 prev = c.point(k, 0.0);
  for (int i = 1; i <= n; ++i) {
    const Vec3 q = c.point(k, static_cast<double>(i) / n);
    sum += (q - prev).norm();
    prev = q;
  }
  return sum;
}

} // namespace

TEST(Bezier, TangentDirectionIsTheKinematicModel) {
  Joint j;
  j.theta = 0.7;
  j.psi = -0.3;
  const Vec3 t = tangent_direction(j);
  EXPECT_NEAR(t.norm(), 1.0, 1e-15);
  EXPECT_NEAR(t.x(), std::cos(0.7) * std::cos(0.3), 1e-15);
  EXPECT_NEAR(t.y(), std::sin(0.7) * std::cos(0.3), 1e-15);
  EXPECT_NEAR(t.z(), -std::sin(0.3), 1e-15);
}

TEST(Bezier, JointsAreG1AndTheClosedChainReturnsToP1) {
  const BezierChain c = test::random_curvy_chain(7, 12, 300, 60);
  ASSERT_EQ(c.curves(), 12u);
  for (std::size_t k = 0; k < c.curves(); ++k) {
    const std::size_t next = (k + 1) % c.curves();
    const auto a = c.control(k);
    const auto b = c.control(next);
    EXPECT_EQ(a[3], b[0]) << "eq. 11 at joint " << next;
    const Vec3 tb = a[3] - a[2]; // incoming t_b
    const Vec3 ta = b[1] - b[0]; // outgoing t_a
    EXPECT_LE(tb.cross(ta).norm() / (tb.norm() * ta.norm()), 1e-9)
        << "joint " << next;
    EXPECT_GT(tb.dot(ta), 0.0) << "same direction at joint " << next;
    // The derivatives agree in direction too (Γ' = 3 t at the ends).
    EXPECT_LE(c.derivative(k, 1.0)
                  .normalized()
                  .cross(c.derivative(next, 0.0).normalized())
                  .norm(),
              1e-9);
    EXPECT_NEAR(tb.norm(), c.joints[next].l_in, 1e-9);
    EXPECT_NEAR(ta.norm(), c.joints[next].l_out, 1e-9);
  }
  EXPECT_LE((c.point(c.curves() - 1, 1.0) - c.joints[0].p).norm(), 1e-12);
  BezierChain open = c;
  open.closed = false;
  EXPECT_EQ(open.curves(), 11u);
}

TEST(Bezier, LengthMatchesAFinePolyline) {
  const BezierChain c = test::random_curvy_chain(3, 6, 200, 40);
  for (std::size_t k = 0; k < c.curves(); ++k) {
    // Richardson on the polyline (its error is O(h²)) gives an independent
    // value good to ~1e-12.
    const double p1 = polyline_length(c, k, 20000),
                 p2 = polyline_length(c, k, 40000);
    const double ref = p2 + (p2 - p1) / 3.0;
    EXPECT_NEAR(c.length(k), ref, 1e-6 * ref) << "curve " << k;
  }
  // A straight curve is its chord, whatever the tangent lengths.
  const BezierChain s =
      test::straight_leg(Vec3(1, 2, 3), Vec3(0, 0.6, 0.8), 50.0, 0.1, 0.7);
  EXPECT_NEAR(s.length(0), 50.0, 50.0 * 1e-12);
}

TEST(Bezier, LengthHandlesACusp) {
  // Γ'(½) = ¾ (P3 + P2 − P1 − P0): with P0 = (0,0), P1 = (3,3), P2 = (−1,3), P3
  // = (4,0) it vanishes, the curve has a cusp there and |Γ'| a kink the
  // adaptive quadrature must isolate.
  BezierChain cusp;
  cusp.closed = false;
  Joint u, w;
  u.p = Vec3(0, 0, 0);
  w.p = Vec3(4, 0, 0);
  u.theta = M_PI / 4;
  u.l_out = std::sqrt(18.0);
  w.theta = std::atan2(-3.0, 5.0); // P3 − P2 = (5, −3)
  w.l_in = std::sqrt(34.0);
  cusp.joints = {u, w};
  EXPECT_LE((cusp.control(0)[2] - Vec3(-1, 3, 0)).norm(), 1e-12);
  EXPECT_LE(cusp.derivative(0, 0.5).norm(), 1e-12)
      << "the construction has a cusp at t = 1/2";
  EXPECT_GT(cusp.curvature(0, 0.5), 1e9);
  const double q1 = polyline_length(cusp, 0, 20000),
               q2 = polyline_length(cusp, 0, 40000);
  const double ref = q2 + (q2 - q1) / 3.0;
  EXPECT_NEAR(cusp.length(0), ref, 1e-8 * ref);
}

TEST(Bezier, CurvatureOfTheQuarterCircleApproximation) {
  // The classic cubic for a quarter circle of radius R (tangent lengths k·R, k
  // = 0.5523) is within 0.03 % of the circle in radius and its curvature
  // within 2.5 % of 1/R; at the ends it is exactly κ = (2/3)|(P1 − P0) × (P2 −
  // P1)| / |P1 − P0|³ = 2(1 − k) / (3k²R).
  const double r = 25.0, k = 4.0 / 3.0 * (std::sqrt(2.0) - 1.0);
  BezierChain c;
  c.closed = false;
  Joint a, b;
  a.p = Vec3(r, 0, 5);
  a.theta = M_PI / 2;
  b.p = Vec3(0, r, 5);
  b.theta = M_PI;
  a.l_out = b.l_in = k * r;
  c.joints = {a, b};
  EXPECT_NEAR(c.curvature(0, 0.0) * r, 2.0 * (1.0 - k) / (3.0 * k * k), 1e-12);
  EXPECT_NEAR(c.curvature(0, 1.0) * r, 2.0 * (1.0 - k) / (3.0 * k * k), 1e-12);
  for (double t : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    EXPECT_NEAR(c.curvature(0, t) * r, 1.0, 0.025) << t;
    EXPECT_NEAR((c.point(0, t) - Vec3(0, 0, 5)).norm(), r, 3e-4 * r);
  }
  EXPECT_NEAR(c.length(0), M_PI / 2 * r, 1e-3 * r);
  // The second derivative by central differences of the first.
  const double h = 1e-5;
  const Vec3 fd =
      (c.derivative(0, 0.4 + h) - c.derivative(0, 0.4 - h)) / (2 * h);
  EXPECT_LE((fd - c.second_derivative(0, 0.4)).norm(), 1e-6 * fd.norm());
}
