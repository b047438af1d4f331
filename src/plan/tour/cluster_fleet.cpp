#include "vantage/plan/tour/cluster_fleet.hpp"

#include <algorithm>
#include <chrono>
#include <numeric>
#include <optional>
#include <set>

#include "vantage/core/budget.hpp"
#include "vantage/core/clock.hpp"
#include "vantage/core/error.hpp"
#include "vantage/plan/tour/clusters.hpp"

namespace vantage::plan::tour {

namespace {

constexpr int kClustersPerUav = 4;
constexpr int kMaxPasses = 50;

// Clusters renumbered 0..C-1 in order of first appearance, so that labels from polygons (which
// may skip numbers) and from k-means are handled alike.
std::vector<int> compact(const std::vector<int>& labels, int& count) {
  std::vector<int> map, out(labels.size());
  for (std::size_t k = 0; k < labels.size(); ++k) {
    const int l = labels[k];
    if (l >= int(map.size())) map.resize(std::size_t(l) + 1, -1);
    if (map[std::size_t(l)] < 0) map[std::size_t(l)] = count++;
    out[k] = map[std::size_t(l)];
  }
  return out;
}

class Planner {
 public:
  Planner(const std::vector<Vec2>& pts, const std::vector<int>& cluster_of, const TourParams& p)
      : pts_(pts), cluster_of_(cluster_of), params_(p) {}

  // The tour of the waypoints of `clusters`, with input indices in its order.
  PlannedTour plan(const std::vector<int>& clusters) const {
    std::vector<std::size_t> members;
    for (std::size_t k = 0; k < pts_.size(); ++k)
      if (std::find(clusters.begin(), clusters.end(), cluster_of_[k]) != clusters.end()) members.push_back(k);
    PlannedTour out;
    if (members.size() == 1) {
      out.tour = loiter_tour(members[0], pts_[members[0]], params_.turn_radius_m, params_.method);
      out.etsp_length_m = 0.0;
      out.lower_bound_m = 0.0;
      return out;
    }
    std::vector<Vec2> sub;
    std::vector<int> labels;
    for (std::size_t k : members) sub.push_back(pts_[k]), labels.push_back(cluster_of_[k]);
    TourParams p = params_;
    int count = 0;
    p.cluster_of = compact(labels, count);
    p.clusters = 0;
    out = plan_tour(sub, p);
    for (std::size_t& k : out.tour.order) k = members[k];
    return out;
  }

 private:
  const std::vector<Vec2>& pts_;
  const std::vector<int>& cluster_of_;
  const TourParams& params_;
};

std::size_t longest(const std::vector<AircraftTour>& a) {
  std::size_t best = 0;
  for (std::size_t k = 1; k < a.size(); ++k)
    if (a[k].planned.tour.length_m() > a[best].planned.tour.length_m()) best = k;
  return best;
}

double max_length(const std::vector<AircraftTour>& a) { return a[longest(a)].planned.tour.length_m(); }

// One improving move or swap of clusters between the longest tour and another; false when none.
bool improve(std::vector<AircraftTour>& a, const Planner& planner) {
  const std::size_t i = longest(a);
  const double before = max_length(a);
  struct Candidate {
    double longest = 0;
    std::size_t j = 0;
    AircraftTour ai, aj;
  };
  std::optional<Candidate> best;
  auto consider = [&](std::size_t j, std::vector<int> ci, std::vector<int> cj) {
    if (ci.empty() || cj.empty()) return;
    AircraftTour ni{ci, planner.plan(ci)}, nj{cj, planner.plan(cj)};
    double worst = std::max(ni.planned.tour.length_m(), nj.planned.tour.length_m());
    for (std::size_t k = 0; k < a.size(); ++k)
      if (k != i && k != j) worst = std::max(worst, a[k].planned.tour.length_m());
    if (worst < before * (1.0 - 1e-9) && (!best || worst < best->longest)) best = Candidate{worst, j, ni, nj};
  };
  for (std::size_t j = 0; j < a.size(); ++j) {
    if (j == i) continue;
    for (int c : a[i].clusters) {
      std::vector<int> ci, cj = a[j].clusters;
      for (int d : a[i].clusters)
        if (d != c) ci.push_back(d);
      cj.push_back(c);
      consider(j, ci, cj);
      for (int d : a[j].clusters) {  // swap c and d
        std::vector<int> si = ci, sj;
        si.push_back(d);
        for (int e : a[j].clusters)
          if (e != d) sj.push_back(e);
        sj.push_back(c);
        consider(j, si, sj);
      }
    }
  }
  if (!best) return false;
  a[i] = best->ai;
  a[best->j] = best->aj;
  return true;
}

}  // namespace

Tour loiter_tour(std::size_t waypoint, const Vec2& at, double rho, const std::string& method) {
  Tour t;
  t.method = method;
  t.turn_radius_m = rho;
  t.closed = true;
  t.order = {waypoint};
  t.poses = {{at.x(), at.y(), 0.0}};
  DubinsPath circle;
  circle.start = t.poses[0];
  circle.turn_radius_m = rho;
  circle.word = DubinsWord::kLSL;
  circle.segment_m = {2.0 * M_PI * rho, 0.0, 0.0};
  t.legs = {circle};
  return t;
}

ClusterFleet plan_cluster_fleet(const std::vector<Vec2>& pts, int uavs, const TourParams& params) {
  params.validate();
  if (uavs < 1) throw_usage_error("`uavs` must be at least 1");
  if (std::size_t(uavs) > pts.size())
    throw_usage_error("`uavs` " + std::to_string(uavs) + " is more than the " + std::to_string(pts.size()) + " waypoints");
  const auto t0 = std::chrono::steady_clock::now();
  ClusterFleet fleet;
  int clusters = 0;
  const std::set<int> given(params.cluster_of.begin(), params.cluster_of.end());
  if (!params.cluster_of.empty() && int(given.size()) >= uavs) {
    fleet.cluster_of = compact(params.cluster_of, clusters);
  } else {
    const int k = std::min<int>(int(pts.size()), kClustersPerUav * uavs);
    fleet.cluster_of = compact(kmeans_clusters(pts, k, params.seed), clusters);
  }
  const Planner planner(pts, fleet.cluster_of, params);
  // Longest processing time first: each cluster, longest own tour first, to the aircraft with
  // the least so far; the first `uavs` clusters go to distinct aircraft.
  std::vector<double> own(static_cast<std::size_t>(clusters));
  for (int c = 0; c < clusters; ++c) own[std::size_t(c)] = planner.plan({c}).tour.length_m();
  std::vector<int> by_length(static_cast<std::size_t>(clusters));
  std::iota(by_length.begin(), by_length.end(), 0);
  std::stable_sort(by_length.begin(), by_length.end(), [&](int a, int b) { return own[std::size_t(a)] > own[std::size_t(b)]; });
  std::vector<double> load(static_cast<std::size_t>(uavs), 0.0);
  fleet.aircraft.resize(std::size_t(uavs));
  for (int c : by_length) {
    const std::size_t k = std::size_t(std::min_element(load.begin(), load.end()) - load.begin());
    fleet.aircraft[k].clusters.push_back(c);
    load[k] += own[std::size_t(c)];
  }
  for (auto& a : fleet.aircraft) a.planned = planner.plan(a.clusters);
  for (int pass = 0; pass < kMaxPasses && uavs > 1 && !params.budget.spent() && improve(fleet.aircraft, planner); ++pass) {
  }
  fleet.longest_m = max_length(fleet.aircraft);
  fleet.seconds = seconds_since(t0);
  return fleet;
}

}  // namespace vantage::plan::tour
