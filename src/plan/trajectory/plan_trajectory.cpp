#include "vantage/plan/trajectory/plan_trajectory.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "../canonical_order.hpp"
#include "routes.hpp"
#include "vantage/core/clock.hpp"
#include "vantage/core/error.hpp"
#include "vantage/plan/turns.hpp"

namespace vantage::plan::trajectory {

namespace {

// Ground-track curvature below this (a radius over 1 km) is straight flight for the turn count.
constexpr double kStraightCurvature = 1e-3;
// A straight stretch longer than this ends a turn.
constexpr double kStraightBreakM = 2.0;

}  // namespace

void TrajectoryParams::validate() const {
  const auto& names = trajectory_method_names();
  if (method != "auto" && std::find(names.begin(), names.end(), method) == names.end())
    throw_usage_error("`method` must be one of auto, som, tos, 3daa, ea (got '" + method + "')");
  limits.validate();
  if (!(delta_m >= 0.0) || !std::isfinite(delta_m)) throw_usage_error("`delta_m` must be 0 or a positive number of metres");
  if (!(clearance_m >= 0.0) || !std::isfinite(clearance_m)) throw_usage_error("`clearance_m` must be 0 or more metres");
  if (!(ds_m > 0.0) || !std::isfinite(ds_m) || ds_m > 10.0) throw_usage_error("`ds_m` must be between 0 and 10 metres");
  lio.validate();
  if (!std::isnan(tos_altitude_m) && !std::isfinite(tos_altitude_m)) throw_usage_error("`tos_altitude_m` must be a number");
  if (ea_population < 4) throw_usage_error("`ea_population` must be at least 4");
  if (ea_generations < 0) throw_usage_error("`ea_generations` must be 0 or more");
}

const std::vector<std::string>& trajectory_method_names() {
  static const std::vector<std::string> names{"tos", "3daa", "ea", "som"};
  return names;
}

const std::vector<std::string>& auto_method_order() {
  static const std::vector<std::string> names{"som", "ea", "3daa", "tos"};
  return names;
}

AutoChoice choose_fastest(const std::vector<MethodOutcome>& o) {
  if (o.empty()) throw Error(ErrorCategory::kInternal, "choose_fastest: no outcomes");
  // Fewest violations first, then the best coverage among those: some method is always eligible.
  std::size_t fewest = o[0].clearance_violations;
  for (const auto& m : o) fewest = std::min(fewest, m.clearance_violations);
  // Only the methods through the given waypoints set the coverage bar (tos flies its own lattice:
  // one over the whole area may see more than the waypoints the user chose, which must not make
  // auto trade their trajectory for a slower one elsewhere); all of them if none does.
  double best_cov = -INFINITY;
  for (bool any : {false, true}) {
    for (const auto& m : o)
      if (m.coverage && m.clearance_violations == fewest && (any || m.method != "tos"))
        best_cov = std::max(best_cov, *m.coverage);
    if (best_cov > -INFINITY) break;
  }
  auto eligible = [&](const MethodOutcome& m) {
    return m.clearance_violations == fewest && (!m.coverage || *m.coverage >= best_cov - kAutoCoverageTolerance);
  };
  std::vector<std::size_t> idx(o.size());
  for (std::size_t k = 0; k < o.size(); ++k) idx[k] = k;
  // Ties keep the earlier method of auto_method_order (the order given).
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return o[a].time_s < o[b].time_s; });
  AutoChoice c;
  bool found = false;
  for (std::size_t k : idx) {
    if (!eligible(o[k])) {
      if (!found) c.excluded.push_back(k);
      continue;
    }
    if (!found) c.winner = k, found = true;
    else if (!c.runner_up) c.runner_up = k;
  }
  return c;
}

std::size_t Trajectory::violations() const {
  return std::size_t(std::count_if(clearance.begin(), clearance.end(), [](const CurveClearance& c) { return c.violated; }));
}

double Trajectory::min_clearance_m() const {
  double m = INFINITY;
  for (const auto& c : clearance) m = std::min(m, c.min_clearance_m);
  return m;
}

Trajectory plan_trajectory(const site::Site& site, const std::vector<Vec3>& wps, const TrajectoryParams& p) {
  p.validate();
  if (p.method == "auto") throw Error(ErrorCategory::kInternal, "plan_trajectory: 'auto' is chosen by the caller");
  if (wps.size() < 2) throw_usage_error("a trajectory needs at least two waypoints (got " + std::to_string(wps.size()) + ")");
  for (std::size_t k = 0; k < wps.size(); ++k)
    if (!wps[k].allFinite())
      throw Error(ErrorCategory::kInput, "waypoint " + std::to_string(k + 1) + " has a coordinate that is not a finite number");
  const auto t0 = std::chrono::steady_clock::now();
  const BudgetWatch watch(p.budget);
  // p₁ is the start; the others go to the method in their canonical order (by x, y, z), so that
  // the trajectory does not depend on the order in which they were given.
  const std::vector<std::size_t> perm = plan::detail::canonical_order(wps, 1);
  const std::vector<Vec3> sorted = plan::detail::permuted(wps, perm);
  detail::Route route;
  if (p.method == "som") route = detail::som_route(sorted, p);
  else if (p.method == "tos") route = detail::tos_route(site, sorted, p);
  else if (p.method == "3daa") route = detail::alternating_route(sorted, p);
  else route = detail::ea_route(sorted, p);
  if (p.method != "tos") {  // tos's order indexes its own lattice
    plan::detail::map_back(route.order, perm);
    route.waypoints = wps;
  }
  Trajectory t;
  t.method = p.method;
  t.order = route.order;
  t.waypoints = route.waypoints;
  t.chain = route.chain;
  for (std::size_t k = 0; k < t.chain.joints.size(); ++k) t.joint_visit.push_back(int(k));
  const auto c0 = std::chrono::steady_clock::now();
  t.clearance = detail::check_and_repair(site.scene, t.chain, t.joint_visit, p.clearance_m, 2 * t.order.size() + 4, t.vias);
  t.clearance_seconds = seconds_since(c0);
  t.profile = speed_profile(t.chain, p.limits, p.periodic, p.ds_m);
  t.seconds = seconds_since(t0);
  t.status = watch.status();
  return t;
}

TurnCount count_turns(const SpeedProfile& profile) {
  TurnCount out;
  double sweep = 0.0, straight = 0.0;
  auto close = [&] {
    if (std::abs(sweep) > 0.0) {
      ++out.turns;
      if (std::abs(sweep) > kSharpTurnRad) ++out.sharp;
    }
    sweep = 0.0;
  };
  const auto& s = profile.samples;
  for (std::size_t k = 1; k < s.size(); ++k) {
    const Vec2 a(s[k - 1].v.x(), s[k - 1].v.y()), b(s[k].v.x(), s[k].v.y());
    const double ds = s[k].s - s[k - 1].s;
    if (a.norm() < 1e-9 || b.norm() < 1e-9 || ds <= 0.0) continue;  // at rest or vertical: no heading
    const double d = std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
    if (std::abs(d) < kStraightCurvature * ds) {
      straight += ds;
      if (straight > kStraightBreakM) close();
      continue;
    }
    straight = 0.0;
    if (sweep != 0.0 && (sweep > 0.0) != (d > 0.0)) close();
    sweep += d;
  }
  close();
  return out;
}

}  // namespace vantage::plan::trajectory
