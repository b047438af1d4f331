// The streamed result files (issue 33: no DOM of a long plan's records): JsonObjectStream writes
// the bytes of nlohmann's dump(2); coverage.json written record by record parses, is in that
// format, and holds every waypoint, camera and leg; the HTML page, which keeps only the legs it
// shows while parsing, still counts them all.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../../src/report/json_stream.hpp"
#include "support/cli.hpp"
#include "support/html.hpp"
#include "support/scenes.hpp"
#include "vantage/core/error.hpp"
#include "vantage/report/coverage_json.hpp"
#include "vantage/report/html_report.hpp"

using nlohmann::ordered_json;
using vantage::report::detail::JsonObjectStream;
using vantage::testing::slurp;
using vantage::testing::temp_dir;

namespace {

// The document nlohmann writes for `j`, as write_json_file writes it.
std::string dumped(const ordered_json& j) { return j.dump(2) + "\n"; }

// Every member of `j` streamed, its arrays element by element.
std::string streamed(const ordered_json& j) {
  std::ostringstream os;
  JsonObjectStream s(os);
  for (const auto& [key, value] : j.items()) {
    if (!value.is_array()) {
      s.put(key, value);
      continue;
    }
    s.begin_array(key);
    for (const auto& e : value) s.element(e);
    s.end_array();
  }
  s.finish();
  return os.str();
}

}  // namespace

TEST(JsonObjectStream, WritesTheBytesOfDump2) {
  ordered_json j;
  j["coverage"] = 0.123456789012345;
  j["tiny"] = 1e-300;
  j["negative"] = -42;
  j["count"] = std::size_t{18446744073709551615ULL};
  j["flag"] = true;
  j["none"] = nullptr;
  j["text"] = "two\nlines, a \"quote\", a tab\t and ünïcödé";
  j["empty_array"] = ordered_json::array();
  j["empty_object"] = ordered_json::object();
  j["numbers"] = {1.5, 2, -3};
  j["records"] = ordered_json::array();
  for (int k = 0; k < 3; ++k)
    j["records"].push_back({{"index", k}, {"at", {k, 0.5 * k, -k}}, {"nested", {{"deeper", {{"list", ordered_json::array()}}}}}});
  j["last"] = {{"a", ordered_json::object()}, {"b", {ordered_json::array(), ordered_json::object()}}};
  EXPECT_EQ(streamed(j), dumped(j));
  // An empty document, and a document whose only member is an empty streamed array.
  EXPECT_EQ(streamed(ordered_json::object()), dumped(ordered_json::object()));
  const ordered_json only = {{"waypoints", ordered_json::array()}};
  EXPECT_EQ(streamed(only), dumped(only));
}

TEST(JsonObjectStream, RefusesMembersInsideAnOpenArray) {
  std::ostringstream os;
  JsonObjectStream s(os);
  EXPECT_THROW(s.element(1), vantage::Error);
  s.begin_array("a");
  EXPECT_THROW(s.put("b", 1), vantage::Error);
  EXPECT_THROW(s.finish(), vantage::Error);
  s.end_array();
  EXPECT_THROW(s.end_array(), vantage::Error);
  s.finish();
  EXPECT_EQ(os.str(), "{\n  \"a\": []\n}\n");
}

namespace {

// A 2 x 1 raster target, three waypoints (a frustum camera at each), two legs (one unsafe).
struct SmallAudit {
  vantage::coverage::Target target;
  vantage::coverage::CoverageResult result;
  vantage::coverage::CoverageMetrics metrics;
  std::vector<vantage::Waypoint> waypoints;
  std::vector<vantage::io::ResolvedAltitude> altitudes;
  std::vector<vantage::Vec3> cameras;
  std::vector<std::string> sources, items;
  std::vector<vantage::scene::LegClearance> legs;
  std::vector<vantage::camera::PoseRecord> poses;
  vantage::report::AuditContext ctx;

  SmallAudit() {
    using vantage::Vec3;
    target.x0 = 0, target.y0 = 0, target.resolution_m = 1, target.nx = 2, target.ny = 1;
    target.add_sample(Vec3(0.5, 0.5, 0), Vec3::UnitZ(), 1.0);
    target.add_sample(Vec3(1.5, 0.5, 0), Vec3::UnitZ(), 1.0);
    result.count = {1, 0};
    result.best_gsd_cm = {2.0f, INFINITY};
    metrics.coverage = 0.5;
    for (int k = 0; k < 3; ++k) {
      vantage::Waypoint w;
      w.position = Vec3(k, 2.0 * k, 60.0 + k);
      waypoints.push_back(w);
      vantage::io::ResolvedAltitude a;
      a.description = "local z from the CSV, waypoint " + std::to_string(k + 1);
      altitudes.push_back(a);
      cameras.push_back(w.position);
      sources.push_back("waypoint");
      items.push_back(k == 1 ? "" : "line " + std::to_string(k + 2));
      result.camera_seen_area_m2.push_back(1.0 + k);
      result.camera_unique_area_m2.push_back(0.25 * k);
      vantage::camera::PoseRecord p;
      p.attitude.yaw_deg = 10.0 * k;
      p.yaw_source = "along the track";
      p.pitch_source = "default";
      p.roll_source = "default";
      poses.push_back(p);
    }
    legs.push_back({0, 1, 2.24, 58.0, Vec3(0.5, 1.0, 60.5), false, false});
    legs.push_back({1, 2, 2.24, 3.5, Vec3(1.5, 3.0, 61.5), false, true});
    ctx.inputs = {"plane.obj", "plan.csv"};
    ctx.waypoints = waypoints;
    ctx.altitudes = altitudes;
    ctx.cameras = cameras.size();
    ctx.camera_positions = cameras;
    ctx.camera_sources = sources;
    ctx.camera_items = items;
    ctx.camera_events["waypoint"] = 3;
    ctx.legs = legs;
    ctx.clearance_m = 5.0;
    ctx.frustum = vantage::camera::FrustumCamera{};
    ctx.poses = poses;
    ctx.warnings = {"a note"};
  }
};

}  // namespace

TEST(CoverageJson, StreamedFileIsDump2AndHoldsEveryRecord) {
  SmallAudit a;
  const std::string path = temp_dir("coverage_json_stream") + "/coverage.json";
  vantage::report::write_coverage_json(path, a.target, a.result, a.metrics, a.ctx);
  const std::string text = slurp(path);
  const ordered_json j = ordered_json::parse(text);
  EXPECT_EQ(dumped(j), text);  // parsed and dumped again by nlohmann: the same bytes
  ASSERT_EQ(j["waypoints"].size(), 3u);
  ASSERT_EQ(j["camera_positions"].size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    const auto& w = j["waypoints"][k];
    EXPECT_EQ(w["index"].get<std::size_t>(), k);
    EXPECT_EQ(w["y"].get<double>(), 2.0 * static_cast<double>(k));
    EXPECT_EQ(w["altitude_reference"], a.altitudes[k].description);
    EXPECT_EQ(w["pose"]["yaw_deg"].get<double>(), 10.0 * static_cast<double>(k));
    EXPECT_EQ(w["pose"]["yaw_source"], "along the track");
    EXPECT_EQ(w["seen_area_m2"].get<double>(), 1.0 + static_cast<double>(k));
    const auto& c = j["camera_positions"][k];
    EXPECT_EQ(c["z"].get<double>(), 60.0 + static_cast<double>(k));
    EXPECT_EQ(c["source"], "waypoint");
    EXPECT_EQ(c.contains("item"), k != 1);  // an empty item label is left out
    EXPECT_EQ(c["unique_area_m2"].get<double>(), 0.25 * static_cast<double>(k));
  }
  ASSERT_EQ(j["legs"].size(), 2u);
  EXPECT_FALSE(j["legs"][0]["unsafe"].get<bool>());
  EXPECT_TRUE(j["legs"][1]["unsafe"].get<bool>());  // 3.5 m < 5 m clearance
  EXPECT_TRUE(j["legs"][1]["intersects"].is_boolean());
  EXPECT_EQ(j["legs"][1]["at"], ordered_json({1.5, 3.0, 61.5}));
  EXPECT_EQ(j["unsafe_legs"].get<std::size_t>(), 1u);
  EXPECT_FALSE(j.contains("camera_poses"));  // photo mode: the poses are the waypoints'
  // The keys in the documented order, the per-record arrays where they always were.
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  const std::vector<std::string> expected = {
      "coverage", "covered_area_m2", "target_area_m2", "uncovered_area_m2", "samples", "covered_samples", "resolution_m",
      "grid", "cameras", "mode", "camera_events", "camera_positions", "rays_cast", "footprint_pairs", "cameras_below_surface",
      "multiplicity_histogram", "gsd_cm", "gsd_histogram_cm", "camera", "waypoints", "target", "holes", "hole_count", "legs",
      "clearance_m", "unsafe_legs", "crs", "geographic_bounds", "triangles", "inputs", "warnings", "threads", "seconds",
      "trace_seconds"};
  EXPECT_EQ(keys, expected);
}

TEST(CoverageJson, VideoModeStreamsTheCameraPosesAndTheFallbackSource) {
  SmallAudit a;
  a.ctx.mode = "video";
  a.ctx.along_track_step_m = 2.0;
  a.ctx.camera_sources = {};
  a.ctx.camera_source_fallback = "along_track";
  const std::string path = temp_dir("coverage_json_video") + "/coverage.json";
  vantage::report::write_coverage_json(path, a.target, a.result, a.metrics, a.ctx);
  const std::string text = slurp(path);
  const ordered_json j = ordered_json::parse(text);
  EXPECT_EQ(dumped(j), text);
  ASSERT_EQ(j["camera_poses"].size(), 3u);
  EXPECT_EQ(j["camera_poses"][2]["yaw_deg"].get<double>(), 20.0);
  EXPECT_FALSE(j["waypoints"][0].contains("pose"));
  for (const auto& c : j["camera_positions"]) EXPECT_EQ(c["source"], "along_track");
}

TEST(HtmlReport, CountsEveryLegWhileKeepingOnlyTheUnsafeOnes) {
  // 5 000 legs, two unsafe: the page keeps those two while parsing and still says how many in all.
  const std::string dir = temp_dir("html_report_legs");
  ordered_json j = {{"coverage", 1.0}, {"unsafe_legs", 2}, {"clearance_m", 5.0}, {"legs", ordered_json::array()}};
  for (int k = 0; k < 5000; ++k) {
    const bool bad = k == 17 || k == 4321;
    j["legs"].push_back({{"from", k}, {"to", k + 1}, {"length_m", 1.0}, {"min_clearance_m", bad ? 1.25 : 60.0},
                         {"clearance_is_lower_bound", false}, {"at", {k, 0.0, 60.0}}, {"intersects", false}, {"unsafe", bad}});
  }
  std::ofstream(dir + "/coverage.json") << j.dump(2) << "\n";
  ASSERT_EQ(vantage::report::write_html_report(dir, "legs"), 1u);
  const std::string page = slurp(dir + "/index.html");
  EXPECT_NE(page.find("2 of 5000 legs unsafe"), std::string::npos);
  const auto table = page.find("<table class=\"sortable legs\"");
  ASSERT_NE(table, std::string::npos);
  const std::string rows = page.substr(table, page.find("</table>", table) - table);
  EXPECT_EQ(vantage::testing::count_of(rows, "<tr><td"), 2u);
  EXPECT_NE(rows.find(">18<"), std::string::npos);    // leg 18 → 19 (1-based)
  EXPECT_NE(rows.find(">4322<"), std::string::npos);  // leg 4322 → 4323
}
