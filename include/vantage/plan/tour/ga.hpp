#pragma once
/// A genetic algorithm over the visiting order and the headings of a Dubins tour: the GA baseline
/// of the paper's Fig. 5d and Table 1. A baseline to compare against, not a competitive solver.
#include <cstdint>
#include <vector>

#include "vantage/core/budget.hpp"
#include "vantage/core/types.hpp"
#include "vantage/plan/tour/headings.hpp"

namespace vantage::plan::tour {

/// Parameters of ga_tour.
struct GaOptions {
  int population = 60;     ///< individuals per generation (≥ 2)
  int generations = 300;   ///< generations at most (≥ 0); fewer for large n, see ga_tour
  int headings = 16;       ///< discretised headings a mutation draws from (≥ 1), as dp_headings
  std::uint64_t seed = 1;  ///< vantage::Rng seed: the same seed gives the same tour
  Budget budget;           ///< the search stops at it with the best tour so far
  /// Throws vantage::Error (usage) naming the option that is out of range.
  void validate() const;
};

/// A tour found by a genetic algorithm at turning radius ρ (metres). An individual is a
/// permutation of the points and a heading per point; its fitness is its Dubins tour length
/// (dubins_tour_length, closing leg when `closed`). The first population holds the ETSP order with
/// alternating headings (alternating_headings) and random permutations with random headings from
/// the `headings` uniform values. Each generation keeps the 2 best (elitism) and breeds the rest
/// from parents chosen by binary tournament: order crossover (OX) of the permutations, uniform crossover
/// of the headings, then mutations — a segment reversal (2-opt move), a swap, a heading changed to
/// a uniform value or to the direction of one of its legs. With elitism the result is never longer
/// than the ETSP + alternating individual. Closed tours are rotated to start at point 0.
///
/// Bounded time: the generations are capped so that population · generations · n ≤ 10⁷ Dubins
/// leg evaluations (about 3 s on one core): 1000 points with the defaults run 166 of the 300
/// generations, 100 points all of them. Single-threaded, deterministic for given points and
/// options. Throws vantage::Error for ρ ≤ 0 or not finite, fewer than two points, a non-finite
/// coordinate (naming the waypoint, 1-based), and what options.validate() throws.
HeadedTour ga_tour(const std::vector<Vec2>& points, double turn_radius_m, bool closed, const GaOptions& options = {});

}  // namespace vantage::plan::tour
