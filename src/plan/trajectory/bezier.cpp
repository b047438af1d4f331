#include "vantage/plan/trajectory/bezier.hpp"

#include <cassert>
#include <cmath>
#include <limits>

namespace vantage::plan::trajectory {

namespace {

// 8-point Gauss–Legendre nodes and weights on [-1, 1] (Abramowitz & Stegun,
// Table 25.4).
constexpr std::array<double, 4> kGlNode = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363};
constexpr std::array<double, 4> kGlWeight = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};

/// ∫_a^b |Γ'(t)| dt by the 8-point rule.
template <class F>
double gauss8(const F& speed, double a, double b) {
  const double c = 0.5 * (a + b);
  const double h = 0.5 * (b - a);
  double sum = 0.0;
  for (std::size_t i = 0; i < kGlNode.size(); ++i) sum += kGlWeight[i] * (speed(c - h * kGlNode[i]) + speed(c + h * kGlNode[i]));
  return sum * h;
}

/// Adaptive bisection: |Γ'| is the square root of a quartic, analytic except
/// where Γ' vanishes (a cusp, where it has a kink), so the 8-point rule
/// converges fast on every piece that does not hold the kink and bisection
/// isolates the kink.
template <class F>
double adaptive(const F& speed, double a, double b, double whole, double tol, int depth) {
  const double m = 0.5 * (a + b);
  const double left = gauss8(speed, a, m);
  const double right = gauss8(speed, m, b);
  if (depth <= 0 || std::abs(left + right - whole) <= tol) return left + right;
  return adaptive(speed, a, m, left, 0.5 * tol, depth - 1) + adaptive(speed, m, b, right, 0.5 * tol, depth - 1);
}

}  // namespace

Vec3 tangent_direction(const Joint& joint) {
  const double c = std::cos(joint.psi);
  return {std::cos(joint.theta) * c, std::sin(joint.theta) * c, std::sin(joint.psi)};
}

std::size_t BezierChain::curves() const {
  if (joints.size() < 2) return 0;
  return closed ? joints.size() : joints.size() - 1;
}

std::size_t BezierChain::end_joint(std::size_t k) const { return k + 1 == joints.size() ? 0 : k + 1; }

std::array<Vec3, 4> BezierChain::control(std::size_t k) const {
  assert(k < curves());
  const Joint& a = joints[k];
  const Joint& b = joints[end_joint(k)];
  return {a.p, a.p + a.l_out * tangent_direction(a), b.p - b.l_in * tangent_direction(b), b.p};
}

Vec3 BezierChain::point(std::size_t k, double t) const {
  const auto c = control(k);
  const double u = 1.0 - t;
  return u * u * u * c[0] + 3.0 * t * u * u * c[1] + 3.0 * t * t * u * c[2] + t * t * t * c[3];
}

Vec3 BezierChain::derivative(std::size_t k, double t) const {
  const auto c = control(k);
  const double u = 1.0 - t;
  return 3.0 * (u * u * (c[1] - c[0]) + 2.0 * t * u * (c[2] - c[1]) + t * t * (c[3] - c[2]));
}

Vec3 BezierChain::second_derivative(std::size_t k, double t) const {
  const auto c = control(k);
  return 6.0 * ((1.0 - t) * (c[2] - 2.0 * c[1] + c[0]) + t * (c[3] - 2.0 * c[2] + c[1]));
}

double BezierChain::curvature(std::size_t k, double t) const {
  const Vec3 d1 = derivative(k, t);
  const double speed = d1.norm();
  if (speed == 0.0) return std::numeric_limits<double>::infinity();
  return d1.cross(second_derivative(k, t)).norm() / (speed * speed * speed);
}

double BezierChain::length(std::size_t k) const {
  const auto c = control(k);
  // Γ'(t)/3 = q0 (1−t)² + 2 q1 t(1−t) + q2 t², hoisted out of the quadrature.
  const Vec3 q0 = c[1] - c[0], q1 = c[2] - c[1], q2 = c[3] - c[2];
  const auto speed = [&](double t) {
    const double u = 1.0 - t;
    return 3.0 * (u * u * q0 + 2.0 * t * u * q1 + t * t * q2).norm();
  };
  const double whole = gauss8(speed, 0.0, 1.0);
  // The control polygon bounds the length from above: a scale for the absolute
  // tolerance that also holds when the curve degenerates to a point.
  const double scale = q0.norm() + q1.norm() + q2.norm();
  if (scale == 0.0) return 0.0;
  return adaptive(speed, 0.0, 1.0, whole, 1e-12 * scale, 40);
}

double BezierChain::total_length() const {
  double sum = 0.0;
  for (std::size_t k = 0; k < curves(); ++k) sum += length(k);
  return sum;
}

}  // namespace vantage::plan::trajectory
