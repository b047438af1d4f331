#include "vantage/optimize/plan_evaluation.hpp"

#include <algorithm>

#include "vantage/coverage/metrics.hpp"

namespace vantage::optimize {

std::vector<Vec3> plan_positions(const AltitudeConstraints& constraints, const std::vector<double>& z) {
  std::vector<Vec3> p(constraints.size());
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = Vec3(constraints.xy(i).x(), constraints.xy(i).y(), z[i]);
  return p;
}

double objective_value(const PlanEvaluation& e, Objective objective) {
  switch (objective) {
    case Objective::kGsdMean: return e.mean_gsd_cm;
    case Objective::kGsdP95: return e.gsd_p95_cm;
    case Objective::kHeightMean: return e.mean_height_above_surface_m;
    case Objective::kReconP05: return e.mean_gsd_cm;  // its phase B and baselines run as gsd-mean
  }
  return e.mean_gsd_cm;
}

PlanEvaluation evaluate_plan(const coverage::VisibilityKernel& kernel, const AltitudeConstraints& constraints,
                             const std::vector<double>& z) {
  PlanEvaluation e;
  e.result = kernel.accumulate(plan_positions(constraints, z));
  const auto m = coverage::compute_metrics(kernel.target(), e.result, 0);
  e.coverage = m.coverage;
  e.covered_area_m2 = m.covered_area_m2;
  e.target_area_m2 = m.target_area_m2;
  e.mean_gsd_cm = m.gsd_mean_cm;
  e.gsd_p50_cm = m.gsd_median_cm;
  e.gsd_p95_cm = m.gsd_p95_cm;
  e.gsd_max_cm = m.gsd_max_cm;
  e.gsd_ratio = m.gsd_min_cm > 0.0 ? m.gsd_max_cm / m.gsd_min_cm : 0.0;
  double sum = 0.0, mx = -INFINITY;
  for (std::size_t i = 0; i < constraints.size(); ++i) {
    const double h = constraints.height_above_surface(i, z[i]);
    sum += h;
    mx = std::max(mx, h);
  }
  e.mean_height_above_surface_m = sum / static_cast<double>(constraints.size());
  e.max_height_above_surface_m = mx;
  e.violations = constraints.check(z).size();
  return e;
}

}  // namespace vantage::optimize
