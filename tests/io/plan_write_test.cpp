// Writing plans back (issue 9 item 4): the output format from the extension and the input, names
// and descriptions kept, numbers that read back bit for bit, WPML's flight speed.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "support/errors.hpp"
#include "support/scenes.hpp"
#include "vantage/core/error.hpp"
#include "vantage/io/flight_plan.hpp"

using namespace vantage;
using namespace vantage::io;
using vantage::testing::error_of;
using vantage::testing::has;

namespace {

std::string dir() {
  static const std::string d = vantage::testing::temp_dir("plan_write");
  return d;
}

std::vector<const PlanItem*> positions(const FlightPlan& plan) {
  std::vector<const PlanItem*> out;
  for (const PlanItem& item : plan.items)
    if (item.has_position()) out.push_back(&item);
  return out;
}

// Three waypoints whose numbers need all 17 significant digits (0.1 + 0.2, a third, 1e-7 steps).
FlightPlan awkward_plan(PlanFormat format) {
  FlightPlan plan;
  const bool local = format == PlanFormat::kLocalCsv;
  const AltitudeFrame frame = local ? AltitudeFrame::kLocal
                              : (format == PlanFormat::kKml || format == PlanFormat::kKmz) ? AltitudeFrame::kAmsl
                                                                                              : AltitudeFrame::kRelativeToHome;
  const double lat[] = {46.501234567890123, 46.5 + 1.0 / 3.0 * 1e-3, 46.5000001};
  const double lon[] = {7.9012345678901234, 7.9 + (0.1 + 0.2) * 1e-3, -7.0000000000000009};
  const double alt[] = {60.123456789012345, 0.1 + 0.2, 1650.0 / 7.0};
  const double yaw[] = {33.333333333333336, 0.1 + 0.2, 179.99999999999997};
  const double speed[] = {4.7, 1.0 / 3.0, 12.300000000000001};
  for (int k = 0; k < 3; ++k) {
    PlanItem item;
    item.position = local ? PositionKind::kLocal : PositionKind::kGeographic;
    if (local) {
      item.x_m = 381000.0 + lat[k];  // national-grid sized
      item.y_m = 5200000.0 + alt[k];
    } else {
      item.lat_deg = lat[k];
      item.lon_deg = lon[k];
    }
    item.altitude_m = alt[k];
    item.frame = frame;
    item.mav_command = 16;
    if (format != PlanFormat::kKml && format != PlanFormat::kKmz) item.yaw_deg = yaw[k];
    if (format == PlanFormat::kLitchiCsv || format == PlanFormat::kDjiWpml) item.speed_mps = speed[k];
    plan.items.push_back(item);
  }
  plan.home = HomePosition{46.49999999999999, 7.8999999999999995, 1650.0000000000002};
  return plan;
}

void expect_same_positions(const FlightPlan& a, const FlightPlan& b, const std::string& what) {
  const auto pa = positions(a), pb = positions(b);
  ASSERT_EQ(pa.size(), pb.size()) << what;
  for (std::size_t k = 0; k < pa.size(); ++k) {
    // Exact: the writer's digits must read back to the very same doubles.
    EXPECT_EQ(pa[k]->lat_deg, pb[k]->lat_deg) << what << " waypoint " << k;
    EXPECT_EQ(pa[k]->lon_deg, pb[k]->lon_deg) << what << " waypoint " << k;
    EXPECT_EQ(pa[k]->x_m, pb[k]->x_m) << what << " waypoint " << k;
    EXPECT_EQ(pa[k]->y_m, pb[k]->y_m) << what << " waypoint " << k;
    EXPECT_EQ(pa[k]->altitude_m, pb[k]->altitude_m) << what << " waypoint " << k;
    EXPECT_EQ(pa[k]->frame, pb[k]->frame) << what << " waypoint " << k;
    EXPECT_EQ(pa[k]->yaw_deg, pb[k]->yaw_deg) << what << " waypoint " << k;
    EXPECT_EQ(pa[k]->speed_mps, pb[k]->speed_mps) << what << " waypoint " << k;
  }
}


}  // namespace

TEST(PlanWrite, EveryFormatReadsBackTheSameDoublesAndWritesThemAgain) {
  const struct {
    PlanFormat format;
    const char* name;
  } formats[] = {{PlanFormat::kQgcPlan, "rt.plan"},     {PlanFormat::kWpl, "rt.waypoints"},    {PlanFormat::kKml, "rt.kml"},
                 {PlanFormat::kKmz, "rt.kmz"},          {PlanFormat::kLitchiCsv, "rt_litchi.csv"},
                 {PlanFormat::kDjiWpml, "rt_wpml.kmz"}, {PlanFormat::kLocalCsv, "rt_local.csv"}};
  for (const auto& f : formats) {
    const std::string what = std::string(plan_format_name(f.format));
    const FlightPlan original = awkward_plan(f.format);
    const std::string first = dir() + "/1_" + f.name, second = dir() + "/2_" + f.name;
    write_flight_plan(first, original, f.format);
    PlanReadOptions ro;
    ro.format = f.format;
    const FlightPlan read1 = read_flight_plan(first, ro);
    // MAVLink formats carry the speeds as DO_CHANGE_SPEED items instead: not set on these.
    expect_same_positions(original, read1, what + " write → read");
    write_flight_plan(second, read1, f.format);
    const FlightPlan read2 = read_flight_plan(second, ro);
    expect_same_positions(read1, read2, what + " read → write → read");
    if (f.format == PlanFormat::kQgcPlan || f.format == PlanFormat::kWpl) {
      ASSERT_TRUE(read2.home.has_value()) << what;
      EXPECT_EQ(read2.home->lat_deg, original.home->lat_deg) << what;
      EXPECT_EQ(read2.home->lon_deg, original.home->lon_deg) << what;
      EXPECT_EQ(read2.home->alt_amsl_m, original.home->alt_amsl_m) << what;
    }
  }
}

TEST(PlanWrite, MavlinkSpeedCommandsReadBackTheExactSpeeds) {
  FlightPlan plan = awkward_plan(PlanFormat::kWpl);
  plan.items[0].speed_mps = 1.0 / 3.0;
  plan.items[2].speed_mps = 12.300000000000001;
  for (const auto& [format, name] : {std::pair{PlanFormat::kWpl, "speed.waypoints"}, std::pair{PlanFormat::kQgcPlan, "speed.plan"}}) {
    const std::string path = dir() + "/" + name;
    write_flight_plan(path, plan, format);
    std::vector<double> speeds;
    for (const PlanItem& item : read_flight_plan(path).items)
      if (item.mav_command == 178) speeds.push_back(item.mav_params[1]);
    ASSERT_EQ(speeds.size(), 2u) << name;
    EXPECT_EQ(speeds[0], 1.0 / 3.0) << name;
    EXPECT_EQ(speeds[1], 12.300000000000001) << name;
  }
}

TEST(PlanWrite, KmlKeepsPlacemarkNamesAndDescriptions) {
  const std::string in = dir() + "/named.kml";
  std::ofstream(in) << R"(<?xml version="1.0" encoding="UTF-8"?>
<kml xmlns="http://www.opengis.net/kml/2.2"><Document><name>route</name>
  <Placemark><name>North mast</name><description>antenna, 38 m</description><Point><altitudeMode>absolute</altitudeMode>
    <coordinates>7.9012,46.501,1710.5</coordinates></Point></Placemark>
  <Placemark><name>Roof &amp; chimney</name><Point><altitudeMode>absolute</altitudeMode>
    <coordinates>7.9024,46.502,1712.25</coordinates></Point></Placemark>
</Document></kml>)";
  const FlightPlan read1 = read_flight_plan(in);
  ASSERT_EQ(read1.items.size(), 2u);
  EXPECT_EQ(read1.items[0].name, "North mast");
  EXPECT_EQ(read1.items[0].description, "antenna, 38 m");
  EXPECT_EQ(read1.items[1].name, "Roof & chimney");
  EXPECT_EQ(read1.items[1].description, "");
  for (const auto& [format, name] : {std::pair{PlanFormat::kKml, "named_out.kml"}, std::pair{PlanFormat::kKmz, "named_out.kmz"}}) {
    const std::string out = dir() + "/" + name;
    write_flight_plan(out, read1, format);
    const FlightPlan read2 = read_flight_plan(out);
    ASSERT_EQ(read2.items.size(), 2u) << name;  // the display path is not read as waypoints
    EXPECT_EQ(read2.items[0].name, "North mast") << name;
    EXPECT_EQ(read2.items[0].description, "antenna, 38 m") << name;
    EXPECT_EQ(read2.items[1].name, "Roof & chimney") << name;
    EXPECT_EQ(read2.items[1].altitude_m, 1712.25) << name;
  }
}

TEST(PlanWrite, OutputFormatFollowsTheExtensionAndKeepsTheInputsWhereItIsAmbiguous) {
  using F = PlanFormat;
  // Unambiguous extensions ignore the input.
  EXPECT_EQ(plan_format_for_output("a.plan", F::kLitchiCsv), F::kQgcPlan);
  EXPECT_EQ(plan_format_for_output("a.waypoints", F::kQgcPlan), F::kWpl);
  EXPECT_EQ(plan_format_for_output("a.TXT", std::nullopt), F::kWpl);
  EXPECT_EQ(plan_format_for_output("a.kml", F::kDjiWpml), F::kKml);
  // .csv and .kmz keep the input's format.
  EXPECT_EQ(plan_format_for_output("a.csv", F::kLitchiCsv), F::kLitchiCsv);
  EXPECT_EQ(plan_format_for_output("a.csv", F::kLocalCsv), F::kLocalCsv);
  EXPECT_EQ(plan_format_for_output("a.kmz", F::kDjiWpml), F::kDjiWpml);
  EXPECT_EQ(plan_format_for_output("a.kmz", F::kKmz), F::kKmz);
  EXPECT_EQ(plan_format_for_output("a.kmz", F::kKml), F::kKmz);
  // No input plan (waypoints a command generated): the extension's default.
  EXPECT_EQ(plan_format_for_output("a.csv", std::nullopt), F::kLocalCsv);
  EXPECT_EQ(plan_format_for_output("a.kmz", std::nullopt), F::kKmz);
  // Still ambiguous: one line naming both choices.
  const std::string csv = error_of([] { plan_format_for_output("out/a.csv", F::kQgcPlan); });
  EXPECT_TRUE(has(csv, "`out_plan` out/a.csv") && has(csv, "`plan_format` csv") && has(csv, "`plan_format` litchi") &&
              has(csv, "qgc"))
      << csv;
  EXPECT_EQ(csv.find('\n'), std::string::npos);
  const std::string kmz = error_of([] { plan_format_for_output("a.kmz", F::kLitchiCsv); });
  EXPECT_TRUE(has(kmz, "`plan_format` kmz") && has(kmz, "`plan_format` wpml")) << kmz;
  EXPECT_TRUE(has(error_of([] { plan_format_for_output("a.gpx", F::kKml); }), "give `plan_format`"));
  try {
    plan_format_for_output("a.csv", F::kWpl);
  } catch (const Error& e) {
    EXPECT_EQ(e.category(), ErrorCategory::kUsage);
  }
}

TEST(PlanWrite, WpmlStatesThePlansSpeedNotAConstant) {
  PlanReadOptions ro;
  ro.format = PlanFormat::kDjiWpml;
  // The plan's own speed (QGC hoverSpeed, WPML autoFlightSpeed) becomes autoFlightSpeed.
  FlightPlan plan = awkward_plan(PlanFormat::kDjiWpml);
  for (PlanItem& item : plan.items) item.speed_mps.reset();
  plan.speed_mps = 7.25;
  write_flight_plan(dir() + "/speed1.kmz", plan, PlanFormat::kDjiWpml);
  FlightPlan back = read_flight_plan(dir() + "/speed1.kmz", ro);
  EXPECT_EQ(back.speed_mps, 7.25);
  EXPECT_TRUE(plan_write_losses(plan, PlanFormat::kDjiWpml).empty());
  // No plan speed: the first waypoint speed.
  plan.speed_mps.reset();
  plan.items[1].speed_mps = 3.5;
  write_flight_plan(dir() + "/speed2.kmz", plan, PlanFormat::kDjiWpml);
  back = read_flight_plan(dir() + "/speed2.kmz", ro);
  EXPECT_EQ(back.speed_mps, 3.5);
  EXPECT_EQ(back.items[1].speed_mps, 3.5);
  EXPECT_FALSE(back.items[0].speed_mps.has_value());  // flies the route's speed
  // None at all: the documented default, and the loss list says so.
  plan.items[1].speed_mps.reset();
  write_flight_plan(dir() + "/speed3.kmz", plan, PlanFormat::kDjiWpml);
  back = read_flight_plan(dir() + "/speed3.kmz", ro);
  EXPECT_EQ(back.speed_mps, kWpmlDefaultSpeed_mps);
  const auto losses = plan_write_losses(plan, PlanFormat::kDjiWpml);
  ASSERT_EQ(losses.size(), 1u);
  EXPECT_TRUE(has(losses[0], "autoFlightSpeed written as 5 m/s")) << losses[0];
}

TEST(PlanWrite, LitchiWritesThePlansSpeedWhereAWaypointHasNone) {
  FlightPlan plan = awkward_plan(PlanFormat::kLitchiCsv);
  plan.items[0].speed_mps.reset();
  plan.speed_mps = 6.5;
  write_flight_plan(dir() + "/speed.csv", plan, PlanFormat::kLitchiCsv);
  PlanReadOptions ro;
  ro.format = PlanFormat::kLitchiCsv;
  const FlightPlan back = read_flight_plan(dir() + "/speed.csv", ro);
  EXPECT_EQ(back.items[0].speed_mps, 6.5);
  EXPECT_EQ(back.items[1].speed_mps, 1.0 / 3.0);
}

TEST(PlanWrite, LitchiReadsEachUnitFromItsHeaderAndRefusesOnesItDoesNotKnow) {
  const std::string imperial = dir() + "/imperial.csv";
  std::ofstream(imperial) << "latitude,longitude,altitude(ft),heading(deg),curvesize(ft),rotationdir,gimbalmode,gimbalpitchangle,"
                             "actiontype1,actionparam1,altitudemode,speed(mph),poi_latitude,poi_longitude,poi_altitude(ft),"
                             "poi_altitudemode,photo_timeinterval,photo_distinterval(ft)\n"
                             "46.501,7.9012,100,0,0,0,0,-90,-1,0,0,10,0,0,0,0,-1,50\n"
                             "46.502,7.9024,250,0,0,0,0,-90,-1,0,0,0,0,0,0,0,-1,-1\n";
  const FlightPlan plan = read_flight_plan(imperial);
  ASSERT_EQ(plan.items.size(), 2u);
  EXPECT_DOUBLE_EQ(plan.items[0].altitude_m, 30.48);
  EXPECT_DOUBLE_EQ(plan.items[1].altitude_m, 76.2);
  ASSERT_TRUE(plan.items[0].speed_mps.has_value());
  EXPECT_DOUBLE_EQ(*plan.items[0].speed_mps, 4.4704);  // 10 mph
  EXPECT_FALSE(plan.items[1].speed_mps.has_value());   // 0: the mission's cruise speed
  ASSERT_EQ(plan.items[0].camera_actions.size(), 1u);
  EXPECT_DOUBLE_EQ(plan.items[0].camera_actions[0].value, 15.24);  // 50 ft
  // km/h too; a unit vantage does not know names the column.
  const std::string kmh = dir() + "/kmh.csv";
  std::ofstream(kmh) << "latitude,longitude,altitude(m),speed(km/h)\n46.501,7.9012,60,18\n";
  EXPECT_DOUBLE_EQ(*read_flight_plan(kmh).items[0].speed_mps, 5.0);
  const std::string knots = dir() + "/knots.csv";
  std::ofstream(knots) << "latitude,longitude,altitude(m),speed(kn)\n46.501,7.9012,60,10\n";
  const std::string e1 = error_of([&] { read_flight_plan(knots); });
  EXPECT_TRUE(has(e1, "knots.csv:1") && has(e1, "'speed(kn)'") && has(e1, "m/s, km/h or mph")) << e1;
  const std::string yards = dir() + "/yards.csv";
  std::ofstream(yards) << "latitude,longitude,altitude(yd)\n46.501,7.9012,60\n";
  const std::string e2 = error_of([&] { read_flight_plan(yards); });
  EXPECT_TRUE(has(e2, "'altitude(yd)'") && has(e2, "m or ft")) << e2;
}
