#include "vantage/plan/planner_status.hpp"

namespace vantage::plan {

std::string planner_status_name(PlannerStatus status) {
  switch (status) {
    case PlannerStatus::kComplete: return "complete";
    case PlannerStatus::kStoppedAtBudget: return "stopped_at_budget";
    case PlannerStatus::kInfeasible: return "infeasible";
  }
  return "complete";
}

PlannerStatus worse(PlannerStatus a, PlannerStatus b) {
  const auto rank = [](PlannerStatus s) {
    return s == PlannerStatus::kInfeasible ? 2 : s == PlannerStatus::kStoppedAtBudget ? 1 : 0;
  };
  return rank(a) >= rank(b) ? a : b;
}

}  // namespace vantage::plan
