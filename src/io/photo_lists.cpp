// Camera lists instead of photos: OpenDroneMap's geo.txt (docs.opendronemap.org, "Image
// Geolocation Files") and the image,lat,lon,alt[,yaw,pitch,roll] CSV that Pix4D and Metashape export.
#include <cmath>
#include <string>

#include "input_text.hpp"
#include "vantage/core/error.hpp"
#include "vantage/io/photos.hpp"

namespace vantage::io {
namespace {

// ODM's "WGS84 UTM 16N" form of the CRS line as an EPSG code; other lines pass through to PROJ.
std::string geo_txt_crs(std::string_view line, const std::string& path) {
  const auto words = detail::split_blanks(line);
  if (words.size() == 3 && detail::to_lower(words[0]) == "wgs84" && detail::to_lower(words[1]) == "utm") {
    std::string zone(words[2]);
    const char hemi = static_cast<char>(std::toupper(static_cast<unsigned char>(zone.empty() ? ' ' : zone.back())));
    double z = 0;
    if ((hemi != 'N' && hemi != 'S') || !detail::parse_number(zone.substr(0, zone.size() - 1), z) || z < 1 || z > 60 ||
        z != std::floor(z))
      throw_input_error(path, 1, "CRS line 'WGS84 UTM " + zone + "': the zone must be 1-60 followed by N or S");
    return "EPSG:" + std::to_string((hemi == 'N' ? 32600 : 32700) + int(z));
  }
  if (line.empty())
    throw_input_error(path, 1, "the first line must name the CRS (EPSG:xxxx, a PROJ string or WGS84 UTM <zone>N|S)");
  return std::string(line);
}

double field_number(std::string_view field, const std::string& path, long line, const char* what) {
  double v = 0;
  if (!detail::parse_number(detail::trim(field), v) || !std::isfinite(v))
    throw_input_error(path, line, std::string(what) + " is not a number: '" + std::string(detail::trim(field)) + "'");
  return v;
}

// The optional yaw, pitch, roll of a list line (fields k, k+1, k+2 when present).
void list_angles(const std::vector<std::string_view>& f, std::size_t k, const std::string& path, long line,
                 const std::string& tag, PhotoMetadata& m) {
  if (f.size() <= k) return;
  if (f.size() < k + 3)
    throw_input_error(path, line, "yaw, pitch and roll come together (got " + std::to_string(f.size() - k) + " of them)");
  m.yaw_deg = field_number(f[k], path, line, "yaw");
  m.pitch_deg = field_number(f[k + 1], path, line, "pitch");
  m.roll_deg = field_number(f[k + 2], path, line, "roll");
  m.yaw_source = m.pitch_source = m.roll_source = tag;
}

}  // namespace

std::vector<PhotoMetadata> read_geo_txt(const std::string& path) {
  const std::string text = detail::read_file_bytes(path, "the geo.txt file");
  const auto lines = detail::lines_of(detail::strip_bom(text));
  if (lines.empty()) throw_input_error(path, 1, "empty file: the first line must name the CRS");
  const std::string crs = geo_txt_crs(detail::trim(lines[0]), path);
  std::vector<PhotoMetadata> out;
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const long line = long(k) + 1;
    const std::string_view l = detail::trim(lines[k]);
    if (l.empty() || l[0] == '#') continue;
    const auto f = detail::split_blanks(l);
    if (f.size() < 3) throw_input_error(path, line, "expected: image x y [z [yaw pitch roll [hacc vacc]]]");
    PhotoMetadata m;
    m.file = std::string(f[0]);
    m.source = "geo.txt:" + std::to_string(line);
    m.crs = crs;
    m.xy = Vec2(field_number(f[1], path, line, "x"), field_number(f[2], path, line, "y"));
    if (f.size() > 3) m.gps_altitude_m = field_number(f[3], path, line, "z");
    // ODM documents 0 for angles that are not available: three zeros say nothing about the pose.
    list_angles(std::vector<std::string_view>(f.begin(), f.begin() + std::min<std::size_t>(f.size(), 7)), 4, path, line,
                "geo.txt", m);
    if (m.yaw_deg && *m.yaw_deg == 0 && *m.pitch_deg == 0 && *m.roll_deg == 0)
      m.yaw_deg.reset(), m.pitch_deg.reset(), m.roll_deg.reset();
    out.push_back(std::move(m));
  }
  if (out.empty()) throw_input_error(path, 0, "no image line after the CRS line");
  return out;
}

std::vector<PhotoMetadata> read_photo_csv(const std::string& path) {
  const std::string text = detail::read_file_bytes(path, "the camera CSV");
  const auto lines = detail::lines_of(detail::strip_bom(text));
  std::vector<PhotoMetadata> out;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const long line = long(k) + 1;
    const std::string_view l = detail::trim(lines[k]);
    if (l.empty() || l[0] == '#') continue;
    const auto f = detail::split(l, ',');
    double probe = 0;
    // A header of names: its latitude field is no number.
    if (out.empty() && f.size() >= 2 && !detail::parse_number(detail::trim(f[1]), probe)) continue;
    if (f.size() != 4 && f.size() != 7) throw_input_error(path, line, "expected: image,lat,lon,alt[,yaw,pitch,roll]");
    PhotoMetadata m;
    m.file = std::string(detail::trim(f[0]));
    m.source = "csv:" + std::to_string(line);
    const double lat = field_number(f[1], path, line, "lat"), lon = field_number(f[2], path, line, "lon");
    if (std::fabs(lat) > 90 || std::fabs(lon) > 180) throw_input_error(path, line, "lat/lon out of range");
    m.xy = Vec2(lon, lat);
    m.gps_altitude_m = field_number(f[3], path, line, "alt");
    list_angles(f, 4, path, line, "csv", m);
    out.push_back(std::move(m));
  }
  if (out.empty()) throw_input_error(path, 0, "no camera line (image,lat,lon,alt[,yaw,pitch,roll])");
  return out;
}

}  // namespace vantage::io
