#pragma once
/// Camera positions of a plan: photo mode (the waypoints) or video mode (every `step_m` metres
/// along the straight legs between consecutive waypoints).
#include <vector>

#include "vantage/core/budget.hpp"
#include "vantage/core/types.hpp"

namespace vantage::coverage {

/// Positions every step_m along the polyline through `waypoints` (and back to the first when
/// `closed`), starting at the first waypoint and including every waypoint. step_m > 0. Refuses
/// (vantage::Error, kInput) a count of positions `budget`'s memory cannot hold, before any is made.
std::vector<Vec3> along_track_positions(const std::vector<Vec3>& waypoints, double step_m, bool closed,
                                        const Budget& budget = {});

}  // namespace vantage::coverage
