#pragma once
/// Several aircraft on persistent surveillance (paper Sec. 2.2.2 and 3.2.2): evenly spaced in
/// time on one loop (`spaced`), or each on its own loop through a share of the waypoints
/// (`partition`). The loops as timed camera positions for the revisit kernel, the least
/// separation between aircraft, and the multirotor partition balanced by tour time.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "vantage/core/budget.hpp"
#include "vantage/core/types.hpp"
#include "vantage/coverage/revisit.hpp"
#include "vantage/plan/tour/tour.hpp"
#include "vantage/plan/trajectory/speed_profile.hpp"

namespace vantage::plan::fleet {

enum class FleetMode { kSpaced, kPartition };

/// "spaced" or "partition"; throws a usage error naming --fleet otherwise.
FleetMode parse_fleet_mode(const std::string& name);
/// The name parse_fleet_mode reads.
std::string fleet_mode_name(FleetMode mode);

/// A fixed-wing loop flown at constant speed: the densified closed path's points (without the
/// closing copy of the start) at times s / speed, period length / speed. Throws a usage error
/// naming --speed for a speed that is not positive, internal for an empty path.
coverage::TimedRoute tour_route(const std::vector<tour::PathPoint>& path, double length_m, double speed_mps);

/// A multirotor loop: the profile's samples about every `step_m` metres of arc (and each
/// sample's own time t), without its closing sample; period = profile.time_s. O(samples).
coverage::TimedRoute profile_route(const trajectory::SpeedProfile& profile, double step_m);

/// K copies of `loop` evenly spaced in time: copy k starts offset k·period/K along it.
/// Throws a usage error naming --uavs unless uavs ≥ 1.
std::vector<coverage::TimedRoute> spaced_routes(const coverage::TimedRoute& loop, int uavs);

/// Where the aircraft of `route` is at time t (any real t; periodic), linear between its
/// timed positions. O(log positions).
Vec3 position_at(const coverage::TimedRoute& route, double t_s);

/// Least 3D distance between any two aircraft at the times 0, step, 2·step, … < horizon;
/// +inf for fewer than two routes. O(horizon / step · K² · log positions).
double min_separation_m(const std::vector<coverage::TimedRoute>& routes, double horizon_s, double step_s);

/// Flight-time estimate of a closed loop through `points` in `order`: per leg the larger of its
/// horizontal length / v_hor and its climb / v_ver (no acceleration: a lower bound of the
/// speed-profiled time). O(order).
double loop_time_estimate(const std::vector<Vec3>& points, const std::vector<std::size_t>& order,
                          const trajectory::VehicleLimits& limits);

/// Splits `points` into `uavs` subsets (input indices, ascending) balanced by loop time:
/// k-means seeds on XY, then moves of one waypoint from the slowest subset to another while the
/// slowest loop (ETSP order, loop_time_estimate) gets faster. Every point is in exactly one
/// subset; each has at least `min_size` points. The moves stop at `budget` with the partition so
/// far. Throws a usage error naming --uavs unless
/// 1 ≤ uavs and uavs·min_size ≤ points. Deterministic for a seed. Cost: O(passes · n · K) ETSP
/// local searches on a share of the points (capped at kMaxPartitionEvaluations).
std::vector<std::vector<std::size_t>> partition_waypoints(const std::vector<Vec3>& points, int uavs,
                                                          const trajectory::VehicleLimits& limits, std::uint64_t seed,
                                                          std::size_t min_size = 1, const Budget& budget = {});

/// The local moves of partition_waypoints alone, from `sets` (input indices, each ≥ min_size):
/// a waypoint off the slowest loop onto another while the slowest gets faster. Deterministic.
void balance_partition(const std::vector<Vec3>& points, std::vector<std::vector<std::size_t>>& sets,
                       const trajectory::VehicleLimits& limits, std::size_t min_size, const Budget& budget = {});

/// `sets` with one more subset: the slowest subset that holds 2·min_size points is cut in two
/// by k-means on XY (seeded), then balance_partition. Returns false (sets unchanged) when no
/// subset can be cut.
bool split_slowest(const std::vector<Vec3>& points, std::vector<std::vector<std::size_t>>& sets,
                   const trajectory::VehicleLimits& limits, std::uint64_t seed, std::size_t min_size, const Budget& budget = {});

/// Cap of the loop evaluations of partition_waypoints' local moves (keeps 1000 waypoints well
/// under seconds).
inline constexpr std::size_t kMaxPartitionEvaluations = 4000;

}  // namespace vantage::plan::fleet

namespace vantage::plan::fleet {

/// What a fleet's loops give over a horizon: the revisit per sample and its summary, the least
/// separation of the aircraft.
struct FleetEvaluation {
  coverage::RevisitResult revisit;
  coverage::RevisitSummary summary;
  double horizon_s = 0.0;
  double continuous_s = 0.0;                     ///< observations closer than this are one visit
  double min_separation_m = 0.0;                 ///< +inf for one aircraft
  std::optional<double> within_s, within_share;  ///< --revisit S and the area share revisited within S
};

/// Revisit of `routes` over `horizon_s` (0: 3 periods of the longest loop; negative or
/// non-finite: a usage error naming --horizon). One visit: observations at most 1.5 × the
/// largest time step of any route apart. Separation sampled at the smallest time step over the
/// horizon (at most 10⁶ instants). Cost: coverage::revisit plus the separation sampling.
FleetEvaluation evaluate_fleet(const coverage::VisibilityKernel& kernel, const std::vector<coverage::TimedRoute>& routes,
                               double horizon_s, std::optional<double> within_s = std::nullopt);

}  // namespace vantage::plan::fleet

namespace vantage::plan::fleet {

/// One point of the fleet-size curve.
struct SizingPoint {
  int uavs = 1;
  FleetMode mode = FleetMode::kSpaced;
  double p95_s = 0.0;  ///< p95 revisit interval over the seen area, seconds
};

struct FleetSizing {
  std::vector<SizingPoint> curve;       ///< K = 1, 2, … in order; both modes per K (one at K = 1)
  std::optional<SizingPoint> smallest;  ///< the first K (lower p95 between the modes) with p95 ≤ within_s
};

/// The routes of K aircraft flying in `mode`, or nullopt when the mode cannot fly K (too few
/// waypoints to partition).
using RoutesFor = std::function<std::optional<std::vector<coverage::TimedRoute>>(int uavs, FleetMode mode)>;

/// --max-uavs: K = 1 … max_uavs until some mode's p95 revisit interval is ≤ within_s (evaluate_fleet
/// with `horizon_s` at each K). Throws a usage error naming --max-uavs (< 1) or --revisit (not
/// positive). Cost: one evaluate_fleet and one routes_for per point of the curve.
FleetSizing size_fleet(const coverage::VisibilityKernel& kernel, int max_uavs, double within_s, double horizon_s,
                       const RoutesFor& routes_for);

}  // namespace vantage::plan::fleet
