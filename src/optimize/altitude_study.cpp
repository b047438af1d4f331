#include "vantage/optimize/altitude_study.hpp"

namespace vantage::optimize {

namespace {

void evaluate_baselines(const coverage::VisibilityKernel& kernel, const AltitudeConstraints& constraints, AltitudeStudy& s) {
  s.uniform = uniform_baseline(kernel, constraints, s.after.coverage);
  s.uniform_eval = evaluate_plan(kernel, constraints, s.uniform.z);
}

// The uniform height may overshoot the optimum's coverage by one step of its coverage curve:
// then the optimizer runs again with that plan as one to reach, and its run is kept when it
// covers at least as much.
void retry_against_uniform(const coverage::VisibilityKernel& kernel, const AltitudeConstraints& constraints, AltitudeStudy& s) {
  if (!(s.uniform_eval.coverage > s.after.coverage) || s.uniform_eval.violations != 0) return;
  OptimizeResult again = optimize_altitudes(kernel, constraints, s.z_before, {s.paper.z, s.uniform.z});
  ++s.runs;
  PlanEvaluation again_eval = evaluate_plan(kernel, constraints, again.z);
  if (again_eval.coverage < s.after.coverage) return;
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
  return s;
}

}  // namespace vantage::optimize
