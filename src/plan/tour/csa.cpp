#include "vantage/plan/tour/csa.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <string>

#include "tour_input.hpp"
#include "vantage/core/budget.hpp"
#include "vantage/core/error.hpp"
#include "vantage/plan/tour/clusters.hpp"
#include "vantage/plan/tour/etsp.hpp"
#include "vantage/plan/tour/spiral.hpp"

namespace vantage::plan::tour {

namespace {

// Points per cluster tried by the automatic choice of K (the header says why these).
constexpr std::array<int, 6> kPointsPerCluster = {2, 3, 4, 6, 9, 12};

// Member lists of the clusters, numbered by first appearance of their label; members ascending.
std::vector<std::vector<std::size_t>> groups_of(const std::vector<int>& label) {
  std::map<int, std::size_t> dense;
  std::vector<std::vector<std::size_t>> groups;
  for (std::size_t i = 0; i < label.size(); ++i) {
    auto [it, fresh] = dense.try_emplace(label[i], groups.size());
    if (fresh) groups.emplace_back();
    groups[it->second].push_back(i);
  }
  return groups;
}

// One cluster's spiral, chosen among the variants that start on its outer layer at any point,
// flown forward (counter-clockwise, inward) or backward (outward): the one whose Euclidean
// length from `from` through the cluster to `to` is least (an absent end counts zero). Cost
// O(h · m) for m points, h on the outer layer.
std::vector<std::size_t> cluster_path(const std::vector<Vec2>& pts, const std::vector<std::size_t>& members, const Vec2* from,
                                      const Vec2* to) {
  const auto layers = convex_layers(pts, members);
  std::vector<std::size_t> best;
  double best_cost = 0.0;
  for (std::size_t e = 0; e < layers[0].size(); ++e) {
    std::vector<std::size_t> path = chain_layers(pts, layers, e);
    double inner = 0.0;
    for (std::size_t k = 1; k < path.size(); ++k) inner += (pts[path[k]] - pts[path[k - 1]]).norm();
    for (bool backward : {false, true}) {
      const Vec2& first = pts[backward ? path.back() : path.front()];
      const Vec2& last = pts[backward ? path.front() : path.back()];
      const double cost = inner + (from ? (first - *from).norm() : 0.0) + (to ? (*to - last).norm() : 0.0);
      if (best.empty() || cost < best_cost) {
        best = path;
        if (backward) std::reverse(best.begin(), best.end());
        best_cost = cost;
      }
    }
  }
  return best;
}

// The clusters in the ETSP order of their centroids, each flown as the spiral that best joins
// the previous cluster's exit to the next cluster's centroid.
std::vector<std::size_t> clustered_order(const std::vector<Vec2>& pts, const std::vector<std::vector<std::size_t>>& groups,
                                         bool closed, std::uint64_t seed) {
  if (groups.size() == 1) return spiral_order(pts, groups[0]);
  std::vector<Vec2> centroid;
  for (const auto& g : groups) {
    Vec2 c = Vec2::Zero();
    for (std::size_t i : g) c += pts[i];
    centroid.push_back(c / static_cast<double>(g.size()));
  }
  EtspOptions eo;
  eo.closed = closed;
  eo.seed = seed;
  const std::vector<std::size_t> visit = etsp_tour(centroid, eo).order;
  std::vector<std::size_t> order;
  order.reserve(pts.size());
  for (std::size_t v = 0; v < visit.size(); ++v) {
    // The first cluster of a closed tour is entered from the last one, taken at its centroid;
    // the last one leads back to the tour's first point.
    Vec2 from = v > 0 ? pts[order.back()] : centroid[visit.back()];
    Vec2 to = v + 1 < visit.size() ? centroid[visit[v + 1]] : (closed ? pts[order.front()] : Vec2::Zero());
    const bool has_from = v > 0 || closed, has_to = v + 1 < visit.size() || closed;
    const std::vector<std::size_t> part = cluster_path(pts, groups[visit[v]], has_from ? &from : nullptr, has_to ? &to : nullptr);
    order.insert(order.end(), part.begin(), part.end());
  }
  return order;
}

// The DP headings on `order`, or the spirals' traversal headings when those are shorter.
HeadedTour refine(const std::vector<Vec2>& pts, std::vector<std::size_t> order, double rho, bool closed, int headings,
                  const Budget& budget) {
  HeadedTour dp = dp_headings(pts, order, rho, headings, closed, budget);
  HeadedTour sp;
  sp.theta = traversal_headings(pts, order, closed);
  sp.order = std::move(order);
  sp.length_m = dubins_tour_length(pts, sp, rho, closed);
  return dp.length_m < sp.length_m ? dp : sp;
}

}  // namespace

void CsaOptions::validate() const {
  if (clusters < 0) throw_usage_error("`clusters` must be at least 1 (or 0 for automatic)");
  if (headings < 1) throw_usage_error("`headings` must be at least 1");
  for (int l : cluster_of)
    if (l < 0) throw_usage_error("cluster labels must not be negative");
}

HeadedTour csa_tour(const std::vector<Vec2>& points, double turn_radius_m, bool closed, const CsaOptions& options) {
  options.validate();
  detail::check_tour_input(points, turn_radius_m);
  const std::size_t n = points.size();
  if (!options.cluster_of.empty()) {
    if (options.cluster_of.size() != n)
      throw_usage_error("cluster labels: " + std::to_string(options.cluster_of.size()) + " given for " + std::to_string(n) +
                        " waypoints");
    return refine(points, clustered_order(points, groups_of(options.cluster_of), closed, options.seed), turn_radius_m, closed,
                  options.headings, options.budget);
  }
  std::vector<int> ks;
  if (options.clusters > 0) {
    ks.push_back(options.clusters);
  } else {
    ks.push_back(1);
    for (int m : kPointsPerCluster) {
      const int k = static_cast<int>(std::lround(static_cast<double>(n) / m));
      if (k >= 2 && std::find(ks.begin(), ks.end(), k) == ks.end()) ks.push_back(k);
    }
  }
  HeadedTour best;
  for (int k : ks) {
    if (!best.order.empty() && options.budget.spent()) break;  // --max-seconds: the best K so far
    const std::vector<int> label = k == 1 ? std::vector<int>(n, 0) : kmeans_clusters(points, k, options.seed);
    HeadedTour t = refine(points, clustered_order(points, groups_of(label), closed, options.seed), turn_radius_m, closed,
                          options.headings, options.budget);
    if (best.order.empty() || t.length_m < best.length_m) best = std::move(t);
  }
  return best;
}

}  // namespace vantage::plan::tour
