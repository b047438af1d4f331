#pragma once
/// The multirotor trajectory of the paper's Sec. 3.2.2: a chain of cubic Bézier
/// curves (eq. 7–10) through a sequence of joints (the visited waypoint
/// locations), G1 at every joint (eq. 11–13). Each joint carries one tangent
/// direction, given by its heading θ and climb angle ψ (the kinematic model of
/// eq. 5), and two free tangent lengths, so the curves on both sides share the
/// direction by construction and only the lengths l_a, l_b differ. Frame: local
/// metric ENU, metres.
#include <array>
#include <cstddef>
#include <vector>

#include "vantage/core/types.hpp"

namespace vantage::plan::trajectory {

/// A joint of the chain: where two consecutive curves meet, and their common
/// tangent there.
struct Joint {
  Vec3 p = Vec3::Zero();  ///< position, metres
  double theta = 0.0;     ///< heading θ, radians counter-clockwise from +x (any
                          ///< value, modulo 2π)
  double psi = 0.0;       ///< climb angle ψ, radians above the horizontal (−π/2..π/2)
  double l_in = 1.0;      ///< tangent length before the joint (l_b of the incoming
                          ///< curve), metres, ≥ 0
  double l_out = 1.0;     ///< tangent length after the joint (l_a of the outgoing
                          ///< curve), metres, ≥ 0
};

/// The unit tangent of a joint, eq. 5: (cos θ cos ψ, sin θ cos ψ, sin ψ). O(1).
Vec3 tangent_direction(const Joint& joint);

/// A chain of cubic Bézier curves through `joints`. Curve k runs from joint k
/// to joint k+1; a closed chain has one more curve, from the last joint back to
/// joint 0 (the loop back to p₁). A value type: every member function is const,
/// O(1) unless said otherwise, and thread-safe. Indices k ≥ curves() and t
/// outside [0, 1] are not checked (a debug assert).
struct BezierChain {
  std::vector<Joint> joints;
  bool closed = true;

  /// Number of curves: joints.size() when closed (and at least 2 joints),
  /// joints.size() − 1 when open; 0 for fewer than 2 joints.
  std::size_t curves() const;
  /// The joint curve k ends at: k + 1, or 0 for the closing curve.
  std::size_t end_joint(std::size_t k) const;
  /// Control points of curve k (eq. 10): P0 = joint k, P1 = P0 + l_out·t_k, P2
  /// = P3 − l_in·t_{k+1}, P3 = joint k+1 (t_j = tangent_direction(joint j)).
  std::array<Vec3, 4> control(std::size_t k) const;
  /// Γ_k(t), eq. 10, t in [0, 1].
  Vec3 point(std::size_t k, double t) const;
  /// dΓ_k/dt (metres per unit t).
  Vec3 derivative(std::size_t k, double t) const;
  /// d²Γ_k/dt².
  Vec3 second_derivative(std::size_t k, double t) const;
  /// Curvature κ = |Γ' × Γ''| / |Γ'|³ (1/m) of curve k at t; +∞ where Γ'
  /// vanishes (a cusp).
  double curvature(std::size_t k, double t) const;
  /// Arc length of curve k, metres: adaptive Gauss–Legendre quadrature of |Γ'|,
  /// accurate to 1e-9 relative (cusps included). Typically 10–50 evaluations of
  /// Γ'.
  double length(std::size_t k) const;
  /// Sum of length(k) over all curves. O(curves).
  double total_length() const;
};

}  // namespace vantage::plan::trajectory
