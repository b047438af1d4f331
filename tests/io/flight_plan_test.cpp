#include "vantage/io/flight_plan.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/errors.hpp"
#include "vantage/core/error.hpp"
#include "vantage/io/georeference.hpp"
#include "vantage/io/plan_resolve.hpp"

using namespace vantage;
using namespace vantage::io;

namespace {

constexpr double kCm = 0.01;

std::string temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("vantage_plan_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

std::string write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// UTM 32N with the local origin near the format notes' example site (46.5 N, 7.9 E) and
/// U = 1600 m, so that AMSL and local z differ.
Georeference site_georef() {
  const Vec3 o = Georeference("EPSG:32632").local_from_wgs84(46.5, 7.9, 0.0);
  return Georeference("EPSG:32632", Vec3(std::round(o.x()), std::round(o.y()), 1600.0));
}

/// A tilted plane, z = 100 + 0.1 x in the local frame, everywhere.
std::optional<double> tilted_plane(double x, double /*y*/) { return 100.0 + 0.1 * x; }

using vantage::testing::expect_error;

// The mission of the format notes (§3.1, §3.2, §3.3), stated three ways: WP1 60 m above home
// (1650 m AMSL), WP2 at 1720 m AMSL, a camera trigger between them, then RTL.
const char* kMissionPlan = R"({
  "fileType": "Plan", "version": 1, "groundStation": "QGroundControl",
  "mission": {
    "version": 2, "firmwareType": 3, "vehicleType": 2, "cruiseSpeed": 15, "hoverSpeed": 5,
    "globalPlanAltitudeMode": 0, "plannedHomePosition": [46.5000, 7.9000, 1650.0],
    "items": [
      {"type": "SimpleItem", "command": 16, "frame": 3, "doJumpId": 1, "autoContinue": true,
       "Altitude": 60, "AltitudeMode": 1, "AMSLAltAboveTerrain": null,
       "params": [0, 2, 0, 90, 46.5010, 7.9012, 60]},
      {"type": "SimpleItem", "command": 206, "frame": 2, "doJumpId": 2, "autoContinue": true,
       "params": [25, 0, 1, 0, 0, 0, 0]},
      {"type": "SimpleItem", "command": 16, "frame": 0, "doJumpId": 3, "autoContinue": true,
       "Altitude": 1720, "AltitudeMode": 2, "AMSLAltAboveTerrain": null,
       "params": [0, 2, 0, null, 46.5020, 7.9024, 1720]},
      {"type": "SimpleItem", "command": 20, "frame": 2, "doJumpId": 4, "autoContinue": true,
       "params": [0, 0, 0, 0, 0, 0, 0]}
    ]
  },
  "geoFence": {"version": 2, "circles": [], "polygons": []},
  "rallyPoints": {"version": 2, "points": []}
})";

const char* kMissionWpl =
    "QGC WPL 110\n"
    "0\t1\t0\t16\t0\t0\t0\t0\t46.500000\t7.900000\t1650.000000\t1\n"
    "1\t0\t3\t16\t0\t2\t0\t90\t46.501000\t7.901200\t60.000000\t1\n"
    "2\t0\t3\t206\t25\t0\t1\t0\t0\t0\t0\t1\n"
    "3\t0\t0\t16\t0\t2\t0\tnan\t46.502000\t7.902400\t1720.000000\t1\n"
    "4\t0\t3\t20\t0\t0\t0\t0\t0\t0\t0\t1\n";

const char* kMissionKml = R"(<?xml version="1.0" encoding="UTF-8"?>
<kml xmlns="http://www.opengis.net/kml/2.2"><Document><name>route</name>
  <Placemark><name>WP1</name><Point><altitudeMode>absolute</altitudeMode>
    <coordinates>7.901200,46.501000,1710</coordinates></Point></Placemark>
  <Placemark><name>WP2</name><Point><altitudeMode>absolute</altitudeMode>
    <coordinates>7.902400,46.502000,1720</coordinates></Point></Placemark>
  <Placemark><name>path</name><LineString><altitudeMode>absolute</altitudeMode>
    <coordinates>7.901200,46.501000,1710 7.902400,46.502000,1720</coordinates></LineString></Placemark>
</Document></kml>
)";

void expect_same_positions(const std::vector<Waypoint>& a, const std::vector<Waypoint>& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_LT((a[i].position - b[i].position).norm(), kCm) << what << " waypoint " << i + 1;
  }
}

}  // namespace

TEST(FlightPlan, RoundTripsEveryFormatAndFrame) {
  const std::string dir = temp_dir("roundtrip");
  const Georeference georef = site_georef();
  const std::vector<Waypoint> mission = {
      {Vec3(120.0, 240.0, 180.0), 45.0, AltitudeReference::kLocal, std::nullopt},
      {Vec3(260.5, 310.25, 191.0), 90.0, AltitudeReference::kLocal, std::nullopt},
      {Vec3(410.0, 150.0, 185.5), 270.0, AltitudeReference::kLocal, std::nullopt},
  };
  const AltitudeFrame frames[] = {AltitudeFrame::kAmsl, AltitudeFrame::kRelativeToHome, AltitudeFrame::kAboveTerrain,
                                  AltitudeFrame::kLocal};
  const std::pair<PlanFormat, const char*> formats[] = {
      {PlanFormat::kQgcPlan, "plan"}, {PlanFormat::kWpl, "waypoints"}, {PlanFormat::kKml, "kml"},
      {PlanFormat::kKmz, "kmz"},      {PlanFormat::kLitchiCsv, "csv"}, {PlanFormat::kDjiWpml, "kmz"},
      {PlanFormat::kLocalCsv, "csv"}};
  int cases = 0;
  for (const auto& [format, ext] : formats) {
    for (const AltitudeFrame frame : frames) {
      const PositionKind kind = frame == AltitudeFrame::kLocal ? PositionKind::kLocal : PositionKind::kGeographic;
      if (!plan_format_supports(format, kind, frame)) continue;
      const std::string what = std::string(plan_format_name(format)) + " / " + std::string(altitude_frame_name(frame));
      const Georeference* g = kind == PositionKind::kLocal ? nullptr : &georef;
      const FlightPlan plan = plan_from_waypoints(mission, nullptr, g, tilted_plane, frame);
      const std::string path = dir + "/m" + std::to_string(cases++) + "." + ext;
      write_flight_plan(path, plan, format);
      EXPECT_EQ(detect_plan_format(path), format) << what;
      FlightPlan back = read_flight_plan(path);
      // Litchi and WPML do not store the takeoff altitude: the pilot's takeoff point is home.
      if (!back.home) back.home = plan.home;
      ResolveReport report;
      const auto resolved = resolve_plan(back, g, tilted_plane, &report);
      expect_same_positions(resolved, mission, what);
      ASSERT_EQ(report.waypoints.size(), mission.size());
      EXPECT_EQ(report.waypoints[0].frame, frame) << what;
      if (format != PlanFormat::kKml && format != PlanFormat::kKmz) {
        for (std::size_t i = 0; i < mission.size(); ++i) {
          ASSERT_TRUE(resolved[i].yaw_deg.has_value()) << what;
          EXPECT_NEAR(*resolved[i].yaw_deg, *mission[i].yaw_deg, 1e-9) << what;
        }
      }
    }
  }
  EXPECT_EQ(cases, 14);
  std::filesystem::remove_all(dir);
}

TEST(FlightPlan, SameMissionAsPlanWplAndKmlGivesSameWaypoints) {
  const std::string dir = temp_dir("same");
  const Georeference georef = site_georef();
  const auto plan = resolve_plan(read_flight_plan(write_text(dir + "/m.plan", kMissionPlan)), &georef, {}, nullptr);
  const auto wpl = resolve_plan(read_flight_plan(write_text(dir + "/m.waypoints", kMissionWpl)), &georef, {}, nullptr);
  const auto kml = resolve_plan(read_flight_plan(write_text(dir + "/m.kml", kMissionKml)), &georef, {}, nullptr);
  ASSERT_EQ(plan.size(), 2u);
  expect_same_positions(plan, wpl, "plan vs wpl");
  expect_same_positions(plan, kml, "plan vs kml");
  EXPECT_NEAR(plan[0].position.z(), 1710.0 - 1600.0, 1e-9);  // 60 m above a 1650 m home, less origin U
  EXPECT_EQ(plan[0].altitude_reference, AltitudeReference::kRelativeToHome);
  EXPECT_EQ(plan[1].altitude_reference, AltitudeReference::kAmsl);
  EXPECT_DOUBLE_EQ(*plan[0].yaw_deg, 90.0);
  EXPECT_FALSE(plan[1].yaw_deg.has_value());  // NaN yaw = keep the heading mode
  std::filesystem::remove_all(dir);
}

TEST(FlightPlan, RelativeToHomeUsesPlanHomeThenSurfaceElseFails) {
  const Georeference georef = site_georef();
  FlightPlan plan;
  PlanItem wp;
  wp.position = PositionKind::kGeographic;
  wp.lat_deg = 46.501;
  wp.lon_deg = 7.9012;
  wp.altitude_m = 60.0;
  wp.frame = AltitudeFrame::kRelativeToHome;
  plan.items = {wp};
  plan.source_path = "rel.plan";

  plan.home = HomePosition{46.5, 7.9, 1650.0};
  ResolveReport report;
  auto w = resolve_plan(plan, &georef, tilted_plane, &report);
  EXPECT_NEAR(w[0].position.z(), 1650.0 - 1600.0 + 60.0, 1e-9);
  EXPECT_EQ(report.home_source, HomeSource::kPlan);

  plan.home->alt_amsl_m.reset();  // home position known, its altitude not: take the surface there
  w = resolve_plan(plan, &georef, tilted_plane, &report);
  const Vec3 home = georef.local_from_wgs84(46.5, 7.9, 0.0);
  EXPECT_NEAR(w[0].position.z(), 100.0 + 0.1 * home.x() + 60.0, 1e-9);
  EXPECT_EQ(report.home_source, HomeSource::kSurface);
  ASSERT_TRUE(report.home_local.has_value());
  EXPECT_NEAR(report.home_local->z(), 100.0 + 0.1 * home.x(), 1e-9);

  plan.home.reset();
  expect_error([&] { resolve_plan(plan, &georef, tilted_plane, nullptr); }, {"rel.plan", "relative plan with no home"});
  expect_error([&] { resolve_plan(plan, nullptr, tilted_plane, nullptr); },
               {"plan is in lat/lon but the input has no CRS; give `crs`/`origin`"});
}

TEST(FlightPlan, AboveTerrainEndsExactlyAboveTheSurface) {
  const Georeference georef = site_georef();
  FlightPlan plan;
  plan.source_path = "terrain.waypoints";
  for (const double lon : {7.9012, 7.9100}) {
    PlanItem wp;
    wp.position = PositionKind::kGeographic;
    wp.lat_deg = 46.501;
    wp.lon_deg = lon;
    wp.altitude_m = 10.0;
    wp.frame = AltitudeFrame::kAboveTerrain;
    wp.source_location = "line " + std::to_string(plan.items.size() + 2);
    plan.items.push_back(wp);
  }
  ResolveReport report;
  const auto w = resolve_plan(plan, &georef, tilted_plane, &report);
  for (const Waypoint& p : w) {
    EXPECT_NEAR(p.position.z() - *tilted_plane(p.position.x(), p.position.y()), 10.0, 1e-9);
    EXPECT_EQ(p.altitude_reference, AltitudeReference::kAboveTerrain);
  }
  EXPECT_NE(report.waypoints[1].description.find("above the surface"), std::string::npos);

  // The surface ends before the second waypoint.
  const Vec3 first = w[0].position;
  const SurfaceQuery partial = [&](double x, double) -> std::optional<double> {
    if (x > first.x() + 1.0) return std::nullopt;
    return 100.0 + 0.1 * x;
  };
  expect_error([&] { resolve_plan(plan, &georef, partial, nullptr); },
               {"terrain.waypoints", "waypoint 2 (line 3)", "no surface"});

  // Export back into above-terrain altitudes: the same 10 m.
  const FlightPlan out = plan_from_waypoints(w, nullptr, &georef, tilted_plane, AltitudeFrame::kAboveTerrain);
  for (const PlanItem& item : out.items) EXPECT_NEAR(item.altitude_m, 10.0, 1e-6);
}

TEST(FlightPlan, PassesNonPositionPlanItemsThroughUnchanged) {
  const std::string source = R"json({
  "fileType": "Plan", "version": 1, "groundStation": "QGroundControl",
  "mission": {
    "version": 2, "firmwareType": 12, "vehicleType": 2, "cruiseSpeed": 15, "hoverSpeed": 5,
    "globalPlanAltitudeMode": 1, "plannedHomePosition": [46.5, 7.9, 1650.0],
    "items": [
      {"type": "SimpleItem", "command": 22, "frame": 3, "doJumpId": 1, "autoContinue": true,
       "Altitude": 40, "AltitudeMode": 1, "AMSLAltAboveTerrain": null, "params": [0, 0, 0, null, 46.5, 7.9, 40]},
      {"type": "SimpleItem", "command": 178, "frame": 2, "doJumpId": 2, "autoContinue": true,
       "params": [1, 8.5, -1, 0, 0, 0, 0]},
      {"type": "SimpleItem", "command": 16, "frame": 3, "doJumpId": 3, "autoContinue": true,
       "Altitude": 60, "AltitudeMode": 1, "AMSLAltAboveTerrain": null, "params": [0, 2, 0, null, 46.501, 7.9012, 60]},
      {"type": "ComplexItem", "complexItemType": "survey", "version": 5, "angle": 30,
       "polygon": [[46.502, 7.902], [46.503, 7.902], [46.503, 7.904], [46.502, 7.904]],
       "TransectStyleComplexItem": {"version": 2, "TurnAroundDistance": 10,
         "CameraCalc": {"CameraName": "Manual (no camera specs)", "DistanceToSurface": 50, "version": 1},
         "Items": [
           {"type": "SimpleItem", "command": 16, "frame": 3, "doJumpId": 4, "autoContinue": true,
            "params": [0, 0, 0, null, 46.5021, 7.9021, 50]},
           {"type": "SimpleItem", "command": 206, "frame": 2, "doJumpId": 5, "autoContinue": true,
            "params": [25, 0, 1, 0, 0, 0, 0]},
           {"type": "SimpleItem", "command": 16, "frame": 3, "doJumpId": 6, "autoContinue": true,
            "params": [0, 0, 0, null, 46.5029, 7.9039, 50]}],
         "VisualTransectPoints": [[46.5021, 7.9021], [46.5029, 7.9039]]}},
      {"type": "SimpleItem", "command": 20, "frame": 2, "doJumpId": 7, "autoContinue": true,
       "params": [0, 0, 0, 0, 0, 0, 0]}
    ]
  },
  "geoFence": {"version": 2, "polygons": [],
    "circles": [{"circle": {"center": [46.5, 7.9], "radius": 500}, "inclusion": true, "version": 1}]},
  "rallyPoints": {"version": 2, "points": [[46.5005, 7.9005, 30]]}
})json";
  const std::string dir = temp_dir("passthrough");
  const Georeference georef = site_georef();
  const FlightPlan plan = read_flight_plan(write_text(dir + "/in.plan", source));
  ASSERT_EQ(plan.position_count(), 4u);  // takeoff, WP, two survey rows
  std::vector<Waypoint> w = resolve_plan(plan, &georef, tilted_plane, nullptr);

  // Unchanged waypoints: the written document has exactly the values read.
  const std::string same = dir + "/same.plan";
  write_flight_plan(same, plan_from_waypoints(w, &plan, &georef, tilted_plane, std::nullopt), PlanFormat::kQgcPlan);
  const auto original = nlohmann::json::parse(source);
  EXPECT_EQ(nlohmann::json::parse(read_text(same)), original);

  // Raise the second waypoint by 5 m: only its params[6] and Altitude change.
  w[1].position.z() += 5.0;
  const std::string moved = dir + "/moved.plan";
  write_flight_plan(moved, plan_from_waypoints(w, &plan, &georef, tilted_plane, std::nullopt), PlanFormat::kQgcPlan);
  auto out = nlohmann::json::parse(read_text(moved));
  auto& changed = out["mission"]["items"][2];
  EXPECT_NEAR(changed["params"][6].get<double>(), 65.0, 1e-6);
  EXPECT_NEAR(changed["Altitude"].get<double>(), 65.0, 1e-6);
  EXPECT_NEAR(changed["params"][4].get<double>(), 46.501, 1e-12);
  changed = original["mission"]["items"][2];  // everything else must be identical
  EXPECT_EQ(out, original);

  const auto again = resolve_plan(read_flight_plan(moved), &georef, tilted_plane, nullptr);
  EXPECT_NEAR(again[1].position.z(), w[1].position.z(), 1e-6);
  std::filesystem::remove_all(dir);
}

TEST(FlightPlan, ExportWithMoreWaypointsKeepsTemplatePrefixAndSuffix) {
  const std::string dir = temp_dir("export");
  const Georeference georef = site_georef();
  const FlightPlan tpl = read_flight_plan(write_text(dir + "/m.waypoints", kMissionWpl));
  std::vector<Waypoint> w = resolve_plan(tpl, &georef, {}, nullptr);
  w.push_back({w.back().position + Vec3(50, 0, 0), std::nullopt, AltitudeReference::kLocal, std::nullopt});
  const FlightPlan out = plan_from_waypoints(w, &tpl, &georef, {}, AltitudeFrame::kRelativeToHome);
  const std::string path = dir + "/out.waypoints";
  write_flight_plan(path, out, PlanFormat::kWpl);
  const FlightPlan back = read_flight_plan(path);
  ASSERT_EQ(back.items.size(), 4u);  // 3 waypoints + the template's trailing RTL
  EXPECT_EQ(back.items.back().mav_command, 20);
  ASSERT_TRUE(back.home.has_value());
  EXPECT_DOUBLE_EQ(*back.home->alt_amsl_m, 1650.0);
  expect_same_positions(resolve_plan(back, &georef, {}, nullptr), w, "exported");
  std::filesystem::remove_all(dir);
}

TEST(FlightPlan, ReadsTheFormatNotesExamples) {
  const std::string dir = temp_dir("examples");
  // WPL with a takeoff at "current position" (lat = lon = 0) and a terrain-frame row.
  const FlightPlan wpl = read_flight_plan(write_text(dir + "/ex.txt",
                                                     "QGC WPL 110\n"
                                                     "0\t1\t0\t16\t0\t0\t0\t0\t46.500000\t7.900000\t1650.000000\t1\n"
                                                     "1\t0\t3\t22\t0\t0\t0\t0\t0\t0\t40.000000\t1\n"
                                                     "2\t0\t3\t16\t0\t2\t0\t0\t46.501000\t7.901200\t60.000000\t1\n"
                                                     "3\t0\t3\t206\t25\t0\t1\t0\t0\t0\t0\t1\n"
                                                     "4\t0\t10\t16\t0\t2\t0\t0\t46.502000\t7.902400\t60.000000\t1\n"
                                                     "5\t0\t3\t20\t0\t0\t0\t0\t0\t0\t0\t1\n"));
  EXPECT_EQ(wpl.items.size(), 5u);
  EXPECT_EQ(wpl.position_count(), 2u);
  EXPECT_EQ(wpl.items[3].frame, AltitudeFrame::kAboveTerrain);

  // DJI legacy KML: relativeToGround means relative to takeoff.
  const std::string dji = R"(<?xml version="1.0" encoding="UTF-8"?>
<kml xmlns="http://www.opengis.net/kml/2.2" xmlns:mis="www.dji.com"><Document>
  <Placemark><name>WP1</name><ExtendedData xmlns:mis="www.dji.com"><mis:heading>120</mis:heading></ExtendedData>
    <Point><altitudeMode>relativeToGround</altitudeMode><coordinates>7.9012,46.501,60</coordinates></Point></Placemark>
</Document></kml>)";
  const FlightPlan kml = read_flight_plan(write_text(dir + "/dji.kml", dji));
  EXPECT_EQ(kml.items[0].frame, AltitudeFrame::kRelativeToHome);
  EXPECT_DOUBLE_EQ(*kml.items[0].yaw_deg, 120.0);
  ASSERT_FALSE(kml.notes.empty());
  PlanReadOptions as_terrain;
  as_terrain.kml_relative = KmlRelativeMode::kAboveTerrain;
  EXPECT_EQ(read_flight_plan(dir + "/dji.kml", as_terrain).items[0].frame, AltitudeFrame::kAboveTerrain);

  // Litchi, imperial variant, one action pair.
  const FlightPlan litchi =
      read_flight_plan(write_text(dir + "/l.csv",
                                  "latitude,longitude,altitude(ft),heading(deg),actiontype1,actionparam1,altitudemode\n"
                                  "46.501,7.9012,100,45,1,0,1\n"));
  EXPECT_NEAR(litchi.items[0].altitude_m, 30.48, 1e-9);
  EXPECT_EQ(litchi.items[0].frame, AltitudeFrame::kAboveTerrain);

  // Longitude-first WPL rows are swapped back, with a note.
  const FlightPlan swapped = read_flight_plan(
      write_text(dir + "/s.waypoints", "QGC WPL 110\n1\t0\t0\t16\t0\t0\t0\t0\t149.165\t-35.363\t600\t1\n"));
  EXPECT_DOUBLE_EQ(swapped.items[0].lat_deg, -35.363);
  EXPECT_FALSE(swapped.notes.empty());

  // Local CSV without a header, with and without yaw.
  const FlightPlan local = read_flight_plan(write_text(dir + "/w.csv", "# x,y,z\n1,2,3\n4,5,6,90\n"));
  ASSERT_EQ(local.items.size(), 2u);
  EXPECT_FALSE(local.items[0].yaw_deg.has_value());
  EXPECT_DOUBLE_EQ(*local.items[1].yaw_deg, 90.0);
  const auto lw = resolve_plan(local, nullptr, {}, nullptr);
  EXPECT_EQ(lw[1].position, Vec3(4, 5, 6));
  std::filesystem::remove_all(dir);
}

TEST(FlightPlan, BadInputNamesFileAndItemOrLine) {
  const std::string dir = temp_dir("bad");
  const auto read = [&](const std::string& name, const std::string& text) {
    return [=] { read_flight_plan(write_text(dir + "/" + name, text)); };
  };
  expect_error(read("broken.plan", "{\n  \"fileType\": \"Plan\",\n  \"mission\": {\n    \"items\": [,]\n}"),
               {"broken.plan:4", "malformed JSON"});
  std::string missing_params = kMissionPlan;
  missing_params.replace(missing_params.find("\"params\": [0, 2, 0, null"), 9, "\"parms\":");
  expect_error(read("mission.plan", missing_params), {"mission.plan: item 3: missing params"});
  expect_error(read("survey.plan", R"({"fileType": "Plan", "mission": {"items": [
      {"type": "SimpleItem", "command": 16, "frame": 0, "params": [0, 0, 0, 0, 46.5, 7.9, 1700]},
      {"type": "ComplexItem", "complexItemType": "survey", "polygon": []}]}})"),
               {"survey.plan: item 2: survey carries no generated waypoints"});
  expect_error(read("frame.plan", R"({"mission": {"items": [
      {"type": "SimpleItem", "command": 16, "frame": 1, "params": [0, 0, 0, 0, 46.5, 7.9, 10]}]}})"),
               {"frame.plan: item 1: MAV_FRAME 1 is not supported"});
  expect_error(read("empty.plan", R"({"mission": {"items": [
      {"type": "SimpleItem", "command": 20, "frame": 2, "params": [0, 0, 0, 0, 0, 0, 0]}]}})"),
               {"empty.plan", "empty plan"});
  expect_error(read("short.waypoints", "QGC WPL 110\n0\t1\t0\t16\t0\t0\t0\t0\t46.5\t7.9\t1650\t1\n1\t0\t3\t16\t0\n"),
               {"short.waypoints:3", "expected 12 columns, found 5"});
  expect_error(read("nan.waypoints", "QGC WPL 110\n1\t0\t3\t16\t0\t0\t0\t0\tfoo\t7.9\t60\t1\n"),
               {"nan.waypoints:2", "column 9 ('foo') is not a number"});
  expect_error(read("header.waypoints", "QGC WPL 999\n"), {"header.waypoints:1", "unsupported WPL version"});
  expect_error(read("broken.kml", "<?xml version=\"1.0\"?>\n<kml>\n<Document>\n<Placemark></Document></kml>\n"),
               {"broken.kml:4", "malformed XML"});
  expect_error(read("coords.kml",
                    "<kml>\n<Document>\n<Placemark><Point>\n<coordinates>7.9;46.5</coordinates>"
                    "</Point></Placemark></Document></kml>\n"),
               {"coords.kml:4", "bad coordinate tuple '7.9;46.5'"});
  expect_error(read("mode.kml",
                    "<kml><Placemark><Point><altitudeMode>sideways</altitudeMode>"
                    "<coordinates>7.9,46.5,1</coordinates></Point></Placemark></kml>"),
               {"mode.kml:1", "unknown altitudeMode 'sideways'"});
  expect_error(read("litchi.csv", "latitude,longitude,altitude(m)\n46.5,7.9,60\n46.6,7.8\n"),
               {"litchi.csv:3", "expected 3 columns, found 2"});
  expect_error(read("nolat.csv", "latitude,longitude,height\n46.5,7.9,60\n"),
               {"nolat.csv:1", "missing column 'altitude(m)' or 'altitude(ft)'"});
  expect_error(read("local.csv", "x,y,z\n1,2,3\n4,5,high\n"), {"local.csv:3", "z 'high' is not a number"});
  expect_error(read("junk.kmz", "not a zip at all"), {"junk.kmz"});
  expect_error(read("mystery.dat", "hello\nworld\n"), {"mystery.dat", "unknown flight-plan format"});
  expect_error([&] { read_flight_plan(dir + "/absent.plan"); }, {"absent.plan", "cannot open"});

  // Writing: a frame the format cannot hold, and an empty plan.
  FlightPlan rel;
  PlanItem wp;
  wp.position = PositionKind::kGeographic;
  wp.lat_deg = 46.5;
  wp.lon_deg = 7.9;
  wp.frame = AltitudeFrame::kRelativeToHome;
  rel.items = {wp};
  expect_error([&] { write_flight_plan(dir + "/rel.kml", rel, PlanFormat::kKml); },
               {"rel.kml", "cannot store item 1", "relative to home"});
  expect_error([&] { write_flight_plan(dir + "/none.plan", FlightPlan{}, PlanFormat::kQgcPlan); },
               {"none.plan", "empty plan"});
  EXPECT_FALSE(std::filesystem::exists(dir + "/rel.kml"));
  std::filesystem::remove_all(dir);
}

namespace {
std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

TEST(FlightPlan, WaypointSpeedsAreWrittenAsEachFormatCarriesThem) {
  const std::string dir = temp_dir("speeds");
  const Georeference georef = site_georef();
  const std::vector<Waypoint> mission = {
      {Vec3(120.0, 240.0, 180.0), std::nullopt, AltitudeReference::kLocal, 3.0},
      {Vec3(260.5, 310.25, 191.0), std::nullopt, AltitudeReference::kLocal, 3.02},  // no change worth a command
      {Vec3(410.0, 150.0, 185.5), std::nullopt, AltitudeReference::kLocal, 7.5},
  };
  const FlightPlan plan = plan_from_waypoints(mission, nullptr, &georef, tilted_plane, AltitudeFrame::kAmsl);
  // QGC: a DO_CHANGE_SPEED (178, ground speed) before waypoints 1 and 3, not 2.
  write_flight_plan(dir + "/m.plan", plan, PlanFormat::kQgcPlan);
  const auto j = nlohmann::json::parse(slurp(dir + "/m.plan"));
  std::vector<int> commands;
  std::vector<double> speeds;
  for (const auto& item : j["mission"]["items"]) {
    commands.push_back(item["command"].get<int>());
    if (item["command"] == 178) speeds.push_back(item["params"][1].get<double>());
  }
  EXPECT_EQ(commands, (std::vector<int>{178, 16, 16, 178, 16}));
  EXPECT_EQ(speeds, (std::vector<double>{3.0, 7.5}));
  // The positions still read back as the three waypoints.
  expect_same_positions(resolve_plan(read_flight_plan(dir + "/m.plan"), &georef, tilted_plane, nullptr), mission, "qgc");
  // WPL: the same rows between HOME and the waypoints.
  write_flight_plan(dir + "/m.waypoints", plan, PlanFormat::kWpl);
  const std::string wpl = slurp(dir + "/m.waypoints");
  EXPECT_NE(wpl.find("\n1\t0\t2\t178\t1\t3\t-1\t"), std::string::npos) << wpl;
  EXPECT_NE(wpl.find("\n4\t0\t2\t178\t1\t7.5\t-1\t"), std::string::npos) << wpl;
  // Litchi: the speed(m/s) column of each waypoint.
  const FlightPlan relative = plan_from_waypoints(mission, nullptr, &georef, tilted_plane, AltitudeFrame::kRelativeToHome);
  write_flight_plan(dir + "/m.csv", relative, PlanFormat::kLitchiCsv);
  std::istringstream litchi(slurp(dir + "/m.csv"));
  std::string header, row;
  std::getline(litchi, header);
  std::size_t speed_col = 0;
  {
    std::istringstream h(header);
    std::string f;
    for (std::size_t k = 0; std::getline(h, f, ','); ++k)
      if (f == "speed(m/s)") speed_col = k;
  }
  ASSERT_GT(speed_col, 0u);
  std::vector<double> litchi_speeds;
  while (std::getline(litchi, row)) {
    std::istringstream r(row);
    std::string f;
    for (std::size_t k = 0; std::getline(r, f, ','); ++k)
      if (k == speed_col) litchi_speeds.push_back(std::stod(f));
  }
  EXPECT_EQ(litchi_speeds, (std::vector<double>{3.0, 3.02, 7.5}));
  std::filesystem::remove_all(dir);
}
