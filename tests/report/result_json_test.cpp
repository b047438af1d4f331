// Each result file has one writer and one reader: what the writer puts in, the reader gets out.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "support/scenes.hpp"
#include "vantage/core/error.hpp"
#include "vantage/report/fill_gaps_json.hpp"
#include "vantage/report/optimize_json.hpp"
#include "vantage/report/waypoints_json.hpp"

using namespace vantage;

TEST(ResultJson, WaypointsRecordRoundTrips) {
  const auto dir = vantage::testing::temp_dir("waypoints_json");
  report::WaypointsRecord r;
  r.count = 2;
  r.method = "lattice";
  r.bound = 17;
  r.bound_kind = "kershner_lower";
  r.coverage = 0.987654321;
  r.target_area_m2 = 630000;
  r.hole_count = 3;
  r.status = "complete";
  r.samples = 250000;
  r.resolution_m = 2;
  r.camera.fov_deg = 80;
  r.camera.max_gsd_cm = 3.5;
  r.seed = 7;
  r.inputs = {"a.obj", "b.geojson"};
  r.altitude_optimizer = plan::AltitudeRefinement{"converged", 0.99, 0.98, 50, 42.5, 123, 0.5};
  r.detail_numbers = {{"side_m", 86.6}};
  r.detail_texts = {{"note", "x"}};
  r.detail_lists = {{"heights_m", {30, 60}}};
  r.warnings = {"w1"};
  r.waypoints = {{Vec3(1, 2, 3), 10, 5}, {Vec3(4, 5, 6), 20, 15}};
  report::write_waypoints_json(dir + "/waypoints.json", r);
  const auto b = report::read_waypoints_json(dir + "/waypoints.json");
  EXPECT_EQ(b.count, 2u);
  EXPECT_EQ(b.method, "lattice");
  ASSERT_TRUE(b.bound);
  EXPECT_EQ(*b.bound, 17);
  EXPECT_EQ(b.bound_kind, "kershner_lower");
  EXPECT_EQ(b.coverage, r.coverage);
  EXPECT_EQ(b.hole_count, 3u);
  EXPECT_EQ(b.camera.fov_deg, 80);
  ASSERT_TRUE(b.camera.max_gsd_cm);
  EXPECT_EQ(*b.camera.max_gsd_cm, 3.5);
  EXPECT_FALSE(b.camera.max_range_m);
  EXPECT_EQ(b.seed, 7u);
  EXPECT_EQ(b.inputs, r.inputs);
  ASSERT_TRUE(b.altitude_optimizer);
  EXPECT_EQ(b.altitude_optimizer->mean_height_after_m, 42.5);
  EXPECT_EQ(b.altitude_optimizer->evaluations, 123u);
  EXPECT_EQ(b.detail_numbers, r.detail_numbers);
  EXPECT_EQ(b.detail_texts, r.detail_texts);
  EXPECT_EQ(b.detail_lists, r.detail_lists);
  EXPECT_EQ(b.warnings, r.warnings);
  ASSERT_EQ(b.waypoints.size(), 2u);
  EXPECT_EQ(b.waypoints[1].position, Vec3(4, 5, 6));
  EXPECT_EQ(b.waypoints[1].unique_area_m2, 15);
}

TEST(ResultJson, FillGapsRecordRoundTrips) {
  const auto dir = vantage::testing::temp_dir("fill_gaps_json");
  report::FillGapsRecord r;
  r.count_before = 16;
  r.added = 2;
  r.count = 18;
  r.coverage_before = 0.97;
  r.coverage = 0.996;
  r.target_coverage = 0.995;
  r.status = "reached";
  r.route_length_before_m = 2016;
  r.route_length_m = 2503.25;
  r.closed = true;
  r.inserted_at = {3, 9};
  r.inputs = {"c.obj"};
  report::write_fill_gaps_json(dir + "/fill_gaps.json", r);
  const auto b = report::read_fill_gaps_json(dir + "/fill_gaps.json");
  EXPECT_EQ(b.count_before, 16u);
  EXPECT_EQ(b.added, 2u);
  EXPECT_EQ(b.coverage, 0.996);
  EXPECT_EQ(b.status, "reached");
  EXPECT_EQ(b.route_length_m, 2503.25);
  EXPECT_TRUE(b.closed);
  EXPECT_EQ(b.inserted_at, r.inserted_at);
  EXPECT_EQ(b.inputs, r.inputs);
}

TEST(ResultJson, ReadersNameTheFileOfAMalformedOrMistypedResult) {
  const auto dir = vantage::testing::temp_dir("bad_result_json");
  std::ofstream(dir + "/optimize.json") << "{\"before\": {\"coverage\": 0.5,";
  try {
    report::read_optimize_json(dir + "/optimize.json");
    FAIL() << "malformed JSON was read";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("optimize.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("malformed"), std::string::npos) << e.what();
  }
  std::ofstream(dir + "/fill_gaps.json") << "{\"added\": \"two\"}";
  try {
    report::read_fill_gaps_json(dir + "/fill_gaps.json");
    FAIL() << "a string count was read";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("\"added\""), std::string::npos) << e.what();
  }
}
