#include "delaunay.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>

namespace vantage::optimize::detail {

namespace {

struct Tri {
  std::array<int, 3> v;
  Vec2 cc;     // circumcentre
  double r2;   // squared circumradius
};

bool circumcircle(const std::vector<Vec2>& p, std::array<int, 3> v, Vec2& cc, double& r2) {
  const Vec2 a = p[v[0]], b = p[v[1]] - a, c = p[v[2]] - a;
  const double d = 2.0 * (b.x() * c.y() - b.y() * c.x());
  if (std::abs(d) < 1e-300) return false;
  const double b2 = b.squaredNorm(), c2 = c.squaredNorm();
  const Vec2 o((c.y() * b2 - b.y() * c2) / d, (b.x() * c2 - c.x() * b2) / d);
  cc = a + o;
  r2 = o.squaredNorm();
  return true;
}

}  // namespace

std::vector<double> longest_incident_delaunay_edge(const std::vector<Vec2>& points) {
  const int n = static_cast<int>(points.size());
  std::vector<double> out(points.size(), 0.0);
  if (n < 2) return out;

  // Unique points (a duplicate takes its twin's answer).
  std::vector<int> order(n), twin(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return points[a].x() < points[b].x() || (points[a].x() == points[b].x() && points[a].y() < points[b].y());
  });
  std::vector<Vec2> p;
  for (int k = 0; k < n; ++k) {
    const int i = order[k];
    if (k > 0 && points[i] == points[order[k - 1]]) {
      twin[i] = twin[order[k - 1]];
      continue;
    }
    twin[i] = static_cast<int>(p.size());
    p.push_back(points[i]);
  }
  const int m = static_cast<int>(p.size());
  std::vector<double> longest(m, 0.0);
  if (m >= 2) {
    // Work relative to the centroid so that circumcircle tests keep their digits.
    Vec2 c = Vec2::Zero();
    for (const auto& q : p) c += q;
    c /= m;
    double span = 0.0;
    for (auto& q : p) {
      q -= c;
      span = std::max(span, q.cwiseAbs().maxCoeff());
    }
    span = std::max(span, 1.0);
    std::vector<Vec2> pts = p;
    pts.push_back(Vec2(-40.0 * span, -40.0 * span));
    pts.push_back(Vec2(40.0 * span, -40.0 * span));
    pts.push_back(Vec2(0.0, 40.0 * span));
    std::vector<Tri> tris;
    {
      Tri t{{m, m + 1, m + 2}, {}, 0.0};
      circumcircle(pts, t.v, t.cc, t.r2);
      tris.push_back(t);
    }
    for (int i = 0; i < m; ++i) {
      const Vec2& q = pts[i];
      std::map<std::pair<int, int>, int> edge_count;
      std::vector<Tri> keep;
      keep.reserve(tris.size() + 2);
      for (const auto& t : tris) {
        if ((q - t.cc).squaredNorm() < t.r2 * (1.0 + 1e-12)) {
          for (int e = 0; e < 3; ++e) {
            int a = t.v[e], b = t.v[(e + 1) % 3];
            if (a > b) std::swap(a, b);
            ++edge_count[{a, b}];
          }
        } else {
          keep.push_back(t);
        }
      }
      for (const auto& [e, cnt] : edge_count) {
        if (cnt != 1) continue;
        Tri t{{e.first, e.second, i}, {}, 0.0};
        if (!circumcircle(pts, t.v, t.cc, t.r2)) continue;  // collinear with the edge
        keep.push_back(t);
      }
      tris.swap(keep);
    }
    bool any = false;
    for (const auto& t : tris) {
      if (t.v[0] >= m || t.v[1] >= m || t.v[2] >= m) continue;
      any = true;
      for (int e = 0; e < 3; ++e) {
        const int a = t.v[e], b = t.v[(e + 1) % 3];
        const double len = (p[a] - p[b]).norm();
        longest[a] = std::max(longest[a], len);
        longest[b] = std::max(longest[b], len);
      }
    }
    if (!any) {
      // Collinear: the path through the points along the line's main direction.
      const Vec2 dir = (p.back() - p.front()).normalized();
      std::vector<int> line(m);
      std::iota(line.begin(), line.end(), 0);
      std::sort(line.begin(), line.end(), [&](int a, int b) { return p[a].dot(dir) < p[b].dot(dir); });
      for (int k = 0; k + 1 < m; ++k) {
        const double len = (p[line[k]] - p[line[k + 1]]).norm();
        longest[line[k]] = std::max(longest[line[k]], len);
        longest[line[k + 1]] = std::max(longest[line[k + 1]], len);
      }
    }
  }
  for (int i = 0; i < n; ++i) out[i] = longest[twin[i]];
  return out;
}

}  // namespace vantage::optimize::detail
