#pragma once
/// Local iterative optimisation (LIO, the paper's ref. [42]) of a Bézier chain:
/// joint after joint, its heading θ_i, climb ψ_i and tangent lengths l_in,
/// l_out are optimised (NLopt BOBYQA, derivative-free, bounded) to minimise the
/// travel time of the two curves the joint touches; the rest of the chain does
/// not change. G1 holds by construction (eq. 12).
#include <cstddef>
#include <vector>

#include "vantage/core/types.hpp"
#include "vantage/plan/trajectory/bezier.hpp"
#include "vantage/plan/trajectory/speed_profile.hpp"

namespace vantage::plan::trajectory {

/// Parameters of optimise_chain.
struct LioParams {
  int sweeps = 3;                      ///< passes over all joints
  int max_evaluations_per_joint = 60;  ///< budget of the local optimiser per joint and sweep
  double ds_m = 0.5;                   ///< sampling step of the travel-time evaluations, metres
  /// Consecutive joints optimised together (their θ, ψ, l_in, l_out at once, over the
  /// block + 1 curves they shape): 1 is the paper's LIO; 2 finds moves a single joint cannot
  /// (two corners that trade speed). The evaluation budget scales with it.
  int window = 1;
  /// Throws vantage::Error (usage) when sweeps < 0, max_evaluations_per_joint <
  /// 1, ds_m ≤ 0 or window < 1.
  void validate() const;
};

/// The starting chain through `visits` (metres): each joint's tangent along the
/// bisector of the neighbouring chords (the chord itself at the ends of an open
/// chain), climb clamped to ±60°, tangent lengths a third of the adjacent
/// chords. O(n). Throws vantage::Error (input) for a non-finite coordinate.
BezierChain initial_chain(const std::vector<Vec3>& visits, bool closed);

/// LIO: `chain` with θ, ψ, l_in, l_out of each joint optimised in turn (bounds:
/// ψ within ±60°, θ within ±π of its start, lengths in [0.05, 1] × the adjacent
/// chord), `sweeps` times. A joint's change is kept only when the whole chain's
/// E(Γ) does not grow, so the result is never slower than the input.
/// Deterministic. Throws vantage::Error (usage) on bad limits or params. Cost:
/// sweeps × joints × (max_evaluations_per_joint × the two curves' travel time +
/// one E(Γ)).
BezierChain optimise_chain(BezierChain chain, const VehicleLimits& limits, bool periodic, const LioParams& params = {});

}  // namespace vantage::plan::trajectory
