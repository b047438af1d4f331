#include "vantage/scene/scene.hpp"

#include <gtest/gtest.h>

#include "support/scenes.hpp"
#include "vantage/core/error.hpp"

using namespace vantage;
using vantage::testing::add_box;
using vantage::testing::plane_mesh;

TEST(Scene, TopSurfaceFindsBoxRoofAndGround) {
  auto mesh = plane_mesh(0, 0, 100, 2);
  add_box(mesh, Vec3(40, 40, 0), Vec3(60, 60, 30));
  scene::Scene s;
  s.add_mesh(mesh);
  s.commit();
  const auto roof = s.top_surface(50, 50);
  ASSERT_TRUE(roof);
  EXPECT_NEAR(roof->position.z(), 30.0, 1e-4);
  EXPECT_NEAR(roof->normal.z(), 1.0, 1e-9);
  const auto ground = s.top_surface(10, 10);
  ASSERT_TRUE(ground);
  EXPECT_NEAR(ground->position.z(), 0.0, 1e-4);
  EXPECT_FALSE(s.top_surface(150, 10));
}

TEST(Scene, FlippedTrianglesStillGiveUpwardTopNormals) {
  geometry::TriangleMesh m;
  m.add_quad({0, 0, 5}, {0, 10, 5}, {10, 10, 5}, {10, 0, 5});  // clockwise from above: faces down
  scene::Scene s;
  s.add_mesh(m);
  s.commit();
  double x = 5, y = 5, z;
  float nx, ny, nz;
  s.top_surface_many(1, &x, &y, &z, &nx, &ny, &nz);
  EXPECT_NEAR(z, 5.0, 1e-5);
  EXPECT_FLOAT_EQ(nz, 1.0f);
}

TEST(Scene, LargeNationalGridCoordinatesKeepCentimetres) {
  // RD New coordinates like the Delft data: floats alone would round to 3 cm.
  const double x0 = 84616.0, y0 = 447423.0;
  scene::Scene s;
  s.add_mesh(plane_mesh(x0, y0, 500, 2, 1.234));
  s.commit();
  const auto hit = s.top_surface(x0 + 123.456, y0 + 78.9);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->position.z(), 1.234, 0.005);
  EXPECT_NEAR(hit->position.x(), x0 + 123.456, 1e-9);
}

TEST(Scene, OcclusionAndClearance) {
  auto mesh = plane_mesh(0, 0, 100, 2);
  add_box(mesh, Vec3(40, 40, 0), Vec3(60, 60, 30));
  scene::Scene s;
  s.add_mesh(mesh);
  s.commit();
  EXPECT_TRUE(s.occluded(Vec3(30, 50, 10), Vec3(70, 50, 10)));
  EXPECT_FALSE(s.occluded(Vec3(30, 50, 40), Vec3(70, 50, 40)));
  // Clearance: nearest surface of a point above the ground beside the box.
  EXPECT_NEAR(s.clearance(Vec3(10, 10, 7), 100.0), 7.0, 1e-5);
  EXPECT_NEAR(s.clearance(Vec3(35, 50, 20), 100.0), 5.0, 1e-5);   // 5 m from the box's -x face
  EXPECT_NEAR(s.clearance(Vec3(50, 50, 34), 100.0), 4.0, 1e-5);   // 4 m above the roof
  EXPECT_DOUBLE_EQ(s.clearance(Vec3(50, 50, 200), 10.0), 10.0);  // nothing within the radius
}

TEST(Scene, EmptySceneIsAnError) {
  scene::Scene s;
  EXPECT_THROW(s.commit(), Error);
}
