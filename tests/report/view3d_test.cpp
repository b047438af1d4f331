// The 3D view's scene: the buffer decoded here by its documented layout and compared to the
// mesh, the decimation's budget and area, and the raster's merged cells keeping their holes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>

#include "support/scenes.hpp"
#include "vantage/report/view3d.hpp"

using namespace vantage;
namespace vt = vantage::testing;
using report::View3dSurface;

namespace {

template <class T>
T read_le(const std::string& b, std::size_t at) {
  T v{};
  for (std::size_t k = 0; k < sizeof(T); ++k) v |= static_cast<T>(static_cast<unsigned char>(b.at(at + k))) << (8 * k);
  return v;
}

double mesh_area(const geometry::TriangleMesh& m) {
  double a = 0.0;
  for (const auto& t : m.triangles) a += 0.5 * geometry::twice_area(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]);
  return a;
}

// A raster target of nx × ny cells of `r` metres at height z, every cell a sample.
coverage::Target raster(int nx, int ny, double r, double z) {
  coverage::Target t;
  t.nx = nx, t.ny = ny, t.resolution_m = r, t.x0 = 100.0, t.y0 = -50.0;
  t.cell_state.assign(static_cast<std::size_t>(nx) * ny, coverage::CellState::kTarget);
  t.cell_sample.assign(t.cell_state.size(), -1);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const Vec2 c = t.cell_centre(i, j);
      t.cell_sample[static_cast<std::size_t>(j) * nx + i] = static_cast<std::int32_t>(t.size());
      t.add_sample(Vec3(c.x(), c.y(), z), Vec3::UnitZ(), r * r);
      t.cell.back() = j * nx + i;
    }
  return t;
}

}  // namespace

TEST(View3dBuffer, DecodesToTheMeshItWasMadeFrom) {
  View3dSurface s;
  vt::add_box(s.mesh, Vec3(-12.5, 3.0, 0.0), Vec3(40.0, 21.0, 17.25));
  for (std::size_t f = 0; f < s.mesh.triangles.size(); ++f) {
    s.count.push_back(f == 3 ? View3dSurface::kNeutral : static_cast<std::uint16_t>(f));
    s.gsd_cm.push_back(f % 4 == 0 ? std::numeric_limits<float>::infinity() : 1.5f + 0.37f * static_cast<float>(f));
  }
  const report::View3dBuffer b = report::encode_view3d_surface(s);
  ASSERT_EQ(b.vertices, s.mesh.vertices.size());
  ASSERT_EQ(b.faces, s.mesh.triangles.size());
  EXPECT_EQ(b.index_offset % 4, 0u);
  EXPECT_EQ(b.gsd_offset % 4, 0u);
  EXPECT_EQ(b.bytes.size() % 4, 0u);
  for (std::size_t v = 0; v < b.vertices; ++v)
    for (int k = 0; k < 3; ++k) {
      const double p = b.origin[k] + read_le<std::uint16_t>(b.bytes, 6 * v + 2 * k) * b.step[k];
      EXPECT_NEAR(p, s.mesh.vertices[v][k], 0.5 * b.step[k] + 1e-9) << v << " " << k;
    }
  // The box spans 52.5 m in x: quantisation steps under a millimetre.
  EXPECT_LT(b.step.x(), 1e-3);
  for (std::size_t f = 0; f < b.faces; ++f) {
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(read_le<std::uint32_t>(b.bytes, b.index_offset + 12 * f + 4 * k), s.mesh.triangles[f][k]);
    EXPECT_EQ(read_le<std::uint16_t>(b.bytes, b.count_offset + 2 * f), s.count[f]);
    const std::uint16_t g = read_le<std::uint16_t>(b.bytes, b.gsd_offset + 2 * f);
    if (std::isfinite(s.gsd_cm[f])) EXPECT_NEAR(g / 10.0, s.gsd_cm[f], 0.05);
    else EXPECT_EQ(g, 0xFFFF);
  }
}

TEST(View3dBuffer, AFlatAxisGetsStepZeroAndDecodesExactly) {
  View3dSurface s;
  s.mesh = vt::plane_mesh(-5.0, 10.0, 40.0, 3, 12.25);
  s.count.assign(s.mesh.triangles.size(), 1);
  s.gsd_cm.assign(s.mesh.triangles.size(), 2.0f);
  const report::View3dBuffer b = report::encode_view3d_surface(s);
  EXPECT_EQ(b.step.z(), 0.0);  // not 1 m a step: the page sizes the scene from origin and step
  EXPECT_DOUBLE_EQ(b.origin.z(), 12.25);
  EXPECT_NEAR(b.step.x() * 65535.0, 40.0, 1e-9);
  for (std::size_t v = 0; v < b.vertices; ++v) EXPECT_EQ(read_le<std::uint16_t>(b.bytes, 6 * v + 4), 0);
}

TEST(View3dDecimation, MeetsTheBudgetAndKeepsTheArea) {
  // A 100 m plane of 80 000 triangles with a 20 m box on it.
  geometry::TriangleMesh m = vt::plane_mesh(0.0, 0.0, 100.0, 200);
  vt::add_box(m, Vec3(30.0, 30.0, 0.0), Vec3(50.0, 50.0, 20.0));
  const double area = mesh_area(m);
  for (std::size_t budget : {20000u, 5000u}) {
    const report::DecimatedMesh d = report::decimate_to_budget(m, budget);
    EXPECT_LE(d.mesh.triangles.size(), budget);
    EXPECT_GT(d.mesh.triangles.size(), budget / 4) << "far below the budget: too coarse";
    EXPECT_GT(d.cell_m, 0.0);
    ASSERT_EQ(d.source_face.size(), d.mesh.triangles.size());
    for (std::size_t f : d.source_face) EXPECT_LT(f, m.triangles.size());
    EXPECT_NEAR(mesh_area(d.mesh), area, 0.08 * area) << budget;
  }
  // Within budget: unchanged.
  const report::DecimatedMesh same = report::decimate_to_budget(m, m.triangles.size());
  EXPECT_EQ(same.cell_m, 0.0);
  EXPECT_EQ(same.mesh.triangles, m.triangles);
}

TEST(View3dSurface, MergedRasterCellsKeepTheirHoles) {
  site::Site site;  // no mesh: the cells are the whole surface
  const coverage::Target t = raster(40, 30, 2.0, 7.5);
  coverage::CoverageResult r;
  r.count.assign(t.size(), 3);
  r.best_gsd_cm.assign(t.size(), 2.0f);
  r.count[static_cast<std::size_t>(t.cell_sample[17 * 40 + 22])] = 0;  // one unseen cell
  // Unmerged: two triangles per cell, one never-seen cell's two faces.
  const View3dSurface full = report::view3d_surface(site, t, r, nullptr);
  EXPECT_EQ(full.mesh.triangles.size(), 2 * t.size());
  EXPECT_EQ(std::count(full.count.begin(), full.count.end(), 0), 2);
  EXPECT_TRUE(full.decimation.empty());
  EXPECT_NEAR(mesh_area(full.mesh), 40 * 30 * 4.0, 1e-6);
  // A budget of 200 triangles: cells merged 4 × 4 (10 × 8 merged cells, the last row short).
  const View3dSurface merged = report::view3d_surface(site, t, r, nullptr, 200);
  EXPECT_LE(merged.mesh.triangles.size(), 200u);
  EXPECT_EQ(merged.mesh.triangles.size(), 2u * 10 * 8);
  EXPECT_EQ(std::count(merged.count.begin(), merged.count.end(), 0), 2) << "the hole disappeared";
  EXPECT_EQ(std::count(merged.count.begin(), merged.count.end(), 3), 2 * 10 * 8 - 2);
  EXPECT_NE(merged.decimation.find("4 x 4"), std::string::npos) << merged.decimation;
  for (const Vec3& v : merged.mesh.vertices) EXPECT_DOUBLE_EQ(v.z(), 7.5);
  // The merged cells cover the raster's extent, the last row cut at its edge.
  EXPECT_NEAR(mesh_area(merged.mesh), 40 * 30 * 4.0, 1e-6);
}

TEST(View3dPage, WithoutThreeJsNoPageAndANote) {
  site::Site site;
  const coverage::Target t = raster(4, 4, 1.0, 0.0);
  coverage::CoverageResult r;
  r.count.assign(t.size(), 1);
  report::View3dInput in;
  in.site = &site, in.target = &t, in.result = &r;
  in.three_js_dir = "/nonexistent/three";
  const std::string dir = vt::temp_dir("view3d_no_three");
  const std::string note = report::write_view3d_html(dir + "/view3d.html", in);
  EXPECT_NE(note.find("three.js is not installed"), std::string::npos) << note;
  EXPECT_NE(note.find("libjs-three"), std::string::npos) << note;
  EXPECT_FALSE(std::filesystem::exists(dir + "/view3d.html"));
}

TEST(View3dBuffer, RevisitAndReconstructabilitySectionsDecodeAndAreLeftOutWithout) {
  View3dSurface s;
  vt::add_box(s.mesh, Vec3(0.0, 0.0, 0.0), Vec3(10.0, 10.0, 5.0));
  const std::size_t faces = s.mesh.triangles.size();
  s.count.assign(faces, 2);
  s.gsd_cm.assign(faces, 1.0f);
  const std::size_t plain = report::encode_view3d_surface(s).bytes.size();
  for (std::size_t f = 0; f < faces; ++f) {
    s.revisit_bin.push_back(f == 1 ? View3dSurface::kNeutral : static_cast<std::uint16_t>(f % 8));
    s.recon_q.push_back(f % 5 == 0 ? std::numeric_limits<float>::quiet_NaN() : 0.25f * static_cast<float>(f));
  }
  const report::View3dBuffer b = report::encode_view3d_surface(s);
  ASSERT_TRUE(b.has_revisit && b.has_recon);
  EXPECT_EQ(b.revisit_offset, plain) << "the new sections come after the old ones, which keep their place";
  EXPECT_EQ(b.revisit_offset % 4, 0u);
  EXPECT_EQ(b.recon_offset % 4, 0u);
  EXPECT_EQ(b.bytes.size(), plain + 2 * ((2 * faces + 3) / 4 * 4));
  // q up to 0.25 (faces - 1) in 65 000 steps.
  EXPECT_NEAR(b.recon_unit, 0.25 * static_cast<double>(faces - 1) / 65000.0, 1e-9);
  for (std::size_t f = 0; f < faces; ++f) {
    EXPECT_EQ(read_le<std::uint16_t>(b.bytes, b.revisit_offset + 2 * f), s.revisit_bin[f]) << f;
    const std::uint16_t q = read_le<std::uint16_t>(b.bytes, b.recon_offset + 2 * f);
    if (std::isnan(s.recon_q[f])) EXPECT_EQ(q, 0xFFFF) << f;
    else EXPECT_NEAR(q * b.recon_unit, s.recon_q[f], 0.5 * b.recon_unit + 1e-9) << f;
  }
  // Without them the page's buffer is what it was.
  View3dSurface none = s;
  none.revisit_bin.clear(), none.recon_q.clear();
  const report::View3dBuffer n = report::encode_view3d_surface(none);
  EXPECT_FALSE(n.has_revisit || n.has_recon);
  EXPECT_EQ(n.bytes.size(), plain);
}

TEST(View3dSurface, MergedCellsShowTheWorstRevisitAndTheLeastQOfTheirCells) {
  site::Site site;
  const coverage::Target t = raster(40, 30, 2.0, 0.0);
  coverage::CoverageResult r;
  r.count.assign(t.size(), 3);
  r.best_gsd_cm.assign(t.size(), 2.0f);
  report::View3dLayers layers;
  layers.revisit_bin.assign(t.size(), 2);
  layers.recon_q.assign(t.size(), 1.5f);
  auto at = [&](int i, int j) { return static_cast<std::size_t>(t.cell_sample[static_cast<std::size_t>(j) * 40 + i]); };
  layers.revisit_bin[at(5, 6)] = 6;                                      // merged cell (1, 1)
  layers.revisit_bin[at(9, 2)] = 0;                                      // merged cell (2, 0): not seen over the horizon
  layers.recon_q[at(30, 20)] = 0.25f;                                    // merged cell (7, 5)
  layers.recon_q[at(13, 25)] = std::numeric_limits<float>::quiet_NaN();  // merged cell (3, 6): under 2 views
  // Unmerged: the cells' own values, two faces each.
  const View3dSurface full = report::view3d_surface(site, t, r, nullptr, report::kView3dMaxTriangles, &layers);
  ASSERT_EQ(full.revisit_bin.size(), full.count.size());
  ASSERT_EQ(full.recon_q.size(), full.count.size());
  EXPECT_EQ(full.revisit_bin[2 * at(5, 6)], 6);
  EXPECT_EQ(full.revisit_bin[2 * at(5, 6) + 1], 6);
  EXPECT_EQ(full.revisit_bin[2 * at(6, 6)], 2);
  EXPECT_FLOAT_EQ(full.recon_q[2 * at(30, 20)], 0.25f);
  EXPECT_TRUE(std::isnan(full.recon_q[2 * at(13, 25)]));
  // Merged 4 x 4 (10 x 8 merged cells): the merged cell holding each odd cell shows it.
  const View3dSurface m = report::view3d_surface(site, t, r, nullptr, 200, &layers);
  ASSERT_EQ(m.count.size(), 2u * 10 * 8);
  auto face = [](int i, int j) { return 2 * static_cast<std::size_t>(j * 10 + i); };
  EXPECT_EQ(m.revisit_bin[face(1, 1)], 6);
  EXPECT_EQ(m.revisit_bin[face(2, 0)], 0);
  EXPECT_EQ(m.revisit_bin[face(0, 0)], 2);
  EXPECT_EQ(std::count(m.revisit_bin.begin(), m.revisit_bin.end(), 2), 2 * (10 * 8 - 2));
  EXPECT_FLOAT_EQ(m.recon_q[face(7, 5)], 0.25f);
  EXPECT_TRUE(std::isnan(m.recon_q[face(3, 6)]));
  EXPECT_EQ(std::count(m.recon_q.begin(), m.recon_q.end(), 1.5f), 2 * (10 * 8 - 2));
}
