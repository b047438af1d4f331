// `vantage plan methods` and the status every result file carries (issue 26): a tour cut short by
// --max-seconds says stopped_at_budget and is still a valid tour; a lattice plan and its tour,
// under no pressure, say complete.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <set>

#include "support/cli.hpp"
#include "support/scenes.hpp"
#include "vantage/io/tsplib.hpp"
#include "vantage/plan/planner.hpp"

using vantage::testing::run_cli;
using vantage::testing::slurp;
using vantage::testing::temp_dir;

namespace {

nlohmann::json read_json(const std::string& path) { return nlohmann::json::parse(slurp(path)); }

bool is_permutation_of_n(std::vector<std::size_t> order, std::size_t n) {
  std::sort(order.begin(), order.end());
  std::vector<std::size_t> all(n);
  std::iota(all.begin(), all.end(), 0);
  return order == all;
}

}  // namespace

TEST(PlanMethodsCli, JsonListsEveryRegisteredMethodWithItsFamily) {
  const std::string dir = temp_dir("plan_methods");
  const auto r = run_cli("plan methods --json", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.is_array());
  const auto& methods = vantage::plan::planner_methods();
  ASSERT_EQ(j.size(), methods.size());
  std::map<std::string, std::set<std::string>> by_family;
  for (std::size_t k = 0; k < j.size(); ++k) {
    EXPECT_EQ(j[k]["name"], methods[k].name);
    EXPECT_EQ(j[k]["family"], vantage::plan::family_name(methods[k].family));
    EXPECT_EQ(j[k]["description"], methods[k].description);
    by_family[j[k]["family"].get<std::string>()].insert(j[k]["name"].get<std::string>());
  }
  // The methods the commands accept, each under its family.
  EXPECT_EQ(by_family["waypoints"], (std::set<std::string>{"lattice", "art-gallery", "greedy"}));
  EXPECT_EQ(by_family["tour"], (std::set<std::string>{"alternating", "spiral", "csa", "dp", "ga", "gwo"}));
  EXPECT_EQ(by_family["trajectory"], (std::set<std::string>{"som", "tos", "3daa", "ea", "auto"}));
  EXPECT_EQ(by_family.size(), 3u);
  // The table: one line per method.
  const auto t = run_cli("plan methods", dir);
  ASSERT_EQ(t.exit_code, 0) << t.err;
  for (const auto& m : methods) EXPECT_NE(t.out.find(m.name + " "), std::string::npos) << m.name;
  EXPECT_EQ(std::count(t.out.begin(), t.out.end(), '\n'), long(methods.size()));
}

// TSPLIB rat783 as waypoints and 0.05 s: the ETSP search stops at the budget, the tour is built on
// the order it had, written, and says so.
TEST(PlanStatusCli, Rat783TourWithinAFiftiethOfASecondIsStoppedAtBudget) {
  const std::string tsp = std::string(VANTAGE_SHARED_DATA) + "/tsplib/rat783.tsp";
  if (!std::filesystem::exists(tsp)) GTEST_SKIP() << "shared data absent";
  const std::string dir = temp_dir("status_rat783");
  const auto inst = vantage::io::read_tsplib(tsp);
  {
    std::ofstream csv(dir + "/rat783.csv");
    csv << "x,y,z\n";
    for (const auto& p : inst.points) csv << p.x() << ',' << p.y() << ",100\n";
  }
  const auto r = run_cli("plan tour -q --waypoints " + dir + "/rat783.csv --turn-radius 5 --max-seconds 0.05 --out " + dir + "/out", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("stopped at --max-seconds 0.05"), std::string::npos) << r.err;
  const auto j = read_json(dir + "/out/tour.json");
  EXPECT_EQ(j["status"], "stopped_at_budget");
  EXPECT_EQ(j["count"], inst.points.size());
  EXPECT_TRUE(is_permutation_of_n(j["order"].get<std::vector<std::size_t>>(), inst.points.size()));
  EXPECT_EQ(j["legs"].size(), inst.points.size());  // closed: one leg per waypoint
}

// A lattice plan of 24 waypoints and the tour through them: nothing stops either.
TEST(PlanStatusCli, LatticePlanAndItsTwentyFourWaypointTourAreComplete) {
  const std::string dir = temp_dir("status_lattice");
  std::ofstream(dir + "/area.geojson") << R"({"type":"Polygon","coordinates":[[[0,0],[600,0],[600,400],[0,400],[0,0]]]})";
  const auto w = run_cli("plan waypoints -q --area " + dir + "/area.geojson --method lattice --altitude 74 --resolution 10"
                         " --max-seconds 600 --out " + dir + "/plan", dir);
  ASSERT_EQ(w.exit_code, 0) << w.err;
  const auto wj = read_json(dir + "/plan/waypoints.json");
  EXPECT_EQ(wj["status"], "complete");
  ASSERT_EQ(wj["count"], 24) << "the lattice of this area and altitude";
  const auto t = run_cli("plan tour -q --area " + dir + "/area.geojson --waypoints " + dir + "/plan/waypoints.csv"
                         " --resolution 10 --max-seconds 600 --out " + dir + "/tour", dir);
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_EQ(t.err.find("stopped at"), std::string::npos) << t.err;
  const auto tj = read_json(dir + "/tour/tour.json");
  EXPECT_EQ(tj["status"], "complete");
  EXPECT_EQ(tj["count"], 24);
}
