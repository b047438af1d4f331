#pragma once
/// The Euclidean TSP order of waypoints: the visiting order a tour planner starts from (the
/// alternating algorithm of Savla et al., the paper's Sec. 2.2.2, takes the ETSP order and then
/// chooses headings). A heuristic, not an exact solver: greedy-edge construction, then 2-opt and
/// Or-opt on k-nearest-neighbour candidate lists with don't-look bits, then an iterated local
/// search (segment-swap kicks, kept only when the tour gets shorter).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "vantage/core/budget.hpp"
#include "vantage/core/types.hpp"

namespace vantage::plan::tour {

/// Parameters of etsp_tour.
struct EtspOptions {
  /// Closed loop (back to the first point) or open path with free ends.
  bool closed = true;
  /// Candidate neighbours per point for the moves; 10 is the usual choice for 2-opt/Or-opt
  /// (Johnson & McGeoch, "The TSP: a case study in local optimization", 1997).
  int neighbours = 10;
  /// Kicks of the iterated local search; negative: automatic (grows with n, bounded so that
  /// 1000 points take well under a second). 0: local search only.
  long kicks = -1;
  /// Seed of the kicks (vantage::Rng). The result depends only on the points and the options.
  std::uint64_t seed = 1;
  /// The local search and the kicks stop at it with the tour so far (always a valid tour).
  Budget budget;
  /// Throws vantage::Error (usage) naming the bad field.
  void validate() const;
};

/// A tour: `order` is a permutation of 0..n-1 (closed tours start at point 0), `length_m` the
/// length of the closed loop or open path in the points' units.
struct EtspTour {
  std::vector<std::size_t> order;
  double length_m = 0.0;
};

/// A short tour through `points` (XY). Deterministic for given points and options; throws
/// vantage::Error (input) naming a point with a non-finite coordinate. n ≤ 4 (closed) or n ≤ 3
/// (open) are solved exactly. Cost: O(n log n) construction and neighbour lists, then
/// O(kicks · n) at worst for the search (each kick copies the tour). Single-threaded.
EtspTour etsp_tour(const std::vector<Vec2>& points, const EtspOptions& options = {});

/// Length of visiting `points` in `order` (closed adds the leg back to the first). O(n).
double tour_length(const std::vector<Vec2>& points, const std::vector<std::size_t>& order, bool closed);

}  // namespace vantage::plan::tour
