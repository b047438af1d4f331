#pragma once
/// A flight order for generated waypoints. Set cover and lattices produce waypoints in the order
/// they were chosen, which as a route zigzags across the area (and through the ridges between);
/// this orders them as a short open tour. Not the tour planner of the paper's Section 2.2.2 (no
/// turning radius, one UAV): the ETSP open path every tour method starts from.
#include <cstddef>
#include <vector>

#include "vantage/core/budget.hpp"
#include "vantage/core/types.hpp"

namespace vantage::plan {

/// Visiting order (a permutation of 0..n-1) of a short open tour through `points`, by XY
/// distance: tour::etsp_tour's open path (greedy edge, 2-opt/Or-opt, iterated local search) of
/// the points in their canonical order (by x, then y, then z), flown from the end nearer the
/// south-west corner of their bounds. Depends only on the set of points, not on their order.
/// Stops its search at `budget` with the path so far. Cost: etsp_tour's (under a second at 1000
/// points). Single-threaded.
std::vector<std::size_t> flight_order(const std::vector<Vec3>& points, const Budget& budget = {});

}  // namespace vantage::plan
