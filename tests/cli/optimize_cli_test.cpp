// End-to-end runs of `vantage optimize`: the documented outputs, the must-shows checked on the
// files it writes (constraints re-measured here on the mesh), determinism and bad input.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/cli.hpp"
#include "support/scenes.hpp"
#include "vantage/io/mesh.hpp"
#include "vantage/io/waypoints_csv.hpp"
#include "vantage/scene/scene.hpp"

using vantage::testing::run_cli;
using vantage::testing::slurp;
using vantage::testing::temp_dir;
namespace fs = std::filesystem;

namespace {

const std::string kCity = std::string(VANTAGE_SOURCE_DIR) + "/meshes/city_small.obj";
const std::string kCityPlan = std::string(VANTAGE_SOURCE_DIR) + "/meshes/city_small.waypoints.csv";

nlohmann::json read_json(const std::string& path) { return nlohmann::json::parse(slurp(path)); }

std::string write(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

// 2 m cells keep the run short; the constraints are the same.
const std::string kCommon = " --mesh " + kCity + " --resolution 2 --zmin 20 --zmax 180 --clearance 8 --separation 30";

}  // namespace

TEST(OptimizeCli, WritesTheDocumentedFilesAndMeetsTheMustShows) {
  const auto dir = temp_dir("optimize_city");
  const auto r = run_cli("optimize" + kCommon + " --waypoints " + kCityPlan + " --out " + dir + "/out -q", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"optimized.csv", "optimize.json", "before.png", "after.png"})
    EXPECT_TRUE(fs::exists(dir + "/out/" + f)) << f;
  const auto j = read_json(dir + "/out/optimize.json");
  for (const char* side : {"before", "after"})
    for (const char* key : {"coverage", "covered_area_m2", "mean_height_above_surface_m", "max_height_above_surface_m", "mean_gsd_cm"})
      EXPECT_TRUE(j[side].contains(key)) << side << "." << key;
  for (const char* b : {"uniform", "paper_rule"}) {
    ASSERT_TRUE(j["baselines"].contains(b)) << b;
    EXPECT_TRUE(j["baselines"][b].contains("coverage")) << b;
  }
  EXPECT_GT(j["evaluations"].get<int>(), 0);
  EXPECT_TRUE(j.contains("seconds"));
  ASSERT_EQ(j["z_before"].size(), 16u);
  ASSERT_EQ(j["z_after"].size(), 16u);

  // Must-shows: never worse than the input or either baseline.
  const double after = j["after"]["coverage"].get<double>();
  EXPECT_GE(after, j["before"]["coverage"].get<double>());
  EXPECT_GE(after, j["baselines"]["uniform"]["coverage"].get<double>() - 1e-12);
  EXPECT_GE(after, j["baselines"]["paper_rule"]["coverage"].get<double>() - 1e-12);

  // Constraints re-measured on the mesh from optimized.csv, not taken from the report.
  const auto wps = vantage::io::read_waypoints_csv(dir + "/out/optimized.csv");
  ASSERT_EQ(wps.size(), 16u);
  vantage::scene::Scene scene;
  scene.add_mesh(vantage::io::load_mesh(kCity).mesh);
  scene.commit();
  for (std::size_t i = 0; i < wps.size(); ++i) {
    const auto& p = wps[i].position;
    const auto top = scene.top_surface(p.x(), p.y());
    ASSERT_TRUE(top) << i;
    const double h = p.z() - top->position.z();
    EXPECT_GE(h, 20.0 - 0.01) << "waypoint " << i;   // CSV holds millimetres
    EXPECT_LE(h, 180.0 + 0.01) << "waypoint " << i;
    EXPECT_GE(scene.clearance(p, 100.0), 8.0 - 0.01) << "waypoint " << i;
    EXPECT_NEAR(p.z(), j["z_after"][i].get<double>(), 0.001) << i;
    for (std::size_t k = i + 1; k < wps.size(); ++k)
      EXPECT_GE((p - wps[k].position).norm(), 30.0 - 0.01) << i << " vs " << k;
  }
}

TEST(OptimizeCli, TargetCoverageLowersTheMeanHeightAndIsDeterministic) {
  const auto dir = temp_dir("optimize_target");
  std::string csv[2];
  for (int t = 0; t < 2; ++t) {
    const std::string out = dir + "/out" + std::to_string(t);
    const auto r = run_cli("optimize" + kCommon + " --waypoints " + kCityPlan + " --target-coverage 0.95 --seed 7 --threads " +
                               std::to_string(t + 1) + " --out " + out + " -q",
                           dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    csv[t] = slurp(out + "/optimized.csv");
    const auto j = read_json(out + "/optimize.json");
    EXPECT_GE(j["after"]["coverage"].get<double>(), 0.95 - 1e-9);
    EXPECT_LT(j["after"]["mean_height_above_surface_m"].get<double>(),
              j["before"]["mean_height_above_surface_m"].get<double>());
    // The uniform baseline at the same coverage flies higher on average.
    EXPECT_LE(j["after"]["mean_height_above_surface_m"].get<double>(),
              j["baselines"]["uniform"]["mean_height_above_surface_m"].get<double>() + 1e-6);
  }
  EXPECT_EQ(csv[0], csv[1]) << "same seed, 1 and 2 threads";
}

TEST(OptimizeCli, BadInputGetsOneLineAndNoOutput) {
  const auto dir = temp_dir("optimize_bad");
  const auto empty = write(dir + "/empty.csv", "x,y,z\n");
  // A 60 m clearance cannot hold anywhere between 10 and 12 m above the streets and roofs.
  struct Case {
    std::string args, message;
    int code;
  };
  const std::vector<Case> cases{
      {"--zmin 100 --zmax 50 --waypoints " + kCityPlan, "--zmin", 1},
      {"--separation -1 --waypoints " + kCityPlan, "--separation", 1},
      {"--clearance -2 --waypoints " + kCityPlan, "--clearance", 1},
      {"--waypoints " + empty, "no waypoints", 2},
      {"--zmin 10 --zmax 12 --clearance 60 --waypoints " + kCityPlan, "waypoint", 2},
  };
  for (const auto& c : cases) {
    const std::string out = dir + "/out";
    const auto r = run_cli("optimize --mesh " + kCity + " --resolution 4 " + c.args + " --out " + out, dir);
    EXPECT_EQ(r.exit_code, c.code) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(out + "/optimize.json")) << c.args;
    EXPECT_FALSE(fs::exists(out + "/optimized.csv")) << c.args;
  }
}
