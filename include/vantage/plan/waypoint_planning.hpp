#pragma once
/// `vantage plan waypoints` as a library call: a generator chosen by name over a site, the
/// result put in flight order, optionally lowered by the altitude optimizer, and audited by the
/// same kernel as `vantage audit`.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "vantage/coverage/metrics.hpp"
#include "vantage/coverage/visibility.hpp"
#include "vantage/plan/planner_status.hpp"
#include "vantage/plan/vantage_sets.hpp"
#include "vantage/plan/waypoint_generator.hpp"
#include "vantage/site/site.hpp"

namespace vantage::plan {

/// The candidate options `plan waypoints` (greedy) and `plan fill-gaps` share.
struct CandidateOptions {
  double zmin_m = 4.0;            ///< lowest height above the surface (the paper's H_min)
  double zmax_m = 120.0;          ///< highest (the usual legal ceiling)
  std::vector<double> heights_m;  ///< explicit candidate heights (default: `levels` of zmax)
  int levels = 4;
  double spacing = 0.5;  ///< candidate XY spacing as a fraction of the footprint radius
  std::size_t max_candidates = 20000;
  double clearance_m = 0.5;   ///< C2
  double separation_m = 1.0;  ///< C1
  double target_coverage = 0.99;
  /// The vantage-set parameters for a cone of `fov_deg`, validated (usage errors name the option).
  VantageSetParams vantage_set_params(double fov_deg) const;
};

struct WaypointPlanningParams {
  std::string method = "greedy";  ///< a name of waypoint_generator_names()
  CandidateOptions candidates;
  std::optional<double> altitude_m;  ///< lattice height above the highest surface (default zmax)
  double z_step_m = 0.0;             ///< lattice: sweep the height down in these steps (0 = off)
  double relief_c_m = 0.2;           ///< art-gallery: c of Algorithm 1 (--relief-c; Table 4: 0.2 m)
  int lattice_trials = 256;
  std::uint64_t seed = 1;
  bool optimize_altitudes = false;  ///< then lower each waypoint with the altitude optimizer
  double optimize_seconds = 30.0;
  /// The budget of the call: the generator's best-so-far loops, the optimizer and the audit's
  /// kernel (when built with it) stop or throw at it.
  Budget budget;
  /// The generator parameters for a cone of `fov_deg`, validated for `method`.
  GeneratorParams generator_params(double fov_deg) const;
};

/// What the altitude optimizer did to the generated waypoints.
struct AltitudeRefinement {
  std::string status;
  double coverage_before = 0.0, target_coverage = 0.0;
  double mean_height_before_m = 0.0, mean_height_after_m = 0.0;
  std::uint64_t evaluations = 0;
  double seconds = 0.0;
};

struct PlannedWaypoints {
  GeneratedWaypoints generated;  ///< as the method returned them (set order)
  std::vector<Vec3> positions;   ///< in flight order (a short open tour), altitudes refined when asked
  std::optional<AltitudeRefinement> refinement;
  coverage::CoverageResult result;  ///< the audit of `positions`
  coverage::CoverageMetrics metrics;
  double planning_seconds = 0.0;  ///< the generator alone
  /// complete; stopped_at_budget (the generator or the flight order stopped at the budget);
  /// infeasible (greedy: the target coverage is out of reach; generated.status_message says why).
  PlannerStatus status = PlannerStatus::kComplete;
};

/// Runs the method over the site. `kernel` is over the site's target. Throws vantage::Error for
/// an unknown method (kUsage), a method that produced no waypoint (kInput), and what the
/// generator throws.
PlannedWaypoints plan_waypoints(const site::Site& site, const coverage::VisibilityKernel& kernel,
                                const WaypointPlanningParams& params);

}  // namespace vantage::plan
