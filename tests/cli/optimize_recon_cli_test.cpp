// `vantage optimize --objective recon-p05` end to end (issue 27 item 6): optimize.json's
// refinement figures checked against a separate `audit --reconstructability` of optimized.csv.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>

#include "support/cli.hpp"

using vantage::testing::run_cli;
using vantage::testing::slurp;
using vantage::testing::temp_dir;

namespace {

std::string write(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

}  // namespace

// A 30 m plane and two waypoints 20 m apart, one at 100 m (see tests/optimize/recon_refine_test).
TEST(OptimizeReconCli, RefinesAndTheAuditAgrees) {
  const auto dir = temp_dir("optimize_recon");
  const auto mesh = write(dir + "/plane.obj", "v -5 -15 0\nv 25 -15 0\nv 25 15 0\nv -5 15 0\nf 1 2 3\nf 1 3 4\n");
  const auto plan = write(dir + "/wp.csv", "x,y,z\n0,0,100\n20,0,40\n");
  const std::string common = " --mesh " + mesh + " --resolution 1 --recon-dmax 150";
  auto r = run_cli(
      "optimize" + common + " --waypoints " + plan + " --zmin 10 --zmax 100 --objective recon-p05 --out " + dir + "/out", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("reconstructability p05 of the samples the start sees: before"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(slurp(dir + "/out/optimize.json"));
  EXPECT_EQ(j["objective"], "recon-p05");
  const auto& rr = j["recon_refinement"];
  EXPECT_EQ(rr["dmax_m"].get<double>(), 150.0);
  const double before = rr["before"]["p05_seen"].get<double>(), after = rr["after"]["p05_seen"].get<double>();
  EXPECT_GE(after, before);
  EXPECT_EQ(j["objective_value"].get<double>(), after);
  EXPECT_GE(rr["after"]["coverage"].get<double>(), rr["before"]["coverage"].get<double>() - 0.001);
  EXPECT_GT(rr["evaluations"].get<int>(), 0);
  // Every sample is seen, so the audit's whole-target p05 is the objective's.
  r = run_cli("audit" + common + " --reconstructability --waypoints " + dir + "/out/optimized.csv --out " + dir + "/audit -q",
              dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto a = nlohmann::json::parse(slurp(dir + "/audit/coverage.json"));
  EXPECT_NEAR(a["reconstruction"]["p05"].get<double>(), rr["after"]["p05"].get<double>(), 1e-6);
  EXPECT_NEAR(a["reconstruction"]["p05"].get<double>(), after, 1e-6);
  EXPECT_NEAR(a["coverage"].get<double>(), j["after"]["coverage"].get<double>(), 1e-9);
}

TEST(OptimizeReconCli, BadReconDmaxIsAUsageError) {
  const auto dir = temp_dir("optimize_recon_bad");
  const auto mesh = write(dir + "/plane.obj", "v 0 0 0\nv 30 0 0\nv 30 30 0\nv 0 30 0\nf 1 2 3\nf 1 3 4\n");
  const auto plan = write(dir + "/wp.csv", "x,y,z\n10,10,50\n20,20,50\n");
  const auto r = run_cli(
      "optimize --mesh " + mesh + " --waypoints " + plan + " --objective recon-p05 --recon-dmax -3 --out " + dir + "/out -q",
      dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--recon-dmax"), std::string::npos) << r.err;
  EXPECT_FALSE(std::ifstream(dir + "/out/optimize.json").good());
}
