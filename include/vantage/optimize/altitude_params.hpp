#pragma once
/// Parameters of the altitude optimizer: the bounds and safety margins of the paper's eq. 2 and 4,
/// the objective, its tolerance and the search budget. Units are metres unless a name says otherwise.
#include <cstdint>
#include <optional>
#include <string_view>

#include "vantage/core/budget.hpp"

namespace vantage::optimize {

/// What phase B minimises among plans that keep the coverage floor (issue 10). GSD is each
/// sample's best ground sample distance over the waypoints that see it (the resolution the
/// survey delivers there); the height is a proxy for it with a degenerate optimum (a few
/// waypoints very low, the rest at the ceiling).
enum class Objective {
  kGsdMean,     ///< area-weighted mean of the seen samples' best GSD (default)
  kGsdP95,      ///< area-weighted 95th percentile of the seen samples' best GSD
  kHeightMean,  ///< mean height above the surface over the waypoints (the paper's comparison)
  /// Issue 27: phases A and B as kGsdMean, then a refinement that raises the area-weighted 5th
  /// percentile of reconstructability (optimize/recon_refine.hpp) within the coverage tolerance.
  kReconP05,
};
/// "gsd-mean", "gsd-p95", "height-mean", "recon-p05".
std::string_view objective_name(Objective o);
/// The Objective of a name objective_name gives; throws a usage error naming --objective otherwise.
Objective parse_objective(std::string_view name);

struct AltitudeParams {
  /// Zmin ≤ z ≤ Zmax (eq. 2), metres above the top surface under each waypoint, or local z with
  /// `absolute`. The default ceiling is the EU/FAA open-category limit (120 m ≈ 400 ft AGL).
  double zmin_m = 10.0;
  double zmax_m = 120.0;
  bool absolute = false;  ///< --absolute: zmin_m / zmax_m are local z, not heights above the surface
  /// c2 of eq. 4: minimum 3D distance from a waypoint to every surface (walls and overhangs too,
  /// not only the ground below). 0 switches it off. Default: GNSS position error of a multirotor
  /// (±1.5 m) plus gusts; the paper's Table 4 uses 0.5 m on a 20 m scene.
  double clearance_m = 5.0;
  /// c1 of eq. 4: minimum 3D distance between any two waypoints. 0 switches it off.
  double separation_m = 5.0;
  /// --target-coverage F (0 < F ≤ 1): minimise the mean height subject to coverage ≥ F. Unset:
  /// maximise coverage, then minimise the mean height among plans within `coverage_tolerance`.
  std::optional<double> target_coverage;
  /// --max-gsd-ratio K (≥ 1): over the samples seen, the worst of their best GSDs divided by the
  /// best of them stays ≤ K (photogrammetry fails beyond about 2). Unset = no limit.
  std::optional<double> max_gsd_ratio;
  /// τ, a fraction of the target area: plans whose coverage differs by at most τ count as equal
  /// coverage, and the one with the lower mean height wins. The result's coverage is at least the
  /// best coverage found minus τ (and never below the input's).
  double coverage_tolerance = 1e-3;
  /// Heights closer than this are not told apart by the local search (m).
  double height_tolerance_m = 0.25;
  /// Seeds the multi-start probes (same seed, same result, on any thread count).
  std::uint64_t seed = 1;
  /// Budgets, 0 = unlimited: coverage evaluations and wall-clock seconds. Checked between groups
  /// of waypoints, so a run may exceed them by one group; the result is the best plan so far.
  std::uint64_t max_evaluations = 0;
  double max_seconds = 0.0;
  /// The caller's budget (deadline, cancel), checked with the two above.
  Budget budget;
  /// --objective: what phase B minimises (see Objective).
  Objective objective = Objective::kGsdMean;
  /// --relief-c: c of the paper's Algorithm 1, lines 11–15, the relief allowed over the even
  /// ground (Table 4: 0.2 m), for the paper_rule baseline.
  double relief_c_m = 0.2;
  /// Tests: after every accepted move of phase B, re-trace the whole plan and compare the
  /// incremental objective with it (OptimizeResult::incremental_max_rel_error). Costs one full
  /// trace per move.
  bool verify_incremental = false;
  /// Rounds of each phase over the waypoints; later rounds revisit only waypoints whose
  /// neighbours moved.
  int max_sweeps = 3;
  /// --recon-dmax (kReconP05): d_max of the reconstructability heuristic, m; 0 = the audit's
  /// default (coverage::default_reconstruction_dmax of the plan the refinement starts from).
  double recon_dmax_m = 0.0;

  /// Throws a usage error naming the option (--zmin, --zmax, --clearance, …) that is out of range.
  void validate() const;
};

}  // namespace vantage::optimize
