#pragma once
/// A flight order for generated waypoints. Set cover and lattices produce waypoints in the order
/// they were chosen, which as a route zigzags across the area (and through the ridges between);
/// this orders them as a short open tour. Not the tour planner of the paper's Section 2.2.2 (no
/// turning radius, one UAV): a short, deterministic order for a first flight.
#include <cstddef>
#include <vector>

#include "vantage/core/budget.hpp"
#include "vantage/core/types.hpp"

namespace vantage::plan {

/// Visiting order (a permutation of 0..n-1) of a short open tour through `points`, by XY
/// distance: the library's one ETSP solver (tour::etsp_tour, open, default options) flown from
/// the end of the path nearer the south-west corner of the points' bounds. Its local search
/// stops at `budget` with the order so far. Deterministic. Cost: that of etsp_tour (O(n log n)
/// construction, then the bounded search; 1000 points well under a second).
std::vector<std::size_t> short_tour_order(const std::vector<Vec3>& points, const Budget& budget = {});

}  // namespace vantage::plan
