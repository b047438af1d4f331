#pragma once
// Flight logs written by the tests, byte by byte from the formats' public definitions (not by
// the readers' code): ArduPilot DataFlash (binary and Mission Planner's text), PX4 ULog with
// camera_capture, DJI Timestamp.MRK.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace vantage::testing {

struct LogShot {
  double lat = 0, lon = 0;                      // degrees
  double alt = 0, rel_alt = 0, gps_alt = 0;     // m
  double yaw = 0, pitch = -90, roll = 0;        // degrees (the camera's, for ULog; the vehicle's yaw for DataFlash)
  int week = 2300;
  double tow_s = 100000;                        // seconds of the GPS week
  int result = 1;                               // ULog capture result
  double n_mm = 0, e_mm = 0, v_mm = 0;          // MRK antenna-to-sensor offsets
  int quality = 50;                             // MRK RTK flag
};

using Bytes = std::vector<std::uint8_t>;

template <class T>
void put(Bytes& b, T v) {
  std::uint8_t raw[sizeof v];
  std::memcpy(raw, &v, sizeof v);
  b.insert(b.end(), raw, raw + sizeof v);
}
inline void put_text(Bytes& b, const std::string& s, std::size_t n) {
  for (std::size_t k = 0; k < n; ++k) b.push_back(k < s.size() ? static_cast<std::uint8_t>(s[k]) : 0);
}

// A DataFlash FMT record (type 0x80) describing message `type`.
inline Bytes dataflash_fmt(std::uint8_t type, std::uint8_t length, const std::string& name, const std::string& format,
                           const std::string& labels) {
  Bytes b = {0xA3, 0x95, 0x80, type, length};
  put_text(b, name, 4);
  put_text(b, format, 16);
  put_text(b, labels, 64);
  return b;
}

// CAM messages as ArduPilot 4.1+ writes them (QBHIHLLeeeccC), or as 3.x did (QIHLLeeeccC,
// Roll/Pitch/Yaw), with an ATT message between shots; `garbage` bytes after the second shot and
// the last message cut short when `truncate`.
inline Bytes dataflash_log(const std::vector<LogShot>& shots, bool old_labels, std::size_t garbage, bool truncate) {
  Bytes b = dataflash_fmt(0x80, 89, "FMT", "BBnNZ", "Type,Length,Name,Format,Columns");
  const std::uint8_t cam = 10, att = 11;
  const std::uint8_t cam_len = old_labels ? 3 + 8 + 4 + 2 + 4 + 4 + 4 + 4 + 4 + 2 + 2 + 2 : 3 + 8 + 1 + 2 + 4 + 2 + 4 + 4 + 4 + 4 + 4 + 2 + 2 + 2;
  const Bytes fcam = old_labels ? dataflash_fmt(cam, cam_len, "CAM", "QIHLLeeeccC", "TimeUS,GPSTime,GPSWeek,Lat,Lng,Alt,RelAlt,GPSAlt,Roll,Pitch,Yaw")
                                : dataflash_fmt(cam, cam_len, "CAM", "QBHIHLLeeeccC", "TimeUS,I,Img,GPSTime,GPSWeek,Lat,Lng,Alt,RelAlt,GPSAlt,R,P,Y");
  b.insert(b.end(), fcam.begin(), fcam.end());
  const Bytes fatt = dataflash_fmt(att, 3 + 8 + 4 + 4, "ATT", "Qff", "TimeUS,Roll,Pitch");
  b.insert(b.end(), fatt.begin(), fatt.end());
  for (std::size_t k = 0; k < shots.size(); ++k) {
    const LogShot& s = shots[k];
    Bytes a = {0xA3, 0x95, att};
    put<std::uint64_t>(a, 1000 * k), put<float>(a, 1.5f), put<float>(a, -2.5f);
    b.insert(b.end(), a.begin(), a.end());
    Bytes m = {0xA3, 0x95, cam};
    put<std::uint64_t>(m, 1000000 * (k + 1));
    if (!old_labels) put<std::uint8_t>(m, 0), put<std::uint16_t>(m, static_cast<std::uint16_t>(k + 1));
    put<std::uint32_t>(m, static_cast<std::uint32_t>(std::llround(s.tow_s * 1000)));
    put<std::uint16_t>(m, static_cast<std::uint16_t>(s.week));
    put<std::int32_t>(m, static_cast<std::int32_t>(std::llround(s.lat * 1e7)));
    put<std::int32_t>(m, static_cast<std::int32_t>(std::llround(s.lon * 1e7)));
    put<std::int32_t>(m, static_cast<std::int32_t>(std::llround(s.alt * 100)));
    put<std::int32_t>(m, static_cast<std::int32_t>(std::llround(s.rel_alt * 100)));
    put<std::int32_t>(m, static_cast<std::int32_t>(std::llround(s.gps_alt * 100)));
    put<std::int16_t>(m, static_cast<std::int16_t>(std::llround(s.roll * 100)));
    put<std::int16_t>(m, static_cast<std::int16_t>(std::llround(s.pitch * 100)));
    put<std::uint16_t>(m, static_cast<std::uint16_t>(std::llround(s.yaw * 100)));
    if (truncate && k + 1 == shots.size()) m.resize(m.size() / 2);
    b.insert(b.end(), m.begin(), m.end());
    if (k == 1)
      for (std::size_t g = 0; g < garbage; ++g) b.push_back(static_cast<std::uint8_t>(0x11 + g));
  }
  return b;
}

// The same CAM messages as Mission Planner's text log (values scaled).
inline std::string dataflash_text_log(const std::vector<LogShot>& shots) {
  std::string t = "FMT, 128, 89, FMT, BBnNZ, Type,Length,Name,Format,Columns\n"
                  "FMT, 10, 46, CAM, QBHIHLLeeeccC, TimeUS,I,Img,GPSTime,GPSWeek,Lat,Lng,Alt,RelAlt,GPSAlt,R,P,Y\n"
                  "PARM, 1000, CAM_TRIGG_DIST, 20\n";
  char line[512];
  for (std::size_t k = 0; k < shots.size(); ++k) {
    const LogShot& s = shots[k];
    std::snprintf(line, sizeof line, "CAM, %zu, 0, %zu, %lld, %d, %.7f, %.7f, %.2f, %.2f, %.2f, %.2f, %.2f, %.2f\n", 1000000 * (k + 1), k + 1,
                  static_cast<long long>(std::llround(s.tow_s * 1000)), s.week, s.lat, s.lon, s.alt, s.rel_alt, s.gps_alt, s.roll, s.pitch,
                  s.yaw);
    t += line;
  }
  return t;
}

// A ULog message: uint16 size, uint8 type, payload.
inline void ulog_message(Bytes& b, char type, const Bytes& payload) {
  put<std::uint16_t>(b, static_cast<std::uint16_t>(payload.size()));
  b.push_back(static_cast<std::uint8_t>(type));
  b.insert(b.end(), payload.begin(), payload.end());
}
inline Bytes text_bytes(const std::string& s) { return Bytes(s.begin(), s.end()); }

// The camera's attitude as PX4's quaternion (w, x, y, z; body to NED; yaw, pitch, roll: ZYX).
inline void quaternion_of(double yaw_deg, double pitch_deg, double roll_deg, float q[4]) {
  const double d = M_PI / 360.0;  // half angles
  const double cy = std::cos(yaw_deg * d), sy = std::sin(yaw_deg * d), cp = std::cos(pitch_deg * d), sp = std::sin(pitch_deg * d),
               cr = std::cos(roll_deg * d), sr = std::sin(roll_deg * d);
  q[0] = static_cast<float>(cr * cp * cy + sr * sp * sy);
  q[1] = static_cast<float>(sr * cp * cy - cr * sp * sy);
  q[2] = static_cast<float>(cr * sp * cy + sr * cp * sy);
  q[3] = static_cast<float>(cr * cp * sy - sr * sp * cy);
}

// A ULog with a vehicle_status topic (with a nested type) and camera_capture samples.
inline Bytes ulog_log(const std::vector<LogShot>& shots, std::uint8_t incompat0 = 0) {
  Bytes b = {'U', 'L', 'o', 'g', 0x01, 0x12, 0x35, 0x01};
  put<std::uint64_t>(b, 123456);
  Bytes flags(8 + 8 + 24, 0);
  flags[8] = incompat0;
  ulog_message(b, 'B', flags);
  ulog_message(b, 'F', text_bytes("inner:uint16_t a;uint8_t[2] b;"));
  ulog_message(b, 'F', text_bytes("vehicle_status:uint64_t timestamp;inner[3] nested;uint8_t arming_state;"));
  ulog_message(b, 'F', text_bytes("camera_capture:uint64_t timestamp;uint64_t timestamp_utc;uint32_t seq;double lat;double lon;float alt;"
                                  "float ground_distance;float[4] q;int8_t result;uint8_t[3] _padding0;"));
  Bytes info;
  info.push_back(static_cast<std::uint8_t>(std::strlen("char[9] sys_name")));
  const std::string key = "char[9] sys_name", val = "PX4 test";
  info.insert(info.end(), key.begin(), key.end());
  info.insert(info.end(), val.begin(), val.end());
  ulog_message(b, 'I', info);
  Bytes sub = {0};
  put<std::uint16_t>(sub, 3);
  for (char c : std::string("vehicle_status")) sub.push_back(static_cast<std::uint8_t>(c));
  ulog_message(b, 'A', sub);
  Bytes sub2 = {0};
  put<std::uint16_t>(sub2, 7);
  for (char c : std::string("camera_capture")) sub2.push_back(static_cast<std::uint8_t>(c));
  ulog_message(b, 'A', sub2);
  for (std::size_t k = 0; k < shots.size(); ++k) {
    const LogShot& s = shots[k];
    Bytes st;
    put<std::uint16_t>(st, 3);
    put<std::uint64_t>(st, 1000 * k);
    st.insert(st.end(), 3 * 4, 0);
    st.push_back(2);
    ulog_message(b, 'D', st);
    Bytes d;
    put<std::uint16_t>(d, 7);
    put<std::uint64_t>(d, 2000000 * (k + 1));
    put<std::uint64_t>(d, static_cast<std::uint64_t>(1780000000.0e6 + 2.0e6 * static_cast<double>(k)));
    put<std::uint32_t>(d, static_cast<std::uint32_t>(k));
    put<double>(d, s.lat), put<double>(d, s.lon), put<float>(d, static_cast<float>(s.alt)), put<float>(d, 25.0f);
    float q[4];
    quaternion_of(s.yaw, s.pitch, s.roll, q);
    for (float v : q) put<float>(d, v);
    put<std::int8_t>(d, static_cast<std::int8_t>(s.result));
    d.insert(d.end(), 3, 0);
    ulog_message(b, 'D', d);
  }
  return b;
}

// A DJI Timestamp.MRK line per shot (the antenna's position: the sensor's minus the offsets
// is the caller's business; here lat/lon/alt are written as given).
inline std::string mrk_log(const std::vector<LogShot>& shots) {
  std::string t;
  char line[512];
  for (std::size_t k = 0; k < shots.size(); ++k) {
    const LogShot& s = shots[k];
    std::snprintf(line, sizeof line, "%zu\t%.6f\t[%d]\t%6.0f,N\t%6.0f,E\t%6.0f,V\t%.9f,Lat\t%.9f,Lon\t%.4f,Ellh\t0.011234, 0.010987, 0.023456\t%d,Q\n",
                  k + 1, s.tow_s, s.week, s.n_mm, s.e_mm, s.v_mm, s.lat, s.lon, s.alt, s.quality);
    t += line;
  }
  return t;
}

inline void write_bytes(const std::string& path, const Bytes& b) {
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

}  // namespace vantage::testing
