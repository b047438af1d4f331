#include "vantage/plan/tour/plan_tour.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "../canonical_order.hpp"
#include "vantage/core/budget.hpp"
#include "vantage/core/clock.hpp"
#include "vantage/core/error.hpp"
#include "vantage/plan/tour/csa.hpp"
#include "vantage/plan/tour/etsp.hpp"
#include "vantage/plan/tour/ga.hpp"
#include "vantage/plan/tour/gwo.hpp"
#include "vantage/plan/tour/headings.hpp"
#include "vantage/plan/tour/spiral.hpp"

namespace vantage::plan::tour {

namespace {

constexpr std::size_t kLowerBoundMaxPoints = 5000;

void check_points(const std::vector<Vec2>& pts, const TourParams& p) {
  if (pts.size() < 2) throw_usage_error("a tour needs at least two waypoints (got " + std::to_string(pts.size()) + ")");
  for (std::size_t k = 0; k < pts.size(); ++k)
    if (!std::isfinite(pts[k].x()) || !std::isfinite(pts[k].y()))
      throw Error(ErrorCategory::kInput, "waypoint " + std::to_string(k + 1) + " has a coordinate that is not a finite number");
  if (p.clusters > int(pts.size()))
    throw_usage_error("`clusters` " + std::to_string(p.clusters) + " is more than the " + std::to_string(pts.size()) +
                      " waypoints");
  if (!p.cluster_of.empty() && p.cluster_of.size() != pts.size())
    throw Error(ErrorCategory::kInternal, "tour: one cluster label per waypoint expected");
}

// The passing poses of a heading result, at the waypoints themselves.
Tour exact(const std::string& name, const std::vector<Vec2>& pts, const HeadedTour& h, const TourParams& p) {
  return make_tour(name, pts, h, p.turn_radius_m, p.closed);
}

// δ-neighbourhoods on the order of `h`; kept only when shorter (it is never longer by design,
// the check guards the claim the tour files make).
Tour with_delta(const std::string& name, const std::vector<Vec2>& pts, const HeadedTour& h, const TourParams& p) {
  Tour t = exact(name, pts, h, p);
  if (p.delta_m <= 0.0) return t;
  const NeighbourhoodTour nb =
      dp_neighbourhoods(pts, h.order, p.turn_radius_m, p.headings, p.delta_m, p.delta_samples, p.closed, p.budget);
  Tour d = make_tour(name, nb.order, nb.poses, p.turn_radius_m, p.closed);
  return d.length_m() < t.length_m() ? d : t;
}

// A closed tour is the same loop from any of its waypoints: start it at the input's first, where
// the operator launches (the convention of every closed tour here).
void start_at_first_waypoint(Tour& t) {
  const auto it = std::find(t.order.begin(), t.order.end(), std::size_t{0});
  if (it == t.order.end() || t.legs.size() != t.order.size() || t.poses.size() != t.order.size()) return;
  const std::ptrdiff_t r = it - t.order.begin();
  std::rotate(t.order.begin(), t.order.begin() + r, t.order.end());
  std::rotate(t.poses.begin(), t.poses.begin() + r, t.poses.end());
  std::rotate(t.legs.begin(), t.legs.begin() + r, t.legs.end());
}

Tour run_method(const std::vector<Vec2>& pts, const TourParams& p, double& etsp_length) {
  const double rho = p.turn_radius_m;
  EtspOptions eo;
  eo.closed = p.closed;
  eo.seed = p.seed;
  eo.budget = p.budget;
  const EtspTour etsp = etsp_tour(pts, eo);
  etsp_length = etsp.length_m;
  if (p.method == "alternating") return exact(p.method, pts, alternating_headings(pts, etsp.order, rho, p.closed), p);
  if (p.method == "dp") {
    if (p.delta_m > 0.0) {
      const NeighbourhoodTour nb =
          dp_neighbourhoods(pts, etsp.order, rho, p.headings, p.delta_m, p.delta_samples, p.closed, p.budget);
      return make_tour(p.method, nb.order, nb.poses, rho, p.closed);
    }
    return exact(p.method, pts, dp_headings(pts, etsp.order, rho, p.headings, p.closed, p.budget), p);
  }
  if (p.method == "spiral") return exact(p.method, pts, spiral_tour(pts, rho, p.closed), p);
  if (p.method == "csa") {
    CsaOptions co;
    co.clusters = p.clusters;
    co.cluster_of = p.cluster_of;
    co.headings = p.headings;
    co.seed = p.seed;
    co.budget = p.budget;
    return with_delta(p.method, pts, csa_tour(pts, rho, p.closed, co), p);
  }
  if (p.method == "ga") {
    GaOptions go;
    go.population = p.ga_population;
    go.generations = p.ga_generations;
    go.headings = p.headings;
    go.seed = p.seed;
    go.budget = p.budget;
    return exact(p.method, pts, ga_tour(pts, rho, p.closed, go), p);
  }
  if (p.method == "gwo") {
    GwoOptions go;
    go.population = p.gwo_population;
    go.iterations = p.gwo_iterations;
    go.seed = p.seed;
    go.budget = p.budget;
    return exact(p.method, pts, gwo_tour(pts, rho, p.closed, go), p);
  }
  throw Error(ErrorCategory::kInternal, "tour: unknown method " + p.method);
}

}  // namespace

void TourParams::validate() const {
  const auto& names = tour_method_names();
  if (std::find(names.begin(), names.end(), method) == names.end())
    throw_usage_error("`method` must be one of alternating, spiral, csa, dp, ga, gwo (got '" + method + "')");
  if (!(turn_radius_m > 0.0) || !std::isfinite(turn_radius_m))
    throw_usage_error("`turn_radius` must be a positive number of metres");
  if (headings < 1) throw_usage_error("`headings` must be at least 1");
  if (headings > 360) throw_usage_error("`headings` must be at most 360");
  if (!(delta_m >= 0.0) || !std::isfinite(delta_m)) throw_usage_error("`delta_m` must be 0 or a positive number of metres");
  if (delta_samples < 1 || delta_samples > 64) throw_usage_error("`delta_samples` must be between 1 and 64");
  if (clusters < 0) throw_usage_error("`clusters` must be 0 (automatic) or a positive count");
  if (ga_population < 4) throw_usage_error("`ga_population` must be at least 4");
  if (ga_generations < 0) throw_usage_error("`ga_generations` must be 0 or more");
  if (gwo_population < 4) throw_usage_error("`gwo_population` must be at least 4");
  if (gwo_iterations < 0) throw_usage_error("`gwo_iterations` must be 0 or more");
}

const std::vector<std::string>& tour_method_names() {
  static const std::vector<std::string> names{"spiral", "alternating", "ga", "gwo", "dp", "csa"};
  return names;
}

double spanning_tree_length(const std::vector<Vec2>& pts, const Budget& budget) {
  const std::size_t n = pts.size();
  if (n < 2) return 0.0;
  std::vector<double> best(n, std::numeric_limits<double>::infinity());
  std::vector<char> in(n, 0);
  best[0] = 0.0;
  double total = 0.0;
  for (std::size_t it = 0; it < n; ++it) {
    if ((it & 255) == 0 && budget.exceeded()) return -1.0;  // O(n^2): past the budget, no bound
    std::size_t u = n;
    for (std::size_t v = 0; v < n; ++v)
      if (!in[v] && (u == n || best[v] < best[u])) u = v;
    in[u] = 1;
    total += best[u];
    for (std::size_t v = 0; v < n; ++v)
      if (!in[v]) best[v] = std::min(best[v], (pts[u] - pts[v]).norm());
  }
  return total;
}

PlannedTour plan_tour(const std::vector<Vec2>& pts, const TourParams& p) {
  p.validate();
  check_points(pts, p);
  PlannedTour out;
  // The methods run on the waypoints in their canonical order (by x, then y, then the given
  // cluster label), so that the tour does not depend on the order of the input.
  std::vector<Vec3> keys;
  for (std::size_t k = 0; k < pts.size(); ++k)
    keys.emplace_back(pts[k].x(), pts[k].y(), p.cluster_of.empty() ? 0.0 : double(p.cluster_of[k]));
  const std::vector<std::size_t> perm = plan::detail::canonical_order(keys);
  const std::vector<Vec2> sorted = plan::detail::permuted(pts, perm);
  TourParams q = p;
  if (!p.cluster_of.empty()) q.cluster_of = plan::detail::permuted(p.cluster_of, perm);
  const BudgetWatch watch(p.budget);
  const auto t0 = std::chrono::steady_clock::now();
  out.tour = run_method(sorted, q, out.etsp_length_m);
  plan::detail::map_back(out.tour.order, perm);
  if (p.closed) start_at_first_waypoint(out.tour);
  out.status = watch.status();
  out.seconds = seconds_since(t0);
  // Past the budget the tour is kept without its bound (the bound has no value before its end).
  if (const double mst = pts.size() <= kLowerBoundMaxPoints ? spanning_tree_length(sorted, p.budget) : -1.0; mst >= 0.0)
    out.lower_bound_m = std::max(0.0, mst - 2.0 * p.delta_m * double(pts.size()));
  return out;
}

}  // namespace vantage::plan::tour
