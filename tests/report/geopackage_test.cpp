// The camera footprints of coverage.gpkg's footprints layer against their closed forms.
#include "vantage/report/geopackage.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "vantage/geometry/polygon.hpp"

using namespace vantage;

TEST(CameraFootprint, ConeIsTheCircleOfEquationSix) {
  coverage::VisibilityOptions vis;
  vis.cone.fov_deg = 60;
  const auto ring = report::camera_footprint(vis, Vec3(10, 20, 50), {}, 5);
  ASSERT_EQ(ring.size(), 64u);
  const double r = 45 * std::tan(M_PI / 6);
  for (const auto& v : ring) EXPECT_NEAR((v - Vec2(10, 20)).norm(), r, 1e-9);
  // The inscribed 64-gon's area, counter-clockwise.
  EXPECT_NEAR(geometry::signed_area(ring), 32 * r * r * std::sin(2 * M_PI / 64), 1e-9);
}

TEST(CameraFootprint, NadirFrustumIsTheSensorRectangleScaledByHeight) {
  coverage::VisibilityOptions vis;
  vis.frustum = camera::FrustumCamera{};  // 13.2 × 8.8 mm, 8.8 mm lens
  const double h = 80;
  const auto ring = report::camera_footprint(vis, Vec3(0, 0, h), {0.0, -90.0, 0.0}, 0);
  ASSERT_EQ(ring.size(), 4u);
  const double w = 2 * h * vis.frustum->tan_half_right(), d = 2 * h * vis.frustum->tan_half_up();
  EXPECT_NEAR(geometry::signed_area(ring), w * d, 1e-6);
  // Heading north: the image's width across x (east), its height along y.
  double xmax = 0, ymax = 0;
  for (const auto& v : ring) xmax = std::max(xmax, std::abs(v.x())), ymax = std::max(ymax, std::abs(v.y()));
  EXPECT_NEAR(xmax, w / 2, 1e-9);
  EXPECT_NEAR(ymax, d / 2, 1e-9);
}

TEST(CameraFootprint, NoneBelowTheGroundOrWithTheHorizonInView) {
  coverage::VisibilityOptions vis;
  EXPECT_TRUE(report::camera_footprint(vis, Vec3(0, 0, 5), {}, 10).empty());
  vis.frustum = camera::FrustumCamera{};
  EXPECT_TRUE(report::camera_footprint(vis, Vec3(0, 0, 50), {0.0, 0.0, 0.0}, 0).empty());  // looking at the horizon
  EXPECT_EQ(report::camera_footprint(vis, Vec3(0, 0, 50), {0.0, -45.0, 0.0}, 0).size(), 4u);
}
