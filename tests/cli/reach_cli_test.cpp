// `vantage audit --reconstructability`'s unreachable vs missed end to end: a slab floating over a
// plane (the ground under it unreachable, the open ground the plan left out missed), the sample
// city's record against its samples.csv and holes.geojson, and the refusals.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/cli.hpp"
#include "support/scenes.hpp"
#include "vantage/io/obj_writer.hpp"

using nlohmann::json;
using vantage::testing::kSampleCity;
using vantage::testing::kSampleCityPlan;
using vantage::testing::run_cli;
using vantage::testing::slurp;
namespace fs = std::filesystem;

namespace {

json record(const std::string& dir) { return json::parse(slurp(dir + "/coverage.json"))["reconstruction"]; }

// A 200 m plane with a 60 × 60 m slab 5–6 m over its middle, and two cameras over one corner.
std::string slab_inputs(const std::string& dir) {
  vantage::geometry::TriangleMesh m = vantage::testing::plane_mesh(0, 0, 200, 8);
  vantage::testing::add_box(m, {70, 70, 5}, {130, 130, 6});
  vantage::io::write_obj(dir + "/slab.obj", m);
  std::ofstream(dir + "/slab.csv") << "x,y,z\n30,30,40\n50,30,40\n";
  return " --mesh " + dir + "/slab.obj --waypoints " + dir + "/slab.csv --reconstructability --recon-dmax 60";
}

}  // namespace

// The surface target: the ground under the slab's middle (a 2 · 18.7 m square at least: 5 m ·
// tan 75° from every edge is shaded) is unreachable, the open ground the cameras left out is
// missed, and the two add up to the unseen area.
TEST(ReachCli, SlabGroundIsUnreachableAndOpenGroundMissed) {
  const std::string dir = vantage::testing::temp_dir("reach_cli_slab");
  const auto r = run_cli("audit" + slab_inputs(dir) + " --target surface --resolution 2 --out " + dir + "/out", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("unreachable from any viewpoint"), std::string::npos) << r.out;
  const json all = json::parse(slurp(dir + "/out/coverage.json"));
  const json rec = all["reconstruction"];
  const double unseen = all["uncovered_area_m2"].get<double>();
  const double unreachable = rec["unreachable_area_m2"].get<double>(), missed = rec["missed_area_m2"].get<double>();
  EXPECT_NEAR(unreachable + missed, unseen, 1e-6 * unseen);
  EXPECT_NEAR(rec["unseen_area_m2"].get<double>(), unseen, 1e-6 * unseen);
  // Under the slab: its 3600 m² underside faces the ground (unreachable), and of the ground
  // below it at least the middle 22.6 m square; at most the whole 3600 m² of ground and the
  // slab's sides' lower parts. The open plane (40 000 − 3600 m², most unseen) is missed.
  EXPECT_GT(unreachable, 3600 + 22.6 * 22.6);
  EXPECT_LT(unreachable, 2 * 3600 + 240);
  EXPECT_GT(missed, 30000);
  EXPECT_EQ(rec["reachability"]["rays"].get<int>(), 64);
  EXPECT_EQ(rec["reachability"]["zmin_m"].get<double>(), 4.0);
  EXPECT_EQ(rec["reachability"]["dmax_m"].get<double>(), 60.0);
  EXPECT_NE(slurp(dir + "/out/report.html").find("unreachable</b>"), std::string::npos);
}

// The raster of the sample city: samples.csv's `reach` is `seen` exactly where a camera saw the
// cell, its unreachable and missed cells sum to the record's areas, and every hole of
// holes.geojson has a class that agrees with its shares.
TEST(ReachCli, CityRecordMatchesSamplesCsvAndHoles) {
  const std::string dir = vantage::testing::temp_dir("reach_cli_city");
  const std::string audit = "audit --mesh " + kSampleCity + " --waypoints " + kSampleCityPlan +
                            " --resolution 2 --reconstructability --recon-dmax 120 --samples-csv --out " + dir + "/out";
  const auto r = run_cli(audit, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json rec = record(dir + "/out");
  std::istringstream in(slurp(dir + "/out/samples.csv"));
  std::string line;
  std::getline(in, line);
  ASSERT_EQ(line, "i,j,x,y,z,count,recon,parallax_deg,tri_error_cm,reach");
  double unreachable = 0, missed = 0;
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    const std::string reach = line.substr(line.rfind(',') + 1);
    int i, j, c;
    double x, y, z;
    ASSERT_EQ(std::sscanf(line.c_str(), "%d,%d,%lf,%lf,%lf,%d", &i, &j, &x, &y, &z, &c), 6) << line;
    EXPECT_EQ(reach == "seen", c > 0) << line;
    ASSERT_TRUE(reach == "seen" || reach == "missed" || reach == "unreachable") << line;
    unreachable += reach == "unreachable" ? 4.0 : 0.0;  // 2 m cells
    missed += reach == "missed" ? 4.0 : 0.0;
    ++rows;
  }
  ASSERT_GT(rows, 1000u);
  EXPECT_NEAR(rec["unreachable_area_m2"].get<double>(), unreachable, 1e-6);
  EXPECT_NEAR(rec["missed_area_m2"].get<double>(), missed, 1e-6);
  EXPECT_GT(missed, 0.0);
  const json holes = json::parse(slurp(dir + "/out/holes.geojson"));
  ASSERT_FALSE(holes["features"].empty());
  for (const auto& f : holes["features"]) {
    const json& p = f["properties"];
    const double u = p["unreachable_share"].get<double>(), m = p["missed_share"].get<double>();
    EXPECT_NEAR(u + m, 1.0, 2e-3);
    const std::string cls = p["class"].get<std::string>();
    EXPECT_EQ(cls, u >= 0.9 ? "unreachable" : m >= 0.9 ? "missed" : "mixed") << p.dump();
  }
}

TEST(ReachCli, BadOptionsAreOneLineAndWriteNothing) {
  const std::string dir = vantage::testing::temp_dir("reach_cli_bad");
  const std::string audit = "audit --mesh " + kSampleCity + " --waypoints " + kSampleCityPlan + " --resolution 4";
  struct Case {
    std::string args, flag;
  };
  for (const Case& c : {Case{" --reconstructability --reach-rays 0", "--reach-rays"},
                        Case{" --reconstructability --reach-zmin -2", "--reach-zmin"},
                        Case{" --reconstructability --reach-incidence 120", "--reach-incidence"},
                        Case{" --reach-rays 32", "--reconstructability"}}) {
    const auto r = run_cli(audit + c.args + " --out " + dir + "/out", dir);
    EXPECT_EQ(r.exit_code, 1) << c.args;  // a usage error, as every out-of-range option
    EXPECT_NE(r.err.find(c.flag), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir + "/out")) << c.args;
  }
}
