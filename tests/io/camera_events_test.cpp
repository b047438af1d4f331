// Camera events: where a plan's triggers fire, checked against hand-computed positions.
#include "vantage/io/camera_events.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "vantage/core/error.hpp"
#include "vantage/io/flight_plan.hpp"
#include "vantage/io/plan_resolve.hpp"

using namespace vantage;
using namespace vantage::io;

namespace {

PlanItem local_wp(double x, double y, double z, double hold_s = 0.0) {
  PlanItem w;
  w.position = PositionKind::kLocal;
  w.frame = AltitudeFrame::kLocal;
  w.x_m = x, w.y_m = y, w.altitude_m = z;
  w.mav_command = 16;
  w.mav_params = {hold_s, 0, 0, NAN, 0, 0, 0};
  w.source_location = "item " + std::to_string(static_cast<int>(x)) + "," + std::to_string(static_cast<int>(y));
  return w;
}

PlanItem command(int cmd, std::array<double, 7> params) {
  PlanItem c;
  c.mav_command = cmd;
  c.mav_frame = 2;
  c.mav_params = params;
  c.source_location = "item cmd " + std::to_string(cmd);
  return c;
}

CameraEvents events_of(const FlightPlan& plan, CameraEventOptions options = {}) {
  ResolveReport report;
  const auto wps = resolve_plan(plan, nullptr, {}, &report);
  return plan_camera_events(plan, wps, report, options);
}

// A QGC-style survey in the local frame: transects along x from 0 to `length` at y = 0, 30, 60,
// alternating, with turnarounds 10 m beyond both ends and a 206 from entry to exit of each.
FlightPlan survey(double length, double trigger) {
  FlightPlan plan;
  plan.source_path = "survey";
  for (int t = 0; t < 3; ++t) {
    const double y = 30.0 * t;
    const double a = t % 2 == 0 ? 0.0 : length, b = t % 2 == 0 ? length : 0.0, dir = b > a ? 1.0 : -1.0;
    plan.items.push_back(local_wp(a - 10 * dir, y, 50));
    plan.items.push_back(local_wp(a, y, 50));
    plan.items.push_back(command(206, {trigger, 0, 1, 0, 0, 0, 0}));
    plan.items.push_back(local_wp(b, y, 50));
    plan.items.push_back(command(206, {0, 0, 0, 0, 0, 0, 0}));
    plan.items.push_back(local_wp(b + 10 * dir, y, 50));
  }
  return plan;
}

}  // namespace

TEST(CameraEvents, SurveyFiresEveryTriggerDistanceFromEntryToExitOfEachTransect) {
  const auto ev = events_of(survey(100.0, 20.0));
  ASSERT_EQ(ev.events.size(), 18u);  // 100 / 20 + 1 per transect: entry, every 20 m, exit
  EXPECT_EQ(ev.counts.at("distance"), 18u);
  for (int t = 0; t < 3; ++t) {
    for (int k = 0; k < 6; ++k) {
      const auto& p = ev.events[static_cast<std::size_t>(6 * t + k)].position;
      const double x = t % 2 == 0 ? 20.0 * k : 100.0 - 20.0 * k;
      EXPECT_NEAR(p.x(), x, 1e-9) << t << " " << k;
      EXPECT_NEAR(p.y(), 30.0 * t, 1e-9);
      EXPECT_NEAR(p.z(), 50.0, 1e-9);
    }
  }
  EXPECT_TRUE(ev.notes.empty());
}

TEST(CameraEvents, TransectNotAMultipleOfTheTriggerGetsFloorPlusOnePhotos) {
  const auto ev = events_of(survey(95.0, 20.0));
  // Photos at 0, 20, 40, 60, 80 on each transect: 95 / 20 = 4.75, within ±1 of 5.
  EXPECT_EQ(ev.events.size(), 15u);
  EXPECT_NEAR(ev.events[4].position.x(), 80.0, 1e-9);
}

TEST(CameraEvents, DistanceIsMeasuredInAStraightLineFromTheLastPhotoAcrossACorner) {
  FlightPlan plan;
  plan.items.push_back(local_wp(0, 0, 40));
  plan.items.push_back(command(206, {20, 0, 1, 0, 0, 0, 0}));
  plan.items.push_back(local_wp(30, 0, 40));
  plan.items.push_back(local_wp(30, 30, 40));
  const auto ev = events_of(plan);
  ASSERT_EQ(ev.events.size(), 3u);
  EXPECT_NEAR(ev.events[1].position.x(), 20.0, 1e-9);
  // |(30, y) − (20, 0)| = 20 → y = √300.
  EXPECT_NEAR(ev.events[2].position.x(), 30.0, 1e-9);
  EXPECT_NEAR(ev.events[2].position.y(), std::sqrt(300.0), 1e-9);
  // Still on at the end: said so.
  ASSERT_EQ(ev.notes.size(), 1u);
  EXPECT_NE(ev.notes[0].find("still on"), std::string::npos);
}

TEST(CameraEvents, TriggerWithoutImmediatePhotoFiresFirstAfterOneDistance) {
  FlightPlan plan;
  plan.items.push_back(local_wp(0, 0, 40));
  plan.items.push_back(command(206, {25, 0, 0, 0, 0, 0, 0}));
  plan.items.push_back(local_wp(100, 0, 40));
  plan.items.push_back(command(206, {0, 0, 0, 0, 0, 0, 0}));
  const auto ev = events_of(plan);
  ASSERT_EQ(ev.events.size(), 4u);  // 25, 50, 75, 100
  EXPECT_NEAR(ev.events[0].position.x(), 25.0, 1e-9);
}

TEST(CameraEvents, ImageCaptureIntervalUsesTheCommandedSpeedAndFiresDuringAHold) {
  FlightPlan plan;
  plan.items.push_back(local_wp(0, 0, 40));
  plan.items.push_back(command(178, {1, 5, -1, 0, 0, 0, 0}));      // 5 m/s
  plan.items.push_back(command(2000, {0, 2, 0, 0, 0, 0, 0}));      // every 2 s, no limit
  plan.items.push_back(local_wp(50, 0, 40, 5.0));                  // hold 5 s
  plan.items.push_back(command(2001, {0, 0, 0, 0, 0, 0, 0}));
  plan.items.push_back(local_wp(100, 0, 40));
  const auto ev = events_of(plan);
  // 0, 10, …, 50 while flying (10 m apart = 2 s at 5 m/s), then 2 s and 4 s into the hold.
  ASSERT_EQ(ev.events.size(), 8u);
  EXPECT_EQ(ev.counts.at("time"), 8u);
  for (int k = 0; k <= 5; ++k) EXPECT_NEAR(ev.events[static_cast<std::size_t>(k)].position.x(), 10.0 * k, 1e-9);
  EXPECT_NEAR(ev.events[6].position.x(), 50.0, 1e-9);
  EXPECT_NEAR(ev.events[7].position.x(), 50.0, 1e-9);
}

TEST(CameraEvents, CaptureCountLimitsTheSeries) {
  FlightPlan plan;
  plan.speed_mps = 4.0;
  plan.items.push_back(local_wp(0, 0, 40));
  plan.items.push_back(command(2000, {0, 1, 3, 0, 0, 0, 0}));  // 3 images, 1 s apart
  plan.items.push_back(local_wp(100, 0, 40));
  const auto ev = events_of(plan);
  ASSERT_EQ(ev.events.size(), 3u);
  EXPECT_NEAR(ev.events[2].position.x(), 8.0, 1e-9);  // 2 s at the plan's 4 m/s
}

TEST(CameraEvents, TriggerIntervalNeedsASpeedFromThePlanOrTheOption) {
  FlightPlan plan;
  plan.source_path = "timed.plan";
  plan.items.push_back(local_wp(0, 0, 40));
  plan.items.push_back(command(214, {1000, 0, 0, 0, 0, 0, 0}));  // 1 s
  plan.items.push_back(local_wp(30, 0, 40));
  try {
    events_of(plan);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("`speed`"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("timed.plan"), std::string::npos) << e.what();
  }
  CameraEventOptions o;
  o.speed_mps = 10.0;
  const auto ev = events_of(plan, o);
  ASSERT_EQ(ev.events.size(), 3u);  // 214 fires first after one interval: 10, 20, 30 m
  EXPECT_NEAR(ev.events[0].position.x(), 10.0, 1e-9);
}

TEST(CameraEvents, DigicamAndSingleCapturePlaceOnePhotoAtTheWaypoint) {
  FlightPlan plan;
  plan.items.push_back(local_wp(0, 0, 40));
  plan.items.push_back(local_wp(10, 0, 40));
  plan.items.push_back(command(203, {0, 0, 0, 0, 1, 0, 0}));
  plan.items.push_back(local_wp(20, 0, 40));
  plan.items.push_back(command(2000, {0, 0, 1, 0, 0, 0, 0}));
  EXPECT_TRUE(plan_has_camera_rules(plan));
  const auto ev = events_of(plan);
  ASSERT_EQ(ev.events.size(), 2u);
  EXPECT_EQ(ev.counts.at("photo"), 2u);
  EXPECT_NEAR(ev.events[0].position.x(), 10.0, 1e-9);
  EXPECT_NEAR(ev.events[1].position.x(), 20.0, 1e-9);
  EXPECT_EQ(ev.events[0].item_index, 2u);
}

TEST(CameraEvents, BadTriggerDistanceNamesTheItem) {
  FlightPlan plan;
  plan.source_path = "bad.plan";
  plan.items.push_back(local_wp(0, 0, 40));
  plan.items.push_back(command(206, {-5, 0, 1, 0, 0, 0, 0}));
  plan.items.push_back(local_wp(30, 0, 40));
  try {
    events_of(plan);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("item cmd 206"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("param 1"), std::string::npos) << e.what();
  }
}

TEST(CameraEvents, LitchiDistanceIntervalActionsAndVideoStretch) {
  const auto dir = std::filesystem::temp_directory_path() / ("vantage_events_litchi_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "mission.csv").string();
  std::string header = "latitude,longitude,altitude(m),heading(deg),curvesize(m),rotationdir,gimbalmode,gimbalpitchangle";
  for (int k = 1; k <= 15; ++k) header += ",actiontype" + std::to_string(k) + ",actionparam" + std::to_string(k);
  header += ",altitudemode,speed(m/s),poi_latitude,poi_longitude,poi_altitude(m),poi_altitudemode,photo_timeinterval,photo_distinterval\n";
  // Four waypoints 0.001° of latitude apart (≈ 111 m) along a meridian.
  const auto row = [](double lat, int action1, int action2, double speed, double dist) {
    std::string r = std::to_string(lat) + ",8.0,50,0,0,0,2,-90," + std::to_string(action1) + ",0," + std::to_string(action2) + ",0";
    for (int k = 3; k <= 15; ++k) r += ",-1,0";
    return r + ",0," + std::to_string(speed) + ",0,0,0,0,-1," + std::to_string(dist) + "\n";
  };
  std::ofstream(path) << header << row(47.000, -1, -1, 6, 20) << row(47.001, 1, -1, 0, -1) << row(47.002, 2, -1, 0, -1)
                      << row(47.003, 3, -1, 0, -1);
  FlightPlan plan = read_flight_plan(path);
  ASSERT_EQ(plan.items.size(), 4u);
  EXPECT_EQ(plan.items[0].speed_mps, 6.0);
  EXPECT_FALSE(plan.items[1].speed_mps);  // 0 = the mission's cruise speed
  ASSERT_EQ(plan.items[0].camera_actions.size(), 1u);
  EXPECT_EQ(plan.items[0].camera_actions[0].kind, CameraAction::Kind::kStartDistance);
  EXPECT_TRUE(plan_has_camera_rules(plan));
  // Local metres along the meridian, so that the events are easy to count.
  ResolveReport report;
  std::vector<Waypoint> wps;
  for (std::size_t k = 0; k < plan.items.size(); ++k) {
    Waypoint w;
    w.position = Vec3(0, 100.0 * static_cast<double>(k), 50);
    wps.push_back(w);
    ResolvedAltitude r;
    r.item_index = k;
    report.waypoints.push_back(r);
  }
  CameraEventOptions o;
  o.video_step_m = 25.0;
  const auto ev = plan_camera_events(plan, wps, report, o);
  // Leg 1: every 20 m from 0 to 100 (6 photos), then action 1 at WP2 (1), video from WP3 to WP4
  // every 25 m (frames at 200, 225, 250, 275, 300).
  EXPECT_EQ(ev.counts.at("distance"), 6u);
  EXPECT_EQ(ev.counts.at("photo"), 1u);
  EXPECT_EQ(ev.counts.at("video"), 5u);
  EXPECT_NEAR(ev.events.back().position.y(), 300.0, 1e-9);
  std::filesystem::remove_all(dir);
}
