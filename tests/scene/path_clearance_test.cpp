// Certified clearance along curved paths: a thin pole inside a circular arc, a zero-thickness
// wall across a straight path, and the bound that no gap between samples hides a wall.
#include "vantage/scene/path_clearance.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "support/scenes.hpp"

using namespace vantage;
using vantage::testing::add_box;
using vantage::testing::plane_mesh;

namespace {

// Ground 0..200 and a 1 cm pole 50 m tall at (100, 100).
scene::Scene pole_scene() {
  auto mesh = plane_mesh(0, 0, 200, 4);
  add_box(mesh, Vec3(99.995, 99.995, 0), Vec3(100.005, 100.005, 50));
  scene::Scene s;
  s.add_mesh(mesh);
  s.commit();
  return s;
}

// Three quarters of a circle of radius 10 around the pole, 30 m up: every point is 10 m from the
// pole's axis, 30 m from the ground.
Vec3 arc(double u) {
  const double a = 1.5 * M_PI * u;
  return {100.0 + 10.0 * std::cos(a), 100.0 + 10.0 * std::sin(a), 30.0};
}
constexpr double kArcSpeed = 10.0 * 1.5 * M_PI;  // |d arc / du|
// Nearest to the pole's corner edges, at 45° on the arc: 10 m less half the pole's diagonal.
const double kPoleDistance = 10.0 - 0.005 * std::sqrt(2.0);

}  // namespace

TEST(PathClearance, ArcAroundAThinPoleIsCertifiedAtItsRadius) {
  const scene::Scene s = pole_scene();
  const auto c = scene::path_clearance(s, arc, kArcSpeed, 5.0);
  EXPECT_FALSE(c.violated);
  EXPECT_NEAR(c.min_clearance_m, kPoleDistance, 1e-4);
  EXPECT_GE(c.certified_m, 5.0);
  EXPECT_LE(c.certified_m, c.min_clearance_m);
}

TEST(PathClearance, ArcCloserThanRequiredIsAViolationAtThePole) {
  const scene::Scene s = pole_scene();
  const auto c = scene::path_clearance(s, arc, kArcSpeed, 12.0);
  EXPECT_TRUE(c.violated);
  EXPECT_NEAR(c.min_clearance_m, kPoleDistance, 1e-4);
  EXPECT_NEAR((c.at - arc(c.at_u)).norm(), 0.0, 1e-12);
}

TEST(PathClearance, ZeroThicknessWallAcrossThePathIsFound) {
  auto mesh = plane_mesh(0, 0, 200, 4);
  add_box(mesh, Vec3(101.2, 50, 0), Vec3(101.2, 150, 40));  // a wall with no thickness at x = 101.2
  scene::Scene s;
  s.add_mesh(mesh);
  s.commit();
  // A straight path at 30 m through it: the first samples are 2.5 m apart (required / 2) and the
  // wall lies between two of them, 1.2 and 1.3 m away — both under the requirement.
  const auto line = [](double u) { return Vec3(20.0 + 160.0 * u, 100.0, 30.0); };
  const auto c = scene::path_clearance(s, line, 160.0, 5.0);
  EXPECT_TRUE(c.violated);
  EXPECT_TRUE(c.intersects);  // traced between the samples: it goes through
  EXPECT_DOUBLE_EQ(c.min_clearance_m, 0.0);
  EXPECT_NEAR(c.at.x(), 101.2, 1e-3);
  EXPECT_LE(c.certified_m, c.min_clearance_m);
}

TEST(PathClearance, NearMissBetweenSamplesIsSplitUntilCertified) {
  // A path 5.2 m beside a thin wall's end, required 5 m: samples 2.5 m apart see at least
  // 5.2 m, but the bound between two of them, (5.2 + 5.5 − 2.5) / 2, is under 5 m until split.
  auto mesh = plane_mesh(0, 0, 200, 4);
  add_box(mesh, Vec3(101.2, 50, 0), Vec3(101.2, 94.8, 40));  // ends 5.2 m short of the path
  scene::Scene s;
  s.add_mesh(mesh);
  s.commit();
  const auto line = [](double u) { return Vec3(20.0 + 160.0 * u, 100.0, 30.0); };
  const auto c = scene::path_clearance(s, line, 160.0, 5.0);
  EXPECT_FALSE(c.violated);
  EXPECT_NEAR(c.min_clearance_m, 5.2, 1e-3);  // a split sample lands within 5 cm of x = 101.2
  EXPECT_GE(c.certified_m, 5.0);
  EXPECT_GT(c.queries, 65u);                  // more than the 65 first samples: it split
}

TEST(PathClearance, OverOpenGroundTheHeightIsTheClearance) {
  scene::Scene s;
  s.add_mesh(plane_mesh(0, 0, 200, 4));
  s.commit();
  // A climb from 10 to 40 m: nearest at the low end.
  const auto climb = [](double u) { return Vec3(20.0 + 100.0 * u, 50.0, 10.0 + 30.0 * u); };
  const auto c = scene::path_clearance(s, climb, std::hypot(100.0, 30.0), 8.0);
  EXPECT_FALSE(c.violated);
  EXPECT_NEAR(c.min_clearance_m, 10.0, 1e-9);
  EXPECT_NEAR(c.at_u, 0.0, 1e-12);
  EXPECT_GE(c.certified_m, 8.0);
}
