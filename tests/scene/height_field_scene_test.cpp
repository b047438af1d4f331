// A DEM in the scene (Embree grid tiles, triangles where a tile has nodata) against the same
// terrain given as an ordinary triangle mesh.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "vantage/core/rng.hpp"
#include "vantage/coverage/sampling.hpp"
#include "vantage/coverage/visibility.hpp"
#include "vantage/geometry/height_field.hpp"
#include "vantage/scene/scene.hpp"

using namespace vantage;

namespace {

/// Embree's grid splits the quad (i,j), (i+1,j), (i+1,j+1), (i,j+1) along (i+1,j)–(i,j+1): it
/// intersects a grid cell as the quad v0 v1 v2 v3 in that order, and Embree quads are the
/// triangles (v0, v1, v3) and (v2, v3, v1) (Embree API docs, RTC_GEOMETRY_TYPE_QUAD). The test
/// GridCellsSplitAlongTheSouthEastToNorthWestDiagonal measures it.
geometry::TriangleMesh triangulate(const geometry::HeightField& f) {
  geometry::TriangleMesh m;
  for (int j = 0; j + 1 < f.ny; ++j)
    for (int i = 0; i + 1 < f.nx; ++i) {
      if (!(f.valid(i, j) && f.valid(i + 1, j) && f.valid(i + 1, j + 1) && f.valid(i, j + 1))) continue;
      const auto base = static_cast<std::uint32_t>(m.vertices.size());
      m.vertices.push_back(f.point(i, j));
      m.vertices.push_back(f.point(i + 1, j));
      m.vertices.push_back(f.point(i + 1, j + 1));
      m.vertices.push_back(f.point(i, j + 1));
      m.triangles.push_back({base, base + 1, base + 3});
      m.triangles.push_back({base + 2, base + 3, base + 1});
    }
  return m;
}

geometry::HeightField flat_field(int nx, int ny, double dx, float z = 0.0f) {
  geometry::HeightField f;
  f.nx = nx;
  f.ny = ny;
  f.dx = f.dy = dx;
  f.z.assign(static_cast<std::size_t>(nx) * ny, z);
  return f;
}

float& at(geometry::HeightField& f, int i, int j) { return f.z[static_cast<std::size_t>(j) * f.nx + i]; }

double top_z(const scene::Scene& s, double x, double y) {
  const auto hit = s.top_surface(x, y);
  return hit ? hit->position.z() : NAN;
}

/// Rolling terrain with ridges high enough to hide valleys from cameras 25 m up: the audit
/// comparison then has real occlusion to agree on.
geometry::HeightField ridged_field(int n, double dx, std::uint32_t seed) {
  geometry::HeightField f = flat_field(n, n, dx);
  f.x0 = 500000.0;  // UTM-like magnitudes, so the scene origin shift is exercised too
  f.y0 = 5100000.0;
  Rng rng(seed);
  const double p1 = rng.uniform(0.0, 2.0 * M_PI), p2 = rng.uniform(0.0, 2.0 * M_PI), p3 = rng.uniform(0.0, 2.0 * M_PI);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x = i * dx, y = j * dx;
      at(f, i, j) = static_cast<float>(800.0 + 12.0 * std::sin(x / 9.0 + p1) * std::cos(y / 13.0 + p2) +
                                       6.0 * std::sin((x + y) / 5.0 + p3));
    }
  return f;
}

}  // namespace

TEST(HeightFieldScene, GridCellsSplitAlongTheSouthEastToNorthWestDiagonal) {
  // One non-planar cell: only the north-east corner is raised.
  auto f = flat_field(2, 2, 1.0);
  at(f, 1, 1) = 4.0f;
  scene::Scene s;
  s.add_height_field(f);
  s.commit();
  // Split (0,0)–(1,1) would give 2 at the centre and 3 at (0.75, 0.75); the other diagonal
  // gives 0 and 2 (the plane z = 4(x + y − 1) of the north-east triangle).
  EXPECT_NEAR(top_z(s, 0.5, 0.5), 0.0, 1e-4);
  EXPECT_NEAR(top_z(s, 0.75, 0.75), 2.0, 1e-4);
  EXPECT_NEAR(top_z(s, 0.25, 0.25), 0.0, 1e-4);
}

TEST(HeightFieldScene, NodataTilesUseTheSameDiagonalAsGridTiles) {
  // Two tiles of 64 cells in x; a nodata sample in the east tile turns it into triangles. The
  // same non-planar cell in both tiles must give the same surface.
  auto f = flat_field(129, 3, 1.0);
  for (int tile : {0, 64}) at(f, tile + 11, 1) = 4.0f;  // cell (tile+10, 0)'s north-east corner
  at(f, 120, 2) = NAN;
  scene::Scene s;
  s.add_height_field(f);
  s.commit();
  for (double u : {0.25, 0.5, 0.75, 0.9}) {
    const double grid = top_z(s, 10 + u, u), tris = top_z(s, 74 + u, u);
    EXPECT_NEAR(grid, tris, 1e-4) << "u = " << u;
  }
  // The clearance query (Embree point query over the same cells) sees the same surface: a point
  // above the raised corner's cell is as far from the grid tile as from the triangle tile.
  const double cg = s.clearance(Vec3(10.6, 0.6, 3.0), 10.0), ct = s.clearance(Vec3(74.6, 0.6, 3.0), 10.0);
  EXPECT_NEAR(cg, ct, 1e-4);
  // Exact answer: the north-east triangle's plane 4x + 4y − z − 4 = 0 in cell coordinates.
  EXPECT_NEAR(cg, std::abs(4 * 0.6 + 4 * 0.6 - 3.0 - 4.0) / std::sqrt(33.0), 1e-4);
  // Around the nodata sample there is no surface at all.
  EXPECT_TRUE(std::isnan(top_z(s, 119.5, 1.5)));
  EXPECT_TRUE(std::isnan(top_z(s, 120.5, 1.5)));
  EXPECT_FALSE(std::isnan(top_z(s, 118.5, 1.5)));
}

TEST(HeightFieldScene, TopSurfaceAtSamplesIsTheirHeight) {
  auto f = ridged_field(150, 2.0, 7);
  for (int j = 40; j < 44; ++j)
    for (int i = 90; i < 97; ++i) at(f, i, j) = NAN;
  scene::Scene s;
  s.add_height_field(f);
  s.commit();
  // The 7 × 4 nodata samples touch 8 × 5 cells, which have no triangles.
  EXPECT_EQ(s.triangle_count(), 2u * (149 * 149 - 8 * 5));
  std::size_t checked = 0;
  for (int j = 1; j < f.ny - 1; j += 3)
    for (int i = 1; i < f.nx - 1; i += 3) {
      if (!f.valid(i, j)) continue;
      EXPECT_NEAR(top_z(s, f.x0 + i * f.dx, f.y0 + j * f.dy), f.at(i, j), 2e-3) << i << "," << j;
      ++checked;
    }
  EXPECT_GT(checked, 2000u);
}

TEST(HeightFieldScene, DemAuditAgreesWithTheTriangulatedMesh) {
  // 199 × 199 cells: four tile columns and rows (64, 64, 64, 7 cells), one of them turned into
  // triangles by a nodata speck.
  auto f = ridged_field(200, 1.0, 11);
  at(f, 150, 30) = NAN;
  scene::Scene dem_scene, mesh_scene;
  dem_scene.add_height_field(f);
  dem_scene.commit();
  mesh_scene.add_mesh(triangulate(f));
  mesh_scene.commit();
  ASSERT_EQ(dem_scene.triangle_count(), mesh_scene.triangle_count());
  ASSERT_TRUE(dem_scene.origin().isApprox(mesh_scene.origin()));

  // The same target frame: one sample per DEM cell centre. Those are all vertices of the
  // surface; the mesh scene's vertical rays miss some on the rim (Embree's edge tests on an
  // open boundary), the DEM scene answers there from the heights, so it has a superset.
  coverage::SamplingOptions so;
  so.frame = coverage::RasterFrame{f.x0 - 0.5 * f.dx, f.y0 - 0.5 * f.dy, f.dx, f.nx, f.ny};
  const auto td = coverage::build_raster_target(dem_scene, so);
  const auto tm = coverage::build_raster_target(mesh_scene, so);
  EXPECT_EQ(td.size(), static_cast<std::size_t>(f.nx) * f.ny - 1);  // all but the nodata sample
  std::size_t rim_only = 0;
  for (std::size_t c = 0; c < td.cell_state.size(); ++c) {
    const int i = static_cast<int>(c % f.nx), j = static_cast<int>(c / f.nx);
    if (tm.cell_state[c] == coverage::CellState::kTarget) {
      ASSERT_EQ(td.cell_state[c], coverage::CellState::kTarget) << i << "," << j;
      ASSERT_NEAR(td.z[td.cell_sample[c]], tm.z[tm.cell_sample[c]], 1e-3) << i << "," << j;
    } else if (td.cell_state[c] == coverage::CellState::kTarget) {
      const bool rim = i == 0 || j == 0 || i == f.nx - 1 || j == f.ny - 1 || (std::abs(i - 150) <= 1 && std::abs(j - 30) <= 1);
      EXPECT_TRUE(rim) << i << "," << j;
      ++rim_only;
    }
  }
  std::printf("%zu rim samples only the DEM scene has\n", rim_only);

  // 16 cameras 25 m above the terrain under them, a 90° cone: footprints of 25–45 m radius
  // that overlap and look across the ridges.
  std::vector<Vec3> cams;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      const double x = f.x0 + 25 + 50 * i, y = f.y0 + 25 + 50 * j;
      cams.emplace_back(x, y, top_z(dem_scene, x, y) + 25.0);
    }
  coverage::VisibilityOptions vo;
  // Both kernels on the DEM's target: the same samples, normals and rays; only the scene differs.
  const coverage::VisibilityKernel kd(dem_scene, td, vo), km(mesh_scene, td, vo);
  const auto rd = kd.accumulate(cams), rm = km.accumulate(cams);
  EXPECT_EQ(rd.rays_cast, rm.rays_cast);  // same samples, normals and cameras: same rays
  std::size_t seen_d = 0, seen_m = 0, differ = 0, hidden = 0;
  for (std::size_t k = 0; k < td.size(); ++k) {
    seen_d += rd.count[k] > 0;
    seen_m += rm.count[k] > 0;
    differ += rd.count[k] != rm.count[k];
  }
  for (auto c : rd.camera_seen) hidden += c;
  hidden = rd.rays_cast - hidden;
  const double n = static_cast<double>(td.size());
  std::printf("dem %zu seen, mesh %zu seen, %zu counts differ, %zu rays occluded, of %zu samples\n", seen_d, seen_m, differ,
              hidden, td.size());
  // The terrain really occludes (otherwise agreement would be trivial) ...
  EXPECT_GT(static_cast<double>(hidden), 0.04 * static_cast<double>(rd.rays_cast));  // measured: 5.9 %
  // ... and both scenes hold the same triangles in the same float frame; only the two
  // intersectors' rounding differs, which flips rays grazing an edge to within ~1e-5 m.
  EXPECT_NEAR(static_cast<double>(seen_d) / n, static_cast<double>(seen_m) / n, 1e-3);
  EXPECT_LE(static_cast<double>(differ), 1e-3 * n);
}
