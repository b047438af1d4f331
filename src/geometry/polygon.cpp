#include "vantage/geometry/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vantage::geometry {

double signed_area(const Ring& ring) {
  double a = 0.0;
  const std::size_t n = ring.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& p = ring[i];
    const Vec2& q = ring[(i + 1) % n];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * a;
}

bool ring_contains(const Ring& ring, const Vec2& p) {
  bool inside = false;
  const std::size_t n = ring.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2& a = ring[i];
    const Vec2& b = ring[j];
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (p.x() < x) inside = !inside;
    }
  }
  return inside;
}

namespace {
double orient(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}
bool segments_cross(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = orient(a, b, c), d2 = orient(a, b, d), d3 = orient(c, d, a), d4 = orient(c, d, b);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 && d3 != 0 && d4 != 0;
}
}  // namespace

bool ring_self_intersects(const Ring& ring) {
  const std::size_t n = ring.size();
  if (n < 4) return false;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // neighbours through the closing edge
      if (segments_cross(ring[i], ring[(i + 1) % n], ring[j], ring[(j + 1) % n])) return true;
    }
  }
  return false;
}

namespace {
double distance_to_ring(const Ring& ring, const Vec2& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < ring.size(); ++k) {
    const Vec2& a = ring[k];
    const Vec2& b = ring[(k + 1) % ring.size()];
    const Vec2 ab = b - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (a + t * ab - p).norm());
  }
  return best;
}
}  // namespace

int MultiPolygon::polygon_of(const Vec2& p) const {
  int nearest = -1;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < polygons.size(); ++k) {
    if (ring_contains(polygons[k].outer, p)) return int(k);
    const double d = distance_to_ring(polygons[k].outer, p);
    if (d < best) best = d, nearest = int(k);
  }
  return nearest;
}

bool MultiPolygon::contains(const Vec2& p) const {
  for (const auto& poly : polygons) {
    if (!ring_contains(poly.outer, p)) continue;
    bool in_hole = false;
    for (const auto& h : poly.holes)
      if (ring_contains(h, p)) {
        in_hole = true;
        break;
      }
    if (!in_hole) return true;
  }
  return false;
}

double MultiPolygon::area() const {
  double a = 0.0;
  for (const auto& poly : polygons) {
    a += std::abs(signed_area(poly.outer));
    for (const auto& h : poly.holes) a -= std::abs(signed_area(h));
  }
  return a;
}

std::pair<Vec2, Vec2> MultiPolygon::bounds() const {
  Vec2 lo = Vec2::Constant(INFINITY), hi = Vec2::Constant(-INFINITY);
  for (const auto& poly : polygons)
    for (const auto& p : poly.outer) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  return {lo, hi};
}

MultiPolygon rectangle(const Vec2& min, const Vec2& max) {
  MultiPolygon m;
  m.polygons.push_back({{{min.x(), min.y()}, {max.x(), min.y()}, {max.x(), max.y()}, {min.x(), max.y()}}, {}});
  return m;
}

}  // namespace vantage::geometry
