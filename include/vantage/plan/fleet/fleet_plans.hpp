#pragma once
/// The loops of K aircraft, for one planning method: fixed-wing tours or multirotor
/// trajectories, spaced on one loop or one loop per share of the waypoints (paper Sec. 2.2.2,
/// 3.2.2), and the timed routes the revisit metrics fly.
#include <string>
#include <vector>

#include "vantage/plan/fleet/fleet.hpp"
#include "vantage/plan/tour/plan_tour.hpp"
#include "vantage/plan/trajectory/plan_trajectory.hpp"
#include "vantage/site/site.hpp"

namespace vantage::plan::fleet {

/// Tours of `uavs` fixed-wing aircraft through `xy` by the method of `p`: one tour (uavs = 1),
/// K copies of one loop (spaced) or one loop per share (partition): the cluster fleet of two
/// (tour::plan_cluster_fleet), then grown one aircraft at a time — for each K the better
/// (shorter longest loop) of the K−1 fleet with its longest share split between two aircraft
/// and a fresh cluster fleet of K — so that K + 1 aircraft are never slower than K unless both
/// candidates are. Throws what plan_tour throws. Cost: about 2·K cluster fleets.
std::vector<tour::PlannedTour> plan_fleet_tours(const std::vector<Vec2>& xy, const tour::TourParams& p, int uavs, FleetMode mode);

/// Cameras every `step_m` metres along each tour at altitude `z` (per waypoint), flown at
/// `speed_mps`, as timed loops; spaced: the first loop offset K times (spaced_routes).
std::vector<coverage::TimedRoute> tour_fleet_routes(const std::vector<tour::PlannedTour>& tours, const std::vector<double>& z,
                                                    double step_m, double speed_mps, FleetMode mode);

/// The trajectories of K multirotors, each with the input waypoint indices it visits in flight
/// order (empty for tos, which flies its own lattice).
struct FleetTrajectories {
  std::vector<trajectory::Trajectory> aircraft;
  std::vector<std::vector<std::size_t>> orders;
};

/// One loop (uavs = 1 or spaced: copies of `single` when given, else planned) or one loop per
/// share of the waypoints, at least two waypoints each. The partition is grown one aircraft at a
/// time from the whole set: for each K the K−1 partition with its slowest share cut in two
/// (split_slowest) and a fresh partition_waypoints are both planned, and the one with the lower
/// makespan kept, so that K aircraft are not slower than the K−1 kept before unless neither
/// candidate manages it — then a line in *notes says so. Throws what plan_trajectory throws.
/// Cost: up to 2·K·(K+1)/2 plan_trajectory calls on shares (identical shares planned once).
FleetTrajectories plan_fleet_trajectories(const site::Site& site, const std::vector<Vec3>& waypoints,
                                          const trajectory::TrajectoryParams& p, int uavs, FleetMode mode,
                                          const trajectory::Trajectory* single = nullptr,
                                          std::vector<std::string>* notes = nullptr);

/// The slowest aircraft's time (the makespan), seconds; 0 for none.
double makespan_s(const FleetTrajectories& fleet);

/// Each trajectory's timed profile sampled every `step_m` metres; spaced: the first offset K times.
std::vector<coverage::TimedRoute> trajectory_fleet_routes(const std::vector<trajectory::Trajectory>& aircraft, double step_m,
                                                          FleetMode mode);

}  // namespace vantage::plan::fleet
