// DJI Timestamp.MRK (Phantom 4 RTK white paper, "Timestamp.MRK Information"; the M300/M350
// P1 and L1 write the same): one line per photo, blank-separated —
//   index  seconds-of-GPS-week  [week]  n,N  e,E  v,V  lat,Lat  lon,Lon  h,Ellh  sn, se, sv  q,Q
// n/e/v: the offset in mm from the antenna's phase centre to the camera's sensor (north, east,
// and down positive); lat/lon/h: the antenna's position at the exposure, h above the WGS84
// ellipsoid; sn/se/sv the position's standard deviations (m); q the RTK status (50 fixed, 34
// float, 16 single point, 0 none).
#include <cmath>
#include <map>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "flight_log_readers.hpp"
#include "input_text.hpp"
#include "vantage/core/error.hpp"

namespace vantage::io::detail {
namespace {

std::string quality_name(double q) {
  if (q == 50) return "RTK fixed";
  if (q == 34) return "RTK float";
  if (q == 16) return "single point";
  return fmt::format("status {:g}", q);
}

}  // namespace

CameraLog read_dji_mrk(const std::string& path) {
  CameraLog log;
  log.format = "DJI MRK";
  const std::string text = read_file_bytes(path, "the MRK file");
  const auto lines = lines_of(strip_bom(text));
  std::map<std::string, std::size_t> by_quality;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const long line = static_cast<long>(k) + 1;
    const std::string_view l = trim(lines[k]);
    if (l.empty()) continue;
    const auto words = split_blanks(l);
    // Labelled values ("13,N", "22.58,Lat"), the week in brackets, the rest positional.
    std::map<std::string, double> v;
    std::optional<double> week;
    std::vector<std::string_view> plain;
    for (const std::string_view w : words) {
      if (w.size() > 2 && w.front() == '[' && w.back() == ']') {
        double x = 0;
        if (!parse_number(w.substr(1, w.size() - 2), x))
          throw_input_error(path, line, "GPS week is not a number: '" + std::string(w) + "'");
        week = x;
        continue;
      }
      const std::size_t comma = w.find(',');
      if (comma == std::string_view::npos || comma + 1 == w.size()) {
        plain.push_back(w);
        continue;
      }
      const std::string label(w.substr(comma + 1));
      double x = 0;
      if (!parse_number(w.substr(0, comma), x) || !std::isfinite(x))
        throw_input_error(path, line, label + " is not a number: '" + std::string(w.substr(0, comma)) + "'");
      v[label] = x;
    }
    for (const char* need : {"Lat", "Lon", "Ellh"})
      if (!v.count(need)) throw_input_error(path, line, std::string("no ") + need + " field (expected '<value>," + need + "')");
    if (plain.size() < 2) throw_input_error(path, line, "expected the photo's index and its seconds of the GPS week first");
    double index = 0, seconds = 0;
    if (!parse_number(plain[0], index))
      throw_input_error(path, line, "photo index is not a number: '" + std::string(plain[0]) + "'");
    if (!parse_number(plain[1], seconds) || !std::isfinite(seconds))
      throw_input_error(path, line, "seconds of the GPS week is not a number: '" + std::string(plain[1]) + "'");
    PhotoMetadata m;
    m.file = fmt::format("{}#{:g}", path, index);
    const double q = v.count("Q") ? v["Q"] : -1;
    m.source = fmt::format("mrk:{} ({})", line, v.count("Q") ? quality_name(q) : "no RTK status");
    if (week) m.time = utc_of_gps_time(static_cast<int>(*week), seconds);
    double lat = v["Lat"], lon = v["Lon"], h = v["Ellh"];
    if (q == 0 || (lat == 0 && lon == 0)) {
      log.skipped.push_back({m.file, "no GPS", "no GPS position: the MRK line has no fix (Q 0 or lat/lon 0)"});
      continue;
    }
    if (std::fabs(lat) > 90 || std::fabs(lon) > 180) throw_input_error(path, line, "Lat/Lon out of range");
    // The antenna's position moved to the sensor's (the offsets are what the line says they are).
    const double n = v.count("N") ? v["N"] / 1000 : 0, e = v.count("E") ? v["E"] / 1000 : 0, d = v.count("V") ? v["V"] / 1000 : 0;
    move_on_ellipsoid(lat, lon, n, e);
    h -= d;
    m.xy = Vec2(lon, lat);
    m.gps_altitude_m = h;
    ++by_quality[v.count("Q") ? quality_name(q) : "no RTK status"];
    log.events.push_back(std::move(m));
  }
  if (log.events.empty() && log.skipped.empty()) throw_input_error(path, 0, "no photo line");
  std::string q;
  for (const auto& [name, count] : by_quality) q += fmt::format("{}{} {}", q.empty() ? "" : ", ", count, name);
  log.notes.push_back(fmt::format("camera events: {} MRK line(s) of {} ({}); the antenna-to-sensor offsets applied",
                                  log.events.size() + log.skipped.size(), path, q.empty() ? "none with a fix" : q));
  log.notes.push_back(
      "MRK altitudes: Ellh, m above the WGS84 ellipsoid, taken as the site's vertical datum: no geoid offset "
      "applied (where the site's heights are above sea level, the cameras are off by the geoid's height there: h = H + N)");
  return log;
}

}  // namespace vantage::io::detail
