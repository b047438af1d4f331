#pragma once
/// Fill the gaps of an existing plan: audit it, add the fewest extra viewpoints that bring it to
/// a target coverage (set cover over the samples it misses), and insert each where it lengthens
/// the route least.
#include <cstdint>
#include <optional>
#include <vector>

#include "vantage/camera/frustum.hpp"
#include "vantage/coverage/reachability.hpp"
#include "vantage/plan/vantage_sets.hpp"

namespace vantage::plan {

/// Inserts the points of `extra`, in order, each between the two consecutive route points (or
/// at an end of an open route) where it adds the least length. Returns, per point of the new
/// route, its origin: k ≥ 0 for route[k], −(j + 1) for extra[j]. O(|route| · |extra|) after the
/// insertions, quadratic in the worst case.
std::vector<long> insert_cheapest(std::vector<Vec3>& route, const std::vector<Vec3>& extra, bool closed);

/// Length of the polyline (closed: back to the first point). Metres.
double route_length(const std::vector<Vec3>& route, bool closed);

struct FillGapsResult {
  std::vector<Vec3> route;   ///< the extended plan's waypoints in flight order
  std::vector<long> origin;  ///< per route point, as insert_cheapest returns
  std::size_t added = 0;
  double coverage_before = 0.0;   ///< audited fraction of the target's area
  double planned_coverage = 0.0;  ///< after, as the set cover counts it (the caller audits)
  double length_before_m = 0.0, length_after_m = 0.0;
  VantageSetResult vantage;  ///< candidates and set cover restricted to the uncovered samples
  /// Per added waypoint (origin −(j + 1)), its camera attitude, when the filler chose one (the
  /// reconstructability objective's oblique candidates); empty for the coverage objective.
  std::vector<camera::Attitude> added_attitudes;
  /// With a reachability test: the unseen area before filling, unreachable (no candidate is
  /// aimed at it) and missed.
  std::optional<coverage::Reachability> reachability;
};

/// Audits `waypoints` with `kernel`, covers what they miss with candidates over `area`, inserts
/// the new ones. When the plan already meets the target, adds nothing. With `reach`, the samples
/// the plan misses are first classified (coverage/reachability.hpp) and only the missed ones are
/// aimed at: the unreachable ones count as done for the set cover, whose target becomes the
/// target share of the area a flight can see (t + (1 − t)·unreachable/total of the whole); the
/// cover's figures in the result are restated without them.
FillGapsResult plan_fill_gaps(const coverage::VisibilityKernel& kernel, const scene::Scene& scene,
                              const geometry::MultiPolygon& area, const std::vector<Vec3>& waypoints,
                              const VantageSetParams& params, bool closed, const coverage::ReachabilityOptions* reach = nullptr);

}  // namespace vantage::plan
