// Which camera log a file is, and what the readers share: GPS time to UTC, a quaternion to the
// camera's yaw/pitch/roll, the buffered stream of the binary formats.
#include "vantage/io/flight_logs.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "flight_log_readers.hpp"
#include "vantage/core/error.hpp"

namespace vantage::io {
namespace {

constexpr std::array<std::uint8_t, 7> kULogMagic = {'U', 'L', 'o', 'g', 0x01, 0x12, 0x35};
constexpr double kPi = 3.14159265358979323846;

std::string lower_extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

enum class LogKind { kNone, kDataFlash, kDataFlashText, kULog, kMrk };

LogKind kind_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return LogKind::kNone;
  std::array<char, 64> head{};
  in.read(head.data(), head.size());
  const auto n = static_cast<std::size_t>(in.gcount());
  const auto* u = reinterpret_cast<const std::uint8_t*>(head.data());
  if (n >= kULogMagic.size() && std::equal(kULogMagic.begin(), kULogMagic.end(), u)) return LogKind::kULog;
  // A DataFlash log opens with its FMT records: header A3 95, type 0x80 (FMT's own id).
  if (n >= 3 && u[0] == 0xA3 && u[1] == 0x95 && u[2] == 0x80) return LogKind::kDataFlash;
  const std::string ext = lower_extension(path);
  if (ext == ".mrk") return LogKind::kMrk;
  if (ext == ".log" && std::string_view(head.data(), n).substr(0, 4) == "FMT,") return LogKind::kDataFlashText;
  return LogKind::kNone;
}

}  // namespace

bool is_camera_log(const std::string& path) { return kind_of(path) != LogKind::kNone; }

CameraLog read_camera_log(const std::string& path) {
  switch (kind_of(path)) {
    case LogKind::kDataFlash: return detail::read_dataflash_bin(path);
    case LogKind::kDataFlashText: return detail::read_dataflash_text(path);
    case LogKind::kULog: return detail::read_ulog(path);
    case LogKind::kMrk: return detail::read_dji_mrk(path);
    case LogKind::kNone: break;
  }
  std::ifstream probe(path, std::ios::binary);
  if (!probe) throw_io_error(path, "cannot open the flight log");
  throw_input_error(path, 0, "not a flight log vantage reads (ArduPilot DataFlash .bin/.log, PX4 .ulg, DJI .MRK)");
}

std::string utc_of_gps_time(int week, double seconds) {
  // Unix times at which GPS − UTC grew by one second (IERS Bulletin C), from 1 s in July 1981.
  static constexpr std::array<std::int64_t, 18> kLeaps = {362793600, 394329600,  425865600,  489024000,  567993600,  631152000,
                                                          662688000, 709948800,  741484800,  773020800,  820454400,  867715200,
                                                          915148800, 1136073600, 1230768000, 1341100800, 1435708800, 1483228800};
  constexpr std::int64_t kGpsEpoch = 315964800;  // 1980-01-06T00:00:00Z
  const double t_gps = static_cast<double>(kGpsEpoch) + week * 604800.0 + seconds;
  int leap = 0;
  for (const std::int64_t b : kLeaps)
    if (t_gps - (leap + 1) >= static_cast<double>(b)) ++leap;
  return detail::utc_of_unix_seconds(t_gps - leap);
}

Attitude attitude_of_quaternion(double w, double x, double y, double z) {
  const double n = std::sqrt(w * w + x * x + y * y + z * z);
  w /= n, x /= n, y /= n, z /= n;
  // The rotation's matrix, body to NED: column 0 is the lens axis, column 2 the body's down.
  const double r00 = 1 - 2 * (y * y + z * z), r10 = 2 * (x * y + w * z), r20 = 2 * (x * z - w * y);
  const double r21 = 2 * (y * z + w * x), r22 = 1 - 2 * (x * x + y * y);
  const double r02 = 2 * (x * z + w * y), r12 = 2 * (y * z - w * x);
  const double deg = 180.0 / kPi;
  Attitude a;
  a.pitch_deg = std::asin(std::clamp(-r20, -1.0, 1.0)) * deg;
  if (std::fabs(std::fabs(a.pitch_deg) - 90.0) < 0.01) {
    // Straight down (up): the image's top edge is the body's up (down) axis; its heading is the yaw.
    const double s = r20 > 0 ? -1.0 : 1.0;
    a.yaw_deg = std::atan2(s * r12, s * r02) * deg;
    a.roll_deg = 0;
  } else {
    a.yaw_deg = std::atan2(r10, r00) * deg;
    a.roll_deg = std::atan2(r21, r22) * deg;
  }
  if (a.yaw_deg < 0) a.yaw_deg += 360.0;
  return a;
}

namespace detail {

std::string utc_of_unix_seconds(double t) {
  auto whole = static_cast<std::time_t>(std::floor(t));
  auto ms = static_cast<int>(std::lround((t - std::floor(t)) * 1000.0));
  if (ms == 1000) ++whole, ms = 0;
  std::tm tm{};
  gmtime_r(&whole, &tm);
  return fmt::format("{:04}-{:02}-{:02}T{:02}:{:02}:{:02}.{:03}Z", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday, tm.tm_hour,
                     tm.tm_min, tm.tm_sec, ms);
}

ByteStream::ByteStream(const std::string& path, const char* what) : in_(path, std::ios::binary), buf_(1u << 20) {
  if (!in_) throw_io_error(path, std::string("cannot open ") + what);
}

bool ByteStream::need(std::size_t n) {
  if (end_ - pos_ >= n) return true;
  if (n > buf_.size()) buf_.resize(n);
  std::copy(buf_.begin() + static_cast<std::ptrdiff_t>(pos_), buf_.begin() + static_cast<std::ptrdiff_t>(end_), buf_.begin());
  base_ += pos_;
  end_ -= pos_;
  pos_ = 0;
  while (end_ < buf_.size() && in_) {
    in_.read(reinterpret_cast<char*>(buf_.data() + end_), static_cast<std::streamsize>(buf_.size() - end_));
    end_ += static_cast<std::size_t>(in_.gcount());
    if (end_ - pos_ >= n) break;
  }
  return end_ - pos_ >= n;
}

void move_on_ellipsoid(double& lat_deg, double& lon_deg, double north_m, double east_m) {
  constexpr double a = 6378137.0, f = 1 / 298.257223563, e2 = f * (2 - f);
  const double phi = lat_deg * kPi / 180.0, s = std::sin(phi), w = std::sqrt(1 - e2 * s * s);
  const double meridian = a * (1 - e2) / (w * w * w), normal = a / w;
  lat_deg += north_m / meridian * 180.0 / kPi;
  lon_deg += east_m / (normal * std::cos(phi)) * 180.0 / kPi;
}

}  // namespace detail
}  // namespace vantage::io
