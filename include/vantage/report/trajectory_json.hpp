#pragma once
/// trajectory.json, the result of `vantage plan trajectory`: one record type, its writer and its
/// reader (used by the command and by `vantage report`). Keys in the README.
#include <optional>
#include <string>
#include <vector>

#include "vantage/core/types.hpp"
#include "vantage/coverage/line_of_sight.hpp"
#include "vantage/coverage/return_to_home.hpp"

namespace vantage::report {

/// A curve of the trajectory closer to a surface than required (after the repair).
struct ClearanceViolationRow {
  std::size_t curve = 0;
  double min_clearance_m = 0.0;
  Vec3 at = Vec3::Zero();
  bool intersects = false;          ///< through geometry
  bool waypoint_too_close = false;  ///< an end waypoint is itself too close: not repairable
};

/// One method's trajectory in a --compare run (the paper's Tables 2 and 3 columns and more).
struct TrajectoryComparisonRow {
  std::string method;
  double time_s = 0.0, length_m = 0.0, mean_speed_mps = 0.0, max_speed_mps = 0.0, seconds = 0.0;
  std::size_t waypoints = 0, sharp_turns = 0, clearance_violations = 0;
  std::optional<double> coverage;
  bool chosen = false;    ///< the trajectory written (auto's winner, or the --method given)
  double behind_s = 0.0;  ///< time_s minus the chosen one's (negative: faster but not eligible)
  std::string note;       ///< why auto left it out, if it did
};

/// One aircraft of a fleet (--uavs K): its own loop (partition) or its place on the one loop
/// (spaced).
struct TrajectoryAircraftRow {
  std::size_t uav = 1;    ///< 1-based
  std::size_t count = 0;  ///< waypoints it visits
  double length_m = 0.0, time_s = 0.0;
  double offset_s = 0.0;           ///< spaced: how far ahead on the loop it flies, seconds
  std::optional<double> coverage;  ///< of its own path alone
  std::vector<std::size_t> order;  ///< 0-based input indices in flight order (empty for tos)
};

struct TrajectoryRecord {
  std::string vehicle = "multirotor";
  std::string method;  ///< the method flown
  /// complete or stopped_at_budget (plan::planner_status_name): the worst of the aircraft's.
  std::string status = "complete";
  std::string requested_method;  ///< as asked: "auto" or the method itself
  std::string auto_summary;      ///< auto: which won and by how much, in words
  bool periodic = false;
  std::size_t count = 0;  ///< waypoints visited (all aircraft's)
  std::size_t uavs = 1;
  std::string fleet;  ///< "spaced" or "partition" with several aircraft, else empty
  /// What `coverage` is of: "the flown path", or the union of the fleet's paths.
  std::string coverage_of = "the flown path";
  double v_hor = 0, v_ver = 0, a_hor = 0, a_ver = 0;  ///< the limits used ("limits" in JSON)
  double delta_m = 0.0;
  std::size_t seed = 0;
  /// Fleets: length summed over the aircraft, time_s the makespan (the slowest aircraft), the
  /// mean speed the summed length over the summed times, the max speed over all.
  double length_m = 0.0, time_s = 0.0, mean_speed_mps = 0.0, max_speed_mps = 0.0;
  std::size_t slowest_uav = 1;  ///< 1-based: the aircraft whose time is time_s
  std::size_t turns = 0, sharp_turns = 0;
  double clearance_m = 0.0;      ///< required
  double min_clearance_m = 0.0;  ///< least along the whole curve
  std::size_t vias = 0;          ///< via points the repair inserted
  std::vector<ClearanceViolationRow> clearance_violations;
  std::optional<double> coverage, covered_area_m2, target_area_m2, along_track_m;
  std::size_t cameras = 0;
  double seconds = 0.0, clearance_seconds = 0.0, total_seconds = 0.0;
  std::vector<double> curve_time_s;  ///< per curve (leg), seconds
  std::vector<std::size_t> order;    ///< input indices (tos: indices into `visits`' own lattice)
  std::vector<Vec3> visits;          ///< the waypoints in visiting order, where they are passed
  std::vector<TrajectoryComparisonRow> comparison;
  std::vector<TrajectoryAircraftRow> aircraft;  ///< one per UAV
  std::vector<std::string> inputs, warnings;
};

/// Writes `record` as JSON, atomically, with the line of sight and the return to home along the
/// flown path when measured (`line_of_sight`, `rth`, `sight_legs`). Throws kIo naming the file.
void write_trajectory_json(const std::string& path, const TrajectoryRecord& record, const coverage::LineOfSight* los = nullptr,
                           const coverage::ReturnToHome* rth = nullptr);
/// Reads a trajectory.json; absent keys keep their defaults, a wrong type is a kInput error
/// naming the file and key.
TrajectoryRecord read_trajectory_json(const std::string& path);

}  // namespace vantage::report
