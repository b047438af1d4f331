// The visibility kernel on pure DEMs: the height-field walk (VisibilityOptions::height_field_walk)
// and Embree must give the same audit, ray by ray and metric by metric.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>

#include "vantage/core/rng.hpp"
#include "vantage/coverage/metrics.hpp"
#include "vantage/coverage/sampling.hpp"
#include "vantage/coverage/visibility.hpp"
#include "vantage/geometry/polygon.hpp"
#include "vantage/geometry/procedural.hpp"
#include "vantage/io/dem.hpp"
#include "vantage/scene/height_field_occluder.hpp"
#include "vantage/scene/scene.hpp"

using namespace vantage;

namespace {

constexpr float kHit = -std::numeric_limits<float>::infinity();

// The sample mountains as their height grid (make_mountains writes rows of shared vertices).
geometry::HeightField mountains_field() {
  geometry::MountainParams mp;
  mp.triangles = 60'000;
  mp.size_x_m = mp.size_y_m = 1200.0;
  mp.relief_m = 300.0;
  mp.feature_size_m = 500.0;
  const auto m = geometry::make_mountains(mp);
  int nx = 1;
  while (nx < static_cast<int>(m.vertices.size()) && m.vertices[nx].y() == m.vertices[0].y()) ++nx;
  geometry::HeightField f;
  f.nx = nx;
  f.ny = static_cast<int>(m.vertices.size()) / nx;
  f.dx = f.dy = m.vertices[1].x() - m.vertices[0].x();
  f.x0 = m.vertices[0].x(), f.y0 = m.vertices[0].y();
  for (const auto& v : m.vertices) f.z.push_back(static_cast<float>(v.z()));
  return f;
}

// `n` × `n` cameras on a lattice over the field, `agl_m` over the terrain under each.
std::vector<Vec3> lattice_cameras(const scene::Scene& s, int n, double agl_m) {
  const Aabb3 b = s.bounds();
  std::vector<Vec3> cams;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x = b.min.x() + (i + 0.5) * (b.max.x() - b.min.x()) / n;
      const double y = b.min.y() + (j + 0.5) * (b.max.y() - b.min.y()) / n;
      const auto top = s.top_surface(x, y);
      if (top) cams.emplace_back(x, y, top->position.z() + agl_m);
    }
  return cams;
}

struct RayAgreement {
  std::uint64_t rays = 0, hidden = 0, differ = 0, differ_not_grazing = 0;
};

// Every ray the kernel traces, through Embree and through the height field.
RayAgreement compare_rays(const scene::Scene& s, const coverage::VisibilityKernel& kernel, const std::vector<Vec3>& cams) {
  const auto rec = kernel.record_rays(cams);
  const auto* hf = s.height_field_occluder();
  RayAgreement a;
  for (std::size_t p = 0; p < rec.packets.size(); ++p) {
    scene::RayPacket16 e = rec.packets[p], h = rec.packets[p];
    s.occluded16(rec.masks[p], e, true);
    hf->occluded16(rec.masks[p], h);
    for (int k = 0; k < 16; ++k) {
      if (rec.masks[p].valid[k] == 0) continue;
      ++a.rays;
      a.hidden += e.tfar[k] == kHit;
      if ((e.tfar[k] == kHit) == (h.tfar[k] == kHit)) continue;
      ++a.differ;
      const auto& r = rec.packets[p];
      const double c = hf->min_clearance(Vec3(r.org_x[k], r.org_y[k], r.org_z[k]), Vec3(r.dir_x[k], r.dir_y[k], r.dir_z[k]),
                                         r.tnear[k], r.tfar[k]);
      a.differ_not_grazing += std::abs(c) < 1e-3 ? 0 : 1;
    }
  }
  return a;
}

// The audit's kernel pass and metrics both ways (what coverage.json and coverage.tif are written
// from): identical per-sample results and metrics.
// The walk kernel both ways: rays its quick slope test leaves open walked (walk_from_cells = 0,
// as on a large DEM) and handed to Embree (the default on these small ones).
void expect_same_audit(const scene::Scene& s, const coverage::Target& target, const std::vector<Vec3>& cams,
                       const coverage::VisibilityOptions& vo, bool expect_holes = true);
void expect_same_audit_once(const scene::Scene& s, const coverage::Target& target, const std::vector<Vec3>& cams,
                            const coverage::VisibilityOptions& vo, bool expect_holes) {
  coverage::VisibilityOptions ho = vo, eo = vo;
  ho.height_field_walk = true;
  eo.height_field_walk = false;
  const auto hr = coverage::VisibilityKernel(s, target, ho).accumulate(cams);
  const auto er = coverage::VisibilityKernel(s, target, eo).accumulate(cams);
  EXPECT_EQ(hr.count, er.count);
  EXPECT_EQ(hr.first_camera, er.first_camera);
  EXPECT_EQ(hr.best_range_m, er.best_range_m);
  EXPECT_EQ(hr.best_gsd_cm, er.best_gsd_cm);
  EXPECT_EQ(hr.camera_seen, er.camera_seen);
  EXPECT_EQ(hr.camera_unique_area_m2, er.camera_unique_area_m2);
  EXPECT_EQ(hr.rays_cast, er.rays_cast);
  const auto hm = coverage::compute_metrics(target, hr), em = coverage::compute_metrics(target, er);
  EXPECT_EQ(hm.coverage, em.coverage);
  EXPECT_EQ(hm.covered_area_m2, em.covered_area_m2);
  EXPECT_EQ(hm.multiplicity_histogram_m2, em.multiplicity_histogram_m2);
  EXPECT_EQ(hm.gsd_mean_cm, em.gsd_mean_cm);
  EXPECT_EQ(hm.hole_count, em.hole_count);
  // The audit really has occlusion to agree on: some samples in a cone stay hidden.
  if (expect_holes) {
    EXPECT_LT(hm.coverage, 1.0);
  }
  EXPECT_GT(hm.coverage, 0.0);
}

void expect_same_audit(const scene::Scene& s, const coverage::Target& target, const std::vector<Vec3>& cams,
                       const coverage::VisibilityOptions& vo, bool expect_holes) {
  coverage::VisibilityOptions walked = vo;
  walked.walk_from_cells = 0;
  expect_same_audit_once(s, target, cams, walked, expect_holes);
  coverage::VisibilityOptions handed = vo;
  handed.walk_from_cells = std::size_t{1} << 40;
  expect_same_audit_once(s, target, cams, handed, expect_holes);
}

}  // namespace

TEST(HeightFieldVisibility, KernelUsesTheHeightFieldOnPureDemsUnlessTurnedOff) {
  scene::Scene s;
  s.add_height_field(mountains_field());
  s.commit();
  const auto target = coverage::build_raster_target(s, coverage::SamplingOptions{});
  coverage::VisibilityOptions vo;
  EXPECT_TRUE(coverage::VisibilityKernel(s, target, vo).uses_height_field());
  vo.height_field_walk = false;
  EXPECT_FALSE(coverage::VisibilityKernel(s, target, vo).uses_height_field());
}

TEST(HeightFieldVisibility, SampleMountainsAgreeRayByRayAndAuditIsIdentical) {
  scene::Scene s;
  s.add_height_field(mountains_field());
  s.commit();
  coverage::SamplingOptions so;
  so.resolution_m = 4.0;
  const auto target = coverage::build_raster_target(s, so);
  const auto cams = lattice_cameras(s, 10, 60.0);
  ASSERT_EQ(cams.size(), 100u);
  coverage::VisibilityOptions vo;
  vo.cone.fov_deg = 100.0;  // wide: long grazing rays over ridges
  const coverage::VisibilityKernel kernel(s, target, vo);
  const RayAgreement a = compare_rays(s, kernel, cams);
  EXPECT_GT(a.rays, 20'000u);
  EXPECT_GT(a.hidden, a.rays / 100);  // ridges hide a real share
  EXPECT_EQ(a.differ_not_grazing, 0u);
  EXPECT_EQ(a.differ, 0u) << "grazing disagreements (|clearance| < 1 mm)";
  expect_same_audit(s, target, cams, vo);
}

// Every DEM of the shared terrain folder (GeoTIFF and ASCII grid, metres and degrees warped to
// UTM): a window of up to 120 × 120 cells around its centre at the DEM's own resolution, 200
// cameras 15 cells over the terrain with a 90° cone (some 700 rays each, real occlusion on
// every one); every ray agrees with Embree apart from grazing ones (counted and printed), and
// the audit's results are identical.
TEST(HeightFieldVisibility, SharedTerrainDemsAgreeRayByRay) {
  const std::filesystem::path dir = std::string(VANTAGE_SHARED_DATA) + "/terrain";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "shared data absent: " << dir;
  std::vector<std::filesystem::path> dems;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".tif" || e.path().extension() == ".asc") dems.push_back(e.path());
  std::sort(dems.begin(), dems.end());
  ASSERT_FALSE(dems.empty());
  std::uint64_t hidden = 0;
  for (const auto& path : dems) {
    SCOPED_TRACE(path.filename().string());
    io::Dem dem = io::load_dem(path.string());
    const double cell = dem.grid.cell_x_m;
    scene::Scene s;
    s.add_height_field(std::move(dem.heights));
    s.commit();
    ASSERT_NE(s.height_field_occluder(), nullptr);
    const Aabb3 b = s.bounds();
    const Vec3 c = 0.5 * (b.min + b.max);
    const double half = std::min(60.0 * cell, 0.4 * std::min(b.max.x() - b.min.x(), b.max.y() - b.min.y()));
    coverage::SamplingOptions so;
    so.resolution_m = cell;
    so.area = geometry::rectangle(c.head<2>() - Vec2(half, half), c.head<2>() + Vec2(half, half));
    const auto target = coverage::build_raster_target(s, so);
    std::vector<Vec3> cams;
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 20; ++i) {
        const double x = c.x() - half + (i + 0.5) * (2 * half / 20), y = c.y() - half + (j + 0.5) * (2 * half / 10);
        const auto top = s.top_surface(x, y);
        if (top) cams.emplace_back(x, y, top->position.z() + 15.0 * cell);
      }
    EXPECT_GE(cams.size(), 190u);
    coverage::VisibilityOptions vo;
    vo.cone.fov_deg = 90.0;
    vo.height_field_walk = false;
    const coverage::VisibilityKernel kernel(s, target, vo);
    const RayAgreement a = compare_rays(s, kernel, cams);
    EXPECT_GT(a.rays, 50'000u);
    hidden += a.hidden;
    EXPECT_EQ(a.differ_not_grazing, 0u);
    std::printf("%s: %zu cameras, %llu rays, %llu hidden, %llu differ (all grazing, clearance < 1 mm)\n",
                path.filename().c_str(), cams.size(), static_cast<unsigned long long>(a.rays),
                static_cast<unsigned long long>(a.hidden), static_cast<unsigned long long>(a.differ));
    // The cones overlap: every sample is seen by some camera, so no hole is expected.
    if (a.differ == 0) expect_same_audit(s, target, cams, vo, false);
  }
  EXPECT_GT(hidden, 1000u);  // real occlusion to agree on (St Helens' crater, most of it)
}

// Whether a camera is under the terrain: on a pure DEM the grid's own triangle answers, the
// scene within 1 cm of it. Both kernels must say the same at random points above, under, just
// above and just under the surface (2 mm either side: the scene's own query decides there), and
// off the grid (no surface: not under it).
TEST(HeightFieldVisibility, CamerasUnderTheTerrainAreFoundWithoutTheScene) {
  scene::Scene s;
  s.add_height_field(mountains_field());
  s.commit();
  const auto target = coverage::build_raster_target(s, coverage::SamplingOptions{});
  coverage::VisibilityOptions vo;
  const coverage::VisibilityKernel walk(s, target, vo);
  vo.height_field_walk = false;
  const coverage::VisibilityKernel embree(s, target, vo);
  ASSERT_TRUE(walk.uses_height_field());
  const Aabb3 b = s.bounds();
  Rng rng(7);
  int under = 0, over = 0;
  for (int n = 0; n < 400; ++n) {
    const double x = rng.uniform(b.min.x(), b.max.x()), y = rng.uniform(b.min.y(), b.max.y());
    const auto top = s.top_surface(x, y);
    ASSERT_TRUE(top.has_value());
    const double offsets[] = {-30.0, 40.0, 0.002, -0.002, rng.uniform(-1.0, 1.0)};
    for (const double dz : offsets) {
      const Vec3 c(x, y, top->position.z() + dz);
      const bool w = walk.below_surface(c), e = embree.below_surface(c);
      EXPECT_EQ(w, e) << "dz " << dz;
      EXPECT_EQ(w, dz < 0.0) << "dz " << dz;
      (w ? under : over) += 1;
    }
  }
  EXPECT_GT(under, 700);
  EXPECT_GT(over, 700);
  EXPECT_FALSE(walk.below_surface(Vec3(b.max.x() + 50.0, b.max.y() + 50.0, b.min.z() - 100.0)));
}

// A washboard whose creases run along every cell's diagonal (z = A·tri(x/dx + y/dy), flanks of
// slope A·√2/dx = 2.1): the audit's samples sit at the cell centres, on those creases, and each
// ray starts at its sample lifted 1 cm along the normal of one flank. In a valley that start is
// under the other, steeper flank, so the ray meets it at once; on a ridge it is above both.
// With a narrow cone every ray rises faster (≥ 3.7) than any flank, so only the start decides:
// the kernel's quick test must not take a valley start for one above the surface. Embree
// decides every ray the long way; the audits must be identical, the valleys hidden.
TEST(HeightFieldVisibility, RayStartsUnderAValleyFlankAreHidden) {
  geometry::HeightField f;
  f.nx = 121, f.ny = 121, f.dx = f.dy = 1.0, f.x0 = 402000.0, f.y0 = 5110000.0;
  for (int j = 0; j < f.ny; ++j)
    for (int i = 0; i < f.nx; ++i) f.z.push_back(static_cast<float>(900.0 + ((i + j) % 2 == 0 ? 0.0 : 1.5)));
  scene::Scene s;
  s.add_height_field(f);
  s.commit();
  coverage::SamplingOptions so;
  so.frame = coverage::RasterFrame{f.x0, f.y0, f.dx, f.nx - 1, f.ny - 1};  // cell centres
  const auto target = coverage::build_raster_target(s, so);
  const auto cams = lattice_cameras(s, 6, 40.0);
  coverage::VisibilityOptions vo;
  vo.cone.fov_deg = 30.0;
  expect_same_audit(s, target, cams, vo);
  // About half the samples in the cones (the valley ones) are hidden.
  const auto r = coverage::VisibilityKernel(s, target, vo).accumulate(cams);
  std::size_t in_cones = 0, seen = 0;
  for (std::size_t k = 0; k < target.size(); ++k) {
    bool in = false;
    for (const auto& c : cams) in = in || vo.cone.contains(c, Vec3(target.x[k], target.y[k], target.z[k]));
    in_cones += in;
    seen += r.count[k] > 0;
  }
  ASSERT_GT(in_cones, 1000u);
  EXPECT_GT(seen, in_cones / 4);
  EXPECT_LT(seen, in_cones * 3 / 4);
}

namespace {

// Closed boxes standing on the terrain (their floor 5 m under the ground under their centre, so
// that they sit in the slope), `n` × `n` of them over the field.
geometry::TriangleMesh boxes_on(const scene::Scene& ground, int n, double size_m, double height_m) {
  geometry::TriangleMesh m;
  const Aabb3 b = ground.bounds();
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double cx = b.min.x() + (i + 0.5) * (b.max.x() - b.min.x()) / n;
      const double cy = b.min.y() + (j + 0.3) * (b.max.y() - b.min.y()) / n;
      const auto top = ground.top_surface(cx, cy);
      if (!top) continue;
      const double z0 = top->position.z() - 5.0, z1 = top->position.z() + height_m, h = 0.5 * size_m;
      const auto v0 = static_cast<std::uint32_t>(m.vertices.size());
      for (int k = 0; k < 8; ++k)
        m.vertices.emplace_back(cx + ((k & 1) ? h : -h), cy + ((k & 2) ? h : -h), (k & 4) ? z1 : z0);
      const std::uint32_t f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                      {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
      for (const auto& t : f) m.triangles.push_back({v0 + t[0], v0 + t[1], v0 + t[2]});
    }
  return m;
}

}  // namespace

// Buildings on terrain: the walk answers the DEM, Embree the meshes alone, and a ray is occluded
// when either says so. Every ray of the audit must agree with Embree over the whole scene
// (grazing ones apart), the audit must be identical, and the buildings must hide something the
// bare terrain does not.
TEST(HeightFieldVisibility, BuildingsOnTerrainAgreeWithEmbreeOverTheWholeScene) {
  const geometry::HeightField field = mountains_field();
  scene::Scene bare;
  bare.add_height_field(field);
  bare.commit();
  scene::Scene s;
  s.add_height_field(field);
  s.add_mesh(boxes_on(bare, 8, 40.0, 35.0));
  s.commit();
  ASSERT_EQ(s.height_field_occluder(), nullptr);
  const auto* terrain = s.terrain_occluder();
  ASSERT_NE(terrain, nullptr);
  coverage::SamplingOptions so;
  so.resolution_m = 6.0;
  const auto target = coverage::build_raster_target(s, so);
  const auto cams = lattice_cameras(bare, 8, 60.0);
  coverage::VisibilityOptions vo;
  vo.cone.fov_deg = 100.0;
  const coverage::VisibilityKernel kernel(s, target, vo);
  EXPECT_TRUE(kernel.uses_height_field());
  // Ray by ray: meshes then terrain, against the whole scene.
  const auto rec = kernel.record_rays(cams);
  std::uint64_t rays = 0, hidden = 0, differ = 0;
  for (std::size_t p = 0; p < rec.packets.size(); ++p) {
    scene::RayPacket16 e = rec.packets[p], h = rec.packets[p];
    s.occluded16(rec.masks[p], e, true);
    s.occluded16_meshes(rec.masks[p], h, true);
    scene::PacketMask16 rest = rec.masks[p];
    for (int k = 0; k < 16; ++k)
      if (h.tfar[k] == kHit) rest.valid[k] = 0;
    terrain->occluded16(rest, h);
    for (int k = 0; k < 16; ++k) {
      if (rec.masks[p].valid[k] == 0) continue;
      ++rays;
      hidden += e.tfar[k] == kHit;
      differ += (e.tfar[k] == kHit) != (h.tfar[k] == kHit);
    }
  }
  EXPECT_GT(rays, 20'000u);
  EXPECT_GT(hidden, rays / 50);
  EXPECT_EQ(differ, 0u);
  expect_same_audit(s, target, cams, vo);
  // The boxes hide ground the bare terrain shows: covered share lower than over the bare DEM
  // (its own target: the samples on the roofs are not in the bare one).
  const auto bare_target = coverage::build_raster_target(bare, so);
  const auto with = coverage::compute_metrics(target, kernel.accumulate(cams));
  const auto without = coverage::compute_metrics(bare_target, coverage::VisibilityKernel(bare, bare_target, vo).accumulate(cams));
  EXPECT_LT(with.coverage, without.coverage - 0.005);
}
