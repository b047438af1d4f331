#pragma once
/// The visiting order of Algorithm 2 (paper Sec. 3.2.2): a self-organising map,
/// a ring of neurons that is pulled, epoch after epoch, through the
/// δ-neighbourhoods (spheres) of the waypoints, as in Faigl's growing
/// self-organising array for close-enough TSPs. Per epoch and per waypoint p
/// (in a random order Π(P)): the winner is the nearest neuron not yet a winner
/// this epoch; a new neuron is inserted at it and becomes p's winner; it and
/// its ring neighbours move toward s_p, the point of p's δ-sphere nearest to
/// the winner (eq. 14, with the neighbourhood function of eq. 15 over the ring
/// distance d, zero for d ≥ 0.2 M); at the end of the epoch all non-winners are
/// removed (so the ring holds between n and 2n neurons) and the gain decreases.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "vantage/core/budget.hpp"
#include "vantage/core/types.hpp"

namespace vantage::plan::trajectory {

/// Parameters of som_tour (defaults: the paper's Algorithm 2).
struct SomParams {
  double delta_m = 0.0;    ///< radius δ of the neighbourhood of every waypoint but
                           ///< p₁ (δ = 0 there), metres
  std::uint64_t seed = 1;  ///< seed of the permutations Π(P) (vantage::Rng)
  int max_epochs = 100;    ///< i_max
  double mu = 0.5;         ///< learning rate μ (eq. 14)
  double eta = 0.1;        ///< gain decreasing rate η: γ ← (1 − η)·γ per epoch
  double gain0 = 0.0;      ///< initial gain γ₀ (ring-distance scale of eq. 15); 0:
                           ///< the paper's 12.41 n + 0.6
  Budget budget;           ///< the epochs stop at it with the ring so far
  /// Throws vantage::Error (usage): "--delta" negative or not finite,
  /// max_epochs < 1, μ outside (0, 1], η outside [0, 1), gain0 negative or not
  /// finite.
  void validate() const;
};

/// A tour of Algorithm 2.
struct SomTour {
  /// The visiting order: a permutation of the input indices, order[0] = 0 (p₁).
  std::vector<std::size_t> order;
  /// s_p: where order[k] is visited, within δ of points[order[k]]; visit[0] =
  /// p₁ exactly.
  std::vector<Vec3> visit;
  int epochs = 0;  ///< epochs run
};

/// The SOM tour through `points` (3D, metres; points[0] is p₁, the start).
/// Deterministic for the points and params. Throws vantage::Error: usage for
/// bad params, input for a non-finite coordinate. Cost: O(epochs · n²) (n ≤ 2
/// points: immediate); single-threaded.
SomTour som_tour(const std::vector<Vec3>& points, const SomParams& params);

}  // namespace vantage::plan::trajectory
