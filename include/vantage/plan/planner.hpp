#pragma once
/// Every planning method of the three families behind one interface, in the spirit of OMPL's
/// Planner::solve → PlannerStatus: a problem (the site when the method needs one, the waypoints
/// to visit, the vehicle and the options of the family) and a per-call budget go in; a result
/// comes out with its status, the waypoint set, tour or trajectory, its metrics and a log.
/// Each method is registered once by name with its family and a one-line description
/// (planner_methods(); `vantage plan methods` lists them), and looked up by name (make_planner).
/// The CLI's --compare and its fleets call only this interface.
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "vantage/core/budget.hpp"
#include "vantage/core/types.hpp"
#include "vantage/coverage/visibility.hpp"
#include "vantage/plan/planner_status.hpp"
#include "vantage/plan/tour/plan_tour.hpp"
#include "vantage/plan/trajectory/plan_trajectory.hpp"
#include "vantage/plan/waypoint_planning.hpp"
#include "vantage/site/site.hpp"

namespace vantage::plan {

enum class PlannerFamily {
  kWaypoints,   ///< where to take the pictures: a waypoint set over a site
  kTour,        ///< a fixed-wing tour (Dubins legs) through given waypoints
  kTrajectory,  ///< a timed multirotor trajectory through given waypoints, over a site
};

/// "waypoints", "tour", "trajectory".
std::string family_name(PlannerFamily family);

/// One planning problem. Pointers are borrowed and must outlive the call.
struct PlannerProblem {
  /// waypoints and trajectory: required (the surfaces); tour: not used (may be null).
  const site::Site* site = nullptr;
  /// A kernel over the site's target: waypoints plan and audit with it (required); trajectory
  /// `auto` audits its candidates with it (coverage decides between them; null: the fastest wins).
  const coverage::VisibilityKernel* kernel = nullptr;
  /// tour and trajectory: the waypoints to visit, local frame (a tour uses their XY).
  std::vector<Vec3> waypoints;
  /// The options of each family; the method field of each is set by the planner.
  WaypointPlanningParams waypoint_options;
  tour::TourParams tour_options;
  trajectory::TrajectoryParams trajectory_options;
  /// trajectory `auto`: cameras every this many metres of the flown curve for its audits.
  double along_track_m = 5.0;
};

struct PlannerResult {
  std::string method;
  PlannerFamily family = PlannerFamily::kWaypoints;
  PlannerStatus status = PlannerStatus::kComplete;
  std::string reason;  ///< why, when not complete
  /// The family's result (exactly one is set).
  std::optional<PlannedWaypoints> waypoints;
  std::optional<tour::PlannedTour> tour;
  std::optional<trajectory::Trajectory> trajectory;
  /// Numbers every family has: "count" (waypoints), "length_m", "time_s" (flight, when known),
  /// "seconds" (to plan); then the family's own.
  std::vector<std::pair<std::string, double>> metrics;
  std::vector<std::string> log;  ///< what the method did, one line each
  /// The metric called `name`, or nullopt.
  std::optional<double> metric(std::string_view name) const;
};

class Planner {
 public:
  virtual ~Planner() = default;
  virtual std::string_view name() const = 0;
  virtual PlannerFamily family() const = 0;
  virtual std::string_view description() const = 0;
  /// Plans `problem` within `budget` (passed to every loop of the method; it overrides the
  /// budget fields of the problem's options). Throws vantage::Error for a problem the method
  /// cannot take (a missing site, too few waypoints, bad options) and for a budget spent
  /// before any result exists; otherwise returns a result with its status.
  virtual PlannerResult solve(const PlannerProblem& problem, const Budget& budget) const = 0;
};

/// One registered method.
struct PlannerInfo {
  std::string name;
  PlannerFamily family;
  std::string description;
};

/// Every method, once: waypoints first, then tours, then trajectories, each family in its
/// --compare order.
const std::vector<PlannerInfo>& planner_methods();
/// The names of one family's methods, in that order.
std::vector<std::string> planner_method_names(PlannerFamily family);
/// The method called `name`, or nullptr when none is registered.
std::unique_ptr<Planner> make_planner(std::string_view name);
/// make_planner(name)->solve(problem, budget); a usage error names an unknown method.
PlannerResult solve(std::string_view name, const PlannerProblem& problem, const Budget& budget);
/// make_planner(name), or a usage error naming an unknown method and listing the known ones.
std::unique_ptr<Planner> require_planner(std::string_view name);

/// The result of a tour planned by `method` through `count` waypoints: its status (a reason
/// when stopped at its budget), metrics (count, length_m, etsp_length_m, seconds) and log.
PlannerResult tour_result(const std::string& method, std::size_t count, tour::PlannedTour planned);
/// The result of a planned trajectory through `count` waypoints with `status`: metrics
/// (count, length_m, time_s, clearance_violations, seconds) and log.
PlannerResult trajectory_result(const std::string& method, std::size_t count, PlannerStatus status,
                                trajectory::Trajectory planned);

}  // namespace vantage::plan
