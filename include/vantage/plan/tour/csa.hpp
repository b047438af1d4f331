#pragma once
/// The clustered spiral-alternating tour, the method of the paper's Sec. 2.2.2 (after its ref.
/// [35]): the waypoints are clustered (k-means on positions, or labels the caller gives, e.g. the
/// disjoint polygons of the area), each cluster is flown as a spiral (spiral.hpp), the clusters
/// are visited in the Euclidean TSP order of their centroids and joined by Dubins legs, and the
/// headings of the whole order are then re-chosen by the heading DP (headings.hpp) — the paper's
/// "alternating line segments replaced with Dubins segments".
#include <cstdint>
#include <vector>

#include "vantage/core/budget.hpp"
#include "vantage/core/types.hpp"
#include "vantage/plan/tour/headings.hpp"

namespace vantage::plan::tour {

/// Parameters of csa_tour.
struct CsaOptions {
  /// Number of k-means clusters; 0: automatic (see csa_tour).
  int clusters = 0;
  /// Optional cluster label (any non-negative integers) of every waypoint, e.g. the index of the
  /// area polygon it belongs to; used instead of k-means when not empty.
  std::vector<int> cluster_of;
  /// Discretised headings per waypoint of the DP refinement (dp_headings).
  int headings = 16;
  /// Seed of k-means++ and of the ETSP over the cluster centroids.
  std::uint64_t seed = 1;
  Budget budget;  ///< the search stops at it with the best tour so far
  /// Throws vantage::Error (usage) naming the option: --clusters negative, --headings < 1, a
  /// negative label.
  void validate() const;
};

/// The clustered spiral-alternating tour at turning radius ρ (metres).
///
/// The clusters are visited in the ETSP order of their centroids (etsp_tour, closed or open as
/// the tour). Each cluster is flown as an open spiral over its onion layers (chain_layers): of
/// the variants that start at any point of its outer layer, flown inward (counter-clockwise) or
/// backward (outward), the one with the shortest Euclidean path from the previous cluster's exit
/// through the cluster to the next cluster's centroid is kept. The headings of the whole order
/// are those of dp_headings with `headings` values, unless the traversal headings
/// (traversal_headings) are shorter on that order — so the refinement never lengthens a tour.
///
/// Automatic clusters (clusters = 0, no labels): K = 1 and K = round(n / m) for m = 2, 3, 4, 6,
/// 9 and 12 points per cluster (those with 2 ≤ K ≤ n) are each built and the shortest tour is
/// kept. Small m wins where the waypoints are sparse against ρ (the alternating regime of the
/// paper, Sec. 2.2.2), larger m where they are dense (the spiral regime); on the paper's
/// 700 × 900 m lattice at ρ = 50 m and on 1000 random points in a 10 km square the best m was 2
/// (measured). K = 1 is exactly spiral_tour's order and headings, so with automatic clusters
/// csa_tour is never longer than spiral_tour on the same points.
///
/// Deterministic for given points and options. Throws vantage::Error for ρ ≤ 0 or not finite,
/// fewer than two points, a non-finite coordinate (naming the waypoint, 1-based), K > n, labels
/// whose count is not n, and what options.validate() throws. Cost: one dp_headings per K tried
/// (O(n · C³) closed, C = headings + 2) plus k-means, O(n · K) per Lloyd iteration; about 1 s
/// for 1000 points with 16 headings (7 values of K, closed, one core).
HeadedTour csa_tour(const std::vector<Vec2>& points, double turn_radius_m, bool closed, const CsaOptions& options = {});

}  // namespace vantage::plan::tour
