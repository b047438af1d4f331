// The paper's lattice (Section 2.2.1): hexagon cover, Kershner bound, search, sweep, audit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "support/scenes.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/rng.hpp"
#include "vantage/coverage/metrics.hpp"
#include "vantage/coverage/sampling.hpp"
#include "vantage/coverage/visibility.hpp"
#include "vantage/plan/lattice.hpp"

using namespace vantage;

namespace {

geometry::Polygon l_shape_with_hole() {
  geometry::Polygon p;
  p.outer = {{0, 0}, {300, 0}, {300, 120}, {130, 120}, {130, 260}, {0, 260}};
  p.holes = {{{40, 40}, {90, 40}, {90, 80}, {40, 80}}};
  return p;
}

bool in_polygon(const geometry::Polygon& p, const Vec2& q) {
  if (!geometry::ring_contains(p.outer, q)) return false;
  for (const auto& h : p.holes)
    if (geometry::ring_contains(h, q)) return false;
  return true;
}

}  // namespace

TEST(Lattice, KershnerBoundOfThePapersArea) {
  // 700 × 900 m at R = 120 m: 630 000 / (2.598 · 14 400) = 16.84.
  EXPECT_EQ(plan::kershner_bound(700.0 * 900.0, 120.0), 17u);
  EXPECT_EQ(plan::kershner_bound(1.5 * std::sqrt(3.0), 1.0), 1u);
  EXPECT_EQ(plan::kershner_bound(0.0, 1.0), 0u);
}

TEST(Lattice, VerticesAreTheRightDistanceApart) {
  plan::TriangularLattice lat{0.3, 5.0, -2.0, 10.0};
  const Vec2 o = lat.vertex(0, 0);
  EXPECT_NEAR((lat.vertex(1, 0) - o).norm(), std::sqrt(3.0) * 10.0, 1e-9);
  EXPECT_NEAR((lat.vertex(0, 1) - o).norm(), std::sqrt(3.0) * 10.0, 1e-9);
  EXPECT_NEAR((lat.vertex(1, 0) - lat.vertex(0, 1)).norm(), std::sqrt(3.0) * 10.0, 1e-9);
  EXPECT_NEAR(o.x(), 5.0, 1e-12);
}

TEST(Lattice, DiscsAtCoveringVerticesCoverEveryPointOfThePolygon) {
  const auto poly = l_shape_with_hole();
  Rng rng(7);
  for (int trial = 0; trial < 4; ++trial) {
    plan::TriangularLattice lat{0.25 * trial, 3.0 * trial, 11.0 * trial, 25.0};
    const auto v = plan::covering_vertices(poly, lat);
    ASSERT_FALSE(v.empty());
    int tested = 0;
    for (int k = 0; k < 20000; ++k) {
      const Vec2 q(300.0 * rng.uniform01(), 260.0 * rng.uniform01());
      if (!in_polygon(poly, q)) continue;
      ++tested;
      double best = INFINITY;
      for (const Vec2& c : v) best = std::min(best, (c - q).norm());
      ASSERT_LE(best, 25.0) << "point " << q.transpose() << " uncovered, trial " << trial;
    }
    EXPECT_GT(tested, 5000);
  }
}

TEST(Lattice, CountOnThePapersAreaIsNearTheBound) {
  // Section 2.3.1: a 700 × 900 m area; Section 2.2.1: from Zmin = 120 m; α = 90° (Table 4).
  plan::LatticeParams p;
  p.height_m = 120.0;
  p.fov_deg = 90.0;
  const auto area = geometry::rectangle({0, 0}, {700, 900});
  const auto r = plan::plan_lattice(area, p);
  std::printf("lattice 700x900 m at 120 m: %zu waypoints, Kershner bound %zu, expected with boundary %.1f\n", r.xy.size(),
              r.kershner, r.expected);
  EXPECT_EQ(r.kershner, 17u);
  EXPECT_GE(r.xy.size(), r.kershner);
  // Within 5 % of the bound plus the boundary term of Steiner's formula.
  EXPECT_LE(static_cast<double>(r.xy.size()), 1.05 * r.expected);
}

TEST(Lattice, SearchIsReproducibleAndNeverWorseThanTheFirstTrial) {
  plan::LatticeParams p;
  p.height_m = 50.0;
  p.trials = 64;
  geometry::MultiPolygon area{{l_shape_with_hole()}};
  const auto a = plan::plan_lattice(area, p);
  const auto b = plan::plan_lattice(area, p);
  ASSERT_EQ(a.xy.size(), b.xy.size());
  for (std::size_t k = 0; k < a.xy.size(); ++k) EXPECT_EQ(a.xy[k], b.xy[k]);
  p.trials = 1;
  EXPECT_LE(a.xy.size(), plan::plan_lattice(area, p).xy.size());
}

TEST(Lattice, SweepLowersTheAltitudeWhileTheCountHolds) {
  plan::LatticeParams p;
  p.height_m = 120.0;
  p.z_step_m = 1.0;
  p.min_height_m = 60.0;
  p.trials = 32;
  const auto r = plan::plan_lattice(geometry::rectangle({0, 0}, {700, 900}), p);
  ASSERT_GE(r.sweep.size(), 2u);
  EXPECT_LE(r.height_m, 120.0);
  EXPECT_EQ(r.xy.size(), r.sweep.front().count);
  // The step after the chosen one needed more waypoints (or the sweep hit its floor).
  EXPECT_TRUE(r.sweep.back().count > r.sweep.front().count || r.sweep.back().height_m < p.min_height_m + 1.0);
}

TEST(Lattice, EveryPolygonOfAMultiPolygonIsCovered) {
  geometry::MultiPolygon area;
  area.polygons.push_back(geometry::rectangle({0, 0}, {100, 100}).polygons[0]);
  area.polygons.push_back(geometry::rectangle({400, 0}, {460, 50}).polygons[0]);
  plan::LatticeParams p;
  p.height_m = 30.0;
  p.trials = 16;
  const auto r = plan::plan_lattice(area, p);
  ASSERT_EQ(r.polygons.size(), 2u);
  std::size_t far = 0;
  for (const Vec2& v : r.xy) far += v.x() > 300.0 ? 1 : 0;
  EXPECT_EQ(far, r.polygons[1].count);
  EXPECT_GE(far, 1u);
}

TEST(Lattice, AuditedCoverageOnAFlatPlaneIsComplete) {
  scene::Scene s;
  s.add_mesh(vantage::testing::plane_mesh(-50, -50, 500, 4));
  s.commit();
  geometry::MultiPolygon area{{l_shape_with_hole()}};
  coverage::SamplingOptions so;
  so.area = area;
  so.resolution_m = 2.0;
  const auto target = coverage::build_raster_target(s, so);
  coverage::VisibilityOptions vo;
  vo.cone.fov_deg = 70.0;
  coverage::VisibilityKernel kernel(s, target, vo);
  plan::LatticeParams p;
  p.height_m = 40.0;
  p.fov_deg = 70.0;
  p.trials = 32;
  const auto r = plan::plan_lattice(area, p);
  std::vector<Vec3> cams;
  for (const Vec2& v : r.xy) cams.emplace_back(v.x(), v.y(), p.height_m);
  const auto m = coverage::compute_metrics(target, kernel.accumulate(cams));
  EXPECT_DOUBLE_EQ(m.coverage, 1.0) << r.xy.size() << " waypoints";
}

TEST(Lattice, RejectsBadParameters) {
  plan::LatticeParams p;
  p.height_m = -1.0;
  EXPECT_THROW(p.validate(), Error);
  p = {};
  p.trials = 0;
  EXPECT_THROW(p.validate(), Error);
  p = {};
  EXPECT_THROW(plan::plan_lattice(geometry::MultiPolygon{}, p), Error);
}
