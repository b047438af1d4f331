#pragma once
/// A flight order for generated waypoints. Set cover and lattices produce waypoints in the order
/// they were chosen, which as a route zigzags across the area (and through the ridges between);
/// this orders them as a short open tour. Not the tour planner of the paper's Section 2.2.2 (no
/// turning radius, one UAV): a cheap, deterministic order for a first flight.
#include <cstddef>
#include <vector>

#include "vantage/core/budget.hpp"
#include "vantage/core/types.hpp"

namespace vantage::plan {

/// Visiting order (a permutation of 0..n-1) of a short open tour through `points`, by XY
/// distance: nearest neighbour from the point nearest the south-west corner of their bounds,
/// then 2-opt until no move shortens it (or `max_passes` passes). Deterministic. O(n²) per pass.
std::vector<std::size_t> short_tour_order(const std::vector<Vec3>& points, int max_passes = 50, const Budget& budget = {});

}  // namespace vantage::plan
