#pragma once
/// An indexed triangle mesh in double precision, in the input's coordinates (metres).
#include <array>
#include <cstdint>
#include <vector>

#include "vantage/core/types.hpp"

namespace vantage::geometry {

struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;

  std::size_t triangle_count() const { return triangles.size(); }
  /// Bounds of the vertices that triangles use. O(triangles).
  Aabb3 bounds() const;
  /// Appends `other`, re-indexing its triangles.
  void append(const TriangleMesh& other);
  /// Adds one triangle from three new vertices.
  void add_triangle(const Vec3& a, const Vec3& b, const Vec3& c);
  /// Adds a quad a-b-c-d (counter-clockwise seen from its front) as two triangles.
  void add_quad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);
  /// Translates every vertex.
  void translate(const Vec3& offset);
};

/// Twice the area of triangle (a, b, c) — the norm of the cross product.
double twice_area(const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace vantage::geometry
