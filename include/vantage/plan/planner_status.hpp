#pragma once
/// How a planning call ended, for every family (waypoints, tours, trajectories), in the spirit
/// of OMPL's PlannerStatus: the result is complete, was cut short by its budget (the best found
/// so far), or the method could not meet its goal (with a reason). Problems with no answer at
/// all (bad input, too few waypoints, a budget spent before any result) are vantage::Error.
#include <cstdint>
#include <string>

#include "vantage/core/budget.hpp"

namespace vantage::plan {

enum class PlannerStatus {
  kComplete,         ///< the method ran to its end
  kStoppedAtBudget,  ///< the budget ran out (or was cancelled): the best result so far
  kInfeasible,       ///< the method's goal cannot be met (greedy: the target coverage); see the reason
};

/// "complete", "stopped_at_budget", "infeasible": the `status` of every result file.
std::string planner_status_name(PlannerStatus status);

/// The more severe of two (infeasible, then stopped_at_budget, then complete): the status of a
/// fleet or a comparison from its members'.
PlannerStatus worse(PlannerStatus a, PlannerStatus b);

/// Whether a loop stopped at `budget` since the watch was made (Budget::stops grew): a call
/// made under a budget tells a cut-short result from a finished one. O(1).
class BudgetWatch {
 public:
  explicit BudgetWatch(const Budget& budget) : budget_(budget), stops_(budget.stops()) {}
  bool stopped() const { return budget_.stops() > stops_; }
  PlannerStatus status() const { return stopped() ? PlannerStatus::kStoppedAtBudget : PlannerStatus::kComplete; }

 private:
  Budget budget_;
  std::uint64_t stops_;
};

}  // namespace vantage::plan
