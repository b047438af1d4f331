// Constraints of the altitude problem (eq. 2 and 4), parameters and the paper's d_l.
#include <gtest/gtest.h>

#include <cmath>

#include "support/scenes.hpp"
#include "vantage/core/error.hpp"
#include "vantage/optimize/altitude_constraints.hpp"

using namespace vantage;
using optimize::AltitudeConstraints;
using optimize::AltitudeParams;

namespace {

std::string usage_error_of(const AltitudeParams& p) {
  try {
    p.validate();
  } catch (const Error& e) {
    EXPECT_EQ(e.category(), ErrorCategory::kUsage);
    return e.what();
  }
  return {};
}

// Ground 0..100 m with a 200 m tower over x, y in [40, 60].
scene::Scene tower_scene(double tower_h = 200.0) {
  auto mesh = vantage::testing::plane_mesh(0, 0, 100, 10);
  vantage::testing::add_box(mesh, Vec3(40, 40, 0), Vec3(60, 60, tower_h));
  scene::Scene s;
  s.add_mesh(std::move(mesh));
  s.commit();
  return s;
}

}  // namespace

TEST(AltitudeParams, ValidateNamesTheOptionOutOfRange) {
  AltitudeParams p;
  p.zmin_m = 50, p.zmax_m = 40;
  const auto m = usage_error_of(p);
  EXPECT_NE(m.find("`zmin_m`"), std::string::npos) << m;
  EXPECT_NE(m.find("`zmax_m`"), std::string::npos) << m;
  p = {};
  p.clearance_m = -1;
  EXPECT_NE(usage_error_of(p).find("`clearance_m`"), std::string::npos);
  p = {};
  p.separation_m = -0.5;
  EXPECT_NE(usage_error_of(p).find("`separation_m`"), std::string::npos);
  p = {};
  p.target_coverage = 1.2;
  EXPECT_NE(usage_error_of(p).find("`target_coverage`"), std::string::npos);
  p = {};
  p.max_gsd_ratio = 0.5;
  EXPECT_NE(usage_error_of(p).find("`max_gsd_ratio`"), std::string::npos);
  p = {};
  p.zmin_m = 0.0;  // eq. 2: 0 < Zmin above the surface
  EXPECT_NE(usage_error_of(p).find("`zmin_m`"), std::string::npos);
  p.absolute = true;  // a local z of 0 is fine
  EXPECT_EQ(usage_error_of(p), "");
}

TEST(AltitudeConstraints, EmptyPlanIsAnInputError) {
  const auto s = tower_scene();
  try {
    AltitudeConstraints c(s, {}, AltitudeParams{});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.category(), ErrorCategory::kInput);
    EXPECT_NE(std::string(e.what()).find("no waypoints"), std::string::npos);
  }
}

TEST(AltitudeConstraints, ClearanceCutsTheRangeBesideAWall) {
  // 5 m from the wall of an 80 m tower with c2 = 8 m: below the roof the clearance is 5 m; above
  // it the distance to the roof edge (40, y, 80) reaches 8 m + 1 cm margin at z = 80 + √(8.01² − 5²).
  const auto s = tower_scene(80.0);
  AltitudeParams p;
  p.clearance_m = 8.0;
  p.separation_m = 0.0;
  AltitudeConstraints c(s, {Vec2(35, 50), Vec2(10, 10)}, p);
  EXPECT_DOUBLE_EQ(c.surface_z(0), 0.0);
  EXPECT_DOUBLE_EQ(c.lo_z(0), 10.0);
  EXPECT_DOUBLE_EQ(c.hi_z(0), 120.0);
  const auto& f = c.clearance_feasible(0);
  ASSERT_EQ(f.size(), 1u);
  const double z_edge = 80.0 + std::sqrt(8.01 * 8.01 - 25.0);  // 86.258
  EXPECT_GE(f[0].lo, z_edge - 1e-6);
  EXPECT_LE(f[0].lo, z_edge + 0.06);  // the walk is conservative by at most one 5 cm step
  EXPECT_DOUBLE_EQ(f[0].hi, 120.0);
  // Independent check at the ends of the interval, and just below it.
  EXPECT_GE(s.clearance(Vec3(35, 50, f[0].lo), 20.0), 8.0);
  EXPECT_LT(s.clearance(Vec3(35, 50, z_edge - 0.2), 20.0), 8.01);
  // Far from the tower only the ground matters: all of [10, 120].
  ASSERT_EQ(c.clearance_feasible(1).size(), 1u);
  EXPECT_DOUBLE_EQ(c.clearance_feasible(1)[0].lo, 10.0);
  // check() reports a waypoint inside the cut, with the clearance it has.
  const auto v = c.check({50.0, 30.0});
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].kind, optimize::Violation::Kind::kClearance);
  EXPECT_EQ(v[0].waypoint, 0u);
  EXPECT_NEAR(v[0].value_m, 5.0, 1e-3);
  EXPECT_NE(v[0].message().find("--clearance"), std::string::npos);
}

TEST(AltitudeConstraints, WaypointThatCanKeepClearanceNowhereIsNamed) {
  // 3 m from a 200 m wall, c2 = 5 m, ceiling 120 m: no height works.
  const auto s = tower_scene(200.0);
  AltitudeParams p;
  p.clearance_m = 5.0;
  try {
    AltitudeConstraints c(s, {Vec2(10, 10), Vec2(37, 50)}, p);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.category(), ErrorCategory::kInput);
    const std::string m = e.what();
    EXPECT_NE(m.find("waypoint 2 "), std::string::npos) << m;  // the second, counted from 1
    EXPECT_NE(m.find("`clearance_m`"), std::string::npos) << m;
  }
}

TEST(AltitudeConstraints, SeparationExcludesABandAroundTheNeighbour) {
  // XY 3 m apart, c1 = 5 m: |dz| ≥ 4 m (+1 mm margin).
  const auto s = tower_scene(80.0);
  AltitudeParams p;
  p.separation_m = 5.0;
  p.clearance_m = 0.0;
  AltitudeConstraints c(s, {Vec2(10, 10), Vec2(13, 10), Vec2(90, 90)}, p);
  ASSERT_EQ(c.close_pairs().size(), 1u);
  EXPECT_NEAR(c.close_pairs()[0].min_dz_m, 4.001, 1e-9);
  const auto a = c.allowed(0, {30.0, 50.0, 40.0});
  ASSERT_EQ(a.size(), 2u);
  EXPECT_DOUBLE_EQ(a[0].lo, 10.0);
  EXPECT_NEAR(a[0].hi, 45.999, 1e-9);
  EXPECT_NEAR(a[1].lo, 54.001, 1e-9);
  EXPECT_DOUBLE_EQ(a[1].hi, 120.0);
  const auto v = c.check({30.0, 32.0, 40.0});
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].kind, optimize::Violation::Kind::kSeparation);
  EXPECT_NEAR(v[0].value_m, std::sqrt(13.0), 1e-9);
}

TEST(AltitudeConstraints, NoSurfaceUnderAWaypointNeedsAbsolute) {
  const auto s = tower_scene(80.0);
  EXPECT_THROW(AltitudeConstraints(s, {Vec2(-50, -50)}, AltitudeParams{}), Error);
  AltitudeParams p;
  p.absolute = true;
  p.zmin_m = 20, p.zmax_m = 60;
  AltitudeConstraints c(s, {Vec2(-50, -50)}, p);
  EXPECT_DOUBLE_EQ(c.lo_z(0), 20.0);
  EXPECT_DOUBLE_EQ(c.hi_z(0), 60.0);
}
