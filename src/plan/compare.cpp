#include "vantage/plan/compare.hpp"

#include <algorithm>

#include "vantage/core/error.hpp"
#include "vantage/plan/fleet/fleet_plans.hpp"

namespace vantage::plan {

namespace {

void finish(FleetResult& f) {
  for (const auto& a : f.aircraft) {
    if (f.status == PlannerStatus::kComplete && a.status != PlannerStatus::kComplete) f.reason = a.reason;
    f.status = worse(f.status, a.status);
  }
}

FleetResult tour_fleet(const PlannerProblem& problem, const std::string& method, const FleetRequest& fleet,
                       const Budget& budget) {
  tour::TourParams p = problem.tour_options;
  p.method = method;
  p.budget = budget;
  std::vector<Vec2> xy;
  for (const Vec3& w : problem.waypoints) xy.emplace_back(w.x(), w.y());
  FleetResult f;
  for (tour::PlannedTour& t : fleet::plan_fleet_tours(xy, p, fleet.uavs, fleet.mode)) {
    f.orders.push_back(t.tour.order);
    const std::size_t count = t.tour.order.size();
    f.aircraft.push_back(tour_result(method, count, std::move(t)));
  }
  return f;
}

FleetResult trajectory_fleet(const PlannerProblem& problem, const Planner& planner, const FleetRequest& fleet,
                             const Budget& budget, const trajectory::Trajectory* single) {
  if (!problem.site) throw_usage_error(std::string(planner.name()) + ": the planning problem needs a site");
  FleetResult f;
  trajectory::TrajectoryParams p = problem.trajectory_options;
  p.method = std::string(planner.name());
  p.budget = budget;
  fleet::FleetTrajectories planned =
      fleet::plan_fleet_trajectories(*problem.site, problem.waypoints, p, fleet.uavs, fleet.mode, single, &f.notes);
  f.orders = std::move(planned.orders);
  for (std::size_t k = 0; k < planned.aircraft.size(); ++k) {
    const PlannerStatus status = planned.aircraft[k].status;
    const std::size_t count = p.method == "tos" ? problem.waypoints.size() : f.orders[k].size();
    f.aircraft.push_back(trajectory_result(p.method, count, status, std::move(planned.aircraft[k])));
  }
  return f;
}

}  // namespace

void FleetRequest::validate() const {
  if (uavs < 1) throw_usage_error("`uavs` must be at least 1");
}

double FleetResult::makespan() const {
  double m = 0.0;
  for (const auto& a : aircraft) m = std::max(m, a.metric("time_s").value_or(a.metric("length_m").value_or(0.0)));
  return m;
}

FleetResult solve_fleet(const PlannerProblem& problem, std::string_view method, const FleetRequest& fleet, const Budget& budget,
                        const trajectory::Trajectory* single) {
  fleet.validate();
  const auto planner = require_planner(method);
  FleetResult f;
  if (planner->family() == PlannerFamily::kWaypoints && fleet.uavs != 1)
    throw_usage_error(std::string(method) + ": a waypoints method plans no fleet (`uavs` must be 1)");
  if (fleet.uavs == 1 && !single) {
    // One aircraft: the method itself, through the one interface.
    f.aircraft.push_back(planner->solve(problem, budget));
    const PlannerResult& a = f.aircraft.back();
    if (a.tour) f.orders.push_back(a.tour->tour.order);
    if (a.trajectory) f.orders.push_back(method == "tos" ? std::vector<std::size_t>{} : a.trajectory->order);
  } else if (planner->family() == PlannerFamily::kTour) {
    f = tour_fleet(problem, std::string(method), fleet, budget);
  } else {
    f = trajectory_fleet(problem, *planner, fleet, budget, single);
  }
  f.method = std::string(method);
  f.family = planner->family();
  finish(f);
  return f;
}

PlannerStatus Comparison::status() const {
  PlannerStatus s = PlannerStatus::kComplete;
  for (const auto& r : results) s = worse(s, r.status);
  return s;
}

Comparison compare(const PlannerProblem& problem, const std::vector<std::string>& methods, const Budget& budget,
                   const CompareOptions& options) {
  if (methods.empty()) throw_usage_error("a comparison needs at least one method");
  Comparison c;
  for (const std::string& m : methods) {
    if (options.stop_when_spent && !c.results.empty() && budget.spent()) {
      c.skipped.push_back(m);
      continue;
    }
    c.results.push_back(solve_fleet(problem, m, options.fleet, budget));
    if (options.on_result) options.on_result(c.results.back());
  }
  return c;
}

}  // namespace vantage::plan
