#pragma once
// Private to src/io: the per-format camera-log readers behind read_camera_log, and the buffered
// byte stream the binary ones share (logs run to gigabytes: never read whole).
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "vantage/io/flight_logs.hpp"

namespace vantage::io::detail {

CameraLog read_dataflash_bin(const std::string& path);
CameraLog read_dataflash_text(const std::string& path);
CameraLog read_ulog(const std::string& path);
CameraLog read_dji_mrk(const std::string& path);

/// A file read forward through a window: `need(n)` makes n bytes available at `data()` (false
/// at the end of the file, with `available()` what is left), `skip(n)` moves on. `offset()` is
/// the file offset of `data()`, for errors.
class ByteStream {
 public:
  ByteStream(const std::string& path, const char* what);
  bool need(std::size_t n);
  const std::uint8_t* data() const { return buf_.data() + pos_; }
  std::size_t available() const { return end_ - pos_; }
  void skip(std::size_t n) { pos_ += n; }
  std::uint64_t offset() const { return base_ + pos_; }

 private:
  std::ifstream in_;
  std::vector<std::uint8_t> buf_;
  std::size_t pos_ = 0, end_ = 0;
  std::uint64_t base_ = 0;  // file offset of buf_[0]
};

/// Little-endian loads (both formats are little-endian on every platform that writes them).
template <class T>
T load_le(const std::uint8_t* p) {
  T v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}

/// "YYYY-MM-DDTHH:MM:SS.sssZ" of a UTC instant, seconds since 1970.
std::string utc_of_unix_seconds(double seconds);

/// lat/lon moved by metres north and east on the WGS84 ellipsoid (the MRK's mm offsets: the
/// local radii are exact to far below a millimetre over such distances).
void move_on_ellipsoid(double& lat_deg, double& lon_deg, double north_m, double east_m);

}  // namespace vantage::io::detail
