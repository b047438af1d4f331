#include "delaunay.hpp"

#include <algorithm>

#include "vantage/geometry/triangulation.hpp"

namespace vantage::optimize::detail {

std::vector<double> longest_incident_delaunay_edge(const std::vector<Vec2>& points) {
  std::vector<double> out(points.size(), 0.0);
  if (points.size() < 2) return out;
  const geometry::DelaunayGraph g = geometry::delaunay_graph(points);
  for (const auto& e : g.edges) {
    const double len = (points[e[0]] - points[e[1]]).norm();
    out[e[0]] = std::max(out[e[0]], len);
    out[e[1]] = std::max(out[e[1]], len);
  }
  for (std::size_t i = 0; i < points.size(); ++i) out[i] = out[g.representative[i]];
  return out;
}

}  // namespace vantage::optimize::detail
