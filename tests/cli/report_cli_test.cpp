// Every command that writes an --out folder writes report.html in it: the page `vantage report`
// writes over that folder, part of the command's output set (staged with it: a run that fails
// leaves none). One fast run of each command on the sample city, 8 m cells.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "support/cli.hpp"
#include "support/html.hpp"
#include "support/scenes.hpp"
#include "vantage/report/coverage_json.hpp"
#include "vantage/report/fleet_files.hpp"

using namespace vantage::testing;
namespace fs = std::filesystem;

namespace {

const std::string kSite = "--mesh " + kSampleCity + " --resolution 8 ";

class ReportCli : public ::testing::Test {
 protected:
  // The runs are made once per build of the CLI (support/cli.hpp), from inside their folder
  // with relative paths, so that the folder can be renamed into place with its inputs found.
  static void SetUpTestSuite() {
    dir_ = vantage::testing::shared_runs("report_cli", [](const std::string& mine) {
      auto ok = [&](const std::string& args) {
        const auto r = run_cli(args + " -q", mine, mine);
        EXPECT_EQ(r.exit_code, 0) << args << "\n" << r.err;
      };
      ok("audit " + kSite + "--waypoints " + kSampleCityPlan + " --out audit");
      ok("optimize " + kSite + "--waypoints " + kSampleCityPlan + " --zmin 20 --zmax 180 --max-evaluations 40 --out optimize");
      ok("plan waypoints " + kSite + "--method greedy --zmax 180 --out plan");
      ok("plan fill-gaps " + kSite + "--waypoints " + kSampleCityPlan + " --zmax 180 --target-coverage 0.99 --out fill");
      ok("plan tour " + kSite + "--waypoints plan/waypoints.csv --turn-radius 40 --out tour");
      ok("plan trajectory " + kSite + "--waypoints plan/waypoints.csv --out trajectory");
    });
  }
  static nlohmann::json json(const std::string& file) { return nlohmann::json::parse(slurp(dir_ + "/" + file)); }
  // The section of `result` (audit/coverage.json …) in the folder's own report.html.
  static std::string page_section(const std::string& folder, const std::string& result) {
    return html_section(slurp(dir_ + "/" + folder + "/report.html"), result);
  }
  static std::string dir_;
};
std::string ReportCli::dir_;

}  // namespace

TEST_F(ReportCli, EachCommandsReportShowsTheNumbersOfItsJson) {
  const auto audit = json("audit/coverage.json");
  std::string s = page_section("audit", "coverage.json");
  ASSERT_FALSE(s.empty());
  EXPECT_EQ(html_tile(s, "coverage"), audit["coverage"].get<double>());
  EXPECT_EQ(html_tile(s, "gsd_cm\\.p95"), audit["gsd_cm"]["p95"].get<double>());
  EXPECT_EQ(html_tile(s, "hole_count"), audit["hole_count"].get<double>());

  const auto opt = json("optimize/optimize.json");
  s = page_section("optimize", "optimize.json");
  ASSERT_FALSE(s.empty());
  EXPECT_EQ(html_tile(s, "after\\.coverage"), opt["after"]["coverage"].get<double>());
  EXPECT_EQ(html_tile(s, "before\\.coverage"), opt["before"]["coverage"].get<double>());
  EXPECT_EQ(html_tile(s, "after\\.mean_gsd_cm"), opt["after"]["mean_gsd_cm"].get<double>());

  const auto plan = json("plan/waypoints.json");
  s = page_section("plan", "waypoints.json");
  ASSERT_FALSE(s.empty());
  EXPECT_EQ(html_tile(s, "coverage"), plan["coverage"].get<double>());
  EXPECT_EQ(html_tile(s, "count"), plan["count"].get<double>());

  const auto fill = json("fill/fill_gaps.json");
  s = page_section("fill", "fill_gaps.json");
  ASSERT_FALSE(s.empty());
  EXPECT_EQ(html_tile(s, "coverage"), fill["coverage"].get<double>());
  EXPECT_EQ(html_tile(s, "added"), fill["added"].get<double>());

  const auto tour = json("tour/tour.json");
  s = page_section("tour", "tour.json");
  ASSERT_FALSE(s.empty());
  EXPECT_EQ(html_tile(s, "length_m"), tour["length_m"].get<double>());
  EXPECT_EQ(html_tile(s, "flight_time_s"), tour["flight_time_s"].get<double>());
  // A closed tour also evaluates its revisits: the fleet section is on the page too.
  if (fs::exists(dir_ + "/tour/fleet.json")) {
    EXPECT_FALSE(page_section("tour", "fleet.json").empty());
  }

  const auto traj = json("trajectory/trajectory.json");
  s = page_section("trajectory", "trajectory.json");
  ASSERT_FALSE(s.empty());
  EXPECT_EQ(html_tile(s, "length_m"), traj["length_m"].get<double>());
  EXPECT_EQ(html_tile(s, "time_s"), traj["time_s"].get<double>());
  EXPECT_EQ(html_tile(s, "min_clearance_m"), traj["min_clearance_m"].get<double>());
}

TEST_F(ReportCli, TheCommandsPageIsTheOneVantageReportWritesOverTheFolder) {
  // Same folder, same inputs (run from the folder the runs were made in, so that their relative
  // input paths resolve alike): the same bytes, and the page's images are files that exist.
  // Two folders (every command commits through the same Run::commit; each `vantage report`
  // costs a process start): the one with the most maps, and a tour with its fleet and an input
  // given by a relative path.
  for (const char* folder : {"optimize", "tour"}) {
    const std::string d = dir_ + "/" + folder;
    const auto r = run_cli("report " + d + " --out " + d + "/again.html", dir_, dir_);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(slurp(d + "/report.html"), slurp(d + "/again.html")) << folder;
    const std::string page = slurp(d + "/report.html");
    for (const auto& src : vantage::testing::all_matches(page, "src=\"([^\"]+\\.png)\""))
      EXPECT_TRUE(fs::exists(d + "/" + src)) << folder << ": " << src;
    EXPECT_EQ(page.find(".staging-"), std::string::npos) << folder;
    EXPECT_EQ(page.find("not found from here"), std::string::npos) << folder;  // every input checksummed
    fs::remove(d + "/again.html");
  }
}

TEST_F(ReportCli, OptimizesGsdMapsAreZoomableWithLegendWaypointsAndHoles) {
  const std::string page = slurp(dir_ + "/optimize/report.html");
  for (const char* map : {"gsd_before", "gsd_after"}) {
    const auto side = json(std::string("optimize/") + map + ".map.json");
    // Four GSD bins, never seen and no target, each with a swatch; the shares add up to 100 %.
    ASSERT_EQ(side["legend"].size(), 7u);
    double share = 0.0;
    for (std::size_t k = 1; k < 6; ++k) {
      EXPECT_EQ(side["legend"][k]["swatch_px"].size(), 4u);
      share += std::stod(side["legend"][k]["value"].get<std::string>());
    }
    EXPECT_NEAR(share, 100.0, 0.35);  // five shares rounded to 0.1 %
    EXPECT_EQ(side["waypoints"].size(), json("optimize/optimize.json")["waypoints"].size());
    // The viewer block of this map: a pan/zoom viewer (not a plain image), one marker per
    // waypoint and per hole its sidecar lists.
    const std::string id = "r1-" + std::string(map);
    const auto at = page.find("data-map=\"" + id + "\"");
    ASSERT_NE(at, std::string::npos) << map;
    const std::string block = page.substr(at, page.find("</figure>", at) - at);
    EXPECT_NE(block.find("<div class=\"map-viewer\""), std::string::npos) << map;
    EXPECT_EQ(count_of(block, "\"kind\":\"waypoint\""), side["waypoints"].size());
    EXPECT_EQ(count_of(block, "\"kind\":\"hole\""), side["holes"].size());
    EXPECT_EQ(count_of(block, "class=\"swatch\""), 6u);
  }
}

TEST_F(ReportCli, AFailingRunLeavesNoReport) {
  // Refused after the run set up its staged output (40 loops of a partition need 80
  // waypoints, the plan has 10 or so): nothing under --out, no page.
  const std::string args = "plan trajectory " + kSite + "--waypoints plan/waypoints.csv --uavs 40 --out ";
  const auto r = run_cli(args + dir_ + "/failed", dir_, dir_);
  ASSERT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--uavs 40"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ + "/failed/report.html"));
  EXPECT_FALSE(fs::exists(dir_ + "/failed"));
  // Over the folder of an earlier run: its page stays as it was.
  const std::string before = slurp(dir_ + "/trajectory/report.html");
  ASSERT_NE(run_cli(args + dir_ + "/trajectory", dir_, dir_).exit_code, 0);
  EXPECT_EQ(slurp(dir_ + "/trajectory/report.html"), before);
}

// The typed readers the report reads through hold what the files hold (read here a second time
// without a schema): coverage.json's holes, legs and waypoints, fleet.json's aircraft and revisit.
TEST_F(ReportCli, TypedReadersHoldWhatTheFilesHold) {
  const auto raw = json("audit/coverage.json");
  const vantage::report::AuditSummary a = vantage::report::read_coverage_json(dir_ + "/audit/coverage.json");
  EXPECT_EQ(a.clearance_m, raw["clearance_m"].get<double>());
  EXPECT_EQ(a.footprint_pairs, raw["footprint_pairs"].get<std::uint64_t>());
  EXPECT_EQ(a.gsd_max_cm, raw["gsd_cm"]["max"].get<double>());
  ASSERT_EQ(a.holes.size(), raw["holes"].size());
  ASSERT_FALSE(a.holes.empty());
  EXPECT_EQ(a.holes[0].area_m2, raw["holes"][0]["area_m2"].get<double>());
  EXPECT_EQ(a.holes[0].centroid.y(), raw["holes"][0]["centroid"][1].get<double>());
  ASSERT_EQ(a.leg_records.size(), raw["legs"].size());
  EXPECT_EQ(a.leg_records.back().to, raw["legs"].back()["to"].get<std::size_t>());
  EXPECT_EQ(a.leg_records.back().at.z(), raw["legs"].back()["at"][2].get<double>());
  ASSERT_EQ(a.waypoints.size(), raw["waypoints"].size());
  EXPECT_EQ(a.waypoints[3].position.x(), raw["waypoints"][3]["x"].get<double>());
  EXPECT_EQ(*a.waypoints[3].unique_area_m2, raw["waypoints"][3]["unique_area_m2"].get<double>());
  EXPECT_EQ(a.multiplicity_histogram_m2.size(), raw["multiplicity_histogram"].size());
  EXPECT_EQ(a.warnings.size(), raw["warnings"].size());

  ASSERT_TRUE(fs::exists(dir_ + "/tour/fleet.json"));
  const auto fleet = json("tour/fleet.json");
  const vantage::report::FleetRecord f = vantage::report::read_fleet_json(dir_ + "/tour/fleet.json");
  EXPECT_EQ(f.uavs, fleet["uavs"].get<std::size_t>());
  EXPECT_EQ(f.mode, fleet["mode"].get<std::string>());
  ASSERT_EQ(f.aircraft.size(), fleet["aircraft"].size());
  EXPECT_EQ(f.aircraft[0].waypoints, fleet["aircraft"][0]["waypoints"].get<std::vector<std::size_t>>());
  EXPECT_EQ(f.aircraft[0].period_s, fleet["aircraft"][0]["period_s"].get<double>());
  EXPECT_EQ(f.revisit.p95_s, fleet["revisit_s"]["p95"].get<double>());
  EXPECT_EQ(f.revisit.seen_share, fleet["seen_share"].get<double>());
  EXPECT_EQ(f.min_separation_m.has_value(), !fleet["min_separation_m"].is_null());
}
