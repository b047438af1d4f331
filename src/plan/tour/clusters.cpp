#include "vantage/plan/tour/clusters.hpp"

#include <cstddef>
#include <limits>
#include <string>

#include "tour_input.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/rng.hpp"

namespace vantage::plan::tour {

namespace {

// Lloyd's iterations converge in a few dozen steps on waypoint sets; the bound only stops a
// rare cycle between equal-cost assignments.
constexpr int kMaxLloydIterations = 100;

// k-means++: the first centre uniform, each next one drawn with probability ∝ D², the squared
// distance to the nearest centre so far.
std::vector<Vec2> seed_centres(const std::vector<Vec2>& pts, std::size_t k, Rng& rng) {
  const std::size_t n = pts.size();
  std::vector<Vec2> centres{pts[rng.below(n)]};
  std::vector<double> d2(n);
  for (std::size_t i = 0; i < n; ++i) d2[i] = (pts[i] - centres[0]).squaredNorm();
  while (centres.size() < k) {
    double total = 0.0;
    for (double d : d2) total += d;
    std::size_t pick = 0;
    if (total > 0.0) {
      double r = rng.uniform01() * total;
      pick = n - 1;
      for (std::size_t i = 0; i < n; ++i) {
        if (r < d2[i]) {
          pick = i;
          break;
        }
        r -= d2[i];
      }
    } else {
      pick = rng.below(n);  // every point sits on a centre already: the repair below separates them
    }
    centres.push_back(pts[pick]);
    for (std::size_t i = 0; i < n; ++i) d2[i] = std::min(d2[i], (pts[i] - centres.back()).squaredNorm());
  }
  return centres;
}

// Nearest centre of every point (ties to the lower centre index); then every empty cluster takes
// the point farthest from its own centre among clusters of two or more, and is centred on it.
void assign(const std::vector<Vec2>& pts, std::vector<Vec2>& centres, std::vector<int>& label) {
  const std::size_t n = pts.size(), k = centres.size();
  std::vector<double> dist(n);
  std::vector<std::size_t> size(k, 0);
  for (std::size_t i = 0; i < n; ++i) {
    double best = std::numeric_limits<double>::infinity();
    int c = 0;
    for (std::size_t j = 0; j < k; ++j) {
      const double d = (pts[i] - centres[j]).squaredNorm();
      if (d < best) best = d, c = static_cast<int>(j);
    }
    label[i] = c;
    dist[i] = best;
    ++size[static_cast<std::size_t>(c)];
  }
  for (std::size_t j = 0; j < k; ++j) {
    if (size[j] > 0) continue;
    std::size_t far = n;
    for (std::size_t i = 0; i < n; ++i)
      if (size[static_cast<std::size_t>(label[i])] >= 2 && (far == n || dist[i] > dist[far])) far = i;
    --size[static_cast<std::size_t>(label[far])];
    label[far] = static_cast<int>(j);
    size[j] = 1;
    dist[far] = 0.0;
    centres[j] = pts[far];
  }
}

}  // namespace

std::vector<int> kmeans_clusters(const std::vector<Vec2>& points, int k, std::uint64_t seed) {
  const std::size_t n = points.size();
  if (k < 1 || static_cast<std::size_t>(k) > n)
    throw_usage_error("`clusters` must be between 1 and the number of waypoints (" + std::to_string(n) + ")");
  detail::check_points_finite(points);
  const std::size_t kk = static_cast<std::size_t>(k);
  Rng rng(seed);
  std::vector<Vec2> centres = seed_centres(points, kk, rng);
  std::vector<int> label(n, -1), previous;
  for (int it = 0; it < kMaxLloydIterations; ++it) {
    previous = label;
    assign(points, centres, label);
    if (label == previous) break;
    std::vector<Vec2> sum(kk, Vec2::Zero());
    std::vector<double> count(kk, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      sum[static_cast<std::size_t>(label[i])] += points[i];
      count[static_cast<std::size_t>(label[i])] += 1.0;
    }
    for (std::size_t j = 0; j < kk; ++j) centres[j] = sum[j] / count[j];
  }
  // Renumber by first appearance, so equal partitions give equal labels.
  std::vector<int> rename(kk, -1);
  int next = 0;
  for (int& l : label) {
    int& r = rename[static_cast<std::size_t>(l)];
    if (r < 0) r = next++;
    l = r;
  }
  return label;
}

}  // namespace vantage::plan::tour
