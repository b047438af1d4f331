#pragma once
/// The numbers optimize.json reports for one plan (before, after, each baseline): measured
/// coverage from one full trace, heights above the surface, GSD.
#include <vector>

#include "vantage/coverage/result.hpp"
#include "vantage/coverage/visibility.hpp"
#include "vantage/optimize/altitude_constraints.hpp"

namespace vantage::optimize {

struct PlanEvaluation {
  double coverage = 0.0;  ///< area-weighted fraction of the target seen, 0..1
  double covered_area_m2 = 0.0;
  double target_area_m2 = 0.0;
  double mean_height_above_surface_m = 0.0;  ///< over waypoints, z − top surface under each
  double max_height_above_surface_m = 0.0;
  double mean_gsd_cm = 0.0;  ///< mean over seen samples of their best GSD (0 when none)
  double gsd_p50_cm = 0.0;   ///< median, 95th percentile and maximum of the same (cm), as the audit
  double gsd_p95_cm = 0.0;
  double gsd_max_cm = 0.0;
  double gsd_ratio = 0.0;           ///< worst / best of the per-sample best GSD (0 when none seen)
  std::size_t violations = 0;       ///< constraints broken (AltitudeConstraints::check)
  coverage::CoverageResult result;  ///< per-sample counts, for heatmaps
};

/// One kernel.accumulate of the waypoints at (xy, z), then the metrics. Parallel over the
/// kernel's sample blocks; identical on any thread count.
PlanEvaluation evaluate_plan(const coverage::VisibilityKernel& kernel, const AltitudeConstraints& constraints,
                             const std::vector<double>& z);

/// The value of `objective` for an evaluated plan: mean_gsd_cm, gsd_p95_cm or
/// mean_height_above_surface_m (as the audit measures them).
double objective_value(const PlanEvaluation& e, Objective objective);

/// Waypoint positions (x, y from the constraints, z given), local frame.
std::vector<Vec3> plan_positions(const AltitudeConstraints& constraints, const std::vector<double>& z);

}  // namespace vantage::optimize
