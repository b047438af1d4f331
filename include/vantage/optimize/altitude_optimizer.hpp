#pragma once
/// Altitude refinement against measured coverage (issue 4). The waypoints' x, y stay fixed; each
/// z_i is chosen so that the occlusion-aware coverage the visibility kernel measures is as high
/// as it can be and, among plans of equal coverage (within AltitudeParams::coverage_tolerance),
/// the objective (AltitudeParams::objective: mean or 95th-percentile best GSD, or mean height) is
/// lowest; with a target coverage F, the objective is minimised subject to coverage ≥ F. Every returned plan keeps the
/// constraints of AltitudeConstraints (range, clearance, separation; the GSD ratio when asked).
///
/// Method (details in src/optimize/altitude_optimizer.cpp): a start that covers each waypoint's
/// Voronoi cell by eq. 6 (ignoring occlusion), then block-coordinate rounds over the waypoints.
/// Each waypoint's 1-D problem is solved by seeded stratified probes (the multi-start stage) and
/// NLopt's COBYLA (min z subject to "coverage ≥ need") inside the bracket they find. Phase A
/// raises coverage, phase B lowers the objective while coverage stays above the floor. Coverage
/// is evaluated incrementally: per-sample counts; a probe of waypoint i traces only i's footprint
/// (for the height objective only its samples no other waypoint sees). The GSD objectives keep
/// each sample's best two GSDs and their waypoints, so a probe of one waypoint gives the plan's
/// objective exactly in O(its footprint) and a move updates it in O(its neighbours' footprints).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "vantage/coverage/visibility.hpp"
#include "vantage/optimize/altitude_constraints.hpp"

namespace vantage::optimize {

/// How a run ended. Budgets and unreachable targets are outcomes, not errors.
enum class OptimizeStatus {
  kConverged,         ///< a full round changed nothing, or max_sweeps rounds were done
  kEvaluationBudget,  ///< max_evaluations reached; the best plan so far is returned
  kTimeBudget,        ///< max_seconds reached; the best plan so far is returned
  kTargetNotReached,  ///< coverage ≥ target_coverage is not reachable; best coverage returned
  kGsdRatioNotMet,    ///< no plan found keeps the GSD ratio ≤ K; the least-violating is returned
};
/// "converged", "evaluation_budget", "time_budget", "target_not_reached", "gsd_ratio_not_met".
std::string_view status_name(OptimizeStatus status);

struct OptimizeResult {
  OptimizeStatus status = OptimizeStatus::kConverged;
  std::vector<double> z;        ///< local z per waypoint (m), whole millimetres
  double coverage = 0.0;        ///< of z, from the optimizer's own counts (0..1)
  double max_coverage = 0.0;    ///< best coverage phase A found
  double floor_coverage = 0.0;  ///< the coverage phase B kept (target, or best − τ, or the input's)
  double mean_height_above_surface_m = 0.0;
  /// The objective phase B minimised, as the optimizer measured it: the mean or 95th-percentile
  /// best GSD (cm, fixed-point exact from double ranges) or the mean height (m).
  double objective_value = 0.0;
  /// With AltitudeParams::verify_incremental: the largest relative difference between the
  /// incremental mean GSD and a full re-trace of the plan after an accepted move, and how many
  /// moves were checked.
  double incremental_max_rel_error = 0.0;
  std::uint64_t incremental_checks = 0;
  std::uint64_t evaluations = 0;    ///< coverage evaluations: probes of one waypoint + whole plans
  std::uint64_t camera_traces = 0;  ///< visibility traces of one camera position
  std::uint64_t rays = 0;           ///< occlusion rays traced
  int sweeps = 0;                   ///< rounds over the waypoints (both phases)
  double seconds = 0.0;
  std::string start;  ///< "voronoi_cover", "input" or "reference"
};

/// Optimises the altitudes of the waypoints of `constraints` (their x, y), starting from and
/// measured against `initial_z` (the plan's z, one per waypoint; it may break constraints: the
/// optimizer moves it into the feasible set first). `reference_plans` (e.g. the baselines) are
/// further plans the result must not fall below in coverage when they keep every constraint.
/// The kernel's target is what coverage is measured on. Deterministic for params().seed on any
/// thread count (parallel over waypoints whose footprints cannot overlap). Throws vantage::Error
/// (kUsage) when initial_z does not have one z per waypoint.
OptimizeResult optimize_altitudes(const coverage::VisibilityKernel& kernel, const AltitudeConstraints& constraints,
                                  const std::vector<double>& initial_z,
                                  const std::vector<std::vector<double>>& reference_plans = {});

}  // namespace vantage::optimize
