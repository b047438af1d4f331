// End-to-end runs of `vantage plan trajectory`: the paper's 20 × 20 m scene with three prisms and
// its art-gallery waypoints (Sec. 3.3), every method under the same limits, checked from
// trajectory.csv alone; a tall building of the sample city between two waypoints.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "support/cli.hpp"
#include "support/scenes.hpp"
#include "vantage/io/mesh.hpp"
#include "vantage/scene/scene.hpp"

using vantage::testing::run_cli;
using vantage::testing::slurp;
using vantage::testing::temp_dir;
namespace fs = std::filesystem;

namespace {

struct Row {
  double t, x, y, z, vx, vy, vz, speed;
};

std::vector<Row> read_csv(const std::string& path) {
  std::istringstream in(slurp(path));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t,x,y,z,vx,vy,vz,speed,yaw");
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    Row r{};
    char c;
    std::istringstream s(line);
    s >> r.t >> c >> r.x >> c >> r.y >> c >> r.z >> c >> r.vx >> c >> r.vy >> c >> r.vz >> c >> r.speed;
    rows.push_back(r);
  }
  return rows;
}

const char* kPaperObstacles = R"({"type":"FeatureCollection","features":[
 {"type":"Feature","properties":{"height":4},"geometry":{"type":"Polygon","coordinates":[[[3,3],[8,4],[5,8],[3,3]]]}},
 {"type":"Feature","properties":{"height":"6 m"},"geometry":{"type":"Polygon","coordinates":[[[12,3],[17,4],[16,9],[11,8],[12,3]]]}},
 {"type":"Feature","properties":{"levels":1},"geometry":{"type":"Polygon","coordinates":[[[4,12],[9,11],[10,16],[5,17],[4,12]]]}}]})";

class TrajectoryCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = temp_dir("trajectory_cli");
    std::ofstream(dir_ + "/area.geojson") << R"({"type":"Polygon","coordinates":[[[0,0],[20,0],[20,20],[0,20],[0,0]]]})";
    std::ofstream(dir_ + "/obstacles.geojson") << kPaperObstacles;
    const auto r = run_cli("plan waypoints " + site() + "--method art-gallery --out " + dir_ + "/gallery", dir_);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static std::string site() {
    return "--area " + dir_ + "/area.geojson --obstacles " + dir_ + "/obstacles.geojson --resolution 0.25 ";
  }
  // The art-gallery waypoints under the paper's Table 4 limits.
  static std::string gallery() { return "--waypoints " + dir_ + "/gallery/waypoints.csv --paper-limits --clearance 1 "; }
  static std::string dir_;
};
std::string TrajectoryCli::dir_;

}  // namespace

TEST_F(TrajectoryCli, PapersSceneEveryMethodUnderTheSameLimits) {
  const std::string out = dir_ + "/compare";
  const auto r = run_cli("plan trajectory " + site() + "--waypoints " + dir_ +
                             "/gallery/waypoints.csv --paper-limits --clearance 1 --compare --out " + out,
                         dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(out + "/trajectory.json"));
  std::map<std::string, nlohmann::json> row;
  for (const auto& c : j["comparison"]) row[c["method"].get<std::string>()] = c;
  ASSERT_EQ(row.size(), 4u);
  const auto time = [&](const char* m) { return row[m]["time_s"].get<double>(); };
  const auto cov = [&](const char* m) { return row[m]["coverage"].get<double>(); };
  // The paper's Figs. 8–9: Algorithm 2 is faster than 3D alternating and the one-altitude TOS,
  // and TOS, blind to occlusion, leaves ground behind the prisms unseen.
  EXPECT_LT(time("som"), time("3daa"));
  EXPECT_LT(time("som"), time("tos"));
  EXPECT_LT(cov("tos"), cov("som"));
  EXPECT_EQ(j["method"], "som");
  EXPECT_DOUBLE_EQ(j["limits"]["v_hor"].get<double>(), 1.2);
  // trajectory.csv alone: every limit holds at every sample, the loop returns to p1 at rest.
  const auto rows = read_csv(out + "/trajectory.csv");
  ASSERT_GT(rows.size(), 100u);
  for (const Row& s : rows) {
    ASSERT_LE(std::hypot(s.vx, s.vy), 1.2 + 1e-3) << "t " << s.t;
    ASSERT_LE(std::abs(s.vz), 0.5 + 1e-3) << "t " << s.t;
  }
  EXPECT_NEAR(rows.front().speed, 0.0, 1e-6);
  EXPECT_NEAR(rows.back().speed, 0.0, 1e-6);
  EXPECT_NEAR(std::hypot(rows.back().x - rows.front().x, rows.back().y - rows.front().y), 0.0, 1e-3);
  EXPECT_NEAR(rows.back().t, j["time_s"].get<double>(), 1e-3);
  // Accelerations by finite differences over 1 s windows: within the limits (+ sampling slack).
  for (std::size_t a = 0, b = 0; a < rows.size(); ++a) {
    while (b < rows.size() && rows[b].t < rows[a].t + 1.0) ++b;
    if (b >= rows.size()) break;
    const double dt = rows[b].t - rows[a].t;
    EXPECT_LE(std::hypot(rows[b].vx - rows[a].vx, rows[b].vy - rows[a].vy) / dt, 1.2 * 1.05 + 0.02) << "t " << rows[a].t;
    EXPECT_LE(std::abs(rows[b].vz - rows[a].vz) / dt, 0.5 * 1.05 + 0.02) << "t " << rows[a].t;
  }
  EXPECT_TRUE(fs::exists(out + "/trajectory.png"));
  EXPECT_NE(slurp(out + "/compare.md").find("| som |"), std::string::npos);
}

TEST_F(TrajectoryCli, TallBuildingBetweenTwoWaypointsIsClearedAndAnImpossibleClearanceReported) {
  // The sample city's tallest tower (x 271–296, y 128–157, 125 m) between two waypoints at 60 m.
  const std::string city = std::string(VANTAGE_SOURCE_DIR) + "/meshes/city_small.obj";
  std::ofstream(dir_ + "/tower.csv") << "x,y,z\n250,142,60\n320,142,60\n";
  const std::string args = "plan trajectory --mesh " + city + " --resolution 4 --waypoints " + dir_ + "/tower.csv ";
  const auto r = run_cli(args + "--clearance 5 --out " + dir_ + "/tower", dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(dir_ + "/tower/trajectory.json"));
  EXPECT_GE(j["min_clearance_m"].get<double>(), 5.0);
  EXPECT_TRUE(j["clearance_violations"].empty());
  EXPECT_GT(j["vias"].get<int>(), 0);  // it had to go over the tower
  // Independent check: Embree's closest point from every sample of trajectory.csv.
  vantage::scene::Scene scene;
  scene.add_mesh(vantage::io::load_mesh(city).mesh);
  scene.commit();
  double least = INFINITY, top = 0.0;
  for (const Row& s : read_csv(dir_ + "/tower/trajectory.csv"))
    least = std::min(least, scene.clearance({s.x, s.y, s.z}, 50.0)), top = std::max(top, s.z);
  EXPECT_GE(least, 5.0 - 2e-3);  // millimetre rounding of the CSV
  EXPECT_GT(top, 125.0 + 5.0);   // over the tower's roof
  // A clearance no path between these waypoints can keep is reported per curve, through the tower.
  const auto bad = run_cli(args + "--clearance 80 --out " + dir_ + "/tower80", dir_);
  ASSERT_EQ(bad.exit_code, 0) << bad.err;
  const auto k = nlohmann::json::parse(slurp(dir_ + "/tower80/trajectory.json"));
  ASSERT_FALSE(k["clearance_violations"].empty());
  EXPECT_NE(bad.err.find("closer than --clearance 80"), std::string::npos) << bad.err;
}

TEST_F(TrajectoryCli, SameSeedSameTrajectoryOnOneAndTwoThreads) {
  const std::string args = "plan trajectory " + site() + "--waypoints " + dir_ + "/gallery/waypoints.csv --delta 1 --seed 7 ";
  const auto one = run_cli(args + "--threads 1 --out " + dir_ + "/t1", dir_);
  const auto two = run_cli(args + "--threads 2 --out " + dir_ + "/t2", dir_);
  ASSERT_EQ(one.exit_code, 0) << one.err;
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_EQ(slurp(dir_ + "/t1/trajectory.csv"), slurp(dir_ + "/t2/trajectory.csv"));
}

TEST_F(TrajectoryCli, BadInputIsOneLineAndWritesNothing) {
  std::ofstream(dir_ + "/one.csv") << "x,y,z\n10,10,12\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--waypoints " + dir_ + "/gallery/waypoints.csv --v-hor 0", "--v-hor"},
      {"--waypoints " + dir_ + "/gallery/waypoints.csv --a-ver -1", "--a-ver"},
      {"--waypoints " + dir_ + "/gallery/waypoints.csv --method fast", "--method"},
      {"--waypoints " + dir_ + "/one.csv", "at least two waypoints"},
      // Fleets: K ≤ 0, more aircraft than a partition can give two waypoints each, horizon ≤ 0.
      {gallery() + "--uavs 0", "--uavs"},
      {gallery() + "--uavs 4 --fleet partition", "--uavs"},
      {gallery() + "--horizon 0", "--horizon"},
      {gallery() + "--max-uavs 3", "--max-uavs"},
  };
  for (const auto& [args, expect] : cases) {
    const std::string out = dir_ + "/bad";
    const auto r = run_cli("plan trajectory " + site() + args + " --out " + out, dir_);
    EXPECT_NE(r.exit_code, 0) << args;
    EXPECT_NE(r.err.find(expect), std::string::npos) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
}

namespace {

nlohmann::json fleet_run(const std::string& dir, const std::string& args, const std::string& name) {
  const std::string out = dir + "/" + name;
  const auto r = run_cli("plan trajectory " + args + " --out " + out + " -q", dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out + "/revisit.png"));
  return nlohmann::json::parse(slurp(out + "/fleet.json"));
}

}  // namespace

// The paper's Sec. 3.3.2: a second UAV on the surveillance loop cuts the mean time between two
// observations of a point by about 47 %.
TEST_F(TrajectoryCli, TwoUavsCutTheMeanRevisitOnThePapersScene) {
  const std::string base = site() + gallery() + "--loop ";
  const auto one = fleet_run(dir_, base, "fleet1");
  EXPECT_EQ(one["uavs"], 1);
  ASSERT_EQ(one["aircraft"].size(), 1u);
  EXPECT_TRUE(one["min_separation_m"].is_null());
  const double p1 = one["aircraft"][0]["period_s"];
  EXPECT_NEAR(one["horizon_s"].get<double>(), 3.0 * p1, 1e-6);
  for (const char* k : {"mean", "p50", "p95", "max"}) EXPECT_GT(one["revisit_s"][k].get<double>(), 0.0) << k;
  EXPECT_LE(one["revisit_s"]["max"].get<double>(), 3.0 * p1 + 1e-6);
  for (const char* mode : {"spaced", "partition"}) {
    const auto two = fleet_run(dir_, base + "--uavs 2 --fleet " + mode + " --revisit 30", std::string("fleet2") + mode);
    EXPECT_EQ(two["mode"], mode);
    ASSERT_EQ(two["aircraft"].size(), 2u);
    const double cut = 1.0 - two["revisit_s"]["mean"].get<double>() / one["revisit_s"]["mean"].get<double>();
    std::printf("paper's 20 x 20 m scene, 2 UAVs %s: mean revisit %.1f s -> %.1f s, %.0f %% lower (paper: about 47 %%)\n", mode,
                one["revisit_s"]["mean"].get<double>(), two["revisit_s"]["mean"].get<double>(), 100.0 * cut);
    EXPECT_GE(cut, 0.40) << mode;
    EXPECT_GT(two["min_separation_m"].get<double>(), 0.0);
    EXPECT_GE(two["revisited_within_share"].get<double>(), 0.0);
    // Every waypoint is flown: by both aircraft on the one loop, by exactly one in a partition.
    std::vector<int> flown(6, 0);
    for (const auto& a : two["aircraft"])
      for (const auto& w : a["waypoints"]) ++flown.at(w.get<std::size_t>());
    for (int f : flown) EXPECT_EQ(f, std::string(mode) == "spaced" ? 2 : 1) << mode;
    if (std::string(mode) == "spaced") {
      EXPECT_NEAR(two["aircraft"][1]["start_offset_s"].get<double>(), 0.5 * two["aircraft"][0]["period_s"].get<double>(), 1e-9);
    }
  }
}

TEST_F(TrajectoryCli, FleetSizeForARevisitTarget) {
  const std::string out = dir_ + "/sizing";
  const auto r = run_cli("plan trajectory " + site() + gallery() + "--loop --revisit 40 --max-uavs 3 --out " + out, dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("UAVs -> p95 revisit"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(slurp(out + "/fleet.json"));
  ASSERT_FALSE(j["uavs_curve"].empty());
  ASSERT_FALSE(j["smallest_uavs"].is_null());
  // The smallest K: some mode at K meets 40 s, none at K − 1.
  const std::size_t k = j["smallest_uavs"];
  for (const auto& c : j["uavs_curve"]) {
    if (c["uavs"].get<std::size_t>() < k) {
      EXPECT_GT(c["p95_s"].get<double>(), 40.0);
    }
  }
  EXPECT_EQ(j["uavs_curve"].back()["uavs"].get<std::size_t>(), k);
}
