#include "vantage/geometry/extrude.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "vantage/core/error.hpp"
#include "vantage/geometry/triangulation.hpp"

namespace vantage::geometry {

namespace {

// Walls face away from the solid: for a counter-clockwise outer ring the outside lies to the
// right of each edge, and a hole (courtyard) is walked clockwise so that its walls face into it.
void add_walls(TriangleMesh& mesh, const Ring& ring, bool clockwise, double z0, double z1) {
  const bool ccw = signed_area(ring) > 0.0;
  const bool reverse = ccw == clockwise;
  const std::size_t n = ring.size();
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = reverse ? n - 1 - k : k;
    const std::size_t b = reverse ? (a + n - 1) % n : (a + 1) % n;
    const Vec3 pa(ring[a].x(), ring[a].y(), z0), pb(ring[b].x(), ring[b].y(), z0);
    mesh.add_quad(pa, pb, Vec3(pb.x(), pb.y(), z1), Vec3(pa.x(), pa.y(), z1));
  }
}

}  // namespace

TriangleMesh extrude_prism(const Prism& prism) {
  if (!(prism.height_m > 0.0) || !std::isfinite(prism.height_m))
    throw Error(ErrorCategory::kInput, prism.source + ": height must be positive (got " + std::to_string(prism.height_m) + ")");
  if (prism.height_m > kMaxPrismHeight_m)
    throw Error(ErrorCategory::kInput, fmt::format("{}: height {:g} m is beyond {:g} m (the tallest building is 828 m)",
                                                   prism.source, prism.height_m, kMaxPrismHeight_m));
  if (!std::isfinite(prism.base_z_m) || std::abs(prism.base_z_m) > 1.0e5)
    throw Error(ErrorCategory::kInput,
                fmt::format("{}: base height {:g} m is not a height on Earth", prism.source, prism.base_z_m));
  const double z0 = prism.base_z_m, z1 = prism.top_z_m();
  TriangleMesh mesh;
  add_walls(mesh, prism.footprint.outer, false, z0, z1);
  for (const auto& h : prism.footprint.holes) add_walls(mesh, h, true, z0, z1);
  PolygonTriangulation roof;
  try {
    roof = triangulate_polygon(prism.footprint);
  } catch (const Error& e) {
    throw Error(ErrorCategory::kInput, prism.source + ": " + e.what());
  }
  const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
  for (const Vec2& v : roof.vertices) mesh.vertices.emplace_back(v.x(), v.y(), z1);
  for (const auto& t : roof.triangles) mesh.triangles.push_back({base + t[0], base + t[1], base + t[2]});
  return mesh;
}

TriangleMesh ground_rectangle(const Vec2& min, const Vec2& max, double z_m) {
  TriangleMesh m;
  m.add_quad(Vec3(min.x(), min.y(), z_m), Vec3(max.x(), min.y(), z_m), Vec3(max.x(), max.y(), z_m), Vec3(min.x(), max.y(), z_m));
  return m;
}

TriangleMesh height_field_mesh(const HeightField& field) {
  TriangleMesh m;
  std::vector<std::int64_t> index(field.z.size(), -1);
  auto vertex = [&](int i, int j) {
    auto& id = index[static_cast<std::size_t>(j) * field.nx + i];
    if (id < 0) {
      id = static_cast<std::int64_t>(m.vertices.size());
      m.vertices.push_back(field.point(i, j));
    }
    return static_cast<std::uint32_t>(id);
  };
  for (int j = 0; j + 1 < field.ny; ++j)
    for (int i = 0; i + 1 < field.nx; ++i) {
      if (!field.valid(i, j) || !field.valid(i + 1, j) || !field.valid(i + 1, j + 1) || !field.valid(i, j + 1)) continue;
      const auto a = vertex(i, j), b = vertex(i + 1, j), c = vertex(i + 1, j + 1), d = vertex(i, j + 1);
      m.triangles.push_back({a, b, c});
      m.triangles.push_back({a, c, d});
    }
  return m;
}

double lowest_ground_under(const HeightField& field, const Polygon& footprint) {
  Vec2 lo = Vec2::Constant(INFINITY), hi = Vec2::Constant(-INFINITY);
  for (const Vec2& v : footprint.outer) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const int i0 = std::max(0, static_cast<int>(std::floor((lo.x() - field.x0) / field.dx)) - 1);
  const int i1 = std::min(field.nx - 1, static_cast<int>(std::ceil((hi.x() - field.x0) / field.dx)) + 1);
  const int j0 = std::max(0, static_cast<int>(std::floor((lo.y() - field.y0) / field.dy)) - 1);
  const int j1 = std::min(field.ny - 1, static_cast<int>(std::ceil((hi.y() - field.y0) / field.dy)) + 1);
  double z = INFINITY;
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i)
      if (field.valid(i, j)) z = std::min(z, static_cast<double>(field.at(i, j)));
  return std::isfinite(z) ? z : std::numeric_limits<double>::quiet_NaN();
}

std::pair<Vec2, Vec2> footprint_bounds(const std::vector<Prism>& prisms) {
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  if (prisms.empty()) return {Vec2(kNan, kNan), Vec2(kNan, kNan)};
  Vec2 lo = Vec2::Constant(INFINITY), hi = Vec2::Constant(-INFINITY);
  for (const auto& p : prisms)
    for (const Vec2& v : p.footprint.outer) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
  return {lo, hi};
}

TriangleMesh extrude_scene(const std::vector<Prism>& prisms, const Vec2& ground_min, const Vec2& ground_max, double ground_z_m) {
  TriangleMesh mesh = ground_rectangle(ground_min, ground_max, ground_z_m);
  for (const auto& p : prisms) mesh.append(extrude_prism(p));
  return mesh;
}

}  // namespace vantage::geometry
