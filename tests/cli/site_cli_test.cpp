// One site for every command: the same raster, the same plan reading, the same georeference
// options, and nothing left behind by a failed run.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/cli.hpp"
#include "support/scenes.hpp"

using vantage::testing::run_cli;
using vantage::testing::temp_dir;
namespace fs = std::filesystem;

namespace {

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

std::string write(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

// An ASCII grid of 90 × 60 cells of 4 m: a hill in the middle. Its default coverage raster
// (about 250 000 cells over 86 400 m², i.e. 1 m) differs from its own cells, so a command that
// ignored the DEM's cells would sample another raster.
std::string write_hill_dem(const std::string& dir) {
  const std::string path = dir + "/hill.asc";
  std::ofstream out(path);
  out << "ncols 90\nnrows 60\nxllcorner 1000\nyllcorner 2000\ncellsize 4\nNODATA_value -9999\n";
  for (int r = 0; r < 60; ++r) {
    for (int i = 0; i < 90; ++i) {
      const double x = (i + 0.5) * 4.0 - 180.0, y = (59 - r + 0.5) * 4.0 - 120.0;
      out << 100.0 + 30.0 * std::exp(-(x * x + y * y) / (2 * 40.0 * 40.0)) << (i + 1 < 90 ? " " : "\n");
    }
  }
  return path;
}

const std::string kCity = std::string(VANTAGE_SOURCE_DIR) + "/meshes/city_small.obj";

}  // namespace

TEST(SiteCli, PlanAndAuditOfOneDemSampleTheSameRaster) {
  const auto dir = temp_dir("site_dem_raster");
  const std::string dem = write_hill_dem(dir);
  const auto p = run_cli("plan waypoints -q --dem " + dem + " --method greedy --zmax 60 --out " + dir + "/plan", dir);
  ASSERT_EQ(p.exit_code, 0) << p.err;
  const auto a = run_cli("audit -q --dem " + dem + " --waypoints " + dir + "/plan/waypoints.csv --out " + dir + "/audit", dir);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const auto wj = read_json(dir + "/plan/waypoints.json"), cj = read_json(dir + "/audit/coverage.json");
  // The DEM's own cells, 4 m (89 × 59 of them carry a surface: the outer half-cells have none).
  EXPECT_DOUBLE_EQ(wj["resolution_m"].get<double>(), 4.0);
  EXPECT_DOUBLE_EQ(cj["resolution_m"].get<double>(), 4.0);
  EXPECT_EQ(wj["samples"].get<std::size_t>(), cj["samples"].get<std::size_t>());
  EXPECT_EQ(cj["grid"]["nx"].get<int>(), 90);
  EXPECT_EQ(cj["grid"]["ny"].get<int>(), 60);
  EXPECT_NEAR(wj["coverage"].get<double>(), cj["coverage"].get<double>(), 1e-9);
  EXPECT_NEAR(wj["target_area_m2"].get<double>(), cj["target_area_m2"].get<double>(), 1e-6);
  EXPECT_GT(cj["coverage"].get<double>(), 0.9);
}

TEST(SiteCli, WaypointsCsvAndPlanCsvGiveTheSameCameras) {
  const auto dir = temp_dir("site_csv_same");
  // Every CSV the README documents: no header, header, reordered header with yaw, comments.
  const std::vector<std::string> csvs{
      "100,100,150\n300,120,160\n200,300,155\n",
      "x,y,z\n100,100,150\n300,120,160\n200,300,155\n",
      "# plan\n\nz,x,y,yaw\n150,100,100,0\n160,300,120,90\n155,200,300,180\n",
  };
  for (std::size_t k = 0; k < csvs.size(); ++k) {
    const std::string csv = write(dir + "/p" + std::to_string(k) + ".csv", csvs[k]);
    const std::string common = "audit -q --mesh " + kCity + " --resolution 4 --out " + dir + "/o" + std::to_string(k);
    const auto w = run_cli(common + "w --waypoints " + csv, dir);
    const auto p = run_cli(common + "p --plan " + csv, dir);
    ASSERT_EQ(w.exit_code, 0) << csvs[k] << w.err;
    ASSERT_EQ(p.exit_code, 0) << csvs[k] << p.err;
    const auto jw = read_json(dir + "/o" + std::to_string(k) + "w/coverage.json");
    const auto jp = read_json(dir + "/o" + std::to_string(k) + "p/coverage.json");
    ASSERT_EQ(jw["waypoints"].size(), 3u) << csvs[k];
    ASSERT_EQ(jp["waypoints"].size(), 3u) << csvs[k];
    for (std::size_t i = 0; i < 3; ++i)
      for (const char* c : {"x", "y", "z"})
        EXPECT_DOUBLE_EQ(jw["waypoints"][i][c].get<double>(), jp["waypoints"][i][c].get<double>()) << csvs[k] << i << c;
    EXPECT_DOUBLE_EQ(jw["waypoints"][1]["x"].get<double>(), 300.0);
    EXPECT_DOUBLE_EQ(jw["waypoints"][1]["z"].get<double>(), 160.0);
    EXPECT_DOUBLE_EQ(jw["coverage"].get<double>(), jp["coverage"].get<double>());
  }
}

TEST(SiteCli, EveryCommandTakesCrsAndOrigin) {
  const auto dir = temp_dir("site_crs");
  // The sample city placed in UTM 10N: a plan written in lat/lon by `plan waypoints` reads back
  // in `audit`, `optimize` and `fill-gaps` at the same local positions.
  const std::string geo = " --mesh " + kCity + " --crs EPSG:32610 --origin 550000,5200000,30 --resolution 4";
  const auto p = run_cli("plan waypoints -q" + geo + " --zmax 120 --out " + dir + "/plan --out-plan " + dir + "/p.plan", dir);
  ASSERT_EQ(p.exit_code, 0) << p.err;
  const auto a = run_cli("audit -q" + geo + " --plan " + dir + "/p.plan --out " + dir + "/audit", dir);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const auto wj = read_json(dir + "/plan/waypoints.json"), cj = read_json(dir + "/audit/coverage.json");
  ASSERT_EQ(wj["waypoints"].size(), cj["waypoints"].size());
  for (std::size_t i = 0; i < wj["waypoints"].size(); ++i)
    for (const char* c : {"x", "y", "z"})
      EXPECT_NEAR(wj["waypoints"][i][c].get<double>(), cj["waypoints"][i][c].get<double>(), 1e-3) << i << c;
  EXPECT_NE(cj["crs"].get<std::string>().find("UTM zone 10N"), std::string::npos);
  EXPECT_NEAR(cj["coverage"].get<double>(), wj["coverage"].get<double>(), 1e-9);
  const auto o = run_cli("optimize -q" + geo + " --plan " + dir + "/p.plan --zmax 120 --out " + dir + "/opt", dir);
  EXPECT_EQ(o.exit_code, 0) << o.err;
  EXPECT_TRUE(fs::exists(dir + "/opt/optimized.plan"));
  const auto f = run_cli("plan fill-gaps -q" + geo + " --plan " + dir + "/p.plan --target-coverage 0.995 --out " + dir + "/fill", dir);
  EXPECT_EQ(f.exit_code, 0) << f.err;
  EXPECT_TRUE(fs::exists(dir + "/fill/p.plan"));
  // Without --crs a lat/lon plan cannot be placed: the message says which option is missing.
  const auto bad = run_cli("audit -q --mesh " + kCity + " --plan " + dir + "/p.plan --out " + dir + "/bad", dir);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--crs"), std::string::npos) << bad.err;
}

TEST(SiteCli, AFailedRunLeavesNoOutputDirectoryAndNoStaging) {
  const auto dir = temp_dir("site_failed");
  const std::string bad = write(dir + "/bad.csv", "x,y,z\n1,2,3\n4,five,6\n");
  const std::vector<std::string> commands{
      "audit --mesh " + kCity + " --waypoints " + bad,
      "optimize --mesh " + kCity + " --waypoints " + bad,
      "plan fill-gaps --mesh " + kCity + " --waypoints " + bad,
      "plan waypoints --mesh " + dir + "/missing.obj",
  };
  for (const auto& c : commands) {
    const auto r = run_cli(c + " --out " + dir + "/new/deeper/out", dir);
    EXPECT_EQ(r.exit_code, 2) << c << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c << "\n" << r.err;
    EXPECT_FALSE(fs::exists(dir + "/new")) << c;
    for (const auto& e : fs::directory_iterator(dir))
      EXPECT_EQ(e.path().filename().string().find(".staging"), std::string::npos) << c << ": " << e.path();
  }
}
