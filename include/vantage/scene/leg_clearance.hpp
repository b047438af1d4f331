#pragma once
/// Flight safety between waypoints: ground stations sample terrain only at waypoints, so a
/// ridge or a building between two waypoints goes unnoticed. This traces every leg.
#include <vector>

#include "vantage/core/types.hpp"
#include "vantage/scene/scene.hpp"

namespace vantage::scene {

struct LegClearance {
  std::size_t from = 0, to = 0;  ///< waypoint indices
  double length_m = 0.0;
  double min_clearance_m = 0.0;  ///< distance to the nearest surface along the leg (capped at the search radius)
  Vec3 at = Vec3::Zero();        ///< where the minimum is
  bool intersects = false;       ///< the straight leg passes through geometry
  bool capped = false;           ///< nothing within the search radius: min_clearance_m is a lower bound
};

/// Clearance of each leg (consecutive waypoints, and last → first when `closed`), sampled at
/// most `step_m` apart and refined around the minimum; distances beyond `search_radius_m` are
/// reported as that radius. Parallel over legs; deterministic.
std::vector<LegClearance> leg_clearances(const Scene& scene, const std::vector<Vec3>& waypoints, bool closed, double step_m = 1.0,
                                         double search_radius_m = 500.0);

}  // namespace vantage::scene
