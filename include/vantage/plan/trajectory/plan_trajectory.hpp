#pragma once
/// One call for a multirotor trajectory (paper Sec. 3.2.2): the method by name — Algorithm 2
/// (SOM order + Bézier chain + LIO) or a baseline of the paper's comparison (TOS, 3D alternating,
/// an evolutionary algorithm) — under the same vehicle limits, then checked for clearance along
/// the whole curve against the site's surfaces, repaired where it is too close, and timed.
/// What `vantage plan trajectory` runs.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "vantage/core/types.hpp"
#include "vantage/plan/planner_status.hpp"
#include "vantage/plan/trajectory/bezier.hpp"
#include "vantage/plan/trajectory/lio.hpp"
#include "vantage/plan/trajectory/speed_profile.hpp"
#include "vantage/site/site.hpp"

namespace vantage::plan::trajectory {

struct TrajectoryParams {
  /// som, tos, 3daa or ea (trajectory_method_names()); "auto" (the CLI's default) is not planned
  /// here: the command plans every method and keeps choose_fastest's.
  std::string method = "auto";
  VehicleLimits limits;
  bool periodic = false;     ///< --loop: persistent surveillance, no stop at p₁
  double delta_m = 0.0;      ///< som: pass each waypoint (but the first) within δ
  std::uint64_t seed = 1;    ///< SOM permutations, the EA
  double clearance_m = 5.0;  ///< C2: least distance to any surface along the curve
  double ds_m = 0.25;        ///< arc-length step of the speed profile
  LioParams lio;
  /// tos: its one altitude (absolute z, metres); NaN = the mean height of the given waypoints.
  double tos_altitude_m = std::numeric_limits<double>::quiet_NaN();
  double fov_deg = 90.0;  ///< tos: the camera cone its lattice is laid out for
  int ea_population = 40;
  int ea_generations = 80;
  /// The budget of the call: the SOM epochs and the ETSP searches stop at it with the best so far.
  Budget budget;
  /// Throws a usage error naming the option.
  void validate() const;
};

/// The method names, in the order `--compare` lists them.
const std::vector<std::string>& trajectory_method_names();

/// The methods `auto` runs, most promising first (a budget that runs out keeps the first ones).
const std::vector<std::string>& auto_method_order();

/// One method's result as `auto` compares them.
struct MethodOutcome {
  std::string method;
  double time_s = 0.0;             ///< E(Γ), seconds
  std::optional<double> coverage;  ///< of the flown path, 0..1 (none: not audited)
  std::size_t clearance_violations = 0;
};

/// Coverage within this of the best counts as "not lower": the cameras every --along-track
/// metres fall elsewhere on every curve, which moves the coverage by hundredths of a per cent
/// between equally good paths (measured on the paper's scene: 0.02–0.06 percentage points).
inline constexpr double kAutoCoverageTolerance = 1e-3;

/// What `auto` keeps: the fastest outcome whose coverage is within kAutoCoverageTolerance of the
/// best coverage and whose clearance violations are the fewest; `runner_up` the next fastest of
/// those (none when it stands alone). Throws an internal error for no outcomes.
struct AutoChoice {
  std::size_t winner = 0;
  std::optional<std::size_t> runner_up;
  /// Faster methods left out for lower coverage or more clearance violations.
  std::vector<std::size_t> excluded;
};
AutoChoice choose_fastest(const std::vector<MethodOutcome>& outcomes);

/// Distance queries of the clearance check stop here (or at twice the required clearance, when
/// larger): a curve farther than this from everything has "at least" this clearance.
inline constexpr double kClearanceSearchRadiusM = 200.0;

/// The clearance of one curve of the chain, certified along its whole length.
struct CurveClearance {
  std::size_t curve = 0;
  double min_clearance_m = 0.0;  ///< least distance found (capped at the search radius)
  double certified_m = 0.0;      ///< lower bound over the curve
  Vec3 at = Vec3::Zero();        ///< where the least distance is
  bool violated = false;         ///< closer than the required clearance
  bool intersects = false;       ///< through geometry
  /// A waypoint at an end of the curve is itself closer than the required clearance: no path
  /// through it can keep the clearance, so the repair leaves the curve as it is.
  bool waypoint_too_close = false;
};

struct Trajectory {
  std::string method;
  /// The waypoints the trajectory visits, in order: for som, 3daa and ea the given waypoints
  /// (0-based input indices); for tos its own lattice waypoints (`waypoints` below), indexed
  /// into those.
  std::vector<std::size_t> order;
  std::vector<Vec3> waypoints;   ///< what `order` indexes (the input, or tos's lattice)
  BezierChain chain;             ///< closed; joints are the visits plus any via points
  std::vector<int> joint_visit;  ///< per joint: its position in `order`, or −1 for a via point
  SpeedProfile profile;
  std::vector<CurveClearance> clearance;  ///< one per curve of `chain`
  std::size_t vias = 0;                   ///< via points inserted by the clearance repair
  double seconds = 0.0;                   ///< wall time of planning (clearance included)
  double clearance_seconds = 0.0;         ///< of which the clearance checks and repair
  /// complete, or stopped_at_budget when a loop of the method stopped at TrajectoryParams::budget.
  PlannerStatus status = PlannerStatus::kComplete;
  /// Curves still closer than the required clearance after the repair.
  std::size_t violations() const;
  /// Least clearance over all curves.
  double min_clearance_m() const;
};

/// Plans the trajectory through `waypoints` (local frame; waypoints[0] is p₁, the start) over
/// `site`. Validates the parameters and the waypoints (≥ 2, finite). Deterministic for a seed.
Trajectory plan_trajectory(const site::Site& site, const std::vector<Vec3>& waypoints, const TrajectoryParams& params);

/// Turns: maximal runs of the ground track turning one way (stretches straighter than a 1 km
/// radius end them); sharp when the heading sweeps more than 120° — the fixed-wing definition.
struct TurnCount {
  int turns = 0;
  int sharp = 0;
};
TurnCount count_turns(const SpeedProfile& profile);

}  // namespace vantage::plan::trajectory
