#pragma once
// Delaunay triangulation of waypoint XY, for the d_l of the paper's Algorithm 1. Private.
#include <vector>

#include "vantage/core/types.hpp"

namespace vantage::optimize::detail {

/// Per point, the length of the longest Delaunay edge incident to it (0 for an isolated point),
/// from geometry::delaunay_graph (CGAL). Duplicate points take their twin's value. When all
/// points are collinear, the edges are those of the path through them along the line.
std::vector<double> longest_incident_delaunay_edge(const std::vector<Vec2>& points);

}  // namespace vantage::optimize::detail
