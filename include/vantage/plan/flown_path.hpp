#pragma once
/// The path a tour or a trajectory flies, as coverage::FlownPath: its points and the plan's legs
/// (waypoint to waypoint) they fall in, for the line-of-sight and return-to-home checks along
/// it (coverage/path_sight.hpp).
#include <vector>

#include "vantage/coverage/path_sight.hpp"
#include "vantage/plan/tour/tour.hpp"
#include "vantage/plan/trajectory/plan_trajectory.hpp"

namespace vantage::plan {

/// A tour's densified path (tour::densify of `tour`): segment k → k + 1 lies in leg path[k + 1].leg
/// (a leg's end point is its own, the next leg's start is not repeated), legs from order[l] to
/// order[l + 1], a closed tour's last back to order[0]. O(points).
coverage::FlownPath tour_flown_path(const tour::Tour& tour, const std::vector<tour::PathPoint>& path);

/// A trajectory's profile samples: legs between consecutive visits in `order` (via points stay
/// inside their leg), the last one back to order[0] (the chain is closed). O(samples).
coverage::FlownPath trajectory_flown_path(const trajectory::Trajectory& t);

}  // namespace vantage::plan
