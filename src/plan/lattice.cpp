#include "vantage/plan/lattice.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "vantage/camera/cone.hpp"
#include "vantage/core/budget.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/rng.hpp"

namespace vantage::plan {

namespace {

constexpr double kSqrt3 = 1.7320508075688772;
constexpr double kThirdPi = M_PI / 3.0;
// The hexagon is shrunk by this relative amount so that a point exactly on its corner, at
// distance R from the vertex, is still strictly inside the cone after rounding (the kernel works
// in float).
constexpr double kRadiusShrink = 1e-6;

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

struct Hexagon {
  Vec2 centre;
  std::array<Vec2, 6> corner;
};

Hexagon hexagon(const Vec2& c, double radius, double lambda) {
  Hexagon h{c, {}};
  // Corners lie at the centroids of the six triangles around the vertex: angle λ + 30° + k·60°.
  for (int k = 0; k < 6; ++k) {
    const double a = lambda + M_PI / 6.0 + k * kThirdPi;
    h.corner[static_cast<std::size_t>(k)] = c + radius * Vec2(std::cos(a), std::sin(a));
  }
  return h;
}

// Cyrus–Beck: does segment pq keep a part of positive length inside the (counter-clockwise)
// hexagon?
bool segment_enters(const Hexagon& h, const Vec2& p, const Vec2& q) {
  double t0 = 0.0, t1 = 1.0;
  const Vec2 d = q - p;
  for (int k = 0; k < 6; ++k) {
    const Vec2& a = h.corner[static_cast<std::size_t>(k)];
    const Vec2& b = h.corner[static_cast<std::size_t>((k + 1) % 6)];
    const Vec2 e = b - a;
    // Inside: cross(e, x − a) ≥ 0.
    const double num = cross(e, p - a), den = cross(e, d);
    if (den == 0.0) {
      if (num < 0.0) return false;
      continue;
    }
    const double t = -num / den;
    if (den > 0.0) t0 = std::max(t0, t);
    else t1 = std::min(t1, t);
    if (t0 >= t1) return false;
  }
  return (t1 - t0) * d.norm() > 1e-9;
}

double segment_distance(const Vec2& c, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0.0 ? std::clamp((c - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (a + t * ab - c).norm();
}

struct Edge {
  Vec2 a, b;
};

// The hexagon meets the polygon with positive area when its centre is inside the polygon, or a
// polygon edge passes through it; otherwise no boundary crosses it and it is wholly out.
bool hexagon_meets(const std::vector<Edge>& edges, const Hexagon& h, double radius) {
  bool inside = false;
  const Vec2& p = h.centre;
  for (const Edge& e : edges) {
    if ((e.a.y() > p.y()) != (e.b.y() > p.y())) {
      const double x = e.a.x() + (p.y() - e.a.y()) * (e.b.x() - e.a.x()) / (e.b.y() - e.a.y());
      if (p.x() < x) inside = !inside;
    }
  }
  if (inside) return true;
  for (const Edge& e : edges)
    if (segment_distance(p, e.a, e.b) <= radius && segment_enters(h, e.a, e.b)) return true;
  return false;
}

std::vector<Edge> polygon_edges(const geometry::Polygon& polygon) {
  std::vector<Edge> edges;
  auto add = [&](const geometry::Ring& r) {
    for (std::size_t k = 0; k < r.size(); ++k) edges.push_back({r[k], r[(k + 1) % r.size()]});
  };
  add(polygon.outer);
  for (const auto& h : polygon.holes) add(h);
  return edges;
}

double polygon_area(const geometry::Polygon& p) {
  double a = std::abs(geometry::signed_area(p.outer));
  for (const auto& h : p.holes) a -= std::abs(geometry::signed_area(h));
  return a;
}

double polygon_perimeter(const geometry::Polygon& p) {
  double l = 0.0;
  for (const auto& e : polygon_edges(p)) l += (e.b - e.a).norm();
  return l;
}

std::vector<Vec2> covering(const std::vector<Edge>& edges, const Vec2& lo, const Vec2& hi, const TriangularLattice& lat,
                           const Budget& budget) {
  const double r = lat.radius_m * (1.0 - kRadiusShrink);
  const double s = kSqrt3 * r;
  const Vec2 a = s * Vec2(std::cos(lat.lambda_rad), std::sin(lat.lambda_rad));
  const Vec2 b = s * Vec2(std::cos(lat.lambda_rad + kThirdPi), std::sin(lat.lambda_rad + kThirdPi));
  const Vec2 origin(lat.x0_m, lat.y0_m);
  // Lattice coordinates of the bounding box grown by R bound the (i, j) to visit.
  const double det = cross(a, b);
  double imin = INFINITY, imax = -INFINITY, jmin = INFINITY, jmax = -INFINITY;
  for (const Vec2& c :
       {Vec2(lo.x() - r, lo.y() - r), Vec2(hi.x() + r, lo.y() - r), Vec2(hi.x() + r, hi.y() + r), Vec2(lo.x() - r, hi.y() + r)}) {
    const Vec2 d = c - origin;
    const double i = cross(d, b) / det, j = cross(a, d) / det;
    imin = std::min(imin, i), imax = std::max(imax, i), jmin = std::min(jmin, j), jmax = std::max(jmax, j);
  }
  // The (i, j) box is visited in full: at a 0.01 m altitude over a kilometre that is 1e10 nodes.
  const double nodes = (imax - imin + 2.0) * (jmax - jmin + 2.0);
  budget.check_memory(nodes * sizeof(Vec2),
                      fmt::format("the lattice of footprint radius {:.3g} m over the area ({:.3g} nodes)", lat.radius_m, nodes));
  if (!(nodes < 1e9))
    throw_input_error("", 0,
                      fmt::format("the lattice of footprint radius {:.3g} m has {:.3g} nodes over the area; raise `altitude`",
                                  lat.radius_m, nodes));
  std::vector<Vec2> out;
  for (long j = static_cast<long>(std::floor(jmin)); j <= static_cast<long>(std::ceil(jmax)); ++j) {
    budget.check("the lattice");  // one clock read per row of nodes
    for (long i = static_cast<long>(std::floor(imin)); i <= static_cast<long>(std::ceil(imax)); ++i) {
      const Vec2 v = origin + static_cast<double>(i) * a + static_cast<double>(j) * b;
      if (v.x() < lo.x() - r || v.x() > hi.x() + r || v.y() < lo.y() - r || v.y() > hi.y() + r) continue;
      if (hexagon_meets(edges, hexagon(v, r, lat.lambda_rad), r)) out.push_back(v);
    }
  }
  return out;
}

LatticePolygonChoice best_lattice(const geometry::Polygon& polygon, double radius, const LatticeParams& p, std::uint64_t stream,
                                  const TriangularLattice* previous) {
  const auto edges = polygon_edges(polygon);
  Vec2 lo = Vec2::Constant(INFINITY), hi = Vec2::Constant(-INFINITY);
  for (const auto& e : edges) lo = lo.cwiseMin(e.a), hi = hi.cwiseMax(e.a);
  // The lattice trials keep the stream they were drawn from before core/rng (MtRng): a seed
  // still gives the same plan.
  MtRng rng(p.seed * 0x9E3779B97F4A7C15ull + stream);
  const double s = kSqrt3 * radius;
  LatticePolygonChoice best;
  best.count = SIZE_MAX;
  // --max-seconds: the best of the trials so far (trial 0, the anchored lattice, always runs).
  for (int t = 0; t < p.trials && (t == 0 || !p.budget.spent()); ++t) {
    TriangularLattice lat;
    lat.radius_m = radius;
    const Vec2 anchor = polygon.outer.front();
    if (t == 0) {
      lat.x0_m = anchor.x(), lat.y0_m = anchor.y();
    } else {
      // x0, y0 matter only modulo the lattice: draw them in one cell spanned by a and b.
      lat.lambda_rad = rng.uniform01() * kThirdPi;
      const double u = rng.uniform01(), v = rng.uniform01();
      const Vec2 a = s * Vec2(std::cos(lat.lambda_rad), std::sin(lat.lambda_rad));
      const Vec2 b = s * Vec2(std::cos(lat.lambda_rad + kThirdPi), std::sin(lat.lambda_rad + kThirdPi));
      const Vec2 o = anchor + u * a + v * b;
      lat.x0_m = o.x(), lat.y0_m = o.y();
    }
    const std::size_t n = covering(edges, lo, hi, lat, p.budget).size();
    if (n < best.count) best.count = n, best.lattice = lat;
  }
  if (previous) {
    // The sweep's previous best, shrunk about the area's centre to the new radius: a 1 m step
    // keeps its arrangement, which a fresh random draw would rarely find again.
    TriangularLattice lat = *previous;
    const Vec2 c = 0.5 * (lo + hi), o = c + (radius / previous->radius_m) * (Vec2(lat.x0_m, lat.y0_m) - c);
    lat.x0_m = o.x(), lat.y0_m = o.y(), lat.radius_m = radius;
    const std::size_t n = covering(edges, lo, hi, lat, p.budget).size();
    if (n < best.count) best.count = n, best.lattice = lat;
  }
  const double area = polygon_area(polygon);
  best.kershner = kershner_bound(area, radius);
  best.expected = expected_lattice_count(area, polygon_perimeter(polygon), radius);
  return best;
}

}  // namespace

double TriangularLattice::side_m() const { return kSqrt3 * radius_m; }

Vec2 TriangularLattice::vertex(long i, long j) const {
  const double s = side_m();
  return Vec2(x0_m, y0_m) + static_cast<double>(i) * s * Vec2(std::cos(lambda_rad), std::sin(lambda_rad)) +
         static_cast<double>(j) * s * Vec2(std::cos(lambda_rad + kThirdPi), std::sin(lambda_rad + kThirdPi));
}

std::size_t kershner_bound(double area_m2, double radius_m) {
  if (!(area_m2 > 0.0) || !(radius_m > 0.0)) return 0;
  return static_cast<std::size_t>(std::ceil(area_m2 / (1.5 * kSqrt3 * radius_m * radius_m) - 1e-12));
}

double expected_lattice_count(double area_m2, double perimeter_m, double radius_m) {
  const double hex = 1.5 * kSqrt3 * radius_m * radius_m;
  return (area_m2 + perimeter_m * 6.0 * radius_m / (2.0 * M_PI) + hex) / hex;
}

std::vector<Vec2> covering_vertices(const geometry::Polygon& polygon, const TriangularLattice& lattice, const Budget& budget) {
  const auto edges = polygon_edges(polygon);
  Vec2 lo = Vec2::Constant(INFINITY), hi = Vec2::Constant(-INFINITY);
  for (const auto& e : edges) lo = lo.cwiseMin(e.a), hi = hi.cwiseMax(e.a);
  return covering(edges, lo, hi, lattice, budget);
}

void LatticeParams::validate() const {
  if (!(height_m > 0.0) || !std::isfinite(height_m)) throw_usage_error("`altitude` must be a positive height in metres");
  camera::ConeCamera{fov_deg}.validate();
  if (!(z_step_m >= 0.0) || !std::isfinite(z_step_m)) throw_usage_error("`z_step_m` must be 0 (no sweep) or positive metres");
  if (z_step_m > 0.0 && !(min_height_m > 0.0 && min_height_m <= height_m))
    throw_usage_error("`zmin` must be positive and not above `altitude` for the altitude sweep");
  if (trials < 1) throw_usage_error("`lattice_trials` must be at least 1");
}

LatticeResult plan_lattice(const geometry::MultiPolygon& area, const LatticeParams& params) {
  params.validate();
  if (area.empty()) throw_usage_error("the area of interest is empty");
  const camera::ConeCamera cone{params.fov_deg};
  auto solve = [&](double height, const LatticeResult* previous) {
    LatticeResult r;
    r.height_m = height;
    r.radius_m = cone.footprint_radius(height);
    for (std::size_t k = 0; k < area.polygons.size(); ++k) {
      // The same random stream per polygon at every height: a sweep step then differs only by
      // scale, and the counts it compares are not noise.
      r.polygons.push_back(
          best_lattice(area.polygons[k], r.radius_m, params, k, previous ? &previous->polygons[k].lattice : nullptr));
      r.kershner += r.polygons.back().kershner;
      r.expected += r.polygons.back().expected;
    }
    return r;
  };
  auto total = [](const LatticeResult& r) {
    std::size_t n = 0;
    for (const auto& p : r.polygons) n += p.count;
    return n;
  };
  LatticeResult best = solve(params.height_m, nullptr);
  const std::size_t n0 = total(best);
  std::vector<LatticeSweepStep> sweep{{params.height_m, n0}};
  if (params.z_step_m > 0.0) {
    for (double h = params.height_m - params.z_step_m; h >= params.min_height_m - 1e-9; h -= params.z_step_m) {
      LatticeResult r = solve(h, &best);
      const std::size_t n = total(r);
      sweep.push_back({h, n});
      if (n > n0) break;
      best = std::move(r);
    }
  }
  best.sweep = std::move(sweep);
  for (std::size_t k = 0; k < area.polygons.size(); ++k) {
    const auto v = covering_vertices(area.polygons[k], best.polygons[k].lattice, params.budget);
    best.xy.insert(best.xy.end(), v.begin(), v.end());
  }
  return best;
}

}  // namespace vantage::plan
