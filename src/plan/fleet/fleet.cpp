#include "vantage/plan/fleet/fleet.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "vantage/core/budget.hpp"
#include "vantage/core/error.hpp"
#include "vantage/plan/tour/clusters.hpp"
#include "vantage/plan/tour/etsp.hpp"

namespace vantage::plan::fleet {

FleetMode parse_fleet_mode(const std::string& name) {
  if (name == "spaced") return FleetMode::kSpaced;
  if (name == "partition") return FleetMode::kPartition;
  throw_usage_error("`fleet` must be spaced or partition, not '" + name + "'");
}

std::string fleet_mode_name(FleetMode mode) { return mode == FleetMode::kSpaced ? "spaced" : "partition"; }

coverage::TimedRoute tour_route(const std::vector<tour::PathPoint>& path, double length_m, double speed_mps) {
  if (!(speed_mps > 0.0) || !std::isfinite(speed_mps)) throw_usage_error("`speed_mps` must be a positive number of m/s");
  if (path.empty() || !(length_m > 0.0)) throw Error(ErrorCategory::kInternal, "tour_route: an empty path");
  coverage::TimedRoute r;
  r.period_s = length_m / speed_mps;
  for (const auto& p : path) {
    // The closing copy of the start is the next period's first position.
    if (p.s >= length_m - 1e-9 && !r.positions.empty()) break;
    r.positions.push_back(p.position);
    r.times_s.push_back(p.s / speed_mps);
  }
  return r;
}

coverage::TimedRoute profile_route(const trajectory::SpeedProfile& profile, double step_m) {
  if (!(step_m > 0.0) || !std::isfinite(step_m)) throw_usage_error("`along_track` must be a positive number of metres");
  if (profile.samples.empty() || !(profile.time_s > 0.0))
    throw Error(ErrorCategory::kInternal, "profile_route: an empty profile");
  coverage::TimedRoute r;
  r.period_s = profile.time_s;
  double next = 0.0;
  for (const auto& s : profile.samples) {
    if (s.t >= profile.time_s - 1e-9 && !r.positions.empty()) break;
    if (s.s + 1e-9 < next) continue;
    r.positions.push_back(s.p);
    r.times_s.push_back(s.t);
    next = s.s + step_m;
  }
  return r;
}

std::vector<coverage::TimedRoute> spaced_routes(const coverage::TimedRoute& loop, int uavs) {
  if (uavs < 1) throw_usage_error("`uavs` must be at least 1");
  std::vector<coverage::TimedRoute> out(static_cast<std::size_t>(uavs), loop);
  for (int k = 0; k < uavs; ++k) out[k].offset_s = loop.offset_s + k * loop.period_s / uavs;
  return out;
}

Vec3 position_at(const coverage::TimedRoute& route, double t_s) {
  const std::size_t n = route.positions.size();
  if (n == 1) return route.positions[0];
  // The route is at positions[i] at times_s[i] − offset: look up t + offset within one period.
  double u = std::fmod(t_s + route.offset_s, route.period_s);
  if (u < 0.0) u += route.period_s;
  const auto it = std::upper_bound(route.times_s.begin(), route.times_s.end(), u);
  const std::size_t j = static_cast<std::size_t>(it - route.times_s.begin());  // first time > u
  const std::size_t a = j == 0 ? n - 1 : j - 1, b = j == n ? 0 : j;
  double ta = route.times_s[a], tb = route.times_s[b];
  if (j == 0) ta -= route.period_s;  // before the first position: from the last one
  if (j == n) tb += route.period_s;  // after the last: towards the first, next period
  const double w = tb > ta ? (u - ta) / (tb - ta) : 0.0;
  return route.positions[a] + w * (route.positions[b] - route.positions[a]);
}

double min_separation_m(const std::vector<coverage::TimedRoute>& routes, double horizon_s, double step_s) {
  double best = std::numeric_limits<double>::infinity();
  if (routes.size() < 2) return best;
  if (!(step_s > 0.0) || !(horizon_s > 0.0)) throw Error(ErrorCategory::kInternal, "min_separation_m: a bad time step");
  std::vector<Vec3> at(routes.size());
  const auto steps = static_cast<std::size_t>(std::ceil(horizon_s / step_s));
  for (std::size_t i = 0; i < steps; ++i) {
    const double t = i * step_s;
    for (std::size_t k = 0; k < routes.size(); ++k) at[k] = position_at(routes[k], t);
    for (std::size_t a = 0; a < at.size(); ++a)
      for (std::size_t b = a + 1; b < at.size(); ++b) best = std::min(best, (at[a] - at[b]).norm());
  }
  return best;
}

double loop_time_estimate(const std::vector<Vec3>& points, const std::vector<std::size_t>& order,
                          const trajectory::VehicleLimits& limits) {
  double t = 0.0;
  if (order.size() < 2) return t;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const Vec3 d = points[order[(k + 1) % order.size()]] - points[order[k]];
    t += std::max(std::hypot(d.x(), d.y()) / limits.v_hor, std::abs(d.z()) / limits.v_ver);
  }
  return t;
}

namespace {

// Loop time of one subset: the ETSP order by local search only (no kicks: evaluated often).
double subset_time(const std::vector<Vec3>& points, const std::vector<std::size_t>& subset,
                   const trajectory::VehicleLimits& limits) {
  if (subset.size() < 2) return 0.0;
  std::vector<Vec2> xy;
  std::vector<Vec3> p;
  for (std::size_t i : subset) xy.emplace_back(points[i].x(), points[i].y()), p.push_back(points[i]);
  tour::EtspOptions eo;
  eo.kicks = 0;
  return loop_time_estimate(p, tour::etsp_tour(xy, eo).order, limits);
}

}  // namespace

std::vector<std::vector<std::size_t>> partition_waypoints(const std::vector<Vec3>& points, int uavs,
                                                          const trajectory::VehicleLimits& limits, std::uint64_t seed,
                                                          std::size_t min_size, const Budget& budget) {
  if (uavs < 1) throw_usage_error("`uavs` must be at least 1");
  min_size = std::max<std::size_t>(min_size, 1);
  if (static_cast<std::size_t>(uavs) * min_size > points.size())
    throw_usage_error("`uavs` " + std::to_string(uavs) + " with `fleet` partition needs at least " +
                      std::to_string(static_cast<std::size_t>(uavs) * min_size) + " waypoints (the plan has " +
                      std::to_string(points.size()) + ")");
  const std::size_t k = static_cast<std::size_t>(uavs);
  std::vector<std::vector<std::size_t>> sets(k);
  if (k == 1) {
    for (std::size_t i = 0; i < points.size(); ++i) sets[0].push_back(i);
    return sets;
  }
  std::vector<Vec2> xy;
  for (const Vec3& p : points) xy.emplace_back(p.x(), p.y());
  const std::vector<int> label = tour::kmeans_clusters(xy, uavs, seed);
  for (std::size_t i = 0; i < points.size(); ++i) sets[static_cast<std::size_t>(label[i])].push_back(i);
  // k-means never leaves a cluster empty, but a cluster may hold fewer than min_size: top it up
  // with the nearest points of the largest cluster.
  for (std::size_t c = 0; c < k; ++c)
    while (sets[c].size() < min_size) {
      const auto big = std::max_element(sets.begin(), sets.end(), [](auto& a, auto& b) { return a.size() < b.size(); });
      const Vec2 at = xy[sets[c].front()];
      auto near = std::min_element(big->begin(), big->end(),
                                   [&](std::size_t a, std::size_t b) { return (xy[a] - at).norm() < (xy[b] - at).norm(); });
      sets[c].push_back(*near);
      big->erase(near);
      std::sort(sets[c].begin(), sets[c].end());
    }
  balance_partition(points, sets, limits, min_size, budget);
  return sets;
}

void balance_partition(const std::vector<Vec3>& points, std::vector<std::vector<std::size_t>>& sets,
                       const trajectory::VehicleLimits& limits, std::size_t min_size, const Budget& budget) {
  const std::size_t k = sets.size();
  if (k < 2) return;
  std::vector<double> time(k);
  for (std::size_t c = 0; c < k; ++c) time[c] = subset_time(points, sets[c], limits);
  std::size_t evaluations = 0;
  // Local moves (min–max): take a waypoint off the slowest loop onto another when the slower of
  // the two new loops is faster than the slowest was; the best such move each pass.
  while (evaluations < kMaxPartitionEvaluations && !budget.spent()) {  // --max-seconds: the partition so far
    const std::size_t worst = static_cast<std::size_t>(std::max_element(time.begin(), time.end()) - time.begin());
    if (sets[worst].size() <= min_size) break;
    double best = time[worst];
    std::size_t best_i = 0, best_to = k;
    double best_from_t = 0.0, best_to_t = 0.0;
    for (std::size_t i = 0; i < sets[worst].size() && evaluations < kMaxPartitionEvaluations; ++i) {
      std::vector<std::size_t> from = sets[worst];
      const std::size_t w = from[i];
      from.erase(from.begin() + static_cast<std::ptrdiff_t>(i));
      const double from_t = subset_time(points, from, limits);
      ++evaluations;
      if (from_t >= best) continue;
      for (std::size_t c = 0; c < k && evaluations < kMaxPartitionEvaluations; ++c) {
        if (c == worst) continue;
        std::vector<std::size_t> to = sets[c];
        to.insert(std::upper_bound(to.begin(), to.end(), w), w);
        const double to_t = subset_time(points, to, limits);
        ++evaluations;
        if (std::max(from_t, to_t) < best - 1e-9)
          best = std::max(from_t, to_t), best_i = i, best_to = c, best_from_t = from_t, best_to_t = to_t;
      }
    }
    if (best_to == k) break;
    const std::size_t w = sets[worst][best_i];
    sets[worst].erase(sets[worst].begin() + static_cast<std::ptrdiff_t>(best_i));
    sets[best_to].insert(std::upper_bound(sets[best_to].begin(), sets[best_to].end(), w), w);
    time[worst] = best_from_t;
    time[best_to] = best_to_t;
  }
}

bool split_slowest(const std::vector<Vec3>& points, std::vector<std::vector<std::size_t>>& sets,
                   const trajectory::VehicleLimits& limits, std::uint64_t seed, std::size_t min_size, const Budget& budget) {
  min_size = std::max<std::size_t>(min_size, 1);
  std::size_t cut = sets.size();
  double slowest = -1.0;
  for (std::size_t c = 0; c < sets.size(); ++c) {
    if (sets[c].size() < 2 * min_size) continue;
    const double t = subset_time(points, sets[c], limits);
    if (t > slowest) slowest = t, cut = c;
  }
  if (cut == sets.size()) return false;
  std::vector<Vec3> sub;
  for (std::size_t i : sets[cut]) sub.push_back(points[i]);
  std::vector<std::vector<std::size_t>> halves = partition_waypoints(sub, 2, limits, seed, min_size, budget);
  std::vector<std::size_t> whole = sets[cut];
  for (auto& h : halves)
    for (auto& i : h) i = whole[i];
  sets[cut] = halves[0];
  sets.push_back(halves[1]);
  balance_partition(points, sets, limits, min_size, budget);
  return true;
}

}  // namespace vantage::plan::fleet

namespace vantage::plan::fleet {

FleetEvaluation evaluate_fleet(const coverage::VisibilityKernel& kernel, const std::vector<coverage::TimedRoute>& routes,
                               double horizon_s, std::optional<double> within_s) {
  if (!(horizon_s >= 0.0) || !std::isfinite(horizon_s)) throw_usage_error("`horizon_s` must be a positive number of seconds");
  if (within_s && (!(*within_s > 0.0) || !std::isfinite(*within_s)))
    throw_usage_error("`revisit` must be a positive number of seconds");
  if (routes.empty()) throw Error(ErrorCategory::kInternal, "evaluate_fleet: no aircraft");
  double longest = 0.0, largest_step = 0.0, smallest_step = std::numeric_limits<double>::infinity();
  for (const auto& r : routes) {
    longest = std::max(longest, r.period_s);
    for (std::size_t i = 0; i < r.times_s.size(); ++i) {
      const double next = i + 1 < r.times_s.size() ? r.times_s[i + 1] : r.times_s[0] + r.period_s;
      const double dt = next - r.times_s[i];
      largest_step = std::max(largest_step, dt);
      if (dt > 0.0) smallest_step = std::min(smallest_step, dt);
    }
  }
  FleetEvaluation e;
  e.horizon_s = horizon_s > 0.0 ? horizon_s : 3.0 * longest;
  e.continuous_s = std::max(1.5 * largest_step, 1e-6);
  coverage::RevisitSettings settings;
  settings.horizon_s = e.horizon_s;
  settings.continuous_s = e.continuous_s;
  e.revisit = coverage::revisit(kernel, routes, settings);
  e.summary = coverage::summarize_revisit(kernel.target(), e.revisit);
  const double step = std::max(std::isfinite(smallest_step) ? smallest_step : 1.0, e.horizon_s / 1e6);
  e.min_separation_m = min_separation_m(routes, e.horizon_s, step);
  if (within_s) {
    e.within_s = within_s;
    e.within_share = coverage::revisited_within_share(kernel.target(), e.revisit, *within_s);
  }
  return e;
}

}  // namespace vantage::plan::fleet

namespace vantage::plan::fleet {

FleetSizing size_fleet(const coverage::VisibilityKernel& kernel, int max_uavs, double within_s, double horizon_s,
                       const RoutesFor& routes_for) {
  if (max_uavs < 1) throw_usage_error("`max_uavs` must be at least 1");
  if (!(within_s > 0.0) || !std::isfinite(within_s))
    throw_usage_error("`max_uavs` needs `revisit` S, a positive number of seconds");
  FleetSizing out;
  for (int k = 1; k <= max_uavs && !out.smallest; ++k) {
    for (FleetMode mode : {FleetMode::kSpaced, FleetMode::kPartition}) {
      if (k == 1 && mode == FleetMode::kPartition) continue;  // one aircraft: both modes are the one loop
      const auto routes = routes_for(k, mode);
      if (!routes) continue;
      const FleetEvaluation e = evaluate_fleet(kernel, *routes, horizon_s);
      out.curve.push_back({k, mode, e.summary.p95_s});
      if (e.summary.p95_s <= within_s && (!out.smallest || e.summary.p95_s < out.smallest->p95_s))
        out.smallest = out.curve.back();
    }
  }
  return out;
}

}  // namespace vantage::plan::fleet
