// The frustum camera in the kernel and the 3D surface target: a box building on a plane seen by
// four oblique cameras, one per side, checked against closed-form answers.
#include "vantage/coverage/surface_target.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "support/scenes.hpp"
#include "vantage/core/rng.hpp"
#include "vantage/coverage/audit.hpp"
#include "vantage/coverage/surface_metrics.hpp"
#include "vantage/coverage/visibility.hpp"
#include "vantage/report/coverage_ply.hpp"

using namespace vantage;
using namespace vantage::coverage;
using vantage::testing::plane_mesh;
using vantage::testing::segment_hits_box;

namespace {

// Walls and roof of a box (no floor), outward normals (counter-clockwise seen from outside).
void add_building(geometry::TriangleMesh& m, const Vec3& lo, const Vec3& hi) {
  const Vec3 p000(lo.x(), lo.y(), lo.z()), p100(hi.x(), lo.y(), lo.z()), p110(hi.x(), hi.y(), lo.z()),
      p010(lo.x(), hi.y(), lo.z()), p001(lo.x(), lo.y(), hi.z()), p101(hi.x(), lo.y(), hi.z()), p111(hi.x(), hi.y(), hi.z()),
      p011(lo.x(), hi.y(), hi.z());
  m.add_quad(p001, p101, p111, p011);  // roof: faces 0, 1
  m.add_quad(p000, p100, p101, p001);  // south (-y): 2, 3
  m.add_quad(p100, p110, p111, p101);  // east (+x): 4, 5
  m.add_quad(p110, p010, p011, p111);  // north (+y): 6, 7
  m.add_quad(p010, p000, p001, p011);  // west (-x): 8, 9
}

const Vec3 kLo(-10, -10, 0), kHi(10, 10, 10);

struct World {
  geometry::TriangleMesh mesh;
  scene::Scene scene;
  Target target;
};

World box_world(double resolution_m) {
  World w;
  add_building(w.mesh, kLo, kHi);
  w.mesh.append(plane_mesh(-100, -100, 200, 8));
  w.scene.add_mesh(w.mesh);
  w.scene.commit();
  SurfaceSamplingOptions o;
  o.resolution_m = resolution_m;
  o.seed = 3;
  w.target = build_surface_target(w.scene, w.mesh, o);
  return w;
}

// One camera per side, 50 m out from the wall, 40 m up, looking at the building 30° down.
std::vector<camera::Pose> four_obliques() {
  return {{{0, -60, 40}, {0, -30, 0}}, {{60, 0, 40}, {270, -30, 0}}, {{0, 60, 40}, {180, -30, 0}}, {{-60, 0, 40}, {90, -30, 0}}};
}

VisibilityOptions frustum_options() {
  VisibilityOptions v;
  v.frustum = camera::FrustumCamera{};
  return v;
}

Vec3 sample_at(const Target& t, std::size_t s) { return {t.x[s], t.y[s], t.z[s]}; }

// Reads the per-face seen_count of a coverage.ply written by write_coverage_ply.
std::vector<std::int32_t> ply_seen_counts(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::size_t nv = 0, nf = 0;
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream ls(line);
    std::string a, b;
    std::size_t n = 0;
    ls >> a >> b >> n;
    if (a == "element" && b == "vertex") nv = n;
    if (a == "element" && b == "face") nf = n;
  }
  in.seekg(static_cast<std::streamoff>(nv * 24), std::ios::cur);
  std::vector<std::int32_t> out(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    char rec[1 + 12 + 3 + 4 + 4];
    in.read(rec, sizeof rec);
    std::memcpy(&out[f], rec + 16, 4);
  }
  return out;
}

}  // namespace

TEST(SurfaceTarget, SampleAreasSumToTheMeshArea) {
  geometry::TriangleMesh m = plane_mesh(0, 0, 50, 3);
  add_building(m, {5, 5, 0}, {17, 11, 23});
  Rng rng(5);
  for (int k = 0; k < 20; ++k) {  // slivers and slanted triangles of every size, facing up (a floor is not sampled)
    const Vec3 a(rng.uniform(0, 50), rng.uniform(0, 50), rng.uniform(0, 30)),
        b(rng.uniform(0, 50), rng.uniform(0, 50), rng.uniform(0, 30)),
        c(rng.uniform(0, 50), rng.uniform(0, 50), rng.uniform(0, 30));
    if ((b - a).cross(c - a).z() >= 0) m.add_triangle(a, b, c);
    else m.add_triangle(a, c, b);
  }
  scene::Scene sc;
  sc.add_mesh(m);
  sc.commit();
  double area = 0;
  for (const auto& t : m.triangles) area += 0.5 * geometry::twice_area(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]);
  SurfaceSamplingOptions o;
  o.resolution_m = 0.7;
  const Target t = build_surface_target(sc, m, o);
  EXPECT_NEAR(t.total_area_m2(), area, 1e-6 * area);
  EXPECT_GT(t.size(), area / (0.7 * 0.7));
  // Seeded: the same samples twice; another seed moves them.
  const Target again = build_surface_target(sc, m, o);
  EXPECT_EQ(t.x, again.x);
  o.seed = 2;
  EXPECT_NE(build_surface_target(sc, m, o).x, t.x);
}

TEST(SurfaceTarget, ClassesByNormalAndHeight) {
  const World w = box_world(1.0);
  double roof = 0, facade = 0, ground = 0;
  for (std::size_t s = 0; s < w.target.size(); ++s) {
    const double a = w.target.area_m2[s];
    switch (w.target.surface_class[s]) {
      case SurfaceClass::kRoof: roof += a; break;
      case SurfaceClass::kFacade: facade += a; break;
      case SurfaceClass::kGround: ground += a; break;
    }
  }
  EXPECT_NEAR(roof, 400.0, 1e-3);
  EXPECT_NEAR(facade, 4 * 20 * 10, 1e-3);
  EXPECT_NEAR(ground, 200.0 * 200.0, 1e-1);
}

TEST(SurfaceTarget, FourObliquesSeeOneWallEachAndTheRoofAllFour) {
  const World w = box_world(0.5);
  const VisibilityKernel kernel(w.scene, w.target, frustum_options());
  const auto cams = four_obliques();
  const CoverageResult r = kernel.accumulate(cams);
  const VisibleSets sets = kernel.visible_sets(cams);
  const SurfaceMetrics m = compute_surface_metrics(w.target, r, sets, cams);
  // Per face: the roof (faces 0-1) by all four, each wall by exactly one camera.
  for (std::size_t s = 0; s < w.target.size(); ++s) {
    const std::uint32_t f = w.target.face[s];
    if (f < 2) {
      EXPECT_EQ(r.count[s], 4u) << "roof sample " << s;
    } else if (f < 10) {
      EXPECT_EQ(r.count[s], 1u) << "wall sample " << s << " face " << f;
    }
  }
  // ... and the camera seeing a wall is the one facing it (south wall: camera 0, east: 1, ...).
  for (std::size_t c = 0; c < 4; ++c)
    for (std::uint64_t k = sets.offsets[c]; k < sets.offsets[c + 1]; ++k) {
      const std::uint32_t f = w.target.face[sets.ids[k]];
      if (f >= 2 && f < 10) {
        EXPECT_EQ((f - 2) / 2, c);
      }
    }
  // The per-face counts as the PLY stores them.
  const std::string dir = vantage::testing::temp_dir("surface_ply");
  report::write_coverage_ply(dir + "/coverage.ply", w.mesh, m.face_seen_count, m.face_coverage);
  const auto ply = ply_seen_counts(dir + "/coverage.ply");
  ASSERT_EQ(ply.size(), w.mesh.triangles.size());
  EXPECT_EQ(ply[0], 4);
  EXPECT_EQ(ply[1], 4);
  for (int f = 2; f < 10; ++f) EXPECT_EQ(ply[f], 1) << "face " << f;
  const auto& facade = m.classes[static_cast<int>(SurfaceClass::kFacade)];
  EXPECT_NEAR(facade.coverage, 1.0, 1e-9);
  EXPECT_NEAR(facade.multi_view_share, 0.0, 1e-9);  // one view per wall: nothing to reconstruct from
  const auto& roof = m.classes[static_cast<int>(SurfaceClass::kRoof)];
  EXPECT_NEAR(roof.coverage, 1.0, 1e-9);
  EXPECT_NEAR(roof.multi_view_share, 1.0, 1e-9);  // four views 90° apart in azimuth
}

TEST(SurfaceTarget, GroundBehindTheWallIsTheAnalyticShadow) {
  const World w = box_world(1.0);
  const VisibilityKernel kernel(w.scene, w.target, frustum_options());
  const camera::Pose south = four_obliques()[0];
  std::vector<std::uint32_t> seen;
  kernel.visible_samples(south, seen);
  std::vector<char> is_seen(w.target.size(), 0);
  for (auto s : seen) is_seen[s] = 1;
  const camera::FrustumCamera fr;
  const camera::CameraAxes axes = camera::axes_of(south);
  std::size_t ground = 0, mismatches = 0, strip = 0, strip_seen = 0;
  for (std::size_t s = 0; s < w.target.size(); ++s) {
    if (w.target.surface_class[s] != SurfaceClass::kGround) continue;
    const Vec3 p = sample_at(w.target, s);
    if (std::fabs(p.x()) < 10 && std::fabs(p.y()) < 10) continue;  // under the building
    ++ground;
    const bool expect = fr.contains(axes, p) && !segment_hits_box(p, south.position, kLo, kHi);
    mismatches += expect != (is_seen[s] != 0);
    // Behind the north wall on the camera's axis: hidden for 10 < y < 10 + 10·70/30 (the ray over
    // the wall top climbs 30 m in 70 m).
    if (std::fabs(p.x()) < 1.0 && p.y() > 11 && p.y() < 32) strip += 1, strip_seen += is_seen[s];
  }
  EXPECT_GT(ground, 30000u);
  EXPECT_LE(mismatches, ground / 1000);  // only samples within float rounding of an edge
  EXPECT_GT(strip, 20u);
  EXPECT_EQ(strip_seen, 0u);
}

TEST(SurfaceTarget, NadirCamerasOverTheRoofSeeNoWall) {
  const World w = box_world(0.5);
  const VisibilityKernel kernel(w.scene, w.target, frustum_options());
  const std::vector<Vec3> nadir = {{-5, -5, 60}, {5, -5, 60}, {5, 5, 60}, {-5, 5, 60}};
  const CoverageResult r = kernel.accumulate(nadir);
  double wall_seen = 0, roof_seen = 0;
  for (std::size_t s = 0; s < w.target.size(); ++s) {
    if (r.count[s] == 0) continue;
    if (w.target.surface_class[s] == SurfaceClass::kFacade) wall_seen += w.target.area_m2[s];
    if (w.target.surface_class[s] == SurfaceClass::kRoof) roof_seen += w.target.area_m2[s];
  }
  EXPECT_EQ(wall_seen, 0.0);
  EXPECT_NEAR(roof_seen, 400.0, 1e-3);
  // A nadir frame off to the east does see the east wall: perspective, not the cone's disc.
  std::vector<std::uint32_t> ids;
  kernel.visible_samples(Vec3(40, 0, 60), ids);
  std::size_t east = 0;
  for (auto s : ids) east += w.target.face[s] == 4 || w.target.face[s] == 5;
  EXPECT_GT(east, 0u);
}

TEST(SurfaceTarget, FrustumGsdIsHeightTimesPitchOverFocalAtNadir) {
  const World w = box_world(2.0);
  const VisibilityKernel kernel(w.scene, w.target, frustum_options());
  const CoverageResult r = kernel.accumulate(std::vector<Vec3>{{60, 60, 80}});
  const camera::FrustumCamera fr;
  const double expect = 80.0 * fr.pixel_pitch_um() * 1e-6 / (fr.focal_mm * 1e-3) * 100.0;
  std::size_t checked = 0;
  for (std::size_t s = 0; s < w.target.size(); ++s)
    if (r.count[s] > 0 && w.target.surface_class[s] == SurfaceClass::kGround) {
      EXPECT_NEAR(r.best_gsd_cm[s], expect, 1e-3 * expect);
      ++checked;
    }
  EXPECT_GT(checked, 500u);
}

TEST(SurfaceTarget, AccumulateAgreesWithPerCameraSets) {
  const World w = box_world(1.0);
  const VisibilityKernel kernel(w.scene, w.target, frustum_options());
  std::vector<camera::Pose> cams = four_obliques();
  cams.push_back({{30, 20, 50}, {200, -60, 10}});
  cams.push_back({{-20, -70, 25}, {20, -15, -5}});  // near horizontal: an unbounded footprint
  const CoverageResult r = kernel.accumulate(cams);
  const VisibleSets sets = kernel.visible_sets(cams);
  std::vector<std::uint32_t> count(w.target.size(), 0);
  for (auto s : sets.ids) ++count[s];
  EXPECT_EQ(count, plain_copy(r.count));
  std::uint64_t total = 0;
  for (auto c : count) total += c;
  EXPECT_GT(total, 10000u);
}

TEST(SurfaceTarget, AuditResolvesPosesFromWaypointsAndOverrides) {
  const World w = box_world(2.0);
  AuditSettings s;
  s.visibility = frustum_options();
  std::vector<Waypoint> wps(2);
  wps[0].position = {0, -60, 40};
  wps[0].yaw_deg = 0.0;
  wps[0].pitch_deg = -30.0;
  wps[1].position = {60, 0, 40};
  const Audit a = audit_plan(w.scene, w.target, wps, s);
  ASSERT_EQ(a.poses.size(), 2u);
  EXPECT_EQ(a.poses[0].yaw_source, "plan");
  EXPECT_EQ(a.poses[1].yaw_source, "along-track");  // the last waypoint looks along its incoming leg
  EXPECT_EQ(a.poses[1].pitch_source, "default");
  ASSERT_TRUE(a.surface.has_value());
  EXPECT_GT(a.surface->classes[static_cast<int>(SurfaceClass::kFacade)].coverage, 0.2);  // the south wall
}
