#pragma once
/// Constrained triangulation of a polygon with holes whose vertices are exactly the ring
/// vertices (no Steiner points). Backed by CGAL's constrained Delaunay triangulation; CGAL stays
/// in src/geometry/triangulation.cpp.
#include <array>
#include <cstdint>
#include <vector>

#include "vantage/geometry/polygon.hpp"

namespace vantage::geometry {

struct PolygonTriangulation {
  /// Ring vertices: the outer ring, then each hole, in input order (input coordinates, metres).
  std::vector<Vec2> vertices;
  /// Vertices of ring r are [ring_start[r], ring_start[r + 1]); ring 0 is the outer ring.
  std::vector<std::uint32_t> ring_start;
  /// Triangles inside the polygon (not in a hole), counter-clockwise.
  std::vector<std::array<std::uint32_t, 3>> triangles;
  /// neighbours[t][k]: the triangle across the edge opposite corner k, or -1 when that edge lies
  /// on a ring (the polygon's boundary).
  std::vector<std::array<std::int32_t, 3>> neighbours;

  /// Ring that vertex v belongs to. O(log rings).
  std::uint32_t ring_of(std::uint32_t v) const;
};

/// Triangulates `polygon` (outer ring and holes, either orientation). Throws vantage::Error
/// (kInput) when rings cross or touch, or two vertices coincide: such input would need Steiner
/// points. O(v log v).
PolygonTriangulation triangulate_polygon(const Polygon& polygon);

/// Delaunay triangulation of a point set, as a graph. Coincident points are one vertex: the
/// first of them represents the rest. Collinear points give the path through them in order.
struct DelaunayGraph {
  std::vector<std::array<std::uint32_t, 2>> edges;  ///< finite edges, by representative index
  std::vector<std::uint32_t> representative;        ///< per input point, the index standing for it
};

/// CGAL's Delaunay_triangulation_2 (exact predicates). O(n log n).
DelaunayGraph delaunay_graph(const std::vector<Vec2>& points);

}  // namespace vantage::geometry
