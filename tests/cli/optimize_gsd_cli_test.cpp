// Issue 10 end to end: `vantage optimize` with the GSD objectives, checked by a fresh
// `vantage audit` of the plan it writes, against the uniform baseline and the input plan at the
// same target coverage, on both sample meshes and on a real city mesh (Delft, 3dfier).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

#include "support/cli.hpp"
#include "support/scenes.hpp"
#include "vantage/report/optimize_json.hpp"

using vantage::testing::run_cli;
using vantage::testing::slurp;
using vantage::testing::temp_dir;
namespace fs = std::filesystem;

namespace {

const std::string kMeshes = std::string(VANTAGE_SOURCE_DIR) + "/meshes/";
const std::string kDelft = std::string(VANTAGE_SHARED_DATA) + "/urban/delft_3dfier/testarea.obj";

nlohmann::json read_json(const std::string& path) { return nlohmann::json::parse(slurp(path)); }

struct Site {
  std::string surface;  // the site options (mesh, crs, resolution)
  std::string bounds;   // optimizer bounds
  double target;
};

// The audit of a written plan: coverage.json.
nlohmann::json audit(const Site& s, const std::string& plan, const std::string& dir, const std::string& extra = "") {
  const auto r = run_cli("audit " + s.surface + " --waypoints " + plan + extra + " --out " + dir + " -q",
                         fs::path(dir).parent_path().string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return read_json(dir + "/coverage.json");
}

// Optimizes `plan` with `objective` and checks, by audits of optimized.csv, the input and the
// uniform baseline's heights, that the optimized plan is no worse than either at the same
// target coverage. Returns optimize.json.
nlohmann::json check_site(const Site& s, const std::string& plan, const std::string& objective, const char* stat) {
  const auto dir = temp_dir("optimize_gsd_" + objective);
  const auto r = run_cli("optimize " + s.surface + s.bounds + " --waypoints " + plan + " --target-coverage " +
                             std::to_string(s.target) + " --objective " + objective + " --out " + dir + "/out -q",
                         dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto j = read_json(dir + "/out/optimize.json");
  EXPECT_EQ(j["objective"], objective);
  const auto after = audit(s, dir + "/out/optimized.csv", dir + "/audit_after");
  EXPECT_GE(after["coverage"].get<double>(), s.target - 1e-9);
  // The audit reads back the same numbers optimize.json reports for the written plan.
  EXPECT_NEAR(after["gsd_cm"]["mean"].get<double>(), j["after"]["gsd_cm"]["mean"].get<double>(), 1e-6);
  EXPECT_NEAR(after["gsd_cm"]["p95"].get<double>(), j["after"]["gsd_cm"]["p95"].get<double>(), 1e-6);
  const double got = after["gsd_cm"][stat].template get<double>();
  // optimize.json's `before` is the same kernel's audit of the input plan.
  const double input = j["before"]["gsd_cm"][stat].template get<double>();
  EXPECT_LE(got, input + 1e-9) << "worse than the input plan";
  const auto& uni = j["baselines"]["uniform"];
  EXPECT_GE(uni["coverage"].get<double>(), s.target - 1e-9);
  EXPECT_LE(got, uni["gsd_cm"][stat].get<double>() + 1e-9) << "worse than one common height";
  for (const char* side : {"before", "after"}) {
    for (const char* k : {"mean", "p50", "p95", "max"}) EXPECT_TRUE(j[side]["gsd_cm"].contains(k)) << side << " " << k;
    EXPECT_GE(j[side]["gsd_ratio"].get<double>(), 1.0);
  }
  for (const char* b : {"uniform", "paper_rule"}) EXPECT_GE(j["baselines"][b]["gsd_ratio"].get<double>(), 1.0) << b;
  // The one reader of optimize.json reads what the writer wrote.
  const auto summary = vantage::report::read_optimize_json(dir + "/out/optimize.json");
  EXPECT_EQ(summary.objective, objective);
  EXPECT_DOUBLE_EQ(summary.after.gsd_cm.p95, j["after"]["gsd_cm"]["p95"].template get<double>());
  EXPECT_DOUBLE_EQ(summary.after.gsd_ratio, j["after"]["gsd_ratio"].template get<double>());
  EXPECT_EQ(summary.baselines.size(), 2u);
  for (const auto& [name, figures] : summary.baselines)
    EXPECT_DOUBLE_EQ(figures.gsd_cm.mean, j["baselines"][name]["gsd_cm"]["mean"].template get<double>()) << name;
  EXPECT_TRUE(fs::exists(dir + "/out/gsd_before.png"));
  EXPECT_TRUE(fs::exists(dir + "/out/gsd_after.png"));
  std::printf("%s %s: %s GSD before %.3f, uniform %.3f, after %.3f cm (audit); ratio after %.2f, uniform %.2f\n",
              s.surface.c_str(), objective.c_str(), stat, input, uni["gsd_cm"][stat].get<double>(), got,
              j["after"]["gsd_ratio"].get<double>(), uni["gsd_ratio"].get<double>());
  return j;
}

// 2 m cells keep the run near a second; the sample meshes' own plans.
const Site kCity{" --mesh " + kMeshes + "city_small.obj --resolution 2", " --zmax 180", 0.97};
const std::string kCityPlan = kMeshes + "city_small.waypoints.csv";

}  // namespace

TEST(OptimizeGsdCli, CityMeanGsdBeatsUniformAndInputWithoutTheDegeneratePattern) {
  const auto j = check_site(kCity, kCityPlan, "gsd-mean", "mean");
  // Issue 10's degenerate plan had a worst/best GSD ratio of 52.7 against 5.1 for one height.
  EXPECT_LE(j["after"]["gsd_ratio"].get<double>(), 2.0 * j["baselines"]["uniform"]["gsd_ratio"].get<double>());
}

TEST(OptimizeGsdCli, CityP95BeatsUniformAndInput) { check_site(kCity, kCityPlan, "gsd-p95", "p95"); }

TEST(OptimizeGsdCli, MountainsMeanGsdBeatsUniformAndInput) {
  const Site s{" --mesh " + kMeshes + "mountains_small.obj --resolution 10", " --zmax 700", 0.99};
  check_site(s, kMeshes + "mountains_small.waypoints.csv", "gsd-mean", "mean");
}

TEST(OptimizeGsdCli, DelftMeanGsdBeatsUniformAndInput) {
  if (!fs::exists(kDelft)) GTEST_SKIP() << "shared data absent";
  const Site s{" --mesh " + kDelft + " --crs EPSG:28992 --resolution 4", " --zmax 100", 0.95};
  const auto dir = temp_dir("optimize_gsd_delft_plan");
  const auto r =
      run_cli("plan waypoints " + s.surface + " --method greedy --zmax 100 --target-coverage 0.97 --out " + dir + " -q", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  check_site(s, dir + "/waypoints.csv", "gsd-mean", "mean");
}

TEST(OptimizeGsdCli, MaxGsdCountsCoverageAtThatResolution) {
  const auto dir = temp_dir("optimize_gsd_max3");
  const auto r = run_cli("optimize" + kCity.surface + kCity.bounds + " --waypoints " + kCityPlan +
                             " --max-gsd 3 --target-coverage 0.8 --out " + dir + "/out -q",
                         dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = read_json(dir + "/out/optimize.json");
  EXPECT_DOUBLE_EQ(j["parameters"]["max_gsd_cm"].get<double>(), 3.0);
  // The audit without the limit: the samples seen at ≤ 3 cm are what optimize counted as
  // covered; with the limit: every covered sample is at ≤ 3 cm and the coverage is the target.
  const auto limited = audit(kCity, dir + "/out/optimized.csv", dir + "/audit3", " --max-gsd 3");
  EXPECT_LE(limited["gsd_cm"]["max"].get<double>(), 3.0);
  EXPECT_NEAR(limited["coverage"].get<double>(), j["after"]["coverage"].get<double>(), 1e-12);
  EXPECT_GE(limited["coverage"].get<double>(), 0.8 - 1e-9);
  const auto free = audit(kCity, dir + "/out/optimized.csv", dir + "/audit_free");
  EXPECT_GE(free["coverage"].get<double>(), limited["coverage"].get<double>());
}

TEST(OptimizeGsdCli, BadObjectiveAndReliefAreUsageErrors) {
  const auto dir = temp_dir("optimize_gsd_bad");
  auto r =
      run_cli("optimize" + kCity.surface + " --waypoints " + kCityPlan + " --objective sharpest --out " + dir + "/out -q", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--objective"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("gsd-mean, gsd-p95, height-mean or recon-p05"), std::string::npos) << r.err;  // the names
  r = run_cli("optimize" + kCity.surface + " --waypoints " + kCityPlan + " --relief-c -1 --out " + dir + "/out -q", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--relief-c"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/out"));
}
