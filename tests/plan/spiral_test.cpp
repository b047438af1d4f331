// The spiral tour: onion layers of the waypoints flown counter-clockwise and chained inward.
#include "vantage/plan/tour/spiral.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace vantage;
using namespace vantage::plan::tour;

namespace {

// Twice the signed area of the polygon through pts[idx...] (positive when counter-clockwise).
double twice_signed_area(const std::vector<Vec2>& pts, const std::vector<std::size_t>& idx) {
  double a = 0.0;
  for (std::size_t k = 0; k < idx.size(); ++k) {
    const Vec2& p = pts[idx[k]];
    const Vec2& q = pts[idx[(k + 1) % idx.size()]];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return a;
}

// True when `seq` is a rotation of `cycle`.
bool is_rotation(const std::vector<std::size_t>& seq, const std::vector<std::size_t>& cycle) {
  if (seq.size() != cycle.size()) return false;
  std::vector<std::size_t> twice = cycle;
  twice.insert(twice.end(), cycle.begin(), cycle.end());
  return std::search(twice.begin(), twice.end(), seq.begin(), seq.end()) != twice.end();
}

// Outer square of side 1000 (points 0..3, CCW), inner square of side 400 centred in it (4..7,
// listed clockwise, so the layers must re-order them).
const std::vector<Vec2> kNested{{0, 0},     {1000, 0},  {1000, 1000}, {0, 1000},
                                {300, 700}, {700, 700}, {700, 300},   {300, 300}};

}  // namespace

TEST(Spiral, NestedSquaresPeelIntoTwoCounterClockwiseLayers) {
  const auto layers = convex_layers(kNested);
  ASSERT_EQ(layers.size(), 2u);
  EXPECT_TRUE(is_rotation(layers[0], {0, 1, 2, 3}));
  EXPECT_TRUE(is_rotation(layers[1], {7, 6, 5, 4}));  // CCW: (300,300) → (700,300) → (700,700) → (300,700)
  EXPECT_EQ(layers[0].front(), 0u);                   // the lowest-x, then lowest-y vertex
}

TEST(Spiral, PointsOnAHullEdgeAndDuplicatesStayInThatLayer) {
  // Corners (0..3), edge midpoints (4..7), a duplicate corner (8), the centre (9).
  const std::vector<Vec2> pts{{0, 0},    {100, 0},  {100, 100}, {0, 100}, {50, 0},
                              {100, 50}, {50, 100}, {0, 50},    {100, 0}, {50, 50}};
  const auto layers = convex_layers(pts);
  ASSERT_EQ(layers.size(), 2u);
  // Along the boundary from (0,0): the bottom edge's midpoint, the corner and its duplicate, …
  EXPECT_EQ(layers[0], (std::vector<std::size_t>{0, 4, 1, 8, 5, 2, 6, 3, 7}));
  EXPECT_EQ(layers[1], (std::vector<std::size_t>{9}));
}

TEST(Spiral, CollinearPointsFormOneLayerFromEndToEnd) {
  const std::vector<Vec2> pts{{3, 3}, {0, 0}, {1, 1}, {2, 2}};
  const auto layers = convex_layers(pts);
  ASSERT_EQ(layers.size(), 1u);
  EXPECT_EQ(layers[0], (std::vector<std::size_t>{1, 2, 3, 0}));
}

TEST(Spiral, EveryPointIsInExactlyOneLayerAndEachLayerIsConvexCounterClockwise) {
  // A triangular lattice patch: many collinear triples on every layer.
  std::vector<Vec2> pts;
  for (int j = 0; j < 9; ++j)
    for (int i = 0; i < 11; ++i) pts.emplace_back(100.0 * i + 50.0 * (j % 2), 86.6 * j);
  const auto layers = convex_layers(pts);
  std::vector<int> seen(pts.size(), 0);
  for (const auto& layer : layers) {
    for (std::size_t i : layer) ++seen[i];
    if (layer.size() < 3) continue;
    // The innermost layer of a lattice may be one row (zero area); the others enclose area CCW.
    EXPECT_GE(twice_signed_area(pts, layer), 0.0);
    if (&layer != &layers.back()) {
      EXPECT_GT(twice_signed_area(pts, layer), 0.0);
    }
    // Convex: no right turn between consecutive edges (straight through is allowed on an edge).
    for (std::size_t k = 0; k < layer.size(); ++k) {
      const Vec2 a = pts[layer[k]], b = pts[layer[(k + 1) % layer.size()]], c = pts[layer[(k + 2) % layer.size()]];
      const Vec2 u = b - a, v = c - b;
      EXPECT_GE(u.x() * v.y() - u.y() * v.x(), -1e-6);
    }
  }
  for (int s : seen) EXPECT_EQ(s, 1);
}

TEST(Spiral, SquareCornersFlyAroundTheHullAtAboutThePerimeter) {
  const double side = 1000.0, rho = 10.0;
  const std::vector<Vec2> pts{{side, side}, {0, 0}, {0, side}, {side, 0}};
  const HeadedTour t = spiral_tour(pts, rho, true);
  EXPECT_TRUE(is_rotation(t.order, {1, 3, 0, 2}));  // (0,0) → (s,0) → (s,s) → (0,s): CCW
  const double perimeter = 4 * side;
  // A Dubins leg is never shorter than its chord; each of the four corners costs at most a
  // full circle at ρ on top of the chord.
  EXPECT_GE(t.length_m, perimeter - 1e-6);
  EXPECT_LE(t.length_m, perimeter + 4 * 2 * M_PI * rho);
  // Each corner is passed on the bisector: at (0,0) between heading −y (in) and +x (out).
  EXPECT_NEAR(t.theta[0], -M_PI / 4, 1e-12);
}

TEST(Spiral, NestedSquaresFlyTheOuterLayerThenTheInnerOneEachCounterClockwise) {
  for (bool closed : {true, false}) {
    const HeadedTour t = spiral_tour(kNested, 20.0, closed);
    ASSERT_EQ(t.order.size(), 8u);
    const std::vector<std::size_t> outer(t.order.begin(), t.order.begin() + 4),
        inner(t.order.begin() + 4, t.order.end());
    EXPECT_EQ(outer, (std::vector<std::size_t>{0, 1, 2, 3}));
    EXPECT_TRUE(is_rotation(inner, {7, 6, 5, 4}));
    // The inner layer is entered at its point nearest to (0, 1000), where the outer one was left.
    EXPECT_EQ(inner.front(), 4u);
    EXPECT_NEAR(t.length_m, dubins_tour_length(kNested, t, 20.0, closed), 1e-9 * t.length_m);
  }
}

TEST(Spiral, ChainedLayersStartWhereAskedAndEnterEachNextLayerNearest) {
  const auto layers = convex_layers(kNested);
  // From the outer layer's third point, (1000, 1000): CCW round to (1000, 0), then into the
  // inner layer at (700, 300).
  EXPECT_EQ(chain_layers(kNested, layers, 2), (std::vector<std::size_t>{2, 3, 0, 1, 6, 5, 4, 7}));
  EXPECT_EQ(convex_layers(kNested, {4, 5, 6, 7}), (std::vector<std::vector<std::size_t>>{{7, 6, 5, 4}}));
}
