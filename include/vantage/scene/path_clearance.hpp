#pragma once
/// Clearance along a curved path (a Bézier piece of a multirotor trajectory, a straight leg):
/// the least distance from the path to any surface, certified rather than sampled. The distance
/// to the surfaces is 1-Lipschitz in space, so along a path u ∈ [0, 1] → p(u) whose speed
/// |dp/du| is at most K, two samples d(u₀), d(u₁) bound every point between them from below by
/// (d(u₀) + d(u₁) − K·(u₁ − u₀)) / 2. An interval whose bound is under the required clearance is
/// split until the bound clears it or a sample falls under it: no wall, however thin, can hide
/// between the samples.
#include <functional>

#include "vantage/core/types.hpp"
#include "vantage/scene/scene.hpp"

namespace vantage::scene {

struct PathClearance {
  double min_clearance_m = 0.0;  ///< least distance found at a sample (capped at the search radius)
  double certified_m = 0.0;      ///< a lower bound of the distance over the whole path
  double at_u = 0.0;             ///< parameter of the least sample
  Vec3 at = Vec3::Zero();        ///< its position
  bool violated = false;         ///< a sample is closer than required (certified_m < required too)
  /// The path passes through geometry: a chord between two consecutive samples hits a surface
  /// (then min_clearance_m = certified_m = 0 and `at` is where it enters).
  bool intersects = false;
  std::size_t queries = 0;  ///< distance queries made
};

/// The clearance of `point` over u ∈ [0, 1] with speed bound `speed_bound_m` (K above, metres per
/// unit u; for a cubic Bézier 3·max |P_{i+1} − P_i| of its control polygon), against
/// `required_m`: sampled first at most min(required/2, 1 m)-ish apart in path length, then
/// split where needed down to 1 mm of path. `search_radius_m` caps each distance query (a
/// clearance of the radius means "at least"). Single-threaded; deterministic.
PathClearance path_clearance(const Scene& scene, const std::function<Vec3(double)>& point, double speed_bound_m,
                             double required_m, double search_radius_m = 500.0);

}  // namespace vantage::scene
