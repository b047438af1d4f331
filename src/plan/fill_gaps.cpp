#include "vantage/plan/fill_gaps.hpp"

#include <algorithm>
#include <limits>

namespace vantage::plan {

std::vector<long> insert_cheapest(std::vector<Vec3>& route, const std::vector<Vec3>& extra, bool closed) {
  std::vector<long> origin(route.size());
  for (std::size_t k = 0; k < route.size(); ++k) origin[k] = static_cast<long>(k);
  for (std::size_t j = 0; j < extra.size(); ++j) {
    const Vec3& p = extra[j];
    const std::size_t n = route.size();
    std::size_t best_at = n;  // insert before index best_at
    double best = std::numeric_limits<double>::infinity();
    if (n == 0) best_at = 0;
    // Between route[k-1] and route[k] (closed: also between the last and the first).
    for (std::size_t k = 1; k < n; ++k) {
      const double d = (route[k - 1] - p).norm() + (p - route[k]).norm() - (route[k - 1] - route[k]).norm();
      if (d < best) best = d, best_at = k;
    }
    if (n > 0) {
      if (closed) {
        const double d = (route[n - 1] - p).norm() + (p - route[0]).norm() - (route[n - 1] - route[0]).norm();
        if (d < best) best = d, best_at = n;
      } else {
        // An open route may also grow at either end.
        const double head = (p - route[0]).norm(), tail = (route[n - 1] - p).norm();
        if (head < best) best = head, best_at = 0;
        if (tail < best) best = tail, best_at = n;
      }
    }
    route.insert(route.begin() + static_cast<std::ptrdiff_t>(best_at), p);
    origin.insert(origin.begin() + static_cast<std::ptrdiff_t>(best_at), -static_cast<long>(j) - 1);
  }
  return origin;
}

double route_length(const std::vector<Vec3>& route, bool closed) {
  double l = 0.0;
  for (std::size_t k = 1; k < route.size(); ++k) l += (route[k] - route[k - 1]).norm();
  if (closed && route.size() > 2) l += (route.front() - route.back()).norm();
  return l;
}

FillGapsResult plan_fill_gaps(const coverage::VisibilityKernel& kernel, const scene::Scene& scene,
                              const geometry::MultiPolygon& area, const std::vector<Vec3>& waypoints,
                              const VantageSetParams& params, bool closed, const coverage::ReachabilityOptions* reach) {
  params.validate();
  FillGapsResult r;
  const auto audit = kernel.accumulate(waypoints);
  const auto& target = kernel.target();
  std::vector<std::uint8_t> covered(target.size(), 0);
  double seen = 0.0, total = 0.0;
  for (std::size_t s = 0; s < target.size(); ++s) {
    total += target.area_m2[s];
    if (audit.count[s] > 0) covered[s] = 1, seen += target.area_m2[s];
  }
  r.coverage_before = total > 0.0 ? seen / total : 0.0;
  VantageSetParams p = params;
  double out_of_reach = 0.0;  // unreachable area, marked covered for the set cover only
  if (reach) {
    coverage::ReachabilityAccumulator acc(*reach);
    const std::vector<coverage::Reach> classes = acc.add(scene, target, audit.count);
    for (std::size_t s = 0; s < target.size(); ++s)
      if (classes[s] == coverage::Reach::kUnreachable) covered[s] = 1;
    r.reachability = acc.result();
    out_of_reach = r.reachability->unreachable_area_m2;
    const double t = params.cover.target_fraction;
    if (total > 0.0) p.cover.target_fraction = std::min(1.0, t + (1.0 - t) * out_of_reach / total);
  }
  r.route = waypoints;
  r.length_before_m = route_length(waypoints, closed);
  if ((total > 0.0 ? (seen + out_of_reach) / total : 0.0) >= p.cover.target_fraction) {
    r.origin = insert_cheapest(r.route, {}, closed);
    r.planned_coverage = r.coverage_before;
    r.length_after_m = r.length_before_m;
    r.vantage.cover.status = SetCoverStatus::kReached;
    r.vantage.cover.covered_weight = seen;
    r.vantage.cover.total_weight = total;
    r.vantage.cover.initial_fraction = r.vantage.cover.reachable_fraction = r.coverage_before;
    return r;
  }
  r.vantage = plan_vantage_sets(kernel, scene, area, p, covered);
  if (out_of_reach > 0.0 && total > 0.0) {
    r.vantage.cover.covered_weight -= out_of_reach;
    r.vantage.cover.initial_fraction -= out_of_reach / total;
    r.vantage.cover.reachable_fraction -= out_of_reach / total;
  }
  r.origin = insert_cheapest(r.route, r.vantage.waypoints, closed);
  r.added = r.vantage.waypoints.size();
  r.planned_coverage = r.vantage.cover.coverage();
  r.length_after_m = route_length(r.route, closed);
  return r;
}

}  // namespace vantage::plan
