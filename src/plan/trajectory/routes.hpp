#pragma once
// Private to plan_trajectory: each method's route (visiting order + Bézier chain) before the
// clearance check, and the clearance check and repair shared by all of them.
#include <cstddef>
#include <vector>

#include "vantage/plan/trajectory/plan_trajectory.hpp"
#include "vantage/scene/scene.hpp"

namespace vantage::plan::trajectory::detail {

struct Route {
  std::vector<std::size_t> order;  // indices into `waypoints`, order[0] = 0
  std::vector<Vec3> waypoints;
  BezierChain chain;  // one joint per visit, in order
};

/// Algorithm 2: SOM order and visits, the initial chain, LIO.
Route som_route(const std::vector<Vec3>& waypoints, const TrajectoryParams& p);
/// The time-optimal strategy at one altitude, occlusion-unaware: lattice waypoints over the area
/// for a flat ground at the lowest surface, ETSP order, the initial chain, LIO.
Route tos_route(const site::Site& site, const std::vector<Vec3>& waypoints, const TrajectoryParams& p);
/// 3D alternating: ETSP order, every other leg straight (both tangents along its chord).
Route alternating_route(const std::vector<Vec3>& waypoints, const TrajectoryParams& p);
/// An evolutionary algorithm over the order and the joints' tangents (seeded).
Route ea_route(const std::vector<Vec3>& waypoints, const TrajectoryParams& p);

/// θ and ψ of a direction (not necessarily unit).
void set_direction(Joint& joint, const Vec3& direction);

/// Checks every curve of `chain` against `scene` (certified, scene::path_clearance) and inserts
/// via points over what is too close (at most `max_vias`), re-checking the new curves.
/// `joint_visit` gets −1 for each via. Returns the final clearance of every curve.
std::vector<CurveClearance> check_and_repair(const scene::Scene& scene, BezierChain& chain, std::vector<int>& joint_visit,
                                             double clearance_m, std::size_t max_vias, std::size_t& vias);

}  // namespace vantage::plan::trajectory::detail
