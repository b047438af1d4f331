// load_dem on DEMs the test writes (ESRI ASCII grids) and on the real DEMs of shared/data.
#include "vantage/io/dem.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "support/scenes.hpp"
#include "vantage/core/error.hpp"
#include "vantage/coverage/sampling.hpp"
#include "vantage/io/georeference.hpp"
#include "vantage/scene/scene.hpp"

using namespace vantage;
using vantage::testing::temp_dir;
namespace fs = std::filesystem;

namespace {

constexpr double kNoData = -9999.0;

/// Height of the synthetic DEM's cell (i, j), j counted from the south: a plane whose x and y
/// slopes differ, so a flipped or transposed read shows.
double synthetic_z(int i, int j) { return 100.0 + 3.0 * i + 7.0 * j; }

/// ESRI ASCII grid (GDAL's AAIGrid): `nx` × `ny` cells of `cell` m, lower-left corner (xll, yll),
/// rows written north first, as the format wants. Cells with nodata(i, j) get NODATA_value.
template <class NoData>
void write_asc(const std::string& path, int nx, int ny, double xll, double yll, double cell, NoData nodata) {
  std::ofstream out(path);
  out << "ncols " << nx << "\nnrows " << ny << "\nxllcorner " << xll << "\nyllcorner " << yll << "\ncellsize " << cell
      << "\nNODATA_value " << kNoData << "\n";
  for (int r = 0; r < ny; ++r) {
    const int j = ny - 1 - r;
    for (int i = 0; i < nx; ++i) out << (nodata(i, j) ? kNoData : synthetic_z(i, j)) << (i + 1 < nx ? " " : "\n");
  }
}

std::string shared_terrain(const std::string& name) { return std::string(VANTAGE_SHARED_DATA) + "/terrain/" + name; }

}  // namespace

TEST(Dem, AsciiGridGivesSizeFrameNodataAndSouthFirstHeights) {
  const auto dir = temp_dir("dem_asc");
  const std::string path = dir + "/t.asc";
  // 9 × 6 cells of 10 m, lower-left corner (1000, 2000); a 2 × 3 nodata block.
  auto hole = [](int i, int j) { return i >= 5 && i <= 6 && j >= 1 && j <= 3; };
  write_asc(path, 9, 6, 1000.0, 2000.0, 10.0, hole);
  const io::Dem dem = io::load_dem(path);
  EXPECT_EQ(dem.grid.width, 9);
  EXPECT_EQ(dem.grid.height, 6);
  EXPECT_EQ(dem.nodata_cells, 6u);
  EXPECT_TRUE(dem.reprojected_from.empty());
  EXPECT_DOUBLE_EQ(dem.grid.west_m, 1000.0);
  EXPECT_DOUBLE_EQ(dem.grid.south_m, 2000.0);
  EXPECT_DOUBLE_EQ(dem.grid.north_m(), 2060.0);
  EXPECT_DOUBLE_EQ(dem.grid.cell_x_m, 10.0);
  EXPECT_DOUBLE_EQ(dem.grid.cell_y_m, 10.0);
  const auto& h = dem.heights;
  EXPECT_EQ(h.nx, 9);
  EXPECT_EQ(h.ny, 6);
  EXPECT_DOUBLE_EQ(h.x0, 1005.0);  // centre of the south-west cell
  EXPECT_DOUBLE_EQ(h.y0, 2005.0);
  EXPECT_DOUBLE_EQ(h.dx, 10.0);
  EXPECT_DOUBLE_EQ(h.dy, 10.0);
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i < 9; ++i) {
      if (hole(i, j))
        EXPECT_TRUE(std::isnan(h.at(i, j))) << i << "," << j;
      else
        EXPECT_FLOAT_EQ(h.at(i, j), static_cast<float>(synthetic_z(i, j))) << i << "," << j;
    }
  EXPECT_EQ(h.valid_count(), 9u * 6u - 6u);
  const Aabb3 b = h.bounds();
  EXPECT_DOUBLE_EQ(b.min.z(), synthetic_z(0, 0));
  EXPECT_DOUBLE_EQ(b.max.z(), synthetic_z(8, 5));

  // In the scene, the top surface at a cell centre is that cell's height; the raster target on
  // the DEM's own frame has a sample per valid cell and kNoSurface on the nodata block.
  scene::Scene s;
  s.add_height_field(dem.heights);
  s.commit();
  for (auto [i, j] : {std::pair{1, 1}, {3, 4}, {7, 4}, {4, 2}, {2, 0}, {8, 2}}) {
    const auto hit = s.top_surface(h.x0 + i * h.dx, h.y0 + j * h.dy);
    ASSERT_TRUE(hit) << i << "," << j;
    EXPECT_NEAR(hit->position.z(), synthetic_z(i, j), 1e-3) << i << "," << j;
    EXPECT_NEAR(hit->normal.z(), 1.0 / std::sqrt(1.0 + 0.3 * 0.3 + 0.7 * 0.7), 1e-5);  // slopes 3 and 7 m per 10 m cell
  }
  coverage::SamplingOptions so;
  so.frame = coverage::RasterFrame{dem.grid.west_m, dem.grid.south_m, dem.grid.cell_x_m, dem.grid.width, dem.grid.height};
  const auto t = coverage::build_raster_target(s, so);
  // The surface is two triangles per cell of four valid samples, so the valid samples (5, 0) and
  // (6, 0), whose every neighbouring cell has a nodata corner, carry no surface either. Every
  // other valid sample does, the DEM's outer rim and the hole's rim included.
  auto isolated = [](int i, int j) { return j == 0 && (i == 5 || i == 6); };
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i < 9; ++i) {
      const std::size_t c = static_cast<std::size_t>(j) * 9 + i;
      if (hole(i, j) || isolated(i, j)) {
        EXPECT_EQ(t.cell_state[c], coverage::CellState::kNoSurface) << i << "," << j;
      } else {
        ASSERT_EQ(t.cell_state[c], coverage::CellState::kTarget) << i << "," << j;
        EXPECT_NEAR(t.z[static_cast<std::size_t>(t.cell_sample[c])], synthetic_z(i, j), 1e-3) << i << "," << j;
      }
    }
  EXPECT_EQ(t.size(), 9u * 6u - 6u - 2u);
}

TEST(Dem, AllNodataThrowsNamingTheFile) {
  const auto dir = temp_dir("dem_all_nodata");
  const std::string path = dir + "/void.asc";
  write_asc(path, 4, 3, 0.0, 0.0, 5.0, [](int, int) { return true; });
  try {
    io::load_dem(path);
    FAIL() << "expected vantage::Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.category(), ErrorCategory::kInput);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("nodata"), std::string::npos) << e.what();
  }
  EXPECT_THROW(io::load_dem(dir + "/missing.tif"), Error);
}

TEST(Dem, StHelensGeoTiffAndAsciiGridAgree) {
  const std::string tif = shared_terrain("mt_st_helens_usgs_30m.tif"), asc = shared_terrain("mt_st_helens_usgs_30m.asc");
  if (!fs::exists(tif) || !fs::exists(asc)) GTEST_SKIP() << "shared data absent";
  const io::Dem a = io::load_dem(tif), b = io::load_dem(asc);
  for (const io::Dem* d : {&a, &b}) {
    EXPECT_EQ(d->grid.width, 327) << d->path;
    EXPECT_EQ(d->grid.height, 468) << d->path;
    EXPECT_EQ(d->nodata_cells, 4151u) << d->path;
    EXPECT_TRUE(d->reprojected_from.empty()) << d->path;  // already metric (NAD27 / UTM 10N)
    EXPECT_FALSE(d->crs_wkt.empty()) << d->path;          // the .asc gets it from its .prj
    const Aabb3 box = d->heights.bounds();
    EXPECT_DOUBLE_EQ(box.min.z(), 682.0) << d->path;
    EXPECT_DOUBLE_EQ(box.max.z(), 2543.0) << d->path;
    EXPECT_DOUBLE_EQ(d->grid.west_m, 557805.0) << d->path;
    EXPECT_DOUBLE_EQ(d->grid.north_m(), 5122005.0) << d->path;
    EXPECT_DOUBLE_EQ(d->heights.dx, 30.0) << d->path;
  }
  EXPECT_DOUBLE_EQ(a.heights.y0, 5107965.0 + 15.0);  // the .asc's yllcorner + half a cell
  ASSERT_EQ(a.heights.z.size(), b.heights.z.size());
  for (std::size_t k = 0; k < a.heights.z.size(); ++k) {
    const float za = a.heights.z[k], zb = b.heights.z[k];
    ASSERT_TRUE((std::isnan(za) && std::isnan(zb)) || za == zb) << k;
  }
}

TEST(Dem, GeographicRainierIsWarpedToUtm10nWithItsSummit) {
  const std::string path = shared_terrain("mt_rainier_90m.tif");
  if (!fs::exists(path)) GTEST_SKIP() << "shared data absent";
  const io::Dem dem = io::load_dem(path);
  EXPECT_EQ(dem.reprojected_to_epsg, 32610);
  EXPECT_FALSE(dem.reprojected_from.empty());
  const io::Georeference geo(dem.crs_wkt);
  EXPECT_NE(geo.crs_name().find("UTM zone 10N"), std::string::npos) << geo.crs_name();
  const auto& h = dem.heights;
  EXPECT_GT(h.dx, 50.0);  // metres now, not degrees (3″ is about 64 m × 93 m here)
  EXPECT_LT(h.dx, 100.0);

  // The summit cell of the source (4371 m at 46.8525 N, 121.7608 W), in the warped DEM.
  const Vec3 summit = geo.local_from_wgs84(46.8525, -121.7608, 0.0);
  int bi = 0, bj = 0;
  float zmax = -INFINITY;
  for (int j = 0; j < h.ny; ++j)
    for (int i = 0; i < h.nx; ++i)
      if (h.valid(i, j) && h.at(i, j) > zmax) zmax = h.at(i, j), bi = i, bj = j;
  // Bilinear resampling averages the peak cell with its neighbours (the slopes there fall
  // ~100 m per cell), so the warped maximum is lower, by tens of metres, never higher.
  EXPECT_LE(zmax, 4371.0f + 0.5f);
  EXPECT_GT(zmax, 4371.0f - 60.0f);
  const Vec3 peak = h.point(bi, bj);
  EXPECT_LT((peak - summit).head<2>().norm(), 150.0) << "warped peak is not at the summit";
  const Vec3 back = geo.wgs84_from_local(peak);
  EXPECT_NEAR(back.x(), 46.8525, 0.002);
  EXPECT_NEAR(back.y(), -121.7608, 0.002);
}

TEST(Dem, EverestVoidsStayNodataAfterTheWarp) {
  const std::string path = shared_terrain("mt_everest_90m.tif");
  if (!fs::exists(path)) GTEST_SKIP() << "shared data absent";
  const io::Dem dem = io::load_dem(path);
  EXPECT_EQ(dem.reprojected_to_epsg, 32645);  // 86–87 E: UTM zone 45N
  const io::Georeference geo(dem.crs_wkt);
  const auto& h = dem.heights;
  // Warped cells whose centre falls inside the source tile (27–28 N, 86–87 E): 9.1 % of the
  // source is void, so about as many of them are nodata; a fill would give ~0 %. (Cells outside
  // the tile are nodata too, which is why the fraction is taken inside it.) A stride keeps
  // the PROJ calls to ~25 000.
  std::size_t inside = 0, voids = 0;
  float zmin = INFINITY, zmax = -INFINITY;
  for (int j = 0; j < h.ny; j += 9)
    for (int i = 0; i < h.nx; i += 9) {
      const Vec3 ll = geo.wgs84_from_local(Vec3(h.x0 + i * h.dx, h.y0 + j * h.dy, 0.0));
      if (ll.x() < 27.0 || ll.x() > 28.0 || ll.y() < 86.0 || ll.y() > 87.0) continue;
      ++inside;
      if (!h.valid(i, j)) {
        ++voids;
        continue;
      }
      zmin = std::min(zmin, h.at(i, j));
      zmax = std::max(zmax, h.at(i, j));
    }
  ASSERT_GT(inside, 10000u);
  EXPECT_NEAR(static_cast<double>(voids) / static_cast<double>(inside), 0.091, 0.01);
  // Bilinear never leaves the source's range (192–8642 m), so no void leaked -32768 in.
  EXPECT_GE(zmin, 192.0f);
  EXPECT_LE(zmax, 8642.0f);
}
