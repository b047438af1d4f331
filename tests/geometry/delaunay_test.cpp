// Delaunay graph of point sets whose triangulation is known by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "vantage/geometry/triangulation.hpp"

using vantage::Vec2;
using vantage::geometry::delaunay_graph;

namespace {
std::set<std::pair<unsigned, unsigned>> edge_set(const vantage::geometry::DelaunayGraph& g) {
  std::set<std::pair<unsigned, unsigned>> s;
  for (const auto& e : g.edges) s.insert({std::min(e[0], e[1]), std::max(e[0], e[1])});
  return s;
}
}  // namespace

TEST(Delaunay, SquareWithCentreIsFourSpokesAndTheHull) {
  // National-grid magnitudes: the answer must not depend on the offset.
  const double x0 = 84616.0, y0 = 447423.0;
  const std::vector<Vec2> p{{x0, y0}, {x0 + 10, y0}, {x0 + 10, y0 + 10}, {x0, y0 + 10}, {x0 + 5, y0 + 5}};
  const auto s = edge_set(delaunay_graph(p));
  const std::set<std::pair<unsigned, unsigned>> expected{{0, 1}, {1, 2}, {2, 3}, {0, 3}, {0, 4}, {1, 4}, {2, 4}, {3, 4}};
  EXPECT_EQ(s, expected);
}

TEST(Delaunay, ThinTriangleAvoidsTheLongDiagonal) {
  // A rhombus flattened along x: Delaunay takes the short diagonal (1-3), not 0-2.
  const std::vector<Vec2> p{{0, 0}, {10, -1}, {20, 0}, {10, 1}};
  const auto s = edge_set(delaunay_graph(p));
  EXPECT_TRUE(s.count({1, 3}));
  EXPECT_FALSE(s.count({0, 2}));
  EXPECT_EQ(s.size(), 5u);
}

TEST(Delaunay, CollinearPointsGiveThePathAndDuplicatesShareAVertex) {
  const std::vector<Vec2> p{{30, 0}, {0, 0}, {10, 0}, {10, 0}, {20, 0}};
  const auto g = delaunay_graph(p);
  EXPECT_EQ(g.representative[3], 2u);  // the duplicate of point 2
  const std::set<std::pair<unsigned, unsigned>> expected{{1, 2}, {2, 4}, {0, 4}};
  EXPECT_EQ(edge_set(g), expected);
}
