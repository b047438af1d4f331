// Camera events of flight logs written by the tests (tests/support/flight_log_writer.hpp):
// DataFlash binary (4.1+ and 3.x labels, corruption, a cut-short end) and text, ULog, DJI MRK.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "support/errors.hpp"
#include "support/files.hpp"
#include "support/flight_log_writer.hpp"
#include "support/scenes.hpp"
#include "vantage/core/error.hpp"
#include "vantage/io/flight_logs.hpp"

using namespace vantage;
using vantage::testing::LogShot;

namespace {

std::vector<LogShot> three_shots() {
  std::vector<LogShot> s(3);
  for (int k = 0; k < 3; ++k) {
    s[k].lat = 46.9 + 0.0001 * k, s[k].lon = 7.4 + 0.0002 * k;
    s[k].alt = 600.25 + k, s[k].rel_alt = 60.5 + k, s[k].gps_alt = 601.75 + k;
    s[k].yaw = 30.0 * (k + 1), s[k].pitch = -90 + 10.0 * k, s[k].roll = 2.0 * k;
    s[k].tow_s = 100000.25 + 2 * k;
  }
  return s;
}

std::string dir_for(const char* name) { return vantage::testing::temp_dir(name); }

// The rotation's matrix (body to NED) of yaw, pitch, roll (ZYX), for comparing attitudes.
std::array<double, 9> matrix_of(double yaw, double pitch, double roll) {
  const double d = M_PI / 180, cy = std::cos(yaw * d), sy = std::sin(yaw * d), cp = std::cos(pitch * d), sp = std::sin(pitch * d),
               cr = std::cos(roll * d), sr = std::sin(roll * d);
  return {cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr, sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr, -sp, cp * sr, cp * cr};
}

}  // namespace

TEST(FlightLogs, GpsTimeIsUtcLessTheLeapSecondsOfItsDay) {
  // Independent: Python's datetime of 1980-01-06 + weeks + seconds − leap seconds (18 since 2017, 13 in 1999).
  EXPECT_EQ(io::utc_of_gps_time(2300, 100000.25), "2024-02-05T03:46:22.250Z");
  EXPECT_EQ(io::utc_of_gps_time(1000, 0), "1999-03-06T23:59:47.000Z");
  EXPECT_EQ(io::utc_of_gps_time(0, 0), "1980-01-06T00:00:00.000Z");
}

TEST(FlightLogs, QuaternionAnglesRoundTripAndNadirKeepsTheImagesHeading) {
  for (const auto& [yaw, pitch, roll] : std::vector<std::array<double, 3>>{{30, -45, 5}, {200, -10, -20}, {359, 20, 0}, {75, -90, 0}, {75, -90, 25}}) {
    float q[4];
    vantage::testing::quaternion_of(yaw, pitch, roll, q);
    const io::Attitude a = io::attitude_of_quaternion(q[0], q[1], q[2], q[3]);
    // Whatever the decomposition (at nadir yaw and roll are one rotation), the rotation is the same.
    const auto m0 = matrix_of(yaw, pitch, roll), m1 = matrix_of(a.yaw_deg, a.pitch_deg, a.roll_deg);
    for (int k = 0; k < 9; ++k) EXPECT_NEAR(m0[k], m1[k], 1e-5) << yaw << " " << pitch << " " << roll << " element " << k;
    EXPECT_NEAR(a.pitch_deg, pitch, 1e-3);
    if (pitch != -90) {
      EXPECT_NEAR(a.yaw_deg, yaw, 1e-3);
    }
  }
}

TEST(FlightLogs, DataFlashCamMessagesOfBothLabelSetsAreTheShotsWithTheirAltitudesAndTime) {
  const std::string dir = dir_for("flight_logs_df");
  const auto shots = three_shots();
  for (const bool old_labels : {false, true}) {
    const std::string path = dir + (old_labels ? "/old.bin" : "/new.bin");
    vantage::testing::write_bytes(path, vantage::testing::dataflash_log(shots, old_labels, 0, false));
    ASSERT_TRUE(io::is_camera_log(path));
    const io::CameraLog log = io::read_camera_log(path);
    EXPECT_EQ(log.format, "DataFlash");
    ASSERT_EQ(log.events.size(), 3u);
    for (int k = 0; k < 3; ++k) {
      const auto& m = log.events[k];
      EXPECT_NEAR(m.xy->y(), shots[k].lat, 1e-7);
      EXPECT_NEAR(m.xy->x(), shots[k].lon, 1e-7);
      EXPECT_NEAR(*m.gps_altitude_m, shots[k].alt, 0.005);
      EXPECT_NEAR(*m.relative_altitude_m, shots[k].rel_alt, 0.005);
      EXPECT_NEAR(*m.absolute_altitude_m, shots[k].gps_alt, 0.005);
      EXPECT_NEAR(*m.yaw_deg, shots[k].yaw, 0.005);
      EXPECT_FALSE(m.pitch_deg.has_value()) << "CAM's pitch is the vehicle's, not the camera's";
      EXPECT_EQ(m.time, io::utc_of_gps_time(2300, shots[k].tow_s));
    }
    EXPECT_NE(log.events[0].file.find(old_labels ? "#CAM1" : "#CAM0-1"), std::string::npos) << log.events[0].file;
  }
}

TEST(FlightLogs, DataFlashCorruptionIsPassedOverAndACutShortEndKeepsTheEventsBefore) {
  const std::string dir = dir_for("flight_logs_df_bad");
  const auto shots = three_shots();
  vantage::testing::write_bytes(dir + "/cut.bin", vantage::testing::dataflash_log(shots, false, 7, true));
  const io::CameraLog log = io::read_camera_log(dir + "/cut.bin");
  ASSERT_EQ(log.events.size(), 2u);
  std::string notes;
  for (const auto& n : log.notes) notes += n + "\n";
  EXPECT_NE(notes.find("7 byte(s)"), std::string::npos) << notes;
  EXPECT_NE(notes.find("ends inside a message"), std::string::npos) << notes;
}

TEST(FlightLogs, DataFlashErrorsNameTheFileTheOffsetAndTheField) {
  const std::string dir = dir_for("flight_logs_df_err");
  auto b = vantage::testing::dataflash_fmt(0x80, 89, "FMT", "BBnNZ", "Type,Length,Name,Format,Columns");
  const auto bad = vantage::testing::dataflash_fmt(10, 20, "CAM", "QXL", "TimeUS,Odd,Lat");
  b.insert(b.end(), bad.begin(), bad.end());
  vantage::testing::write_bytes(dir + "/badfmt.bin", b);
  vantage::testing::expect_error([&] { io::read_camera_log(dir + "/badfmt.bin"); }, {"badfmt.bin", "byte 89", "FMT of CAM", "'X'"});
  // No camera message at all: an error, not an empty audit.
  auto none = vantage::testing::dataflash_log({}, false, 0, false);
  vantage::testing::write_bytes(dir + "/none.bin", none);
  vantage::testing::expect_error([&] { io::read_camera_log(dir + "/none.bin"); }, {"none.bin", "no CAM or TRIG"});
  // Text: a value that is no number names the line and the field.
  std::string t = vantage::testing::dataflash_text_log(three_shots());
  t.replace(t.find("46.9001000"), 10, "46.9x01000");
  vantage::testing::write_text(dir + "/bad.log", t);
  vantage::testing::expect_error([&] { io::read_camera_log(dir + "/bad.log"); }, {"bad.log", ":5", "Lat", "46.9x01000"});
}

TEST(FlightLogs, DataFlashTextLogGivesTheBinarysEvents) {
  const std::string dir = dir_for("flight_logs_df_text");
  const auto shots = three_shots();
  vantage::testing::write_bytes(dir + "/a.bin", vantage::testing::dataflash_log(shots, false, 0, false));
  vantage::testing::write_text(dir + "/a.log", vantage::testing::dataflash_text_log(shots));
  ASSERT_TRUE(io::is_camera_log(dir + "/a.log"));
  const auto bin = io::read_camera_log(dir + "/a.bin"), text = io::read_camera_log(dir + "/a.log");
  EXPECT_EQ(text.format, "DataFlash text");
  ASSERT_EQ(text.events.size(), bin.events.size());
  for (std::size_t k = 0; k < bin.events.size(); ++k) {
    EXPECT_NEAR(text.events[k].xy->y(), bin.events[k].xy->y(), 1e-7);
    EXPECT_NEAR(text.events[k].xy->x(), bin.events[k].xy->x(), 1e-7);
    EXPECT_NEAR(*text.events[k].gps_altitude_m, *bin.events[k].gps_altitude_m, 0.01);
    EXPECT_NEAR(*text.events[k].yaw_deg, *bin.events[k].yaw_deg, 0.01);
    EXPECT_EQ(text.events[k].time, bin.events[k].time);
  }
}

TEST(FlightLogs, ULogCameraCapturesCarryTheCamerasAttitudeAndFailedCapturesAreSkipped) {
  const std::string dir = dir_for("flight_logs_ulog");
  auto shots = three_shots();
  shots[1].result = 0;
  vantage::testing::write_bytes(dir + "/f.ulg", vantage::testing::ulog_log(shots));
  ASSERT_TRUE(io::is_camera_log(dir + "/f.ulg"));
  const io::CameraLog log = io::read_camera_log(dir + "/f.ulg");
  EXPECT_EQ(log.format, "ULog");
  ASSERT_EQ(log.events.size(), 2u);
  ASSERT_EQ(log.skipped.size(), 1u);
  EXPECT_EQ(log.skipped[0].kind, "failed capture");
  for (const auto& [m, s] : {std::pair{log.events[0], shots[0]}, std::pair{log.events[1], shots[2]}}) {
    EXPECT_NEAR(m.xy->y(), s.lat, 1e-12);
    EXPECT_NEAR(m.xy->x(), s.lon, 1e-12);
    EXPECT_NEAR(*m.gps_altitude_m, s.alt, 1e-4);
    EXPECT_NEAR(*m.pitch_deg, s.pitch, 1e-3);
    const auto m0 = matrix_of(s.yaw, s.pitch, s.roll), m1 = matrix_of(*m.yaw_deg, *m.pitch_deg, *m.roll_deg);
    for (int k = 0; k < 9; ++k) EXPECT_NEAR(m0[k], m1[k], 1e-5);
  }
  EXPECT_EQ(log.events[0].time, "2026-05-28T20:26:40.000Z");
  // A reader must refuse incompatible flags it does not know.
  vantage::testing::write_bytes(dir + "/flags.ulg", vantage::testing::ulog_log(shots, 0x02));
  vantage::testing::expect_error([&] { io::read_camera_log(dir + "/flags.ulg"); }, {"flags.ulg", "incompatible flag"});
  // Cut short inside the last sample: the samples before it are read, and the end is noted.
  auto b = vantage::testing::ulog_log(three_shots());
  b.resize(b.size() - 10);
  vantage::testing::write_bytes(dir + "/cut.ulg", b);
  const io::CameraLog cut = io::read_camera_log(dir + "/cut.ulg");
  EXPECT_EQ(cut.events.size(), 2u);
  EXPECT_NE(cut.notes.front().find("ends inside a message"), std::string::npos) << cut.notes.front();
}

TEST(FlightLogs, MrkPositionsMoveFromTheAntennaToTheSensorByTheLoggedOffsets) {
  const std::string dir = dir_for("flight_logs_mrk");
  std::vector<LogShot> shots(2);
  shots[0].lat = 22.58122528, shots[0].lon = 113.94281736, shots[0].alt = 87.305;
  shots[1] = shots[0];
  shots[1].n_mm = 1000, shots[1].e_mm = -2000, shots[1].v_mm = 178, shots[1].quality = 16;
  vantage::testing::write_text(dir + "/100_0001_Timestamp.MRK", vantage::testing::mrk_log(shots));
  ASSERT_TRUE(io::is_camera_log(dir + "/100_0001_Timestamp.MRK"));
  const io::CameraLog log = io::read_camera_log(dir + "/100_0001_Timestamp.MRK");
  ASSERT_EQ(log.events.size(), 2u);
  const auto &a = log.events[0], &b = log.events[1];
  EXPECT_NEAR(a.xy->y(), shots[0].lat, 1e-9);
  EXPECT_NEAR(*a.gps_altitude_m, 87.305, 1e-6);
  EXPECT_NEAR(*b.gps_altitude_m, 87.305 - 0.178, 1e-6);
  // Metres per degree by the usual series (independent of the reader's radii of curvature).
  const double phi = shots[0].lat * M_PI / 180;
  const double m_lat = 111132.954 - 559.822 * std::cos(2 * phi) + 1.175 * std::cos(4 * phi);
  const double m_lon = 111412.84 * std::cos(phi) - 93.5 * std::cos(3 * phi) + 0.118 * std::cos(5 * phi);
  EXPECT_NEAR((b.xy->y() - a.xy->y()) * m_lat, 1.0, 0.002);
  EXPECT_NEAR((b.xy->x() - a.xy->x()) * m_lon, -2.0, 0.002);
  EXPECT_NE(a.source.find("RTK fixed"), std::string::npos) << a.source;
  EXPECT_NE(b.source.find("single point"), std::string::npos) << b.source;
  EXPECT_EQ(a.time, io::utc_of_gps_time(2300, 100000));
  // A line without its latitude names the line and the field.
  vantage::testing::write_text(dir + "/bad.MRK", "1\t100.0\t[2300]\t0,N\t0,E\t0,V\t113.9,Lon\t87.3,Ellh\t50,Q\n");
  vantage::testing::expect_error([&] { io::read_camera_log(dir + "/bad.MRK"); }, {"bad.MRK", ":1", "Lat"});
}

TEST(FlightLogs, OtherFilesAreNoLogsAndHostileBytesNeverCrash) {
  const std::string dir = dir_for("flight_logs_other");
  vantage::testing::write_text(dir + "/cams.csv", "image,lat,lon,alt\na.jpg,1,2,3\n");
  EXPECT_FALSE(io::is_camera_log(dir + "/cams.csv"));
  EXPECT_FALSE(io::is_camera_log(dir + "/missing.bin"));
  // Every prefix of a valid log and a few flipped bytes: an event list or a clean error, never a crash.
  const auto good = vantage::testing::ulog_log(three_shots());
  const auto df = vantage::testing::dataflash_log(three_shots(), false, 0, false);
  for (const auto* src : {&good, &df})
    for (std::size_t cut = 0; cut < src->size(); cut += 7) {
      auto b = *src;
      b.resize(cut);
      if (cut > 20) b[cut / 2] ^= 0x5A;
      vantage::testing::write_bytes(dir + "/h.ulg", b);
      try {
        (void)io::read_camera_log(dir + "/h.ulg");
      } catch (const Error&) {  // a clean error is fine; anything else fails the test
      }
    }
  vantage::testing::write_bytes(dir + "/whole.ulg", good);
  EXPECT_EQ(io::read_camera_log(dir + "/whole.ulg").events.size(), 3u);
}
