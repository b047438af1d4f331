#include "vantage/geometry/procedural.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <utility>
#include <vector>

#include "vantage/core/error.hpp"
#include "vantage/core/parallel.hpp"

using namespace vantage;
using namespace vantage::geometry;

namespace {

Vec3 normal_of(const TriangleMesh& m, const std::array<std::uint32_t, 3>& t) {
  return (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).normalized();
}

bool on_ground(const TriangleMesh& m, const std::array<std::uint32_t, 3>& t) {
  return m.vertices[t[0]].z() == 0.0 && m.vertices[t[1]].z() == 0.0 && m.vertices[t[2]].z() == 0.0;
}

void expect_identical(const TriangleMesh& a, const TriangleMesh& b) {
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  ASSERT_EQ(a.triangles, b.triangles);
  for (std::size_t i = 0; i < a.vertices.size(); ++i) ASSERT_EQ(a.vertices[i], b.vertices[i]) << "vertex " << i;
}

bool same_vertices(const TriangleMesh& a, const TriangleMesh& b) {
  if (a.vertices.size() != b.vertices.size()) return false;
  for (std::size_t i = 0; i < a.vertices.size(); ++i)
    if (a.vertices[i] != b.vertices[i]) return false;
  return true;
}

void expect_no_degenerate_triangles(const TriangleMesh& m) {
  for (const auto& t : m.triangles) ASSERT_GT(twice_area(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]), 1e-6);
}

void expect_usage_error(const std::function<void()>& f) {
  try {
    f();
    ADD_FAILURE() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(e.category(), ErrorCategory::kUsage) << e.what();
    EXPECT_EQ(e.exit_code(), 1);
  }
}

CityParams small_city(std::uint64_t seed) {
  CityParams p;
  p.seed = seed;
  p.triangles = 10'000;
  return p;
}

}  // namespace

TEST(Procedural, SameSeedGivesIdenticalMeshes) {
  expect_identical(make_city(small_city(7)), make_city(small_city(7)));
  MountainParams m;
  m.seed = 7;
  m.triangles = 10'000;
  expect_identical(make_mountains(m), make_mountains(m));
  PlaneParams p;
  p.triangles = 10'000;
  expect_identical(make_plane(p), make_plane(p));
}

TEST(Procedural, MountainsDoNotDependOnThreadCount) {
  MountainParams p;
  p.triangles = 20'000;
  TriangleMesh serial;
  {
    ThreadLimit one(1);
    serial = make_mountains(p);
  }
  expect_identical(serial, make_mountains(p));
}

TEST(Procedural, DifferentSeedGivesDifferentMeshes) {
  EXPECT_FALSE(same_vertices(make_city(small_city(1)), make_city(small_city(2))));
  MountainParams a, b;
  a.triangles = b.triangles = 10'000;
  a.seed = 1;
  b.seed = 2;
  EXPECT_FALSE(same_vertices(make_mountains(a), make_mountains(b)));
}

TEST(Procedural, TriangleCountWithinTenPercentOfTarget) {
  for (const std::size_t target : {std::size_t{10'000}, std::size_t{200'000}}) {
    CityParams c;
    c.triangles = target;
    MountainParams m;
    m.triangles = target;
    PlaneParams p;
    p.triangles = target;
    for (const auto n :
         {make_city(c).triangle_count(), make_mountains(m).triangle_count(), make_plane(p).triangle_count()})
      EXPECT_NEAR(static_cast<double>(n), static_cast<double>(target), 0.1 * static_cast<double>(target));
  }
  // A long thin strip still gets near-square cells and the right count.
  PlaneParams strip;
  strip.size_x_m = 10'000.0;
  strip.size_y_m = 1.0;
  strip.triangles = 10'000;
  EXPECT_NEAR(static_cast<double>(make_plane(strip).triangle_count()), 10'000.0, 1'000.0);
}

TEST(Procedural, CityHasBuildingsAndTowersOnGroundPlane) {
  const CityParams p = small_city(3);
  const TriangleMesh m = make_city(p);
  const Aabb3 box = m.bounds();
  EXPECT_DOUBLE_EQ(box.min.x(), 0.0);
  EXPECT_DOUBLE_EQ(box.min.y(), 0.0);
  EXPECT_DOUBLE_EQ(box.min.z(), 0.0);
  EXPECT_DOUBLE_EQ(box.max.x(), p.size_x_m);
  EXPECT_DOUBLE_EQ(box.max.y(), p.size_y_m);
  // The tallest vertex belongs to a tower.
  EXPECT_GE(box.max.z(), p.tower_min_height_m);
  EXPECT_LE(box.max.z(), p.tower_max_height_m);
  std::size_t tall = 0, low = 0;
  for (const auto& v : m.vertices) {
    if (v.z() >= p.tower_min_height_m) ++tall;
    if (v.z() >= p.min_height_m && v.z() < p.max_height_m) ++low;
  }
  EXPECT_GE(tall, 4u * static_cast<std::size_t>(p.tower_count));  // four roof corners each
  EXPECT_GT(low, 100u);
  expect_no_degenerate_triangles(m);
}

TEST(Procedural, CityRoofsFaceUpAndWallsAreVertical) {
  const TriangleMesh m = make_city(small_city(4));
  std::size_t walls = 0, roofs = 0, gable_slopes = 0;
  for (const auto& t : m.triangles) {
    const Vec3 n = normal_of(m, t);
    if (on_ground(m, t)) {
      // Ground faces up; building bottoms face straight down.
      EXPECT_DOUBLE_EQ(std::abs(n.z()), 1.0);
      continue;
    }
    if (n.z() == 0.0) {
      ++walls;
      continue;
    }
    EXPECT_GT(n.z(), 0.0) << "a roof triangle faces down";
    ++roofs;
    if (n.z() < 1.0) ++gable_slopes;
  }
  EXPECT_GT(walls, 0u);
  EXPECT_GT(roofs, 0u);
  EXPECT_GT(gable_slopes, 0u);
}

TEST(Procedural, CityBuildingsAreClosedOutwardSolids) {
  const TriangleMesh m = make_city(small_city(5));
  std::vector<std::array<std::uint32_t, 3>> solid;
  for (const auto& t : m.triangles)
    if (!(on_ground(m, t) && normal_of(m, t).z() > 0.0)) solid.push_back(t);
  ASSERT_FALSE(solid.empty());

  // Closed and consistently oriented: every directed edge is used once, and its reverse once.
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (const auto& t : solid)
    for (int k = 0; k < 3; ++k) ++edges[{t[k], t[(k + 1) % 3]}];
  for (const auto& [e, count] : edges) {
    ASSERT_EQ(count, 1) << "edge " << e.first << "-" << e.second << " used twice in one direction";
    ASSERT_EQ(edges.count({e.second, e.first}), 1u) << "open edge " << e.first << "-" << e.second;
  }

  // Outward: each connected solid encloses a positive signed volume (divergence theorem).
  std::vector<std::uint32_t> parent(m.vertices.size());
  std::iota(parent.begin(), parent.end(), 0u);
  const auto find = [&](std::uint32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const auto& t : solid) {
    parent[find(t[1])] = find(t[0]);
    parent[find(t[2])] = find(t[0]);
  }
  std::map<std::uint32_t, double> volume;
  for (const auto& t : solid)
    volume[find(t[0])] += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]])) / 6.0;
  EXPECT_GT(volume.size(), 30u) << "too few buildings";
  for (const auto& [root, v] : volume) EXPECT_GT(v, 1.0) << "solid at vertex " << root;
}

TEST(Procedural, MountainsSpanReliefAndFaceUp) {
  MountainParams p;
  p.triangles = 20'000;
  const TriangleMesh m = make_mountains(p);
  const Aabb3 box = m.bounds();
  EXPECT_DOUBLE_EQ(box.min.z(), 0.0);
  EXPECT_NEAR(box.max.z(), p.relief_m, 1e-9);
  EXPECT_DOUBLE_EQ(box.max.x(), p.size_x_m);
  EXPECT_DOUBLE_EQ(box.max.y(), p.size_y_m);

  double sum = 0.0, sum2 = 0.0;
  for (const auto& v : m.vertices) {
    sum += v.z();
    sum2 += v.z() * v.z();
  }
  const double n = static_cast<double>(m.vertices.size());
  const double mean = sum / n, stddev = std::sqrt(sum2 / n - mean * mean);
  EXPECT_GT(stddev, 0.05 * p.relief_m) << "heights barely vary";
  EXPECT_GT(mean, 0.05 * p.relief_m);
  EXPECT_LT(mean, 0.8 * p.relief_m);

  for (const auto& t : m.triangles) ASSERT_GT(normal_of(m, t).z(), 0.0);
  expect_no_degenerate_triangles(m);
}

TEST(Procedural, PlaneAreaIsSizeSquared) {
  PlaneParams p;
  p.size_x_m = p.size_y_m = 250.0;
  p.triangles = 10'000;
  const TriangleMesh m = make_plane(p);
  double area = 0.0;
  for (const auto& t : m.triangles) {
    area += 0.5 * twice_area(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]);
    ASSERT_TRUE(on_ground(m, t));
    ASSERT_DOUBLE_EQ(normal_of(m, t).z(), 1.0);
  }
  EXPECT_NEAR(area, 250.0 * 250.0, 1e-6);
}

TEST(Procedural, ValidateRejectsBadParameters) {
  expect_usage_error([] {
    PlaneParams p;
    p.triangles = 5;
    make_plane(p);
  });
  expect_usage_error([] {
    PlaneParams p;
    p.size_x_m = -1.0;
    p.validate();
  });
  expect_usage_error([] {
    MountainParams p;
    p.size_y_m = std::numeric_limits<double>::quiet_NaN();
    p.validate();
  });
  expect_usage_error([] {
    MountainParams p;
    p.roughness = 1.0;
    p.validate();
  });
  expect_usage_error([] {
    CityParams p;
    p.size_x_m = 50.0;  // no room for two streets and a block
    p.validate();
  });
  expect_usage_error([] {
    CityParams p;  // thousands of buildings cannot fit in 10 000 triangles
    p.size_x_m = p.size_y_m = 5'000.0;
    p.triangles = 10'000;
    make_city(p);
  });
}
