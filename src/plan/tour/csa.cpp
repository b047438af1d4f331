#include "vantage/plan/tour/csa.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <string>

#include "tour_input.hpp"
#include "vantage/core/error.hpp"
#include "vantage/plan/tour/clusters.hpp"
#include "vantage/plan/tour/etsp.hpp"
#include "vantage/plan/tour/spiral.hpp"

namespace vantage::plan::tour {

namespace {

// Points per cluster tried by the automatic choice of K (the header says why these).
constexpr std::array<int, 3> kPointsPerCluster = {6, 9, 12};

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

// The clusters in the ETSP order of their centroids, each flown as a spiral entered near where
// the previous one was left.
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
  // The first cluster is entered from the last one (closed), or on its side away from the next
  // one (open: the reflection of the next centroid through its own).
  Vec2 near = closed ? centroid[visit.back()] : Vec2(2.0 * centroid[visit[0]] - centroid[visit[1]]);
  std::vector<std::size_t> order;
  order.reserve(pts.size());
  for (std::size_t g : visit) {
    const std::vector<std::size_t> part = spiral_order(pts, groups[g], near);
    order.insert(order.end(), part.begin(), part.end());
    near = pts[order.back()];
  }
  return order;
}

// The DP headings on `order`, or the spirals' traversal headings when those are shorter.
HeadedTour refine(const std::vector<Vec2>& pts, std::vector<std::size_t> order, double rho, bool closed, int headings) {
  HeadedTour dp = dp_headings(pts, order, rho, headings, closed);
  HeadedTour sp;
  sp.theta = traversal_headings(pts, order, closed);
  sp.order = std::move(order);
  sp.length_m = dubins_tour_length(pts, sp, rho, closed);
  return dp.length_m < sp.length_m ? dp : sp;
}

}  // namespace

void CsaOptions::validate() const {
  if (clusters < 0) throw_usage_error("--clusters must be at least 1 (or 0 for automatic)");
  if (headings < 1) throw_usage_error("--headings must be at least 1");
  for (int l : cluster_of)
    if (l < 0) throw_usage_error("cluster labels must not be negative");
}

HeadedTour csa_tour(const std::vector<Vec2>& points, double turn_radius_m, bool closed, const CsaOptions& options) {
  options.validate();
  detail::check_tour_input(points, turn_radius_m);
  const std::size_t n = points.size();
  if (!options.cluster_of.empty()) {
    if (options.cluster_of.size() != n)
      throw_usage_error("cluster labels: " + std::to_string(options.cluster_of.size()) + " given for " +
                        std::to_string(n) + " waypoints");
    return refine(points, clustered_order(points, groups_of(options.cluster_of), closed, options.seed), turn_radius_m,
                  closed, options.headings);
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
    const std::vector<int> label =
        k == 1 ? std::vector<int>(n, 0) : kmeans_clusters(points, k, options.seed);
    HeadedTour t = refine(points, clustered_order(points, groups_of(label), closed, options.seed), turn_radius_m, closed,
                          options.headings);
    if (best.order.empty() || t.length_m < best.length_m) best = std::move(t);
  }
  return best;
}

}  // namespace vantage::plan::tour
