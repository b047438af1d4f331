#pragma once
/// What a crew can do about a coverage hole: the plan's waypoint nearest to it (the one to move
/// or lower) and, of the waypoints a fill-gaps run added, the one aimed at it.
#include <cstddef>
#include <optional>
#include <vector>

#include "vantage/core/types.hpp"

namespace vantage::coverage {

/// A point of a list and its horizontal distance, metres.
struct NearestPoint {
  std::size_t index = 0;
  double distance_m = 0.0;
};

/// The point of `points` nearest to `at` in XY (the first of equals); nullopt when there is none
/// (or every distance is NaN). O(points).
std::optional<NearestPoint> nearest_in_xy(const std::vector<Vec3>& points, const Vec2& at);

struct HoleRemedy {
  std::optional<NearestPoint> waypoint;  ///< the plan's waypoint nearest to the hole
  /// The added waypoint nearest to the hole, when one was added (`aimed` says whether it is the
  /// one added for this hole: nearer than every waypoint of the plan, or the plan has none —
  /// fill-gaps may have added its waypoints elsewhere, for another plan or other holes).
  std::optional<NearestPoint> added;
  bool aimed = false;
};

/// The remedy of the hole at `centroid` given the plan's `waypoints` and the waypoints a
/// fill-gaps run `added` (empty: none). O(waypoints + added).
HoleRemedy hole_remedy(const Vec2& centroid, const std::vector<Vec3>& waypoints, const std::vector<Vec3>& added);

}  // namespace vantage::coverage
