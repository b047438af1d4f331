#pragma once
/// k-means clustering of waypoint positions: the clusters of the paper's clustered
/// spiral-alternating tour (Sec. 2.2.2) when the area does not give them.
#include <cstdint>
#include <vector>

#include "vantage/core/types.hpp"

namespace vantage::plan::tour {

/// A cluster label in 0..k-1 for every point (XY, metres): k-means++ seeding (Arthur &
/// Vassilvitskii 2007) drawn from vantage::Rng(seed), then Lloyd iterations until no label
/// changes (at most 100). No cluster is ever empty: an emptied one is re-seeded at the point
/// farthest from its own centre (among clusters that can spare one), so k distinct labels appear
/// even when points coincide. Labels are numbered by first appearance along the input (point 0
/// is in cluster 0). Deterministic for given points, k and seed. Throws vantage::Error (usage)
/// "--clusters must be between 1 and the number of waypoints (N)" unless 1 ≤ k ≤ N, and (input)
/// naming a waypoint (1-based) with a non-finite coordinate. Cost: O(n · k) per iteration.
std::vector<int> kmeans_clusters(const std::vector<Vec2>& points, int k, std::uint64_t seed);

}  // namespace vantage::plan::tour
