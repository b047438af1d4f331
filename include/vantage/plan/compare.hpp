#pragma once
/// What the CLI's --compare, --uavs and --max-uavs do, written once on top of the planner
/// interface (planner.hpp) for every family: several methods on one problem in one run
/// (compare), one method flown by K aircraft (solve_fleet).
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "vantage/core/budget.hpp"
#include "vantage/plan/fleet/fleet.hpp"
#include "vantage/plan/planner.hpp"

namespace vantage::plan {

/// How many aircraft fly a method and how they share the waypoints.
struct FleetRequest {
  int uavs = 1;  ///< at least 1
  fleet::FleetMode mode = fleet::FleetMode::kPartition;
  /// Throws vantage::Error (usage) naming `uavs` unless it is at least 1.
  void validate() const;
};

/// One method flown by a fleet (one aircraft included).
struct FleetResult {
  std::string method;
  PlannerFamily family = PlannerFamily::kTour;
  PlannerStatus status = PlannerStatus::kComplete;  ///< the worst of the aircraft's (worse())
  std::string reason;                               ///< the first aircraft's reason when not complete
  /// One result per aircraft; spaced: K copies of the one loop.
  std::vector<PlannerResult> aircraft;
  /// The input waypoint indices each aircraft visits, in flight order (empty for a method that
  /// flies its own waypoints, as the trajectory baseline tos does).
  std::vector<std::vector<std::size_t>> orders;
  /// Lines a user should read (K aircraft slower than K − 1, and why).
  std::vector<std::string> notes;
  /// The slowest aircraft's time_s (trajectories) or the longest one's length_m (tours: one
  /// airspeed, so the longest loop is the slowest). 0 for none.
  double makespan() const;
};

/// `method` flown by `fleet.uavs` aircraft on `problem` within `budget`. One aircraft: the
/// planner's solve. Spaced: K copies of one loop. Partition (tour and trajectory families):
/// one loop per share of the waypoints, grown one aircraft at a time so that K + 1 aircraft
/// are never slower than K unless no candidate manages it (fleet::plan_fleet_tours,
/// fleet::plan_fleet_trajectories). `single`: the one-aircraft trajectory already planned by
/// this method on this problem (reused, not planned again). Throws a usage error for an
/// unknown method, a fleet of a waypoints method and what the planner throws.
FleetResult solve_fleet(const PlannerProblem& problem, std::string_view method, const FleetRequest& fleet, const Budget& budget,
                        const trajectory::Trajectory* single = nullptr);

struct CompareOptions {
  FleetRequest fleet;  ///< every method flown by this fleet
  /// Methods after the budget is spent are not run (the first always is): `auto`'s rule.
  bool stop_when_spent = false;
  /// Called after each method, in order (the CLI prints or audits there).
  std::function<void(const FleetResult&)> on_result;
};

struct Comparison {
  std::vector<FleetResult> results;  ///< in the order of the methods run
  std::vector<std::string> skipped;  ///< stop_when_spent: the methods not run
  /// The worst status of the results.
  PlannerStatus status() const;
};

/// Every method of `methods` (any family; planner_method_names(family) for all of one) on the
/// same problem, each within `budget` (one budget for the whole comparison). Throws what
/// solve_fleet throws; an empty list is a usage error.
Comparison compare(const PlannerProblem& problem, const std::vector<std::string>& methods, const Budget& budget,
                   const CompareOptions& options = {});

}  // namespace vantage::plan
