#include "vantage/optimize/altitude_study.hpp"

#include <algorithm>

namespace vantage::optimize {

namespace {

// The uniform baseline is held to the coverage the optimizer had to keep: the target when one is
// given and reached, else the optimum's coverage.
double uniform_goal(const AltitudeConstraints& constraints, const AltitudeStudy& s) {
  const auto& t = constraints.params().target_coverage;
  return t ? std::min(*t, s.after.coverage) : s.after.coverage;
}

void evaluate_baselines(const coverage::VisibilityKernel& kernel, const AltitudeConstraints& constraints, AltitudeStudy& s) {
  s.uniform = uniform_baseline(kernel, constraints, uniform_goal(constraints, s), constraints.params().objective);
  s.uniform_eval = evaluate_plan(kernel, constraints, s.uniform.z);
}

// The uniform height may overshoot the optimum's coverage by one step of its coverage curve, or
// (GSD objectives) reach a lower objective at the coverage kept: then the optimizer runs again
// with that plan as one to reach (and, for a GSD objective, as a start of phase B), and its run
// is kept when it covers at least as much and is no worse on the objective.
void retry_against_uniform(const coverage::VisibilityKernel& kernel, const AltitudeConstraints& constraints, AltitudeStudy& s) {
  if (s.uniform_eval.violations != 0) return;
  const Objective obj = constraints.params().objective;
  const bool more_coverage = s.uniform_eval.coverage > s.after.coverage;
  const bool better_objective = obj != Objective::kHeightMean && s.uniform_eval.coverage >= uniform_goal(constraints, s) &&
                                objective_value(s.uniform_eval, obj) < objective_value(s.after, obj);
  if (!more_coverage && !better_objective) return;
  OptimizeResult again = optimize_altitudes(kernel, constraints, s.z_before, {s.paper.z, s.uniform.z});
  ++s.runs;
  PlanEvaluation again_eval = evaluate_plan(kernel, constraints, again.z);
  if (again_eval.coverage < s.after.coverage && !better_objective) return;
  if (better_objective && objective_value(again_eval, obj) > objective_value(s.after, obj)) return;
  again.evaluations += s.result.evaluations;
  again.seconds += s.result.seconds;
  s.result = std::move(again);
  s.after = std::move(again_eval);
  evaluate_baselines(kernel, constraints, s);
}

}  // namespace

AltitudeStudy study_altitudes(const coverage::VisibilityKernel& kernel, const AltitudeConstraints& constraints,
                              const std::vector<double>& z_before) {
  AltitudeStudy s;
  s.z_before = z_before;
  s.input_violations = constraints.check(z_before);
  s.before = evaluate_plan(kernel, constraints, z_before);
  s.paper = paper_rule_baseline(kernel.target(), constraints, kernel.options().cone);
  s.paper_eval = evaluate_plan(kernel, constraints, s.paper.z);
  s.result = optimize_altitudes(kernel, constraints, z_before, {s.paper.z});
  s.after = evaluate_plan(kernel, constraints, s.result.z);
  evaluate_baselines(kernel, constraints, s);
  retry_against_uniform(kernel, constraints, s);
  if (constraints.params().objective == Objective::kReconP05) {
    s.recon = refine_recon_p05(kernel, constraints, s.result.z);
    s.result.z = s.recon->z;
    s.result.objective_value = s.recon->after.p05;
    s.result.seconds += s.recon->seconds;
    if (s.recon->stopped_at_budget && s.result.status == OptimizeStatus::kConverged)
      s.result.status = OptimizeStatus::kTimeBudget;
    s.after = evaluate_plan(kernel, constraints, s.result.z);
  }
  return s;
}

}  // namespace vantage::optimize
