#include "vantage/plan/tour/spiral.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "tour_input.hpp"

namespace vantage::plan::tour {

namespace {

// A point closer to a hull edge than this share of the points' extent lies on it: rounding in
// the cross product must not decide whether a lattice row on the boundary is one layer or two.
constexpr double kOnEdgeRelative = 1e-9;

double cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Andrew's monotone chain over `sorted` (by x, then y, then index; exact duplicates skipped):
// the strictly convex hull, counter-clockwise from the first point. Collinear input gives its two
// ends; a single distinct point gives itself.
std::vector<std::size_t> strict_hull(const std::vector<Vec2>& pts, const std::vector<std::size_t>& sorted) {
  std::vector<std::size_t> u;  // distinct points, in sorted order
  for (std::size_t i : sorted)
    if (u.empty() || pts[i] != pts[u.back()]) u.push_back(i);
  if (u.size() <= 2) return u;
  std::vector<std::size_t> h;
  auto chain = [&](auto first, auto last) {
    const std::size_t base = h.size();
    for (auto it = first; it != last; ++it) {
      while (h.size() >= base + 2 && cross(pts[h[h.size() - 2]], pts[h.back()], pts[*it]) <= 0.0) h.pop_back();
      h.push_back(*it);
    }
    h.pop_back();  // the last point of one chain is the first of the other
  };
  chain(u.begin(), u.end());
  chain(u.rbegin(), u.rend());
  return h;
}

// One onion layer of `remaining` (sorted as for strict_hull): the hull vertices with the points
// on each edge inserted in their place along it.
std::vector<std::size_t> layer_of(const std::vector<Vec2>& pts, const std::vector<std::size_t>& remaining, double eps) {
  const std::vector<std::size_t> hull = strict_hull(pts, remaining);
  if (hull.size() == 1) return remaining;  // all points coincide
  std::vector<char> is_vertex(pts.size(), 0);
  for (std::size_t v : hull) is_vertex[v] = 1;
  struct OnEdge {
    std::size_t edge;
    double t;
    std::size_t index;
  };
  std::vector<OnEdge> on_edge;
  for (std::size_t q : remaining) {
    if (is_vertex[q]) continue;
    for (std::size_t e = 0; e < hull.size(); ++e) {
      const Vec2& a = pts[hull[e]];
      const Vec2 d = pts[hull[(e + 1) % hull.size()]] - a;
      const Vec2 aq = pts[q] - a;
      const double len2 = d.squaredNorm();
      const double t = aq.dot(d) / len2;
      if (t >= 0.0 && t < 1.0 && std::abs(d.x() * aq.y() - d.y() * aq.x()) <= eps * std::sqrt(len2)) {
        on_edge.push_back({e, t, q});
        break;
      }
    }
  }
  std::sort(on_edge.begin(), on_edge.end(), [](const OnEdge& a, const OnEdge& b) {
    return a.edge != b.edge ? a.edge < b.edge : a.t != b.t ? a.t < b.t : a.index < b.index;
  });
  std::vector<std::size_t> layer;
  std::size_t k = 0;
  for (std::size_t e = 0; e < hull.size(); ++e) {
    layer.push_back(hull[e]);
    for (; k < on_edge.size() && on_edge[k].edge == e; ++k) layer.push_back(on_edge[k].index);
  }
  return layer;
}

std::vector<std::vector<std::size_t>> layers_of(const std::vector<Vec2>& pts, std::vector<std::size_t> remaining) {
  std::sort(remaining.begin(), remaining.end(), [&](std::size_t a, std::size_t b) {
    const Vec2 &p = pts[a], &q = pts[b];
    return p.x() != q.x() ? p.x() < q.x() : p.y() != q.y() ? p.y() < q.y() : a < b;
  });
  Vec2 lo = Vec2::Constant(0.0), hi = Vec2::Constant(0.0);
  if (!remaining.empty()) lo = hi = pts[remaining.front()];
  for (std::size_t i : remaining) lo = lo.cwiseMin(pts[i]), hi = hi.cwiseMax(pts[i]);
  const double eps = kOnEdgeRelative * std::max((hi - lo).maxCoeff(), 1e-300);
  std::vector<std::vector<std::size_t>> layers;
  std::vector<char> taken(pts.size(), 0);
  while (!remaining.empty()) {
    layers.push_back(layer_of(pts, remaining, eps));
    for (std::size_t i : layers.back()) taken[i] = 1;
    std::erase_if(remaining, [&](std::size_t i) { return taken[i] != 0; });
  }
  return layers;
}

}  // namespace

std::vector<std::vector<std::size_t>> convex_layers(const std::vector<Vec2>& points) {
  std::vector<std::size_t> all(points.size());
  std::iota(all.begin(), all.end(), 0);
  return layers_of(points, std::move(all));
}

std::vector<std::vector<std::size_t>> convex_layers(const std::vector<Vec2>& points, const std::vector<std::size_t>& subset) {
  return layers_of(points, subset);
}

std::vector<double> traversal_headings(const std::vector<Vec2>& pts, const std::vector<std::size_t>& order, bool closed) {
  const std::size_t n = order.size();
  std::vector<double> theta(n, 0.0);
  // The unit chord from position k to k+1 (zero when the points coincide or there is none).
  auto chord = [&](std::size_t k) -> Vec2 {
    if (n < 2 || (!closed && k + 1 >= n)) return Vec2::Zero();
    const Vec2 d = pts[order[(k + 1) % n]] - pts[order[k]];
    const double len = d.norm();
    return len > 0.0 ? Vec2(d / len) : Vec2::Zero();
  };
  double previous = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 in = (k > 0 || closed) ? chord((k + n - 1) % n) : Vec2::Zero();
    const Vec2 out = chord(k);
    const Vec2 sum = in + out;
    double th = previous;
    if (sum.squaredNorm() > 1e-18) th = std::atan2(sum.y(), sum.x());
    else if (in.squaredNorm() > 0.0) th = std::atan2(in.y(), in.x()) + M_PI / 2;  // a reversal: turn left, the spiral's sense
    theta[k] = previous = th;
  }
  return theta;
}

std::vector<std::size_t> chain_layers(const std::vector<Vec2>& pts, const std::vector<std::vector<std::size_t>>& layers,
                                      std::size_t first) {
  std::vector<std::size_t> order;
  for (std::size_t l = 0; l < layers.size(); ++l) {
    const std::vector<std::size_t>& layer = layers[l];
    std::size_t start = l == 0 ? first % layer.size() : 0;
    if (l > 0) {
      const Vec2 exit = pts[order.back()];
      double best = (pts[layer[0]] - exit).squaredNorm();
      for (std::size_t j = 1; j < layer.size(); ++j) {
        const double d = (pts[layer[j]] - exit).squaredNorm();
        if (d < best) best = d, start = j;
      }
    }
    for (std::size_t j = 0; j < layer.size(); ++j) order.push_back(layer[(start + j) % layer.size()]);
  }
  return order;
}

std::vector<std::size_t> spiral_order(const std::vector<Vec2>& pts, const std::vector<std::size_t>& subset) {
  return chain_layers(pts, layers_of(pts, subset), 0);
}

HeadedTour spiral_tour(const std::vector<Vec2>& points, double turn_radius_m, bool closed) {
  detail::check_tour_input(points, turn_radius_m);
  std::vector<std::size_t> all(points.size());
  std::iota(all.begin(), all.end(), 0);
  HeadedTour t;
  t.order = spiral_order(points, all);
  t.theta = traversal_headings(points, t.order, closed);
  t.length_m = dubins_tour_length(points, t, turn_radius_m, closed);
  return t;
}

}  // namespace vantage::plan::tour
