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

#include "support/browser.hpp"
#include "support/cli.hpp"
#include "support/scenes.hpp"
#include "vantage/core/rng.hpp"
#include "vantage/io/mesh.hpp"
#include "vantage/report/view3d.hpp"
#include "vantage/scene/scene.hpp"

using vantage::testing::run_cli;
using vantage::testing::slurp;
using vantage::testing::temp_dir;
namespace fs = std::filesystem;

namespace {

struct Row {
  int uav;
  double t, x, y, z, vx, vy, vz, speed;
};

std::vector<Row> read_csv(const std::string& path) {
  std::istringstream in(slurp(path));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "uav,t,x,y,z,vx,vy,vz,speed,yaw");
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    Row r{};
    char c;
    std::istringstream s(line);
    s >> r.uav >> c >> r.t >> c >> r.x >> c >> r.y >> c >> r.z >> c >> r.vx >> c >> r.vy >> c >> r.vz >> c >> r.speed;
    rows.push_back(r);
  }
  return rows;
}

struct Limits {
  double v_hor, v_ver, a_hor, a_ver;
};

// The worst ratio to its limit of every speed and acceleration differenced between consecutive
// samples of one aircraft in trajectory.csv: horizontal and vertical speed from the positions
// and from the velocity columns, horizontal (tangential and radial together) and vertical
// acceleration from the velocity vectors.
double worst_ratio(const std::vector<Row>& rows, const Limits& l, std::string* what) {
  double worst = 0.0;
  auto keep = [&](double r, const char* name, double t) {
    if (r > worst) worst = r, *what = std::string(name) + " at t " + std::to_string(t);
  };
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const Row& b = rows[k];
    keep(std::hypot(b.vx, b.vy) / l.v_hor, "v_hor (column)", b.t);
    keep(std::abs(b.vz) / l.v_ver, "v_ver (column)", b.t);
    if (k == 0 || rows[k - 1].uav != b.uav) continue;
    const Row& a = rows[k - 1];
    const double dt = b.t - a.t;
    EXPECT_GT(dt, 0.0) << "t " << a.t;
    if (!(dt > 0.0)) continue;
    keep(std::hypot(b.x - a.x, b.y - a.y) / dt / l.v_hor, "v_hor (positions)", a.t);
    keep(std::abs(b.z - a.z) / dt / l.v_ver, "v_ver (positions)", a.t);
    keep(std::hypot(b.vx - a.vx, b.vy - a.vy) / dt / l.a_hor, "a_hor", a.t);
    keep(std::abs(b.vz - a.vz) / dt / l.a_ver, "a_ver", a.t);
  }
  return worst;
}

// A random scene of the paper's kind: a 40 × 40 m area, three to five prisms 3–9 m tall and
// eight waypoints 10–18 m up, written into `dir`.
void random_scene(const std::string& dir, std::uint64_t seed) {
  fs::create_directories(dir);
  vantage::Rng rng(seed);
  std::ofstream(dir + "/area.geojson") << R"({"type":"Polygon","coordinates":[[[0,0],[40,0],[40,40],[0,40],[0,0]]]})";
  std::ostringstream obs;
  obs << R"({"type":"FeatureCollection","features":[)";
  const int prisms = 3 + int(rng.below(3));
  for (int k = 0; k < prisms; ++k) {
    const double x = rng.uniform(4, 30), y = rng.uniform(4, 30), w = rng.uniform(3, 7), h = rng.uniform(3, 9);
    obs << (k ? "," : "") << R"({"type":"Feature","properties":{"height":)" << h
        << R"(},"geometry":{"type":"Polygon","coordinates":[[[)" << x << "," << y << "],[" << x + w << "," << y << "],[" << x + w
        << "," << y + w << "],[" << x << "," << y + w << "],[" << x << "," << y << "]]]}}";
  }
  obs << "]}";
  std::ofstream(dir + "/obstacles.geojson") << obs.str();
  std::ofstream w(dir + "/waypoints.csv");
  w << "x,y,z\n";
  for (int k = 0; k < 8; ++k) w << rng.uniform(1, 39) << "," << rng.uniform(1, 39) << "," << rng.uniform(10, 18) << "\n";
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
  // The default is auto: the fastest of the four (tos, blind to occlusion, covers less).
  EXPECT_EQ(j["requested_method"], "auto");
  for (const auto& [m, c] : row)
    if (m != "tos") {
      EXPECT_LE(j["time_s"].get<double>(), c["time_s"].get<double>() + 1e-9) << m;
    }
  EXPECT_EQ(row[j["method"].get<std::string>()]["chosen"], true);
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
    // view3d.html: revisit colours on revisit.png's bins; a partition's loops each in its aircraft's colour.
    const std::string page = slurp(dir_ + "/fleet2" + mode + "/view3d.html");
    EXPECT_EQ(page.empty(), !vantage::report::view3d_available()) << mode;
    if (!page.empty()) {
      const nlohmann::json spec = vantage::testing::view3d_page_spec(page);
      const nlohmann::json side = nlohmann::json::parse(slurp(dir_ + "/fleet2" + mode + "/revisit.map.json"));
      ASSERT_TRUE(spec["revisit"].is_object()) << mode;
      for (const auto& row : spec["revisit"]["rows"]) {
        const std::string label = row["label"];
        EXPECT_TRUE(std::any_of(side["legend"].begin(), side["legend"].end(),
                                [&](const nlohmann::json& l) { return l["text"].get<std::string>().rfind(label, 0) == 0; }))
            << label << " is not a bin of revisit.png";
      }
      if (std::string(mode) == "partition") {
        ASSERT_EQ(spec["aircraft"].size(), 2u);
        EXPECT_NE(spec["aircraft"][0]["colour"], spec["aircraft"][1]["colour"]);
        EXPECT_EQ(spec["paths"].size(), 2u);
        EXPECT_EQ(spec["path_aircraft"], nlohmann::json::array({1, 2}));
      } else {
        EXPECT_EQ(spec["paths"].size(), 1u) << "spaced aircraft share one loop";
      }
    }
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

// Issue 35: the limits hold when trajectory.csv itself is differentiated, for every method on
// random scenes, at the default limits and sampling and at the paper's; and auto, run on the
// same scenes, is never slower than a method it could have kept.
TEST_F(TrajectoryCli, EveryMethodsCsvKeepsTheLimitsAndAutoIsNeverSlower) {
  const Limits defaults{10, 3, 3, 2}, paper{1.2, 0.5, 1.2, 0.5};
  for (std::uint64_t seed : {11u, 12u, 13u}) {
    const std::string scene = dir_ + "/random" + std::to_string(seed);
    random_scene(scene, seed);
    const std::string args = "plan trajectory --area " + scene + "/area.geojson --obstacles " + scene +
                             "/obstacles.geojson --resolution 0.5 --waypoints " + scene +
                             "/waypoints.csv --clearance 1 --ea-generations 30 ";
    for (const bool use_paper : {false, true}) {
      if (use_paper && seed != 11u) continue;  // the paper's limits on one scene: the suite stays short
      const std::string lim = use_paper ? "--paper-limits " : "";
      std::map<std::string, nlohmann::json> alone;
      for (const char* m : {"som", "tos", "3daa", "ea"}) {
        const std::string out = scene + "/" + m + (use_paper ? "-paper" : "");
        const auto r = run_cli(args + lim + "--method " + m + " --out " + out, dir_);
        ASSERT_EQ(r.exit_code, 0) << r.err;
        std::string what;
        const double worst = worst_ratio(read_csv(out + "/trajectory.csv"), use_paper ? paper : defaults, &what);
        EXPECT_LE(worst, 1.005) << "seed " << seed << " " << m << (use_paper ? " paper" : "") << ": " << what;
        alone[m] = nlohmann::json::parse(slurp(out + "/trajectory.json"));
        EXPECT_EQ(alone[m]["method"], m);
        EXPECT_TRUE(alone[m]["comparison"].empty()) << "one method asked: no comparison";
      }
      const std::string out = scene + "/auto" + (use_paper ? "-paper" : "");
      const auto r = run_cli(args + lim + "--out " + out, dir_);
      ASSERT_EQ(r.exit_code, 0) << r.err;
      EXPECT_NE(r.out.find("auto: "), std::string::npos) << r.out;
      const auto j = nlohmann::json::parse(slurp(out + "/trajectory.json"));
      EXPECT_EQ(j["requested_method"], "auto");
      ASSERT_EQ(j["comparison"].size(), 4u);
      std::string what;
      EXPECT_LE(worst_ratio(read_csv(out + "/trajectory.csv"), use_paper ? paper : defaults, &what), 1.005) << what;
      // The bar: the best coverage through the given waypoints (tos flies its own lattice).
      const double best_cov = std::max({alone["som"]["coverage"].get<double>(), alone["3daa"]["coverage"].get<double>(),
                                        alone["ea"]["coverage"].get<double>()});
      const std::string chosen = j["method"].get<std::string>();
      std::size_t fewest = 1u << 30;
      for (const auto& c : j["comparison"]) fewest = std::min(fewest, c["clearance_violations"].get<std::size_t>());
      for (const auto& c : j["comparison"]) {
        const std::string m = c["method"].get<std::string>();
        // Each row is that method's own run (deterministic), and auto is not slower than any
        // method it may keep (coverage within 0.1 point of the best, fewest violations).
        EXPECT_NEAR(c["time_s"].get<double>(), alone[m]["time_s"].get<double>(), 1e-9) << m;
        const bool eligible =
            c["coverage"].get<double>() >= best_cov - 1e-3 && c["clearance_violations"].get<std::size_t>() == fewest;
        if (eligible) {
          EXPECT_LE(j["time_s"].get<double>(), c["time_s"].get<double>() + 1e-9) << "seed " << seed << " " << m;
        } else if (c["time_s"].get<double>() < j["time_s"].get<double>()) {
          EXPECT_FALSE(c["note"].get<std::string>().empty()) << m << " faster, left out without a reason";
        }
        EXPECT_NEAR(c["behind_s"].get<double>(), c["time_s"].get<double>() - j["time_s"].get<double>(), 1e-9);
        EXPECT_EQ(c["chosen"].get<bool>(), m == chosen);
      }
    }
  }
}

// Issue 35: a fleet reports the fleet. With K aircraft on separate loops trajectory.json's
// time_s is the slowest aircraft's, aircraft[] holds each one's numbers, trajectory.csv every
// aircraft's samples; the union coverage is named as such; K + 1 aircraft are never slower.
TEST_F(TrajectoryCli, PartitionFleetReportsTheMakespanAndMoreAircraftAreNeverSlower) {
  const std::string scene = dir_ + "/fleet-scene";
  random_scene(scene, 21);
  {
    std::ofstream w(scene + "/waypoints.csv");  // twelve waypoints: three aircraft of four
    vantage::Rng rng(5);
    w << "x,y,z\n";
    for (int k = 0; k < 12; ++k) w << rng.uniform(1, 39) << "," << rng.uniform(1, 39) << "," << rng.uniform(10, 18) << "\n";
  }
  const std::string args = "plan trajectory --area " + scene + "/area.geojson --obstacles " + scene +
                           "/obstacles.geojson --resolution 0.5 --waypoints " + scene +
                           "/waypoints.csv --clearance 1 "
                           "--method 3daa ";
  double previous = INFINITY;
  for (int k = 1; k <= 3; ++k) {
    const std::string out = scene + "/uavs" + std::to_string(k);
    const auto r = run_cli(args + "--uavs " + std::to_string(k) + " --out " + out + " --out-plan " + out + "-plan.csv", dir_);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(slurp(out + "/trajectory.json"));
    ASSERT_EQ(j["aircraft"].size(), std::size_t(k));
    double slowest = 0.0, length = 0.0;
    std::size_t count = 0;
    for (const auto& a : j["aircraft"]) {
      slowest = std::max(slowest, a["time_s"].get<double>());
      length += a["length_m"].get<double>();
      count += a["count"].get<std::size_t>();
      EXPECT_GT(a["coverage"].get<double>(), 0.0);
      EXPECT_LE(a["coverage"].get<double>(), j["coverage"].get<double>() + 1e-12) << "one path sees no more than all";
    }
    EXPECT_DOUBLE_EQ(j["time_s"].get<double>(), slowest);
    EXPECT_NEAR(j["length_m"].get<double>(), length, 1e-9);
    EXPECT_EQ(count, 12u) << "every waypoint flown once";
    if (k > 1) {
      EXPECT_NE(j["coverage_of"].get<std::string>().find("union"), std::string::npos);
      EXPECT_NE(r.out.find("UAV " + std::to_string(k) + ":"), std::string::npos) << r.out;
    }
    // trajectory.csv: every aircraft's samples, each ending at its own time.
    const auto rows = read_csv(out + "/trajectory.csv");
    std::map<int, double> last;
    for (const Row& row : rows) last[row.uav] = row.t;
    ASSERT_EQ(last.size(), std::size_t(k));
    for (int u = 1; u <= k; ++u) EXPECT_NEAR(last[u], j["aircraft"][u - 1]["time_s"].get<double>(), 1e-5) << "uav " << u;
    std::string what;
    EXPECT_LE(worst_ratio(rows, {10, 3, 3, 2}, &what), 1.005) << what;
    std::printf("fleet scene, 3daa, %d UAV(s): makespan %.1f s\n", k, j["time_s"].get<double>());
    EXPECT_LE(j["time_s"].get<double>(), previous + 1e-9) << k << " aircraft slower than " << k - 1;
    previous = j["time_s"].get<double>();
  }
}

// --out-plan's speeds: the horizontal chord between plan waypoints over the time the profile
// takes between them, so never above v_hor.
TEST_F(TrajectoryCli, OutPlanSpeedsKeepTheHorizontalLimit) {
  const std::string out = dir_ + "/plan-speeds";
  const auto r = run_cli("plan trajectory " + site() + gallery() + "--method som --out " + out + " --out-plan " + out +
                             "/plan.plan --crs EPSG:32633 --origin 500000,5000000",
                         dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto plan = nlohmann::json::parse(slurp(out + "/plan.plan"));
  int speeds = 0;
  for (const auto& item : plan["mission"]["items"])
    if (item.value("command", 0) == 178) {  // MAV_CMD_DO_CHANGE_SPEED: param2 the speed
      EXPECT_LE(item["params"][1].get<double>(), 1.2 * 1.005);
      EXPECT_GT(item["params"][1].get<double>(), 0.0);
      ++speeds;
    }
  EXPECT_GT(speeds, 0);
}
