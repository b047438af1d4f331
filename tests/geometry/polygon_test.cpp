#include "vantage/geometry/polygon.hpp"

#include <gtest/gtest.h>

using namespace vantage;
using namespace vantage::geometry;

TEST(Polygon, AreaSubtractsHoles) {
  MultiPolygon m = rectangle({0, 0}, {10, 20});
  m.polygons[0].holes.push_back({{2, 2}, {4, 2}, {4, 5}, {2, 5}});
  EXPECT_DOUBLE_EQ(m.area(), 200.0 - 6.0);
  EXPECT_TRUE(m.contains({1, 1}));
  EXPECT_FALSE(m.contains({3, 3}));
  EXPECT_FALSE(m.contains({11, 1}));
}

TEST(Polygon, DetectsBowTie) {
  EXPECT_TRUE(ring_self_intersects({{0, 0}, {1, 1}, {1, 0}, {0, 1}}));
  EXPECT_FALSE(ring_self_intersects({{0, 0}, {1, 0}, {1, 1}, {0, 1}}));
}
