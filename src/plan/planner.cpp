#include "vantage/plan/planner.hpp"

#include <algorithm>

#include "vantage/core/error.hpp"
#include "vantage/coverage/metrics.hpp"
#include "vantage/plan/fleet/fleet.hpp"

namespace vantage::plan {

namespace {

// The registry: every method once, each family in its --compare order (tour_method_names,
// trajectory_method_names), then `auto`.
const std::vector<PlannerInfo> kMethods = {
    {"lattice", PlannerFamily::kWaypoints, "triangular lattice of camera footprints over the area (paper Sec. 2.2.1)"},
    {"art-gallery", PlannerFamily::kWaypoints, "art-gallery guards of the area and its obstacles (paper Algorithm 1)"},
    {"greedy", PlannerFamily::kWaypoints, "greedy set cover of occlusion-aware vantage sets up to the target coverage"},
    {"spiral", PlannerFamily::kTour, "nested convex hulls flown counter-clockwise, chained inward (paper Sec. 2.2.2)"},
    {"alternating", PlannerFamily::kTour, "ETSP order, headings by the alternating algorithm (Savla et al.)"},
    {"ga", PlannerFamily::kTour, "genetic algorithm over order and headings (the paper's GA baseline)"},
    {"gwo", PlannerFamily::kTour, "grey wolf optimizer over order and headings (the paper's GWO baseline)"},
    {"dp", PlannerFamily::kTour, "ETSP order, best headings by dynamic programming (within --delta of each waypoint)"},
    {"csa", PlannerFamily::kTour, "clustered spiral-alternating: clusters in ETSP order, DP headings (the default)"},
    {"tos", PlannerFamily::kTrajectory, "its own one-altitude lattice, flown as a smooth trajectory (TOS baseline)"},
    {"3daa", PlannerFamily::kTrajectory, "3D alternating algorithm through the waypoints (baseline)"},
    {"ea", PlannerFamily::kTrajectory, "evolutionary algorithm over the order and tangents (baseline)"},
    {"som", PlannerFamily::kTrajectory, "SOM order, Bezier chain and LIO speed profile (paper Algorithm 2)"},
    {"auto", PlannerFamily::kTrajectory, "som, ea, 3daa and tos while the budget lasts; the fastest at the best coverage"},
};

void need_site(const PlannerProblem& p, std::string_view method) {
  if (!p.site) throw_usage_error(std::string(method) + ": the planning problem needs a site");
}

// A method as registered: its name, family and description from the table.
class RegisteredPlanner : public Planner {
 public:
  explicit RegisteredPlanner(const PlannerInfo& info) : info_(info) {}
  std::string_view name() const override { return info_.name; }
  PlannerFamily family() const override { return info_.family; }
  std::string_view description() const override { return info_.description; }

 protected:
  PlannerInfo info_;
};

class WaypointPlanner final : public RegisteredPlanner {
 public:
  using RegisteredPlanner::RegisteredPlanner;

  PlannerResult solve(const PlannerProblem& problem, const Budget& budget) const override {
    need_site(problem, info_.name);
    if (!problem.kernel) throw_usage_error(info_.name + ": the planning problem needs a visibility kernel over the site");
    WaypointPlanningParams p = problem.waypoint_options;
    p.method = info_.name;
    p.budget = budget;
    PlannerResult r;
    r.method = info_.name;
    r.family = family();
    r.waypoints = plan_waypoints(*problem.site, *problem.kernel, p);
    const GeneratedWaypoints& g = r.waypoints->generated;
    r.status = r.waypoints->status;
    r.reason = g.status_message;
    if (r.status == PlannerStatus::kStoppedAtBudget && r.reason.empty())
      r.reason = "the budget ran out: the best waypoints so far";
    r.metrics = {{"count", double(r.waypoints->positions.size())},
                 {"coverage", r.waypoints->metrics.coverage},
                 {"seconds", r.waypoints->planning_seconds}};
    r.log.push_back(info_.name + ": " + std::to_string(r.waypoints->positions.size()) + " waypoints");
    for (const auto& w : g.warnings) r.log.push_back(w);
    return r;
  }
};

class TourPlanner final : public RegisteredPlanner {
 public:
  using RegisteredPlanner::RegisteredPlanner;

  PlannerResult solve(const PlannerProblem& problem, const Budget& budget) const override {
    tour::TourParams p = problem.tour_options;
    p.method = info_.name;
    p.budget = budget;
    std::vector<Vec2> xy;
    for (const Vec3& w : problem.waypoints) xy.emplace_back(w.x(), w.y());
    return tour_result(info_.name, xy.size(), tour::plan_tour(xy, p));
  }
};

class TrajectoryPlanner final : public RegisteredPlanner {
 public:
  using RegisteredPlanner::RegisteredPlanner;

  PlannerResult solve(const PlannerProblem& problem, const Budget& budget) const override {
    need_site(problem, info_.name);
    trajectory::TrajectoryParams p = problem.trajectory_options;
    p.budget = budget;
    const BudgetWatch watch(budget);  // auto: any of its methods stopped
    std::vector<std::string> log;
    trajectory::Trajectory t;
    if (info_.name == "auto") {
      t = plan_auto(problem, p, budget, log);
    } else {
      p.method = info_.name;
      t = trajectory::plan_trajectory(*problem.site, problem.waypoints, p);
    }
    PlannerResult r = trajectory_result(info_.name, problem.waypoints.size(), watch.status(), std::move(t));
    log.insert(log.end(), r.log.begin(), r.log.end());
    r.log = std::move(log);
    return r;
  }

 private:
  // auto: the methods of auto_method_order while the budget lasts (at least one), the fastest
  // kept (choose_fastest; with a target, by the coverage of cameras every along_track_m too).
  static trajectory::Trajectory plan_auto(const PlannerProblem& problem, trajectory::TrajectoryParams p, const Budget& budget,
                                          std::vector<std::string>& log) {
    std::vector<trajectory::Trajectory> planned;
    std::vector<trajectory::MethodOutcome> outcomes;
    for (const std::string& m : trajectory::auto_method_order()) {
      if (!planned.empty() && budget.spent()) {
        log.push_back("auto: " + m + " not run (the budget is spent)");
        continue;
      }
      p.method = m;
      planned.push_back(trajectory::plan_trajectory(*problem.site, problem.waypoints, p));
      std::optional<double> coverage;
      if (problem.kernel) {
        const coverage::TimedRoute route = fleet::profile_route(planned.back().profile, problem.along_track_m);
        coverage = coverage::compute_metrics(problem.kernel->target(), problem.kernel->accumulate(route.positions)).coverage;
      }
      outcomes.push_back({m, planned.back().profile.time_s, coverage, planned.back().violations()});
    }
    const trajectory::AutoChoice c = trajectory::choose_fastest(outcomes);
    log.push_back("auto: " + planned[c.winner].method + " won");
    return std::move(planned[c.winner]);
  }
};

}  // namespace

std::string family_name(PlannerFamily family) {
  switch (family) {
    case PlannerFamily::kWaypoints: return "waypoints";
    case PlannerFamily::kTour: return "tour";
    case PlannerFamily::kTrajectory: return "trajectory";
  }
  return "waypoints";
}

std::optional<double> PlannerResult::metric(std::string_view name) const {
  for (const auto& [k, v] : metrics)
    if (k == name) return v;
  return std::nullopt;
}

const std::vector<PlannerInfo>& planner_methods() { return kMethods; }

std::vector<std::string> planner_method_names(PlannerFamily family) {
  std::vector<std::string> out;
  for (const auto& m : kMethods)
    if (m.family == family) out.push_back(m.name);
  return out;
}

std::unique_ptr<Planner> make_planner(std::string_view name) {
  for (const auto& m : kMethods) {
    if (m.name != name) continue;
    switch (m.family) {
      case PlannerFamily::kWaypoints: return std::make_unique<WaypointPlanner>(m);
      case PlannerFamily::kTour: return std::make_unique<TourPlanner>(m);
      case PlannerFamily::kTrajectory: return std::make_unique<TrajectoryPlanner>(m);
    }
  }
  return nullptr;
}

std::unique_ptr<Planner> require_planner(std::string_view name) {
  auto planner = make_planner(name);
  if (!planner) {
    std::string names;
    for (const auto& m : kMethods) names += (names.empty() ? "" : ", ") + m.name;
    throw_usage_error("unknown planning method '" + std::string(name) + "' (one of " + names + ")");
  }
  return planner;
}

PlannerResult solve(std::string_view name, const PlannerProblem& problem, const Budget& budget) {
  return require_planner(name)->solve(problem, budget);
}

PlannerResult tour_result(const std::string& method, std::size_t count, tour::PlannedTour planned) {
  PlannerResult r;
  r.method = method;
  r.family = PlannerFamily::kTour;
  r.status = planned.status;
  if (r.status == PlannerStatus::kStoppedAtBudget) r.reason = "the budget ran out: the best tour so far";
  r.metrics = {{"count", double(count)},
               {"length_m", planned.tour.length_m()},
               {"etsp_length_m", planned.etsp_length_m},
               {"seconds", planned.seconds}};
  r.log.push_back(method + ": " + std::to_string(count) + " waypoints");
  r.tour = std::move(planned);
  return r;
}

PlannerResult trajectory_result(const std::string& method, std::size_t count, PlannerStatus status,
                                trajectory::Trajectory planned) {
  PlannerResult r;
  r.method = method;
  r.family = PlannerFamily::kTrajectory;
  r.status = status;
  if (r.status == PlannerStatus::kStoppedAtBudget) r.reason = "the budget ran out: the best trajectory so far";
  const trajectory::Trajectory& t = planned;
  r.metrics = {{"count", double(count)},
               {"length_m", t.profile.length_m},
               {"time_s", t.profile.time_s},
               {"clearance_violations", double(t.violations())},
               {"seconds", t.seconds}};
  r.log.push_back(t.method + ": " + std::to_string(t.order.size()) + " waypoints");
  r.trajectory = std::move(planned);
  return r;
}

}  // namespace vantage::plan
