// End-to-end runs of `vantage audit --pilot … --rth-altitude …` on a scene written by the test.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

#include "support/cli.hpp"
#include "support/scenes.hpp"
#include "vantage/io/obj_writer.hpp"

using namespace vantage;
using vantage::testing::run_cli;
using vantage::testing::slurp;
using vantage::testing::temp_dir;
namespace fs = std::filesystem;

namespace {

// Ground 120 m square, a 10 m block x ∈ [30, 50], y ∈ [30, 70]; one leg at 12 m along y = 50
// from x = 10 to x = 110 (2 m over the roof: an unsafe leg too).
struct Fixture {
  std::string dir, mesh, wps;
};

Fixture make_block(const std::string& name) {
  Fixture f;
  f.dir = temp_dir(name);
  auto mesh = vantage::testing::plane_mesh(0, 0, 120, 6);
  vantage::testing::add_box(mesh, Vec3(30, 30, 0), Vec3(50, 70, 10));
  f.mesh = f.dir + "/block.obj";
  io::write_obj(f.mesh, mesh);
  f.wps = f.dir + "/wps.csv";
  std::ofstream(f.wps) << "x,y,z\n10,50,12\n110,50,12\n";
  return f;
}

double sum_of(const nlohmann::json& legs, const char* key) {
  double s = 0.0;
  for (const auto& l : legs) s += l[key].get<double>();
  return s;
}

}  // namespace

// The pilot at (5, 50) on the ground, eye 1.8 m: the sight line to the aircraft at (X, 50, 12)
// rises, so it clears the roof when it is over 10 m at the block's near face x = 30:
// 1.8 + 10.2·25/(X − 5) ≥ 10, X ≤ 5 + 255/8.2. Lost beyond: 110 − 36.098 = 73.902 m of 100.
// Home is the ground under the first waypoint, (10, 50, 0); the way home from beyond the block
// crosses its roof: 10 + 5 m.
TEST(SightCli, LineOfSightAndReturnToHomeInCoverageJsonAndTheReport) {
  const auto f = make_block("sight_block");
  const auto r = run_cli("audit --mesh " + f.mesh + " --waypoints " + f.wps +
                             " --resolution 1 --pilot 5,50 --rth-altitude 12 --out " + f.dir + "/out",
                         f.dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(f.dir + "/out/coverage.json"));
  ASSERT_TRUE(j.contains("line_of_sight"));
  const auto& los = j["line_of_sight"];
  ASSERT_EQ(los["observers"].size(), 1u);
  EXPECT_DOUBLE_EQ(los["observers"][0]["z"].get<double>(), 1.8);
  EXPECT_EQ(los["legs_with_loss"].get<int>(), 1);
  const double lost = 110.0 - (5.0 + 255.0 / 8.2);
  EXPECT_NEAR(los["lost_length_m"].get<double>(), lost, 0.02);
  EXPECT_EQ(los["vlos_max_distance_m"].get<double>(), 500.0);
  EXPECT_NE(los["vlos_max_distance_source"].get<std::string>().find("CAP 722"), std::string::npos);
  EXPECT_EQ(los["radio"]["frequency_ghz"].get<double>(), 2.4);
  const auto& leg = j["legs"][0];
  EXPECT_NEAR(leg["los_share"].get<double>(), 1.0 - lost / 100.0, 0.0002);
  EXPECT_NEAR(leg["los_lost_m"].get<double>(), lost, 0.02);
  EXPECT_NEAR(leg["max_distance_m"].get<double>(), 105.0, 1e-9);
  EXPECT_TRUE(leg.contains("fresnel_share"));
  ASSERT_TRUE(j.contains("rth"));
  const auto& rth = j["rth"];
  EXPECT_EQ(rth["behaviour"].get<std::string>(), "climb-then-return");
  EXPECT_DOUBLE_EQ(rth["home"]["z"].get<double>(), 0.0);
  EXPECT_NE(rth["home"]["source"].get<std::string>().find("first waypoint"), std::string::npos);
  EXPECT_DOUBLE_EQ(rth["min_safe_rth_altitude_m"].get<double>(), 15.0);
  EXPECT_GT(rth["unsafe_share"].get<double>(), 0.5);
  EXPECT_NE(r.out.find("line of sight:"), std::string::npos);
  EXPECT_NE(r.out.find("return to home:"), std::string::npos);
  const std::string html = slurp(f.dir + "/out/report.html");
  EXPECT_NE(html.find("Line of sight along the legs"), std::string::npos);
  EXPECT_NE(html.find("line of sight lost on 1 of 1 legs"), std::string::npos);
  EXPECT_NE(html.find("RTH at 12 m unsafe"), std::string::npos);
  // At 15 m the way home is safe from everywhere.
  const auto safe = run_cli(
      "audit --mesh " + f.mesh + " --waypoints " + f.wps + " --resolution 1 --rth-altitude 15 -q --out " + f.dir + "/safe",
      f.dir);
  ASSERT_EQ(safe.exit_code, 0) << safe.err;
  const auto js = nlohmann::json::parse(slurp(f.dir + "/safe/coverage.json"));
  EXPECT_EQ(js["rth"]["unsafe_samples"].get<int>(), 0);
  EXPECT_FALSE(js.contains("line_of_sight"));
  EXPECT_NE(r.out.find("minimum safe RTH altitude 15.0 m"), std::string::npos) << r.out;
  // A route above every roof flies home at its own altitude: the least RTH altitude is "any", not "0.0 m".
  const std::string high = f.dir + "/high.csv";
  std::ofstream(high) << "x,y,z\n10,50,40\n110,50,40\n";
  const auto h = run_cli(
      "audit --mesh " + f.mesh + " --waypoints " + high + " --resolution 1 --rth-altitude 5 --out " + f.dir + "/high", f.dir);
  ASSERT_EQ(h.exit_code, 0) << h.err;
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(slurp(f.dir + "/high/coverage.json"))["rth"]["min_safe_rth_altitude_m"].get<double>(),
                   0.0);
  EXPECT_NE(h.out.find("minimum safe RTH altitude any (from every point"), std::string::npos) << h.out;
  EXPECT_NE(slurp(f.dir + "/high/report.html").find("any (own altitude)"), std::string::npos);
}

TEST(SightCli, BadObserversAndAltitudesFailWithOneLineAndWriteNothing) {
  const auto f = make_block("sight_bad");
  const std::string base = "audit --mesh " + f.mesh + " --waypoints " + f.wps + " --resolution 2 --out " + f.dir + "/out ";
  for (const char* bad :
       {"--pilot 1000,1000", "--pilot 5,50,-1", "--pilot 5,50,0", "--pilot five,50", "--rth-altitude 0", "--rth-altitude -10",
        "--rth home-first --rth-altitude 30", "--radio-frequency 0 --pilot 5,50", "--pilot-lonlat 4.3,52.0"}) {
    const auto r = run_cli(base + std::string(bad), f.dir);
    EXPECT_EQ(r.exit_code, 1) << bad << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << bad << ": " << r.err;
    EXPECT_FALSE(fs::exists(f.dir + "/out")) << bad;
  }
  const auto outside = run_cli(base + "--pilot 1000,1000", f.dir);
  EXPECT_NE(outside.err.find("--pilot 1000,1000"), std::string::npos) << outside.err;
  EXPECT_NE(outside.err.find("no surface under it"), std::string::npos) << outside.err;
}

// plan tour / plan trajectory with the same options: the checks along the path they fly, per leg
// of the plan.

// An open tour through the two waypoints is the straight line y = 50 (dp heads each along the
// leg): the pilot at (5, 50) loses it beyond X = 5 + 255/8.2 (the audit's analytic case above),
// 73.902 m of 100; the way home from beyond the block crosses its roof: 10 + 5 m.
TEST(SightCli, TourLegLosesThePilotBehindTheBlockAsTheAuditDoes) {
  const auto f = make_block("tour_sight");
  const auto r =
      run_cli("plan tour --mesh " + f.mesh + " --waypoints " + f.wps +
                  " --resolution 2 --open --method dp --turn-radius 20 --pilot 5,50 --rth-altitude 12 --out " + f.dir + "/out",
              f.dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(f.dir + "/out/tour.json"));
  ASSERT_TRUE(j.contains("line_of_sight"));
  ASSERT_TRUE(j.contains("sight_legs"));
  ASSERT_EQ(j["sight_legs"].size(), 1u);
  const auto& leg = j["sight_legs"][0];
  EXPECT_EQ(leg["from"].get<int>(), 0);
  EXPECT_EQ(leg["to"].get<int>(), 1);
  EXPECT_NEAR(leg["length_m"].get<double>(), 100.0, 1e-6);
  const double lost = 110.0 - (5.0 + 255.0 / 8.2);
  EXPECT_NEAR(leg["los_lost_m"].get<double>(), lost, 0.02);
  EXPECT_NEAR(leg["los_share"].get<double>(), 1.0 - lost / 100.0, 0.0002);
  ASSERT_EQ(leg["los_lost"].size(), 1u);
  EXPECT_NEAR(leg["los_lost"][0][1].get<double>(), 100.0, 1e-6);
  EXPECT_EQ(j["line_of_sight"]["legs_with_loss"].get<int>(), 1);
  EXPECT_DOUBLE_EQ(j["rth"]["min_safe_rth_altitude_m"].get<double>(), 15.0);
  EXPECT_GT(j["rth"]["unsafe_share"].get<double>(), 0.5);
  EXPECT_NE(r.out.find("line of sight:"), std::string::npos);
  EXPECT_NE(r.err.find("see \"line_of_sight\" in tour.json"), std::string::npos);
  EXPECT_TRUE(fs::exists(f.dir + "/out/tour.png"));
  const std::string html = slurp(f.dir + "/out/report.html");
  EXPECT_NE(html.find("Line of sight along the legs"), std::string::npos);
  EXPECT_NE(html.find("line of sight lost on 1 of 1 legs"), std::string::npos);
  EXPECT_NE(html.find("RTH at 12 m unsafe"), std::string::npos);
}

// A closed trajectory through the same waypoints: its legs add up to the whole curve and the
// record's totals are the legs' sums; the way home over the roof needs 15 m from somewhere.
TEST(SightCli, TrajectoryLegsAddUpToTheFlownCurve) {
  const auto f = make_block("trajectory_sight");
  const auto r = run_cli("plan trajectory --mesh " + f.mesh + " --waypoints " + f.wps +
                             " --resolution 2 --pilot 5,50 --rth-altitude 12 --out " + f.dir + "/out",
                         f.dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(f.dir + "/out/trajectory.json"));
  ASSERT_TRUE(j.contains("sight_legs"));
  const auto& legs = j["sight_legs"];
  ASSERT_EQ(legs.size(), 2u);  // 1 → 2 and back
  EXPECT_NEAR(sum_of(legs, "length_m"), j["line_of_sight"]["length_m"].get<double>(), 1e-6);
  EXPECT_NEAR(sum_of(legs, "los_lost_m"), j["line_of_sight"]["lost_length_m"].get<double>(), 1e-6);
  EXPECT_NEAR(sum_of(legs, "length_m"), j["length_m"].get<double>(), 0.01 * j["length_m"].get<double>());
  EXPECT_GT(j["line_of_sight"]["lost_length_m"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(j["rth"]["min_safe_rth_altitude_m"].get<double>(), 15.0);
  const std::string html = slurp(f.dir + "/out/report.html");
  EXPECT_NE(html.find("Line of sight along the legs"), std::string::npos);
}

TEST(SightCli, BadSightOptionsFailBeforeAnythingIsWritten) {
  const auto f = make_block("tour_sight_bad");
  for (const std::string bad : {"--pilot 500,500", "--rth-altitude 0", "--pilot 5"}) {
    const auto r = run_cli(
        "plan tour --mesh " + f.mesh + " --waypoints " + f.wps + " --resolution 2 " + bad + " --out " + f.dir + "/out", f.dir);
    EXPECT_NE(r.exit_code, 0) << bad;
    EXPECT_FALSE(fs::exists(f.dir + "/out")) << bad;
  }
  // Waypoints alone: nothing to trace.
  const auto r = run_cli("plan tour --waypoints " + f.wps + " --pilot 5,50 --out " + f.dir + "/out", f.dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("need one"), std::string::npos);
  EXPECT_FALSE(fs::exists(f.dir + "/out"));
}
