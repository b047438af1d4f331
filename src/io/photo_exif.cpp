// EXIF/XMP of one photo through exiv2 (the only file that includes it): the GPS position with
// its refs, the time, the lens and image size, and the attitude tags of DJI's drone-dji XMP and
// Google's GPano; and the writer of small geotagged JPEGs for the benchmarks.
#include <fmt/format.h>

// exiv2 0.27's API hands out std::auto_ptr, deprecated since C++11: its uses here are not ours to change.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
#include <exiv2/exiv2.hpp>

#include <cmath>
#include <mutex>

#include "input_text.hpp"
#include "photo_exif.hpp"
#include "vantage/core/error.hpp"
#include "vantage/io/photos.hpp"

namespace vantage::io {
namespace {

constexpr const char* kDjiNamespace = "http://www.dji.com/drone-dji/1.0/";

// XmpParser::initialize is not thread-safe; the drone-dji prefix must be known before an XmpKey
// names it; exiv2's warnings about odd files would go to stderr per photo (the skip says why).
void init_exiv2() {
  static std::once_flag once;
  std::call_once(once, [] {
    Exiv2::XmpParser::initialize();
    Exiv2::LogMsg::setLevel(Exiv2::LogMsg::mute);
    try {
      Exiv2::XmpProperties::registerNs(kDjiNamespace, "drone-dji");
    } catch (const std::exception&) {
      // Already registered under that prefix: nothing to do.
    }
  });
}

const Exiv2::Exifdatum* exif_of(const Exiv2::ExifData& exif, const char* key) {
  const auto it = exif.findKey(Exiv2::ExifKey(key));
  return it == exif.end() ? nullptr : &*it;
}

std::string exif_text(const Exiv2::ExifData& exif, const char* key) {
  const Exiv2::Exifdatum* d = exif_of(exif, key);
  return d ? std::string(detail::trim(d->toString())) : std::string();
}

// A rational component as a double; nullopt for a zero denominator (a malformed tag).
std::optional<double> rational(const Exiv2::Exifdatum& d, long k) {
  if (k >= d.count()) return std::nullopt;
  const Exiv2::Rational r = d.toRational(k);
  if (r.second == 0) return std::nullopt;
  return double(r.first) / double(r.second);
}

std::optional<double> exif_number(const Exiv2::ExifData& exif, const char* key) {
  const Exiv2::Exifdatum* d = exif_of(exif, key);
  if (!d || d->count() == 0) return std::nullopt;
  const Exiv2::TypeId t = d->typeId();
  if (t == Exiv2::unsignedRational || t == Exiv2::signedRational) return rational(*d, 0);
  const double v = d->toFloat(0);
  return std::isfinite(v) ? std::optional(v) : std::nullopt;
}

// Degrees from EXIF's three rationals (degrees, minutes, seconds); some writers put decimal
// degrees in the first and zeros after, which the same sum reads.
std::optional<double> dms(const Exiv2::ExifData& exif, const char* key) {
  const Exiv2::Exifdatum* d = exif_of(exif, key);
  if (!d || d->count() < 1) return std::nullopt;
  double deg = 0.0;
  for (long k = 0; k < std::min<long>(3, d->count()); ++k) {
    const auto v = rational(*d, k);
    if (!v) return std::nullopt;
    deg += *v / std::pow(60.0, double(k));
  }
  return deg;
}

// An XMP property by namespace prefix and name, parsed as a number ("+12.30" as DJI writes it).
std::optional<double> xmp_number(const Exiv2::XmpData& xmp, const std::string& prefix, const std::string& name) {
  for (const auto& d : xmp) {
    if (d.groupName() != prefix || d.tagName() != name) continue;
    double v = 0.0;
    std::string text(detail::trim(d.toString()));
    if (!text.empty() && text[0] == '+') text.erase(0, 1);
    if (detail::parse_number(text, v) && std::isfinite(v)) return v;
    return std::nullopt;
  }
  return std::nullopt;
}

// The first of the named tags that is present sets `value` and its `source`.
void first_angle(const Exiv2::XmpData& xmp, std::initializer_list<std::pair<const char*, const char*>> tags,
                 std::optional<double>& value, std::string& source) {
  for (const auto& [prefix, name] : tags)
    if (const auto v = xmp_number(xmp, prefix, name)) {
      value = *v, source = std::string(prefix) + ":" + name;
      return;
    }
}

// "2026:12:24 10:00:00" (+ sub-seconds, offset) as ISO 8601 "2026-12-24T10:00:00.123+02:00".
std::string iso_time(const Exiv2::ExifData& exif) {
  std::string t = exif_text(exif, "Exif.Photo.DateTimeOriginal");
  if (t.empty()) t = exif_text(exif, "Exif.Image.DateTime");
  if (t.size() < 19 || t[4] != ':' || t[7] != ':') return "";
  t = t.substr(0, 19);
  t[4] = '-', t[7] = '-', t[10] = 'T';
  const std::string sub = exif_text(exif, "Exif.Photo.SubSecTimeOriginal");
  if (!sub.empty() && sub.find_first_not_of("0123456789") == std::string::npos) t += "." + sub;
  const std::string offset = exif_text(exif, "Exif.Photo.OffsetTimeOriginal");
  if (offset.size() == 6 && (offset[0] == '+' || offset[0] == '-')) t += offset;
  return t;
}

void read_position(const Exiv2::ExifData& exif, PhotoMetadata& m) {
  const auto lat = dms(exif, "Exif.GPSInfo.GPSLatitude"), lon = dms(exif, "Exif.GPSInfo.GPSLongitude");
  const std::string lat_ref = exif_text(exif, "Exif.GPSInfo.GPSLatitudeRef");
  const std::string lon_ref = exif_text(exif, "Exif.GPSInfo.GPSLongitudeRef");
  // A void fix (GPSStatus V) or a position without its hemisphere is no position.
  if (lat && lon && (lat_ref == "N" || lat_ref == "S") && (lon_ref == "E" || lon_ref == "W") &&
      exif_text(exif, "Exif.GPSInfo.GPSStatus") != "V")
    m.xy = Vec2(lon_ref == "W" ? -*lon : *lon, lat_ref == "S" ? -*lat : *lat);
  if (const auto alt = exif_number(exif, "Exif.GPSInfo.GPSAltitude")) {
    // GPSAltitudeRef 1: below sea level (EXIF 2.3 §4.6.6; 0, the default, is above).
    const auto ref = exif_number(exif, "Exif.GPSInfo.GPSAltitudeRef");
    m.gps_altitude_m = ref && *ref == 1.0 ? -*alt : *alt;
  }
}

}  // namespace

void detail::init_photo_reader() { init_exiv2(); }

PhotoMetadata read_photo_metadata(const std::string& path) {
  init_exiv2();
  PhotoMetadata m;
  m.file = path;
  m.source = "exif";
  try {
    Exiv2::Image::AutoPtr image = Exiv2::ImageFactory::open(path);
    if (image.get() == nullptr) throw_input_error(path, 0, "not an image exiv2 reads");
    image->readMetadata();
    const Exiv2::ExifData& exif = image->exifData();
    const Exiv2::XmpData& xmp = image->xmpData();
    read_position(exif, m);
    m.relative_altitude_m = xmp_number(xmp, "drone-dji", "RelativeAltitude");
    m.absolute_altitude_m = xmp_number(xmp, "drone-dji", "AbsoluteAltitude");
    first_angle(xmp, {{"drone-dji", "GimbalYawDegree"}, {"drone-dji", "FlightYawDegree"}, {"GPano", "PoseHeadingDegrees"}},
                m.yaw_deg, m.yaw_source);
    first_angle(xmp, {{"drone-dji", "GimbalPitchDegree"}, {"GPano", "PosePitchDegrees"}}, m.pitch_deg, m.pitch_source);
    first_angle(xmp, {{"drone-dji", "GimbalRollDegree"}, {"GPano", "PoseRollDegrees"}}, m.roll_deg, m.roll_source);
    // EXIF's image direction is the camera's heading when it is referred to true north.
    if (!m.yaw_deg && exif_text(exif, "Exif.GPSInfo.GPSImgDirectionRef") == "T")
      if (const auto dir = exif_number(exif, "Exif.GPSInfo.GPSImgDirection"))
        m.yaw_deg = *dir, m.yaw_source = "exif:GPSImgDirection";
    m.time = iso_time(exif);
    m.focal_mm = exif_number(exif, "Exif.Photo.FocalLength");
    m.focal_35mm = exif_number(exif, "Exif.Photo.FocalLengthIn35mmFilm");
    if (m.focal_mm && !(*m.focal_mm > 0)) m.focal_mm.reset();
    if (m.focal_35mm && !(*m.focal_35mm > 0)) m.focal_35mm.reset();
    const auto w = exif_number(exif, "Exif.Photo.PixelXDimension"), h = exif_number(exif, "Exif.Photo.PixelYDimension");
    m.width_px = w && *w > 0 ? int(*w) : image->pixelWidth();
    m.height_px = h && *h > 0 ? int(*h) : image->pixelHeight();
    m.make = exif_text(exif, "Exif.Image.Make");
    m.model = exif_text(exif, "Exif.Image.Model");
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw_input_error(path, 0, e.what());
  }
  return m;
}

namespace {
// "d/1 m/1 s/10000": EXIF's degrees, minutes, seconds to 1e-4 arcsecond (3 mm).
std::string dms_text(double deg) {
  deg = std::fabs(deg);
  const long total = std::lround(deg * 3600.0 * 10000.0);
  const long d = total / (3600L * 10000L), mnt = (total / (60L * 10000L)) % 60L, s = total % (60L * 10000L);
  return fmt::format("{}/1 {}/1 {}/10000", d, mnt, s);
}
}  // namespace

void write_geotagged_jpeg(const std::string& path, const PhotoMetadata& m) {
  init_exiv2();
  try {
    // exiv2 creates a valid blank JPEG of its own; the pixels do not matter, only the tags.
    Exiv2::Image::AutoPtr image = Exiv2::ImageFactory::create(Exiv2::ImageType::jpeg, path);
    Exiv2::ExifData exif;
    Exiv2::XmpData xmp;
    if (m.xy) {
      exif["Exif.GPSInfo.GPSVersionID"] = "2 3 0 0";
      exif["Exif.GPSInfo.GPSLatitudeRef"] = m.xy->y() < 0 ? "S" : "N";
      exif["Exif.GPSInfo.GPSLatitude"] = dms_text(m.xy->y());
      exif["Exif.GPSInfo.GPSLongitudeRef"] = m.xy->x() < 0 ? "W" : "E";
      exif["Exif.GPSInfo.GPSLongitude"] = dms_text(m.xy->x());
    }
    if (m.gps_altitude_m) {
      exif["Exif.GPSInfo.GPSAltitudeRef"] = *m.gps_altitude_m < 0 ? "1" : "0";
      exif["Exif.GPSInfo.GPSAltitude"] = fmt::format("{}/1000", std::lround(std::fabs(*m.gps_altitude_m) * 1000.0));
    }
    if (m.time.size() >= 19) {
      std::string t = m.time.substr(0, 19);
      t[4] = ':', t[7] = ':', t[10] = ' ';
      exif["Exif.Photo.DateTimeOriginal"] = t;
    }
    if (m.focal_mm) exif["Exif.Photo.FocalLength"] = fmt::format("{}/100", std::lround(*m.focal_mm * 100.0));
    if (m.focal_35mm) exif["Exif.Photo.FocalLengthIn35mmFilm"] = fmt::format("{}", std::lround(*m.focal_35mm));
    if (m.width_px > 0) exif["Exif.Photo.PixelXDimension"] = fmt::format("{}", m.width_px);
    if (m.height_px > 0) exif["Exif.Photo.PixelYDimension"] = fmt::format("{}", m.height_px);
    if (!m.make.empty()) exif["Exif.Image.Make"] = m.make;
    if (!m.model.empty()) exif["Exif.Image.Model"] = m.model;
    const auto put = [&](const char* name, const std::optional<double>& v) {
      if (v) xmp[std::string("Xmp.drone-dji.") + name] = fmt::format("{:+.6f}", *v);
    };
    put("GimbalYawDegree", m.yaw_deg);
    put("GimbalPitchDegree", m.pitch_deg);
    put("GimbalRollDegree", m.roll_deg);
    put("RelativeAltitude", m.relative_altitude_m);
    put("AbsoluteAltitude", m.absolute_altitude_m);
    image->setExifData(exif);
    image->setXmpData(xmp);
    image->writeMetadata();
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw_io_error(path, std::string("cannot write the photo: ") + e.what());
  }
}

}  // namespace vantage::io
#pragma GCC diagnostic pop
