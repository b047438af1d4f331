#pragma once
/// Line of sight and return to home along flown paths (a tour's Dubins path, a trajectory's
/// curves, each aircraft of a fleet): the same checks as along an audit's straight legs
/// (line_of_sight.hpp, return_to_home.hpp), run over the densified path and reported per leg
/// of the plan (waypoint to waypoint), not per piece of polyline.
#include <cstddef>
#include <utility>
#include <vector>

#include "vantage/core/types.hpp"
#include "vantage/coverage/line_of_sight.hpp"
#include "vantage/coverage/return_to_home.hpp"
#include "vantage/coverage/target.hpp"
#include "vantage/scene/scene.hpp"

namespace vantage::coverage {

/// One aircraft's flown path, cut into the legs its plan names.
struct FlownPath {
  std::vector<Vec3> points;  ///< in flight order, ≥ 2 for any check to run
  /// Per segment points[k] → points[k + 1]: the leg it belongs to, 0-based, non-decreasing.
  std::vector<std::size_t> segment_leg;
  /// Per leg: the waypoints it flies from and to (indices into the plan's waypoints).
  std::vector<std::pair<std::size_t, std::size_t>> leg_ends;
  /// Throws an internal error when the sizes or the leg indices do not fit together.
  void validate() const;
};

/// The line of sight along every path, one LegSight per leg of every path (the first path's legs
/// first): each leg's segments merged — lengths, samples and lost metres summed, shares
/// length-weighted, stretches in metres from the leg's start (touching ones joined), the largest
/// distance. Totals over every leg. Deterministic on any thread count.
LineOfSight line_of_sight_along(const scene::Scene& scene, const std::vector<FlownPath>& paths,
                                const std::vector<Observer>& pilots, const std::vector<Observer>& radios,
                                const LineOfSightSettings& settings);

/// The way home from samples along every path (return_to_home over each), samples' `leg` the
/// leg numbered as in line_of_sight_along (the legs of all paths one after the other); the unsafe
/// share weighted by each path's length, the worst sample and the minimum safe altitude over all.
ReturnToHome return_to_home_along(const scene::Scene& scene, const std::vector<FlownPath>& paths, const Vec3& home,
                                  const RthSettings& settings, const Target* heights = nullptr);

}  // namespace vantage::coverage
