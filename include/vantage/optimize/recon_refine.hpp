#pragma once
/// `optimize --objective recon-p05` (issue 27): after the coverage-first optimizer, raise the
/// worst 5 % of reconstructability — the area-weighted 5th percentile of q
/// (coverage/reconstruction.hpp) over the samples the start plan sees (a probe that loses one
/// scores 0 there) — by moving one waypoint's height at a time. Over the start's seen samples
/// because over the whole target, as coverage.json's `reconstruction.p05`, any plan that leaves
/// 5 % unseen has p05 = 0 and nothing to raise; and over a fixed set because over each plan's
/// own seen samples, losing the worst-seen ones would raise it. Both p05s are reported.
///
/// Method: coordinate search. Each sweep visits the waypoints in index order; for waypoint i it
/// probes kCoarseProbes heights spread evenly over the heights it may take with the others fixed
/// (AltitudeConstraints::allowed: range, clearance, separation), then halves the step twice
/// around the best probe. Each probe is scored exactly: waypoint i's visible set re-traced (the
/// others' are kept), the whole plan's reconstructability accumulated afresh. A move is accepted
/// only when p05 rises and the coverage (the area seen by some waypoint) stays at least the
/// start's minus AltitudeParams::coverage_tolerance. Stops when a sweep moves nothing, after
/// max_sweeps, or at the budget (max_seconds, the caller's Budget). Deterministic on any thread
/// count (the accumulator's sums are exact integers).
#include <cstdint>
#include <vector>

#include "vantage/coverage/reconstruction.hpp"
#include "vantage/coverage/visibility.hpp"
#include "vantage/optimize/altitude_constraints.hpp"

namespace vantage::optimize {

/// The reconstructability figures of one plan (the cameras at its waypoints, nadir attitude).
struct ReconFigures {
  double p05 = 0.0;  ///< area-weighted 5th percentile of q over the samples the start plan sees, unseen now = 0 (the objective)
  double target_p05 = 0.0;  ///< the same over the whole target, unseen samples scoring 0 (coverage.json's p05)
  double mean = 0.0;
  double share_at_target = 0.0;
  double coverage = 0.0;  ///< area share of the target seen by some waypoint, 0..1
};

struct ReconRefinement {
  std::vector<double> z;  ///< the refined local z per waypoint (whole millimetres)
  double dmax_m = 0.0;    ///< d_max used (given, or the default of the start plan)
  double target = 1.0;    ///< q target of share_at_target
  ReconFigures before, after;
  int sweeps = 0;
  std::uint64_t evaluations = 0;  ///< plans scored: the start, the probes and each accepted move once more
  std::uint64_t moves = 0;        ///< accepted moves
  bool stopped_at_budget = false;
  double seconds = 0.0;
};

/// Refines `start_z` (which must keep the constraints) for the p05 of reconstructability on the
/// kernel's target. d_max: constraints.params().recon_dmax_m, or when 0 the audit's default
/// for the start plan (throws a usage error naming --recon-dmax when it has none). The start's
/// visible sets must fit the budget's memory.
ReconRefinement refine_recon_p05(const coverage::VisibilityKernel& kernel, const AltitudeConstraints& constraints,
                                 const std::vector<double>& start_z);

}  // namespace vantage::optimize
