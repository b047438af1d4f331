#include "vantage/geometry/triangulation.hpp"

// The only translation unit that includes CGAL: it compiles slowly, and the rest of the project
// sees a plain struct.
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <deque>
#include <string>
#include <unordered_map>

#include "vantage/core/error.hpp"

namespace vantage::geometry {

namespace {

struct FaceInfo {
  int nesting = -1;  // number of ring crossings from the infinite face; odd = inside the polygon
};

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, Kernel>;
using FaceBaseInfo = CGAL::Triangulation_face_base_with_info_2<FaceInfo, Kernel>;
using FaceBase = CGAL::Constrained_triangulation_face_base_2<Kernel, FaceBaseInfo>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
// Crossing constraints would make CGAL construct intersection points (Steiner vertices): the
// input is then not a valid polygon with holes, and we want to say so instead.
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds, CGAL::No_constraint_intersection_tag>;

// Flood fill from the infinite face, one nesting level per constrained edge crossed (CGAL's
// polygon_triangulation example).
void mark_nesting(Cdt& cdt) {
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info().nesting = -1;
  std::deque<Cdt::Face_handle> border{cdt.infinite_face()};
  int level = 0;
  while (!border.empty()) {
    std::deque<Cdt::Face_handle> next_border;
    while (!border.empty()) {
      auto start = border.front();
      border.pop_front();
      if (start->info().nesting != -1) continue;
      std::deque<Cdt::Face_handle> queue{start};
      while (!queue.empty()) {
        auto f = queue.front();
        queue.pop_front();
        if (f->info().nesting != -1) continue;
        f->info().nesting = level;
        for (int i = 0; i < 3; ++i) {
          auto n = f->neighbor(i);
          if (n->info().nesting != -1) continue;
          (cdt.is_constrained(Cdt::Edge(f, i)) ? next_border : queue).push_back(n);
        }
      }
    }
    border.swap(next_border);
    ++level;
  }
}

}  // namespace

std::uint32_t PolygonTriangulation::ring_of(std::uint32_t v) const {
  const auto it = std::upper_bound(ring_start.begin(), ring_start.end(), v);
  return static_cast<std::uint32_t>(it - ring_start.begin()) - 1;
}

PolygonTriangulation triangulate_polygon(const Polygon& polygon) {
  PolygonTriangulation out;
  std::vector<const Ring*> rings{&polygon.outer};
  for (const auto& h : polygon.holes) rings.push_back(&h);
  for (const Ring* r : rings) {
    if (r->size() < 3) throw Error(ErrorCategory::kInput, "triangulation: a ring has fewer than three vertices");
    out.ring_start.push_back(static_cast<std::uint32_t>(out.vertices.size()));
    out.vertices.insert(out.vertices.end(), r->begin(), r->end());
  }
  out.ring_start.push_back(static_cast<std::uint32_t>(out.vertices.size()));

  Cdt cdt;
  std::vector<Cdt::Vertex_handle> handles(out.vertices.size());
  for (std::size_t v = 0; v < out.vertices.size(); ++v) {
    handles[v] = cdt.insert(Cdt::Point(out.vertices[v].x(), out.vertices[v].y()));
    if (cdt.number_of_vertices() != v + 1)
      throw Error(ErrorCategory::kInput, "triangulation: vertex " + std::to_string(v) + " at (" +
                                             std::to_string(out.vertices[v].x()) + ", " + std::to_string(out.vertices[v].y()) +
                                             ") repeats another vertex");
    handles[v]->info() = static_cast<std::uint32_t>(v);
  }
  try {
    for (std::size_t r = 0; r + 1 < out.ring_start.size(); ++r) {
      const std::uint32_t b = out.ring_start[r], e = out.ring_start[r + 1];
      for (std::uint32_t v = b; v < e; ++v) cdt.insert_constraint(handles[v], handles[v + 1 < e ? v + 1 : b]);
    }
  } catch (const Cdt::Intersection_of_constraints_exception&) {
    throw Error(ErrorCategory::kInput, "triangulation: polygon rings cross or touch each other");
  }
  // A vertex lying on another ring's edge splits that edge without a crossing; it still makes
  // the rings touch.
  if (cdt.number_of_vertices() != out.vertices.size())
    throw Error(ErrorCategory::kInput, "triangulation: polygon rings cross or touch each other");
  mark_nesting(cdt);

  std::unordered_map<const void*, std::int32_t> index;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (f->info().nesting % 2 != 1) continue;
    index.emplace(&*f, static_cast<std::int32_t>(out.triangles.size()));
    out.triangles.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
  }
  out.neighbours.resize(out.triangles.size());
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    const auto it = index.find(&*f);
    if (it == index.end()) continue;
    for (int k = 0; k < 3; ++k) {
      std::int32_t n = -1;
      if (!cdt.is_constrained(Cdt::Edge(f, k))) {
        const auto jt = index.find(&*f->neighbor(k));
        if (jt != index.end()) n = jt->second;
      }
      out.neighbours[static_cast<std::size_t>(it->second)][static_cast<std::size_t>(k)] = n;
    }
  }
  if (out.triangles.empty()) throw Error(ErrorCategory::kInput, "triangulation: polygon has no interior");
  return out;
}

DelaunayGraph delaunay_graph(const std::vector<Vec2>& points) {
  using Dt = CGAL::Delaunay_triangulation_2<Kernel, CGAL::Triangulation_data_structure_2<VertexBase>>;
  DelaunayGraph g;
  g.representative.resize(points.size());
  if (points.empty()) return g;
  // Relative to the first point: national-grid coordinates keep their digits in the constructions.
  const Vec2 o = points.front();
  Dt dt;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::size_t before = dt.number_of_vertices();
    const auto v = dt.insert(Kernel::Point_2(points[i].x() - o.x(), points[i].y() - o.y()));
    if (dt.number_of_vertices() > before) v->info() = static_cast<std::uint32_t>(i);
    g.representative[i] = v->info();
  }
  for (auto e = dt.finite_edges_begin(); e != dt.finite_edges_end(); ++e) {
    const auto a = e->first->vertex(Dt::cw(e->second)), b = e->first->vertex(Dt::ccw(e->second));
    g.edges.push_back({a->info(), b->info()});
  }
  return g;
}

}  // namespace vantage::geometry
