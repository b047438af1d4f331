#pragma once
/// One call for a fixed-wing tour (paper Sec. 2.2.2): the method by name, its parameters, the
/// δ-neighbourhoods, and the bounds the result is judged against. What `vantage plan tour` runs.
#include <cstdint>
#include <string>
#include <vector>

#include "vantage/core/budget.hpp"
#include "vantage/core/types.hpp"
#include "vantage/plan/planner_status.hpp"
#include "vantage/plan/tour/tour.hpp"

namespace vantage::plan::tour {

/// Parameters of plan_tour (the options of `vantage plan tour`).
struct TourParams {
  /// alternating, spiral, csa, dp, ga or gwo (tour_method_names()).
  std::string method = "csa";
  double turn_radius_m = 50.0;  ///< ρ, metres (> 0)
  int headings = 16;            ///< dp, csa, ga: discretised headings per waypoint
  /// dp and csa: each waypoint may be passed anywhere within δ metres (DTSPN); 0: exactly.
  /// The other methods pass the waypoints exactly.
  double delta_m = 0.0;
  int delta_samples = 8;  ///< candidate points on each δ-circle (plus its centre)
  int clusters = 0;       ///< csa: k-means clusters; 0 = automatic
  /// csa: given clusters (e.g. the disjoint polygons of the area), one label per waypoint; used
  /// instead of k-means when not empty.
  std::vector<int> cluster_of;
  bool closed = true;      ///< a loop (surveillance circuit) or an open path
  std::uint64_t seed = 1;  ///< ETSP kicks, k-means, GA
  int ga_population = 60;
  int ga_generations = 300;
  int gwo_population = 30;   ///< gwo: wolves
  int gwo_iterations = 200;  ///< gwo: iterations
  /// The budget of the call: the ETSP search, GA, GWO and csa's clusterings stop at it with the
  /// best tour so far; past it the exact heading sweeps fall back to the alternating headings
  /// and the lower bound is left out (PlannedTour::status then says stopped_at_budget).
  Budget budget;
  /// Throws a usage error naming the option (--method, --turn-radius, --headings, --delta, …).
  void validate() const;
};

/// The method names, in the order `--compare` lists them.
const std::vector<std::string>& tour_method_names();

/// A planned tour with what it is judged against.
struct PlannedTour {
  Tour tour;
  /// The ETSP heuristic's length through the waypoints (no turning constraint): what the
  /// Dubins tour costs over a straight-line tour.
  double etsp_length_m = 0.0;
  /// A lower bound of every tour through the waypoints (their minimum spanning tree, less 2δ per
  /// waypoint), when cheap (≤ 5000 waypoints); else negative.
  double lower_bound_m = -1.0;
  double seconds = 0.0;  ///< wall time of the method
  /// complete, or stopped_at_budget when a loop of the method stopped at TourParams::budget.
  PlannerStatus status = PlannerStatus::kComplete;
};

/// Plans a tour through `points` (XY, metres). Validates `params` and the points (a non-finite
/// coordinate is an input error naming the 1-based waypoint; fewer than two waypoints, or more
/// clusters than waypoints, a usage error). Deterministic for given points and parameters.
PlannedTour plan_tour(const std::vector<Vec2>& points, const TourParams& params);

/// Length of the minimum spanning tree of `points` (Prim, O(n²)); −1 when `budget` runs out first.
double spanning_tree_length(const std::vector<Vec2>& points, const Budget& budget = {});

}  // namespace vantage::plan::tour
