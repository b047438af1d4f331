#pragma once
/// The grey wolf optimizer (Mirjalili, Mirjalili & Lewis 2014) over the visiting order and the
/// headings of a Dubins tour: the GWO baseline of the paper's Fig. 5c and Table 1. A baseline to
/// compare against, not a competitive solver.
#include <cstdint>
#include <vector>

#include "vantage/core/budget.hpp"
#include "vantage/core/types.hpp"
#include "vantage/plan/tour/headings.hpp"

namespace vantage::plan::tour {

/// Parameters of gwo_tour.
struct GwoOptions {
  int population = 30;     ///< wolves (≥ 4: α, β, δ and at least one ω)
  int iterations = 200;    ///< iterations at most (≥ 0); fewer for large n, see gwo_tour
  std::uint64_t seed = 1;  ///< vantage::Rng seed: the same seed gives the same tour
  Budget budget;           ///< the search stops at it with the best tour so far
  /// Throws vantage::Error (usage) naming --gwo-population or --gwo-iterations.
  void validate() const;
};

/// A tour found by the grey wolf optimizer at turning radius ρ (metres). GWO is continuous: a
/// wolf is a position in [0, 1]ⁿ × ℝⁿ, random keys (the order sorts the points by key) and one
/// heading per point; its fitness is the Dubins tour length of that order and those headings
/// (closing leg when `closed`). Each iteration every wolf moves to the mean of three steps, one
/// towards each of the three best wolves so far (α, β, δ): X ← L − A·|C·L − X| per coordinate,
/// A = a·(2r₁ − 1), C = 2r₂, with a falling linearly from 2 to 0 (exploration, then encircling).
/// The first pack holds the ETSP order with alternating headings and random wolves; α is the
/// best ever seen, so the result is never longer than the ETSP + alternating tour. Closed tours
/// are rotated to start at point 0.
///
/// Bounded time: iterations are capped so that population · iterations · n ≤ 10⁷ Dubins leg
/// evaluations (as ga_tour). Single-threaded, deterministic for given points and options. Throws
/// vantage::Error for ρ ≤ 0 or not finite, fewer than two points, a non-finite coordinate, and
/// what options.validate() throws.
HeadedTour gwo_tour(const std::vector<Vec2>& points, double turn_radius_m, bool closed, const GwoOptions& options = {});

}  // namespace vantage::plan::tour
