#pragma once
/// The two baselines optimize.json compares the optimizer with, computed in the same run:
/// `uniform` (one common height above the surface, the lowest reaching a coverage) and
/// `paper_rule` (the altitude rule of the paper's Algorithm 1, lines 10–15).
#include <cstdint>
#include <string>
#include <vector>

#include "vantage/camera/cone.hpp"
#include "vantage/coverage/target.hpp"
#include "vantage/coverage/visibility.hpp"
#include "vantage/optimize/altitude_constraints.hpp"
#include "vantage/optimize/altitude_params.hpp"

namespace vantage::optimize {

struct UniformBaseline {
  double height_m = 0.0;          ///< the common height above the surface under each waypoint (m)
  std::vector<double> z;          ///< local z per waypoint (m), whole millimetres
  double coverage = 0.0;          ///< measured coverage of z, 0..1
  double objective = 0.0;         ///< the objective of z, as evaluate_plan measures it
  double lowest_height_m = 0.0;   ///< the lowest common height that reaches the target
  bool reached = false;           ///< false: no height in range reaches the target; z is the best found
  std::uint64_t evaluations = 0;  ///< whole-plan traces done by the search
};

/// One common height h above the surface (z_i = surface_i + h, h in [Zmin, Zmax]; with
/// --absolute, z_i = clamp(surface_i + h, Zmin, Zmax)) whose measured coverage is at least
/// `target_coverage` and whose `objective` is lowest. First the lowest such height: 8 levels
/// over the range, then bisection to `tolerance_m` between the last level below the target and
/// the first one above (coverage is taken as non-decreasing in h there). For the height
/// objective that is the answer; for a GSD objective (which need not grow with h: a higher
/// camera sees steep and hidden samples closer than its neighbours did) 8 more levels from it to
/// the top, then golden-section search around the best of them, among heights that keep the
/// target. Each evaluation is one kernel.accumulate. Clearance and separation are not imposed
/// (one common height cannot dodge a wall); AltitudeConstraints::check reports what it breaks.
UniformBaseline uniform_baseline(const coverage::VisibilityKernel& kernel, const AltitudeConstraints& constraints,
                                 double target_coverage, Objective objective, double tolerance_m = 0.1);

/// How the paper's rule set one waypoint's altitude.
struct PaperRuleWaypoint {
  int line = 11;         ///< Algorithm 1 line that decided: 11 (even area), 13 (beside an obstacle), 15 (above one)
  double d_l_m = 0.0;    ///< longest Delaunay edge at the waypoint (XY)
  double c_m = 0.0;      ///< highest "even" (non-obstacle) surface within d_l (local z)
  double b_m = 0.0;      ///< highest obstacle top within d_l (local z; NaN when none)
  double d_hat_m = 0.0;  ///< max(d_e, d_l) of the obstacle that decided (0 for line 11)
  bool capped = false;   ///< the rule asked for more than Zmax; z is Zmax (the paper's loop bound)
};

struct PaperRuleBaseline {
  std::vector<double> z;  ///< local z per waypoint (m), whole millimetres
  std::vector<PaperRuleWaypoint> waypoints;
};

/// Algorithm 1, lines 10–15, for the given waypoints, with the symbols derived from the raster
/// target (Error kUsage for a non-raster target):
/// - d_l: the longest edge at the waypoint of the Delaunay triangulation of the waypoints' XY
///   (for collinear plans, of the path through them in order along the line);
/// - obstacles (the paper's polyhedra G_k with top faces E_k): connected regions of the raster
///   bounded by walls, a wall being a step between neighbouring cells of more than
///   max(2 m, r·tan 70°); a region is an obstacle when a wall rises to it, except the largest
///   region (the ground);
/// - c: the highest non-obstacle surface within d_l of the waypoint;
/// - b (line 13): the top of an obstacle within d_l; a (line 15): the top of the obstacle under
///   the waypoint; d̂ = max(d_e, d_l) with d_e the farthest cell corner of that obstacle;
/// - z = max{Zmin, c + d_l / tan(α/2), b + c2 + d̂ / tan(α/2) over the obstacles within d_l}.
///   The paper's branches apply to one waypoint each; taking the max over all obstacles within
///   d_l gives the same value when only one obstacle is there, and the coverage the paper
///   argues for when several are. Heights above Zmax are capped (line 9's loop bound).
/// Clearance beyond the c2 in lines 13/15 is not imposed; AltitudeConstraints::check reports it.
PaperRuleBaseline paper_rule_baseline(const coverage::Target& target, const AltitudeConstraints& constraints,
                                      const camera::ConeCamera& cone);

}  // namespace vantage::optimize
