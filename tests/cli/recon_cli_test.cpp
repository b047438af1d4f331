// `vantage audit --reconstructability` end to end on the sample city: the record, the samples.csv
// columns (the record's statistics recomputed from them), the map, tiled = untiled, 1 = N
// threads, and the refusals.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "support/cli.hpp"

using nlohmann::json;
using vantage::testing::kSampleCity;
using vantage::testing::kSampleCityPlan;
using vantage::testing::run_cli;
using vantage::testing::slurp;
namespace fs = std::filesystem;

namespace {

const std::string kAudit =
    "audit --mesh " + kSampleCity + " --waypoints " + kSampleCityPlan + " --resolution 2 --reconstructability";

json record(const std::string& dir) { return json::parse(slurp(dir + "/coverage.json"))["reconstruction"]; }

}  // namespace

TEST(ReconCli, RecordMatchesTheSamplesCsv) {
  const std::string dir = vantage::testing::temp_dir("recon_cli_record");
  const auto r = run_cli(kAudit + " --samples-csv --out " + dir + "/out", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("reconstructability: q >= 1.00"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("predicted blocks:"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::is_regular_file(dir + "/out/reconstructability.png"));
  // The page's section: its verdict part and its map.
  const std::string page = slurp(dir + "/out/report.html");
  EXPECT_NE(page.find("Will it reconstruct?"), std::string::npos);
  EXPECT_NE(page.find("reconstructable "), std::string::npos);
  EXPECT_NE(page.find("reconstructability.png"), std::string::npos);
  const json rec = record(dir + "/out");
  ASSERT_TRUE(rec.is_object());
  EXPECT_EQ(rec["dmax_source"].get<std::string>().rfind("default", 0), 0u);
  EXPECT_GT(rec["dmax_m"].get<double>(), 0.0);
  EXPECT_EQ(rec["constants"]["k0"].get<double>(), 32.0);
  EXPECT_EQ(rec["target"].get<double>(), 1.0);
  // Every cell has the same area on a raster: the record's area-weighted figures are plain
  // means over samples.csv's rows.
  std::istringstream in(slurp(dir + "/out/samples.csv"));
  std::string line;
  std::getline(in, line);
  ASSERT_EQ(line, "i,j,x,y,z,count,recon,parallax_deg,tri_error_cm,reach");  // reach: reach_cli_test
  double sum = 0, n = 0, at_target = 0;
  while (std::getline(in, line)) {
    int i, j, c;
    double x, y, z, q, par;
    ASSERT_EQ(std::sscanf(line.c_str(), "%d,%d,%lf,%lf,%lf,%d,%lf,%lf", &i, &j, &x, &y, &z, &c, &q, &par), 8) << line;
    sum += q, n += 1, at_target += q >= 1.0 ? 1 : 0;
    if (c < 2) {  // fewer than two cameras: nothing to pair, no tri_error
      EXPECT_EQ(q, 0.0) << line;
      EXPECT_EQ(line.substr(0, line.rfind(',')).back(), ',') << line;
    }
  }
  ASSERT_GT(n, 1000);
  EXPECT_NEAR(rec["mean"].get<double>(), sum / n, 1e-4);
  EXPECT_NEAR(rec["share_at_target"].get<double>(), at_target / n, 2.0 / n);  // csv rounding at the threshold
  EXPECT_GT(rec["share_at_target"].get<double>(), 0.0);
  double shares = 0;
  for (const auto& [k, v] : rec["views_histogram"].items()) shares += v.get<double>();
  EXPECT_NEAR(shares, 1.0, 1e-9);
  EXPECT_GE(rec["blocks"].get<std::size_t>(), 1u);
  EXPECT_EQ(rec["blocks"].get<std::size_t>(), rec["block_cameras"].size());
}

TEST(ReconCli, TiledAndOneThreadGiveTheSameRecord) {
  const std::string dir = vantage::testing::temp_dir("recon_cli_tiled");
  ASSERT_EQ(run_cli(kAudit + " --out " + dir + "/whole", dir).exit_code, 0);
  const auto tiled = run_cli(kAudit + " --tile-rows 12 --out " + dir + "/tiled", dir);
  ASSERT_EQ(tiled.exit_code, 0) << tiled.err;
  ASSERT_EQ(run_cli(kAudit + " --threads 1 --out " + dir + "/one", dir).exit_code, 0);
  const json whole = record(dir + "/whole");
  for (const char* other : {"/tiled", "/one"}) {
    json o = record(dir + other);
    EXPECT_EQ(o, whole) << other;
  }
  EXPECT_FALSE(fs::exists(dir + "/tiled/reconstructability.png"));  // a tiled audit keeps no per-sample values
}

TEST(ReconCli, BadOptionsAreOneLineAndWriteNothing) {
  const std::string dir = vantage::testing::temp_dir("recon_cli_bad");
  for (const std::string& bad : {std::string(" --recon-dmax 0"), std::string(" --recon-dmax -3")}) {
    const auto r = run_cli(kAudit + bad + " --out " + dir + "/out", dir);
    EXPECT_EQ(r.exit_code, 1) << bad;  // a usage error, as every out-of-range option
    EXPECT_NE(r.err.find("--recon-dmax"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir + "/out")) << bad;
  }
  const std::string plain = "audit --mesh " + kSampleCity + " --waypoints " + kSampleCityPlan + " --recon-dmax 50";
  const auto r = run_cli(plain + " --out " + dir + "/out2", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--reconstructability"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/out2"));
}
