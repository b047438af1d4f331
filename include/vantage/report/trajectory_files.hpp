#pragma once
/// The files of `vantage plan trajectory`: trajectory.json, trajectory.csv (the timed path),
/// trajectory.png (the path coloured by speed over the coverage of what is flown, with the side
/// view), compare.csv/compare.md with --compare, and the flight plan of --out-plan.
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "vantage/coverage/audit.hpp"
#include "vantage/coverage/path_sight.hpp"
#include "vantage/coverage/revisit.hpp"
#include "vantage/coverage/target.hpp"
#include "vantage/io/staged_directory.hpp"
#include "vantage/plan/trajectory/plan_trajectory.hpp"
#include "vantage/report/trajectory_json.hpp"
#include "vantage/site/site.hpp"

namespace vantage::report {

struct TrajectoryFiles {
  const site::Site* site = nullptr;
  const coverage::Target* target = nullptr;
  const plan::trajectory::TrajectoryParams* params = nullptr;
  const plan::trajectory::Trajectory* trajectory = nullptr;
  /// A fleet's other aircraft (--uavs K, partition): drawn in trajectory.png with the first.
  std::vector<const plan::trajectory::Trajectory*> others;
  const coverage::Audit* audit = nullptr;  ///< of the flown path
  double along_track_m = 0.0;
  std::vector<TrajectoryComparisonRow> comparison;
  std::string out_plan;  ///< empty: none
  std::optional<io::PlanFormat> plan_format;
  double plan_step_m = 5.0;  ///< --out-plan: a waypoint every this many metres along the curve
  std::chrono::steady_clock::time_point started;
  /// A fleet of `uavs`: partition (each its own loop: `trajectory` and `others`) or spaced (all
  /// on `trajectory`'s loop, period/uavs apart).
  std::size_t uavs = 1;
  bool spaced = false;
  std::vector<std::vector<std::size_t>> orders;             ///< per aircraft: input indices flown
  std::vector<std::optional<double>> aircraft_coverage;     ///< per aircraft: its own path's
  std::string requested_method;                             ///< "auto" or the method
  std::string auto_summary;                                 ///< auto: which won, by how much
  const coverage::VisibilityOptions* visibility = nullptr;  ///< the audit's camera: coverage.gpkg (none when null)
  /// The line of sight and the return to home along the flown paths (null: not measured), and
  /// those paths (plan/flown_path.hpp), whose legs the map colours by line of sight.
  const coverage::LineOfSight* line_of_sight = nullptr;
  const coverage::ReturnToHome* rth = nullptr;
  const std::vector<coverage::FlownPath>* flown_paths = nullptr;
  bool view3d = true;  ///< write view3d.html (--no-view3d: not)
  const coverage::RevisitResult* revisit =
      nullptr;  ///< the fleet's revisit over `target` (the 3D view's revisit colours), or null
};

/// The record of a trajectory (and its audit, when given) as trajectory.json holds it.
TrajectoryRecord trajectory_record(const TrajectoryFiles& files);
/// One comparison row.
TrajectoryComparisonRow trajectory_comparison_row(const plan::trajectory::Trajectory& t, const coverage::Audit* audit);
/// Writes the files into `out` (staged) and returns the record written as trajectory.json.
TrajectoryRecord write_trajectory_files(io::StagedDirectory& out, const TrajectoryFiles& files);
/// The comparison as a Markdown table.
std::string trajectory_comparison_markdown(const std::vector<TrajectoryComparisonRow>& rows);
/// The timed samples of every aircraft, as trajectory.csv holds them: per aircraft (1-based uav)
/// its profile's samples; spaced aircraft fly the one loop offset by k·period/K, written from
/// the place each is at t = 0 through one period.
struct FleetSample {
  std::size_t uav = 1;
  const plan::trajectory::ProfileSample* sample = nullptr;
  double t = 0.0;  ///< on the fleet's clock
};
std::vector<FleetSample> fleet_samples(const TrajectoryFiles& files);
/// Positions every `step_m` metres along the profile, at every joint (the visited waypoints) and
/// at its last sample: the flown curve as camera positions for the audit and as plan waypoints.
std::vector<Vec3> sampled_positions(const plan::trajectory::SpeedProfile& profile, double step_m);

}  // namespace vantage::report
