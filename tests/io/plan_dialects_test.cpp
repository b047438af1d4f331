// Plan dialects real tools write, and damaged plans that must fail loudly (issue 9 items 2-3,
// and the plan-reader faults of issue 15). Each file is written here in its dialect.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "support/files.hpp"
#include "support/errors.hpp"
#include "vantage/core/error.hpp"
#include "vantage/io/camera_events.hpp"
#include "vantage/io/flight_plan.hpp"
#include "vantage/io/georeference.hpp"
#include "vantage/io/plan_resolve.hpp"

using namespace vantage;
using namespace vantage::io;
using vantage::testing::error_of;
using vantage::testing::has;

namespace {

std::string dir() {
  static const std::string d = [] {
    const auto p = std::filesystem::temp_directory_path() / ("vantage_dialects_" + std::to_string(::getpid()));
    std::filesystem::create_directories(p);
    return p.string();
  }();
  return d;
}

std::string file(const std::string& name, const std::string& text) {
  const std::string p = dir() + "/" + name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}


std::string plan_with_items(const std::string& items) {
  return R"({"fileType":"Plan","version":1,"groundStation":"QGroundControl","geoFence":{"circles":[],"polygons":[],"version":2},
 "rallyPoints":{"points":[],"version":2},"mission":{"version":2,"firmwareType":12,"vehicleType":2,"cruiseSpeed":15,
 "hoverSpeed":5,"plannedHomePosition":[46.5,7.9,1650],"items":[)" +
         items + "]}}";
}

constexpr const char* kWplHeader = "QGC WPL 110\n0\t1\t0\t16\t0\t0\t0\t0\t46.5\t7.9\t1650\t1\n";

}  // namespace

TEST(PlanDialects, QgcCalculatedAboveTerrainWithNullAmslReadsAltitudeAboveTheSurface) {
  const auto p = file("calc.plan", plan_with_items(R"({"type":"SimpleItem","command":16,"frame":0,"AltitudeMode":3,
    "Altitude":45,"AMSLAltAboveTerrain":null,"params":[0,0,0,null,46.501,7.901,null],"autoContinue":true,"doJumpId":1})"));
  const FlightPlan plan = read_flight_plan(p);
  ASSERT_EQ(plan.position_count(), 1u);
  EXPECT_EQ(plan.items[0].frame, AltitudeFrame::kAboveTerrain);
  EXPECT_DOUBLE_EQ(plan.items[0].altitude_m, 45.0);
  // Resolved on a plane at local z 100: 145.
  const Vec3 o = Georeference("EPSG:32632").local_from_wgs84(46.5, 7.9, 0.0);
  const Georeference g("EPSG:32632", Vec3(std::round(o.x()), std::round(o.y()), 1600.0));
  const auto w = resolve_plan(plan, &g, [](double, double) { return std::optional<double>(100.0); });
  EXPECT_NEAR(w[0].position.z(), 145.0, 1e-9);
}

TEST(PlanDialects, QgcVersionOneItemsCarryTheirPositionInCoordinate) {
  const auto p = file("v1.plan", plan_with_items(R"({"type":"SimpleItem","command":16,"frame":3,
    "params":[2,0,0,0],"coordinate":[46.502,7.903,60],"autoContinue":true,"doJumpId":1})"));
  const FlightPlan plan = read_flight_plan(p);
  ASSERT_EQ(plan.position_count(), 1u);
  EXPECT_DOUBLE_EQ(plan.items[0].lat_deg, 46.502);
  EXPECT_DOUBLE_EQ(plan.items[0].lon_deg, 7.903);
  EXPECT_DOUBLE_EQ(plan.items[0].altitude_m, 60.0);
  EXPECT_EQ(plan.items[0].frame, AltitudeFrame::kRelativeToHome);
  EXPECT_DOUBLE_EQ(plan.items[0].mav_params[0], 2.0);  // hold, kept
  // Moved and written back, the item stays version 1 (coordinate, four params).
  FlightPlan moved = plan;
  moved.source_format = PlanFormat::kQgcPlan;
  moved.items[0].altitude_m = 70.0;
  const std::string out = dir() + "/v1_out.plan";
  write_flight_plan(out, moved, PlanFormat::kQgcPlan);
  const FlightPlan again = read_flight_plan(out);
  EXPECT_DOUBLE_EQ(again.items[0].altitude_m, 70.0);
  EXPECT_DOUBLE_EQ(again.items[0].lat_deg, 46.502);
}

// QGroundControl 3.1's .mission (version "1.0", no fileType), laid out as its MissionController
// saved it: "missionItem"s with param1..param4 and coordinate [lat, lon, alt], an item as
// plannedHomePosition. The relative CONDITION_YAW (param 4 = 1) before any heading turns from
// the course of its leg: item 1 → item 3 runs due east (90°), so 90 + 30 = 120.
TEST(PlanDialects, QgcMissionVersionOneIsReadAsQgroundcontrolLoadsIt) {
  const auto item = [](int id, int command, int frame, const std::string& p, const std::string& coord) {
    return R"({"autoContinue": true, "command": )" + std::to_string(command) + R"(, "coordinate": [)" + coord +
           R"(], "frame": )" + std::to_string(frame) + R"(, "id": )" + std::to_string(id) + ", " + p +
           R"(, "type": "missionItem"})";
  };
  // Yaw (param 4) null on the NAV items: no heading stated (QGroundControl writes NaN as null).
  const std::string items = item(1, 22, 3, R"("param1": 15, "param2": 0, "param3": 0, "param4": null)", "46.5, 7.9, 30") + ",\n" +
                            item(2, 16, 3, R"("param1": 0, "param2": 0, "param3": 0, "param4": null)", "46.5, 7.901, 60") + ",\n" +
                            item(3, 115, 2, R"("param1": 30, "param2": 20, "param3": 1, "param4": 1)", "0, 0, 0") + ",\n" +
                            item(4, 16, 0, R"("param1": 0, "param2": 0, "param3": 0, "param4": null)", "46.5, 7.902, 1710");
  const std::string v1 = R"({
    "MAV_AUTOPILOT": 3,
    "complexItems": [],
    "groundStation": "QGroundControl",
    "items": [)" + items + R"(],
    "plannedHomePosition": )" + item(0, 16, 0, R"("param1": 0, "param2": 0, "param3": 0, "param4": 0)", "46.5, 7.9, 1650") + R"(,
    "version": "1.0"
})";
  const FlightPlan plan = read_flight_plan(file("old.mission", v1));
  ASSERT_EQ(plan.items.size(), 4u);
  ASSERT_TRUE(plan.home.has_value());
  EXPECT_DOUBLE_EQ(plan.home->lat_deg, 46.5);
  EXPECT_DOUBLE_EQ(*plan.home->alt_amsl_m, 1650.0);
  EXPECT_EQ(*plan.items[0].mav_command, 22);
  EXPECT_DOUBLE_EQ(plan.items[0].mav_params[0], 15.0);  // takeoff pitch, param1
  EXPECT_DOUBLE_EQ(plan.items[1].lon_deg, 7.901);
  EXPECT_DOUBLE_EQ(plan.items[1].altitude_m, 60.0);
  EXPECT_EQ(plan.items[1].frame, AltitudeFrame::kRelativeToHome);
  EXPECT_EQ(plan.items[3].frame, AltitudeFrame::kAmsl);
  EXPECT_DOUBLE_EQ(plan.items[3].altitude_m, 1710.0);
  // Item 4's heading: the leg item 2 → item 4 points east; on a sphere its initial bearing at
  // 46.5° N over 77 m differs from 90° by (Δλ/2)·sin φ ≈ 3.6e-4°.
  ASSERT_TRUE(plan.items[3].yaw_deg.has_value());
  EXPECT_NEAR(*plan.items[3].yaw_deg, 120.0, 1e-3);
  EXPECT_EQ(plan.items[3].yaw_source, "CONDITION_YAW relative to the course (item 2 to item 4)");
  // Written as .plan, it is a .plan (fileType Plan) with the same waypoints.
  const std::string out = dir() + "/from_mission.plan";
  write_flight_plan(out, plan, PlanFormat::kQgcPlan);
  const FlightPlan back = read_flight_plan(out);
  ASSERT_EQ(back.items.size(), 4u);
  EXPECT_DOUBLE_EQ(back.items[1].lon_deg, 7.901);
  EXPECT_NEAR(*back.items[3].yaw_deg, 120.0, 1e-3);
  std::ifstream in(out);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_TRUE(has(text, R"("fileType": "Plan")")) << text;
}

TEST(PlanDialects, QgcMissionVersionTwoAndWhatIsNotRead) {
  // Version 2 (QGroundControl 3.1-3.2): the .plan's mission object at the top level.
  const auto p = file("v2.mission", R"({"fileType": "Mission", "version": 2, "groundStation": "QGroundControl",
    "firmwareType": 3, "vehicleType": 2, "cruiseSpeed": 15, "hoverSpeed": 4, "plannedHomePosition": [46.5, 7.9, 1650],
    "items": [{"type": "SimpleItem", "autoContinue": true, "command": 16, "frame": 3, "doJumpId": 1,
               "params": [0, 0, 0, null, 46.501, 7.9, 45]}]})");
  const FlightPlan plan = read_flight_plan(p);
  ASSERT_EQ(plan.position_count(), 1u);
  EXPECT_DOUBLE_EQ(plan.items[0].lat_deg, 46.501);
  EXPECT_DOUBLE_EQ(plan.items[0].altitude_m, 45.0);
  EXPECT_DOUBLE_EQ(*plan.speed_mps, 4.0);
  // A version-1 survey (complexItems) is refused by name, as is an unknown version.
  const std::string e = error_of([&] {
    read_flight_plan(file("survey.mission", R"({"version": "1.0", "MAV_AUTOPILOT": 3, "items": [],
      "complexItems": [{"id": 1, "type": "complexItem", "polygon": []}], "plannedHomePosition": {}})"));
  });
  EXPECT_TRUE(has(e, "survey.mission") && has(e, "complexItems") && has(e, "save it as .plan")) << e;
  const std::string v = error_of([&] { read_flight_plan(file("v9.mission", R"({"fileType": "Mission", "version": 9, "items": []})")); });
  EXPECT_TRUE(has(v, "v9.mission") && has(v, ".mission version 9")) << v;
  // A version-1 item without its coordinate names the item and the field.
  const std::string c = error_of([&] {
    read_flight_plan(file("nocoord.mission", R"({"version": "1.0", "items": [{"type": "missionItem", "id": 1, "command": 16,
      "frame": 3, "autoContinue": true, "param1": 0, "param2": 0, "param3": 0, "param4": 0}]})"));
  });
  EXPECT_TRUE(has(c, "nocoord.mission") && has(c, "item 1") && has(c, "coordinate")) << c;
}

// NaN or an infinity in any numeric field is refused naming the file, the line and the field:
// Litchi (altitude, latitude), KML (latitude), WPML, WPL (an infinite param, a NaN flag).
TEST(PlanDialects, NanOrInfinityInAnyFieldIsRefusedWithFileLineAndField) {
  const std::string litchi_header = "latitude,longitude,altitude(m),heading(deg)\n";
  vantage::testing::expect_error([&] { read_flight_plan(file("nan_alt.csv", litchi_header + "46.5,7.9,40,0\n46.501,7.9,nan,0\n")); },
                                 {"nan_alt.csv", ":3:", "altitude(m)", "not a finite number"});
  vantage::testing::expect_error([&] { read_flight_plan(file("nan_lat.csv", litchi_header + "NaN,7.9,40,0\n")); },
                                 {"nan_lat.csv", ":2:", "latitude", "not a finite number"});
  vantage::testing::expect_error([&] { read_flight_plan(file("inf_head.csv", litchi_header + "46.5,7.9,40,inf\n")); },
                                 {"inf_head.csv", ":2:", "heading(deg)", "not a finite number"});
  const std::string kml = "<?xml version=\"1.0\"?>\n<kml xmlns=\"http://www.opengis.net/kml/2.2\"><Document>\n<Placemark>\n"
                          "<Point><altitudeMode>absolute</altitudeMode>\n<coordinates>7.9,nan,1700</coordinates></Point>\n"
                          "</Placemark></Document></kml>\n";
  vantage::testing::expect_error([&] { read_flight_plan(file("nan.kml", kml)); },
                                 {"nan.kml", ":5:", "latitude 'nan'", "not a finite number"});
  vantage::testing::expect_error(
      [&] { read_flight_plan(file("inf.waypoints", std::string(kWplHeader) + "1\t0\t3\t16\tinf\t0\t0\t0\t46.501\t7.901\t40\t1\n")); },
      {"inf.waypoints", ":3:", "PARAM1", "not a finite number"});
  vantage::testing::expect_error(
      [&] { read_flight_plan(file("nanflag.waypoints", std::string(kWplHeader) + "1\t0\t3\t16\t0\t0\t0\t0\t46.501\t7.901\t40\tnan\n")); },
      {"nanflag.waypoints", ":3:", "AUTOCONTINUE", "not a finite number"});
  // NaN stays MAVLink's "unset" in a WPL param, as QGroundControl writes it: still read.
  const FlightPlan qgc_nan =
      read_flight_plan(file("nanparam.waypoints", std::string(kWplHeader) + "1\t0\t3\t16\t0\t0\t0\tnan\t46.501\t7.901\t40\t1\n"));
  EXPECT_EQ(qgc_nan.position_count(), 1u);
}

// pymavlink's mavwp loader (and the files its save() writes): the version line first, then any
// line starting with '#' is a comment, blank lines are skipped, and a row 0 with command 0 (as
// Mission Planner writes home) is the NAV_WAYPOINT home.
TEST(PlanDialects, WplReadAsPymavlinkReadsIt) {
  const auto p = file("pymavlink.txt",
                      "QGC WPL 110\n# home\n0\t1\t0\t0\t0.000000\t0.000000\t0.000000\t0.000000\t46.500000\t7.900000\t1650.000000\t1\n"
                      "\n# first leg\n1\t0\t3\t16\t0.000000\t0.000000\t0.000000\t0.000000\t46.501000\t7.901000\t40.000000\t1\n"
                      "#\n\n2\t0\t3\t16\t0.000000\t0.000000\t0.000000\t0.000000\t46.502000\t7.901000\t45.000000\t1\n\n");
  const FlightPlan plan = read_flight_plan(p);
  ASSERT_TRUE(plan.home.has_value());
  EXPECT_DOUBLE_EQ(plan.home->lat_deg, 46.5);
  EXPECT_DOUBLE_EQ(*plan.home->alt_amsl_m, 1650.0);
  ASSERT_EQ(plan.items.size(), 2u);
  EXPECT_DOUBLE_EQ(plan.items[1].altitude_m, 45.0);
  EXPECT_EQ(plan.items[1].source_location, "line 9");
}

TEST(PlanDialects, WplCommentsBlankLinesAndHomeCurrentColumn) {
  const auto p = file("comments.waypoints", "QGC WPL 120\n# exported by a script\n\n0\t0\t0\t16\t0\t0\t0\t0\t46.5\t7.9\t1650\t1\n"
                                            "# the survey\n1\t0\t3\t16\t0\t0\t0\t0\t46.501\t7.901\t40\t1\n\n");
  const FlightPlan plan = read_flight_plan(p);
  ASSERT_EQ(plan.items.size(), 1u);
  ASSERT_TRUE(plan.home);
  EXPECT_DOUBLE_EQ(plan.home->alt_amsl_m.value(), 1650.0);
  EXPECT_EQ(plan.home_current, 0);
  const std::string out = dir() + "/comments_out.waypoints";
  write_flight_plan(out, plan, PlanFormat::kWpl);
  std::ifstream in(out);
  std::string line;
  std::getline(in, line);
  std::getline(in, line);
  EXPECT_EQ(line.substr(0, 4), "0\t0\t");  // CURRENT as read
}

namespace {
/// A KMZ holding `entries` (name, text), written with libzip.
std::string kmz(const std::string& name, const std::vector<std::pair<std::string, std::string>>& entries) {
  const std::string path = dir() + "/" + name;
  std::filesystem::remove(path);
  return vantage::testing::write_zip_file(path, entries);
}

std::string wpml_doc(const std::string& folder) {
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<kml xmlns="http://www.opengis.net/kml/2.2" xmlns:wpml="http://www.dji.com/wpmz/1.0.0"><Document>
<wpml:missionConfig><wpml:finishAction>goHome</wpml:finishAction></wpml:missionConfig>
<Folder>)" + folder + "</Folder></Document></kml>";
}
}  // namespace

TEST(PlanDialects, WpmlGlobalHeightInsideCoordinateSysParamOfWpmz100AndActions) {
  // wpmz 1.0.0: globalHeight inside waylineCoordinateSysParam; no takeOffRefPoint; a
  // multipleDistance photo group from point 0 to 1 and a takePhoto on reaching point 1.
  const std::string tpl = wpml_doc(R"(<wpml:templateType>waypoint</wpml:templateType>
<wpml:waylineCoordinateSysParam><wpml:coordinateMode>WGS84</wpml:coordinateMode>
<wpml:heightMode>relativeToStartPoint</wpml:heightMode><wpml:globalHeight>72</wpml:globalHeight></wpml:waylineCoordinateSysParam>
<wpml:autoFlightSpeed>7</wpml:autoFlightSpeed>
<Placemark><Point><coordinates>7.901,46.501</coordinates></Point><wpml:index>0</wpml:index>
<wpml:useGlobalHeight>1</wpml:useGlobalHeight><wpml:useGlobalSpeed>1</wpml:useGlobalSpeed>
<wpml:actionGroup><wpml:actionGroupId>0</wpml:actionGroupId><wpml:actionGroupStartIndex>0</wpml:actionGroupStartIndex>
<wpml:actionGroupEndIndex>1</wpml:actionGroupEndIndex><wpml:actionGroupMode>sequence</wpml:actionGroupMode>
<wpml:actionTrigger><wpml:actionTriggerType>multipleDistance</wpml:actionTriggerType><wpml:actionTriggerParam>12.5</wpml:actionTriggerParam></wpml:actionTrigger>
<wpml:action><wpml:actionId>0</wpml:actionId><wpml:actionActuatorFunc>takePhoto</wpml:actionActuatorFunc></wpml:action></wpml:actionGroup>
</Placemark>
<Placemark><Point><coordinates>7.901,46.502</coordinates></Point><wpml:index>1</wpml:index>
<wpml:useGlobalHeight>0</wpml:useGlobalHeight><wpml:useGlobalSpeed>0</wpml:useGlobalSpeed><wpml:waypointSpeed>3</wpml:waypointSpeed>
<wpml:actionGroup><wpml:actionGroupId>1</wpml:actionGroupId><wpml:actionGroupStartIndex>1</wpml:actionGroupStartIndex>
<wpml:actionGroupEndIndex>1</wpml:actionGroupEndIndex>
<wpml:actionTrigger><wpml:actionTriggerType>reachPoint</wpml:actionTriggerType></wpml:actionTrigger>
<wpml:action><wpml:actionId>0</wpml:actionId><wpml:actionActuatorFunc>takePhoto</wpml:actionActuatorFunc></wpml:action></wpml:actionGroup>
</Placemark>)");
  // Point 1 has no height in the template: waylines.wpml's executeHeight supplies it.
  const std::string way = wpml_doc(R"(<wpml:executeHeightMode>relativeToStartPoint</wpml:executeHeightMode>
<Placemark><Point><coordinates>7.901,46.501</coordinates></Point><wpml:index>0</wpml:index><wpml:executeHeight>72</wpml:executeHeight></Placemark>
<Placemark><Point><coordinates>7.901,46.502</coordinates></Point><wpml:index>1</wpml:index><wpml:executeHeight>80</wpml:executeHeight></Placemark>)");
  const std::string path = kmz("wpmz100.kmz", {{"wpmz/template.kml", tpl}, {"wpmz/waylines.wpml", way}});
  const FlightPlan plan = read_flight_plan(path);
  ASSERT_EQ(plan.position_count(), 2u);
  EXPECT_FALSE(plan.home);  // takeOffRefPoint is optional
  EXPECT_DOUBLE_EQ(plan.items[0].altitude_m, 72.0);
  EXPECT_DOUBLE_EQ(plan.items[1].altitude_m, 80.0);
  EXPECT_DOUBLE_EQ(plan.speed_mps.value_or(0), 7.0);
  EXPECT_DOUBLE_EQ(plan.items[1].speed_mps.value_or(0), 3.0);
  ASSERT_EQ(plan.items[0].camera_actions.size(), 1u);
  EXPECT_EQ(plan.items[0].camera_actions[0].kind, CameraAction::Kind::kStartDistance);
  EXPECT_DOUBLE_EQ(plan.items[0].camera_actions[0].value, 12.5);
  // Point 1: the interval's end, then its own photo.
  ASSERT_EQ(plan.items[1].camera_actions.size(), 2u);
  EXPECT_EQ(plan.items[1].camera_actions[0].kind, CameraAction::Kind::kStopInterval);
  EXPECT_EQ(plan.items[1].camera_actions[1].kind, CameraAction::Kind::kPhoto);
}

TEST(PlanDialects, NullOrNanCoordinateIsAnErrorNamingItemAndField) {
  const auto p = file("null.plan", plan_with_items(R"({"type":"SimpleItem","command":16,"frame":3,
    "params":[0,0,0,null,46.501,7.901,40],"autoContinue":true,"doJumpId":1},
    {"type":"SimpleItem","command":16,"frame":3,"params":[0,0,0,null,null,null,40],"autoContinue":true,"doJumpId":2})"));
  const std::string e = error_of([&] { read_flight_plan(p); });
  EXPECT_TRUE(has(e, "null.plan")) << e;
  EXPECT_TRUE(has(e, "item 2")) << e;
  EXPECT_TRUE(has(e, "params 5/6")) << e;
  const auto w = file("nan.waypoints", std::string(kWplHeader) + "1\t0\t3\t16\t0\t0\t0\t0\t46.501\tnan\t40\t1\n");
  const std::string e2 = error_of([&] { read_flight_plan(w); });
  EXPECT_TRUE(has(e2, "nan.waypoints:3")) << e2;
  EXPECT_TRUE(has(e2, "longitude")) << e2;
  const auto a = file("inf.waypoints", std::string(kWplHeader) + "1\t0\t3\t16\t0\t0\t0\t0\t46.501\t7.9\tinf\t1\n");
  const std::string e3 = error_of([&] { read_flight_plan(a); });
  EXPECT_TRUE(has(e3, "altitude")) << e3;
}

TEST(PlanDialects, WplHugeOrNanFrameAndCommandAreRangeChecked) {
  for (const std::string& row : {std::string("1\t0\t1e10\t16\t0\t0\t0\t0\t46.5\t7.9\t40\t1\n"),
                                 std::string("1\t0\t3\tnan\t0\t0\t0\t0\t46.5\t7.9\t40\t1\n")}) {
    const auto p = file("range.waypoints", std::string(kWplHeader) + row);
    const std::string e = error_of([&] { read_flight_plan(p); });
    EXPECT_TRUE(has(e, "range.waypoints:3")) << e;
    EXPECT_TRUE(has(e, "FRAME") || has(e, "COMMAND")) << e;
    EXPECT_TRUE(has(e, "0-65535")) << e;
  }
}

TEST(PlanDialects, WplSingleSwappedRowIsAnErrorButAWholeSwappedFileIsRead) {
  const auto one = file("one_swapped.waypoints", std::string(kWplHeader) + "1\t0\t3\t16\t0\t0\t0\t0\t46.501\t7.901\t40\t1\n" +
                                                     "2\t0\t3\t16\t0\t0\t0\t0\t-122.1\t37.4\t40\t1\n");
  const std::string e = error_of([&] { read_flight_plan(one); });
  EXPECT_TRUE(has(e, "one_swapped.waypoints:4")) << e;
  EXPECT_TRUE(has(e, "only this row")) << e;
  const auto all = file("all_swapped.waypoints", "QGC WPL 110\n1\t0\t3\t16\t0\t0\t0\t0\t-122.1\t37.4\t40\t1\n"
                                                 "2\t0\t3\t16\t0\t0\t0\t0\t-122.2\t37.5\t40\t1\n");
  const FlightPlan plan = read_flight_plan(all);
  ASSERT_EQ(plan.items.size(), 2u);
  EXPECT_DOUBLE_EQ(plan.items[1].lat_deg, 37.5);
  EXPECT_DOUBLE_EQ(plan.items[1].lon_deg, -122.2);
  ASSERT_FALSE(plan.notes.empty());
}

TEST(PlanDialects, DeeplyNestedPlanIsRefusedWithoutOverflowingTheStack) {
  std::string deep = R"({"fileType":"Plan","mission":{"items":[{"type":"SimpleItem","command":16,"frame":3,"x":)";
  deep.append(100000, '[');
  deep.append(100000, ']');
  deep += R"(,"params":[0,0,0,0,46.5,7.9,40]}]}})";
  const auto p = file("deep.plan", deep);
  const std::string e = error_of([&] { read_flight_plan(p); });
  EXPECT_TRUE(has(e, "deep.plan")) << e;
  EXPECT_TRUE(has(e, "nested more than")) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos);  // one line
}

TEST(PlanDialects, TwoDimensionalKmlNeedsAnAltitudeDefault) {
  const auto p = file("flat.kml", R"(<?xml version="1.0"?><kml xmlns="http://www.opengis.net/kml/2.2"><Document>
<Placemark><LineString><coordinates>7.901,46.501 7.902,46.502</coordinates></LineString></Placemark></Document></kml>)");
  const std::string e = error_of([&] { read_flight_plan(p); });
  EXPECT_TRUE(has(e, "flat.kml")) << e;
  EXPECT_TRUE(has(e, "`altitude_default`")) << e;
  PlanReadOptions o;
  o.altitude_default_m = 35.0;
  const FlightPlan plan = read_flight_plan(p, o);
  ASSERT_EQ(plan.position_count(), 2u);
  EXPECT_EQ(plan.items[1].frame, AltitudeFrame::kAboveTerrain);
  EXPECT_DOUBLE_EQ(plan.items[1].altitude_m, 35.0);
  o.kml_relative = KmlRelativeMode::kRelativeToTakeoff;
  EXPECT_EQ(read_flight_plan(p, o).items[0].frame, AltitudeFrame::kRelativeToHome);
}

TEST(PlanDialects, RelativePlanWithoutHomeSaysWhichOptionToUse) {
  const auto p = file("nohome.waypoints", "QGC WPL 110\n1\t0\t3\t16\t0\t0\t0\t0\t46.501\t7.901\t40\t1\n");
  const FlightPlan plan = read_flight_plan(p);
  const Vec3 o = Georeference("EPSG:32632").local_from_wgs84(46.5, 7.9, 0.0);
  const Georeference g("EPSG:32632", Vec3(std::round(o.x()), std::round(o.y()), 1600.0));
  const std::string e = error_of([&] { resolve_plan(plan, &g, {}); });
  EXPECT_TRUE(has(e, "`home`")) << e;
}
