// `vantage audit --tiled / --tile-rows`: a target traced in tiles writes the files of the untiled
// audit (coverage.json apart from timing, coverage.tif cell for cell) in the memory --max-memory gives.
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <memory>
#include <vector>

#include "support/cli.hpp"
#include "support/scenes.hpp"

using vantage::testing::run_cli;
using vantage::testing::run_measured;

namespace {

const std::string kCity = std::string(VANTAGE_SOURCE_DIR) + "/meshes/city_small.obj";
const std::string kCityPlan = std::string(VANTAGE_SOURCE_DIR) + "/meshes/city_small.waypoints.csv";

nlohmann::json json_without_timing(const std::string& path) {
  auto j = nlohmann::json::parse(std::ifstream(path));
  j.erase("seconds");
  j.erase("trace_seconds");
  return j;
}

std::vector<float> band(const std::string& path, int b, int& nx, int& ny) {
  GDALAllRegister();
  std::unique_ptr<GDALDataset> ds(GDALDataset::Open(path.c_str(), GDAL_OF_RASTER));
  if (!ds) return {};
  nx = ds->GetRasterXSize(), ny = ds->GetRasterYSize();
  std::vector<float> v(static_cast<std::size_t>(nx) * ny);
  if (ds->GetRasterBand(b)->RasterIO(GF_Read, 0, 0, nx, ny, v.data(), nx, ny, GDT_Float32, 0, 0) != CE_None) return {};
  return v;
}

}  // namespace

TEST(TiledCli, SixteenTilesWriteTheUntiledCoverageJsonAndTif) {
  const std::string d = vantage::testing::temp_dir("tiled_cli_same");
  const std::string base = "audit --mesh " + kCity + " --waypoints " + kCityPlan + " -q --out ";
  ASSERT_EQ(run_cli(base + d + "/whole", d).exit_code, 0);
  const auto r = run_cli(base + d + "/tiled --tile-rows 24", d);  // 400 rows: 17 tiles
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("no holes.geojson"), std::string::npos) << r.err;
  const auto a = json_without_timing(d + "/whole/coverage.json"), b = json_without_timing(d + "/tiled/coverage.json");
  EXPECT_GT(a["hole_count"].get<int>(), 10);
  EXPECT_EQ(a.dump(), b.dump());
  for (int k = 1; k <= 2; ++k) {
    int nx = 0, ny = 0, nx2 = 0, ny2 = 0;
    const auto x = band(d + "/whole/coverage.tif", k, nx, ny), y = band(d + "/tiled/coverage.tif", k, nx2, ny2);
    ASSERT_EQ(nx, 400);
    ASSERT_EQ(ny, 400);
    ASSERT_EQ(nx2, nx);
    ASSERT_EQ(ny2, ny);
    std::size_t differ = 0;
    for (std::size_t c = 0; c < x.size(); ++c) differ += x[c] != y[c];
    EXPECT_EQ(differ, 0u) << "band " << k;
  }
}

TEST(TiledCli, SurfaceTargetAndSamplesCsvAreRefused) {
  const std::string d = vantage::testing::temp_dir("tiled_cli_refused");
  const std::string base = "audit --mesh " + kCity + " --waypoints " + kCityPlan + " -q --tiled --out " + d + "/o";
  const auto s = run_cli(base + " --target surface", d);
  EXPECT_EQ(s.exit_code, 1);  // usage errors exit 1
  EXPECT_NE(s.err.find("--target surface is not tiled"), std::string::npos) << s.err;
  const auto c = run_cli(base + " --samples-csv", d);
  EXPECT_EQ(c.exit_code, 1);
  EXPECT_NE(c.err.find("--samples-csv is not written by a tiled audit"), std::string::npos) << c.err;
  EXPECT_FALSE(std::filesystem::exists(d + "/o"));
}

TEST(TiledCli, FourMillionSamplesStayWithinMaxMemory) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer's shadow memory is not the program's";
#endif
  const std::string d = vantage::testing::temp_dir("tiled_cli_memory");
  std::ofstream(d + "/plane.obj") << "v 0 0 0\nv 1000 0 0\nv 1000 1000 0\nv 0 1000 0\nf 1 2 3\nf 1 3 4\n";
  std::ofstream(d + "/wp.csv") << "x,y,z\n300,300,60\n700,700,60\n";
  // 2000 x 2000 cells at 0.5 m: the untiled audit needs about 512 MB, more than 200 MB allows.
  const std::string base = "audit --mesh " + d + "/plane.obj --waypoints " + d + "/wp.csv --resolution 0.5 --max-memory 200M -q";
  const auto tiled = run_measured(base + " --tiled --out " + d + "/tiled");
  ASSERT_EQ(tiled.exit_code, 0);
  std::printf("tiled 4M-sample audit under --max-memory 200M: peak %.0f MB\n", tiled.peak_mb);
  EXPECT_LE(tiled.peak_mb, 220.0);
  const auto j = nlohmann::json::parse(std::ifstream(d + "/tiled/coverage.json"));
  EXPECT_EQ(j["samples"].get<int>(), 4'000'000);
  // Two 90° cones 60 m up over a plane: two discs of radius 60 m, apart.
  EXPECT_NEAR(j["covered_area_m2"].get<double>(), 2 * M_PI * 60.0 * 60.0, 0.01 * 2 * M_PI * 3600.0);
}

// Issue 32: without --tiled, a raster that does not fit --max-memory is traced in tiles by itself
// (and says so) with the --tiled results; where the whole raster is needed (--samples-csv) the
// refusal names the resolution and the budget.
TEST(TiledCli, ARasterOverMaxMemoryTilesByItself) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer's shadow memory is not the program's: 200M cannot hold the run";
#endif
  const std::string d = vantage::testing::temp_dir("tiled_cli_auto");
  std::ofstream(d + "/plane.obj") << "v 0 0 0\nv 1000 0 0\nv 1000 1000 0\nv 0 1000 0\nf 1 2 3\nf 1 3 4\n";
  std::ofstream(d + "/wp.csv") << "x,y,z\n300,300,60\n700,700,60\n";
  const std::string base = "audit --mesh " + d + "/plane.obj --waypoints " + d + "/wp.csv --resolution 0.5 --max-memory 200M";
  const auto tiled = run_cli(base + " -q --tiled --out " + d + "/tiled", d);
  ASSERT_EQ(tiled.exit_code, 0) << tiled.err;
  const auto by_itself = run_cli(base + " --out " + d + "/auto", d);
  ASSERT_EQ(by_itself.exit_code, 0) << by_itself.err;
  EXPECT_NE(by_itself.out.find("does not fit --max-memory: traced in tiles"), std::string::npos) << by_itself.out;
  EXPECT_EQ(json_without_timing(d + "/auto/coverage.json").dump(), json_without_timing(d + "/tiled/coverage.json").dump());
  // Within the budget nothing changes: the sample city is traced whole (its holes.geojson is written).
  const auto small = run_cli("audit --mesh " + kCity + " --waypoints " + kCityPlan + " --out " + d + "/city", d);
  ASSERT_EQ(small.exit_code, 0) << small.err;
  EXPECT_EQ(small.out.find("traced in tiles"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(d + "/city/holes.geojson"));
  const auto csv = run_cli(base + " -q --samples-csv --out " + d + "/csv", d);
  EXPECT_EQ(csv.exit_code, 2);
  EXPECT_NE(csv.err.find("--resolution 0.5 m needs"), std::string::npos) << csv.err;
  EXPECT_NE(csv.err.find("--max-memory is 200 MB"), std::string::npos) << csv.err;
  EXPECT_FALSE(std::filesystem::exists(d + "/csv"));
}
