// The paper's Algorithm 1 (Section 3.2.1): triangulation, hole joining, 3-colouring, the bound
// (n + 2n_1 + … + 2n_k + 2k)/3, the altitude rules, and audits of the result.
#include <gtest/gtest.h>

#include <cstdio>

#include "vantage/core/error.hpp"
#include "vantage/core/rng.hpp"
#include "vantage/coverage/metrics.hpp"
#include "vantage/coverage/sampling.hpp"
#include "vantage/coverage/visibility.hpp"
#include "vantage/geometry/extrude.hpp"
#include "vantage/geometry/triangulation.hpp"
#include "vantage/optimize/paper_rule.hpp"
#include "vantage/plan/art_gallery.hpp"

using namespace vantage;

namespace {

geometry::Prism prism(geometry::Ring ring, double h, const std::string& name) {
  geometry::Prism p;
  p.footprint.outer = std::move(ring);
  p.height_m = h;
  p.source = name;
  return p;
}

/// The paper's Section 3.3 scene: 20 m × 20 m with three obstacles of 3, 4 and 4 vertices.
std::vector<geometry::Prism> paper_obstacles() {
  return {prism({{3, 3}, {8, 4}, {5, 8}}, 4.0, "triangle"),
          prism({{12, 3}, {17, 4}, {16, 9}, {11, 8}}, 6.0, "quad 1"),
          prism({{4, 12}, {9, 11}, {10, 16}, {5, 17}}, 3.0, "quad 2")};
}

/// Audited coverage of `waypoints` over `area` with the prisms on a ground plane z = 0.
double audit(const geometry::MultiPolygon& area, const std::vector<geometry::Prism>& obstacles,
             const std::vector<plan::ArtGalleryWaypoint>& waypoints, double fov_deg, double resolution) {
  const auto [lo, hi] = area.bounds();
  scene::Scene s;
  s.add_mesh(geometry::extrude_scene(obstacles, lo - Vec2(5, 5), hi + Vec2(5, 5)));
  s.commit();
  coverage::SamplingOptions so;
  so.area = area;
  so.resolution_m = resolution;
  const auto target = coverage::build_raster_target(s, so);
  coverage::VisibilityOptions vo;
  vo.cone.fov_deg = fov_deg;
  coverage::VisibilityKernel kernel(s, target, vo);
  std::vector<Vec3> cams;
  for (const auto& w : waypoints) cams.push_back(w.position);
  return coverage::compute_metrics(target, kernel.accumulate(cams)).coverage;
}

}  // namespace

TEST(ArtGalleryTriangulation, SquareWithHoleUsesOnlyRingVertices) {
  geometry::Polygon p;
  p.outer = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  p.holes = {{{4, 4}, {6, 4}, {6, 6}, {4, 6}}};
  const auto t = geometry::triangulate_polygon(p);
  ASSERT_EQ(t.vertices.size(), 8u);
  // A polygon with v vertices and h holes has v + 2h − 2 triangles.
  EXPECT_EQ(t.triangles.size(), 8u);
  double area = 0.0;
  for (std::size_t k = 0; k < t.triangles.size(); ++k) {
    const auto& tri = t.triangles[k];
    const Vec2 a = t.vertices[tri[0]], b = t.vertices[tri[1]], c = t.vertices[tri[2]];
    const double twice = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    EXPECT_GT(twice, 0.0);  // counter-clockwise
    area += 0.5 * twice;
    for (int e = 0; e < 3; ++e) {
      const int n = t.neighbours[k][static_cast<std::size_t>(e)];
      if (n < 0) continue;
      int back = 0;
      for (int f = 0; f < 3; ++f) back += t.neighbours[static_cast<std::size_t>(n)][static_cast<std::size_t>(f)] == static_cast<int>(k);
      EXPECT_EQ(back, 1);
    }
  }
  EXPECT_NEAR(area, 96.0, 1e-9);
  EXPECT_EQ(t.ring_of(5), 1u);
}

TEST(ArtGalleryTriangulation, RejectsCrossingRings) {
  geometry::Polygon p;
  p.outer = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  p.holes = {{{8, 4}, {12, 4}, {12, 6}, {8, 6}}};
  EXPECT_THROW(geometry::triangulate_polygon(p), Error);
}

TEST(ArtGallery, PapersSceneStaysWithinTheBoundAndIsFullyCovered) {
  const auto area = geometry::rectangle({0, 0}, {20, 20});
  const auto obstacles = paper_obstacles();
  plan::ArtGalleryParams p;  // Table 4: α = 90°, H_min = 4 m, c2 = 0.5 m, c = 0.2 m
  p.zmax_m = 60.0;
  const auto r = plan::plan_art_gallery(area, obstacles, p);
  ASSERT_EQ(r.polygons.size(), 1u);
  const auto& s = r.polygons[0];
  EXPECT_EQ(s.n, 4u);
  EXPECT_EQ(s.k, 3u);
  EXPECT_EQ(s.obstacle_vertices, 11u);
  EXPECT_EQ(s.copies, 4u + 11u + 6u);
  EXPECT_EQ(s.diagonals.size(), 3u);
  // (n + 2n_1 + 2n_2 + 2n_3 + 2k)/3 = (4 + 22 + 6)/3 = 10.67.
  EXPECT_EQ(r.bound, 10u);
  EXPECT_LE(r.waypoints.size(), r.bound);
  double zlo = INFINITY, zhi = 0.0;
  for (const auto& w : r.waypoints) {
    EXPECT_GE(w.position.z(), p.zmin_m);
    EXPECT_FALSE(w.clamped);
    zlo = std::min(zlo, w.position.z()), zhi = std::max(zhi, w.position.z());
  }
  const double cov = audit(area, obstacles, r.waypoints, p.fov_deg, 0.25);
  std::printf("art gallery, paper scene: %zu waypoints (bound %zu), z %.1f..%.1f m, audited coverage %.4f\n",
              r.waypoints.size(), r.bound, zlo, zhi, cov);
  EXPECT_DOUBLE_EQ(cov, 1.0);
}

TEST(ArtGallery, RandomScenesStayWithinTheBoundAndAreFullyCovered) {
  Rng rng(11);
  auto u = [&] { return rng.uniform01(); };
  for (int scene = 0; scene < 4; ++scene) {
    // An L-shaped area (non-convex) with k random convex obstacles on a jittered grid of cells.
    geometry::MultiPolygon area;
    area.polygons.push_back({{{0, 0}, {60, 0}, {60, 30}, {30, 30}, {30, 60}, {0, 60}}, {}});
    std::vector<geometry::Prism> obstacles;
    for (int cy = 0; cy < 4; ++cy)
      for (int cx = 0; cx < 4; ++cx) {
        const Vec2 c(7.5 + 15.0 * cx, 7.5 + 15.0 * cy);
        if (!area.contains(c + Vec2(6, 6)) || u() < 0.3) continue;
        const int nv = 3 + static_cast<int>(u() * 4.0);
        geometry::Ring ring;
        const double a0 = u() * 6.283;
        for (int k = 0; k < nv; ++k) {
          const double a = a0 + 6.283 * k / nv, r = 2.0 + 3.0 * u();
          ring.emplace_back(c.x() + r * std::cos(a), c.y() + r * std::sin(a));
        }
        obstacles.push_back(prism(ring, 2.0 + 10.0 * u(), "obstacle"));
      }
    plan::ArtGalleryParams p;
    p.zmax_m = 200.0;
    const auto r = plan::plan_art_gallery(area, obstacles, p);
    std::size_t total = 6 + 2 * obstacles.size();
    for (const auto& o : obstacles) total += 2 * o.footprint.outer.size();
    EXPECT_EQ(r.bound, total / 3);
    EXPECT_LE(r.waypoints.size(), r.bound);
    const double cov = audit(area, obstacles, r.waypoints, p.fov_deg, 0.5);
    std::printf("art gallery, random scene %d: %zu obstacles, %zu waypoints (bound %zu), audited coverage %.4f\n", scene,
                obstacles.size(), r.waypoints.size(), r.bound, cov);
    EXPECT_DOUBLE_EQ(cov, 1.0);
  }
}

TEST(ArtGallery, AreaHolesAndMultiPolygonsCount) {
  geometry::MultiPolygon area;
  area.polygons.push_back({{{0, 0}, {30, 0}, {30, 30}, {0, 30}}, {{{20, 20}, {25, 20}, {25, 25}, {20, 25}}}});
  area.polygons.push_back(geometry::rectangle({50, 0}, {70, 20}).polygons[0]);
  const std::vector<geometry::Prism> obstacles{prism({{5, 5}, {10, 5}, {10, 10}, {5, 10}}, 5.0, "box"),
                                               prism({{55, 5}, {60, 5}, {58, 9}}, 3.0, "tri")};
  const auto r = plan::plan_art_gallery(area, obstacles, {});
  ASSERT_EQ(r.polygons.size(), 2u);
  EXPECT_EQ(r.polygons[0].k, 2u);
  EXPECT_EQ(r.polygons[0].bound, (4u + 4u + 8u + 4u) / 3u);
  EXPECT_EQ(r.polygons[1].bound, (4u + 6u + 2u) / 3u);
  EXPECT_LE(r.waypoints.size(), r.bound);
  EXPECT_DOUBLE_EQ(audit(area, obstacles, r.waypoints, 90.0, 0.5), 1.0);
}

TEST(ArtGallery, RejectsObstaclesOutsideOrOverlapping) {
  const auto area = geometry::rectangle({0, 0}, {20, 20});
  EXPECT_THROW(plan::plan_art_gallery(area, {prism({{30, 3}, {35, 3}, {33, 6}}, 3.0, "far")}, {}), Error);
  EXPECT_THROW(plan::plan_art_gallery(area, {prism({{18, 3}, {25, 3}, {20, 6}}, 3.0, "across")}, {}), Error);
  EXPECT_THROW(plan::plan_art_gallery(area,
                                      {prism({{3, 3}, {8, 3}, {8, 8}, {3, 8}}, 3.0, "a"),
                                       prism({{6, 6}, {10, 6}, {10, 10}, {6, 10}}, 3.0, "b")},
                                      {}),
               Error);
  plan::ArtGalleryParams bad;
  bad.zmax_m = 1.0;
  EXPECT_THROW(plan::plan_art_gallery(area, {}, bad), Error);
}

TEST(ArtGallery, AltitudeBeyondZmaxIsClampedAndReported) {
  plan::ArtGalleryParams p;
  p.zmax_m = 6.0;
  const auto r = plan::plan_art_gallery(geometry::rectangle({0, 0}, {20, 20}), paper_obstacles(), p);
  EXPECT_FALSE(r.warnings.empty());
  for (const auto& w : r.waypoints) EXPECT_LE(w.position.z(), 6.0);
}

TEST(ArtGallery, AltitudesComeFromTheOnePaperRule) {
  // Line 11 on even ground: c + d_l / tan 45° with the paper's c = 0.2 m; line 13 beside a 6 m
  // obstacle whose farthest top vertex is 8 m away: b + c2 + d̂ = 6 + 0.5 + 8.
  const camera::ConeCamera cone{90.0};
  optimize::PaperRuleInputs in;
  in.d_l_m = 5.0;
  in.zmin_z_m = 4.0;
  in.c2_m = 0.5;
  EXPECT_DOUBLE_EQ(optimize::paper_rule_altitude(in, cone).z_m, 5.2);
  in.obstacles.push_back({6.0, 8.0, false});
  const auto a = optimize::paper_rule_altitude(in, cone);
  EXPECT_DOUBLE_EQ(a.z_m, 14.5);
  EXPECT_EQ(a.line, 13);
  EXPECT_DOUBLE_EQ(a.d_hat_m, 8.0);
  // Every waypoint of the planner on the paper's scene has the altitude of that function for its
  // reach (line 11: d_l; line 13: d̂ of its obstacle).
  plan::ArtGalleryParams p;
  p.zmax_m = 60.0;
  const auto r = plan::plan_art_gallery(geometry::rectangle({0, 0}, {20, 20}), paper_obstacles(), p);
  for (const auto& w : r.waypoints) {
    if (w.rule != plan::AltitudeRule::kLine11) continue;
    optimize::PaperRuleInputs g;
    g.d_l_m = w.reach_m;
    g.relief_c_m = p.ground_relief_m;
    g.zmin_z_m = p.zmin_m;
    EXPECT_DOUBLE_EQ(w.position.z(), optimize::paper_rule_altitude(g, cone).z_m);
  }
}
