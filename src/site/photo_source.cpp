#include "vantage/site/photo_source.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <tuple>

#include "vantage/core/error.hpp"
#include "vantage/io/flight_logs.hpp"

namespace vantage::site {
namespace fs = std::filesystem;

namespace {

// The diagonal of 35 mm film (36 x 24 mm): EXIF's FocalLengthIn35mmFilm scales the lens by the
// ratio of this to the sensor's diagonal (CIPA DC-008 leaves the side open; the diagonal is
// what camera makers use, and equals the width ratio for 3:2 sensors).
constexpr double kFilmDiagonal_mm = 43.26661530556787;

struct Home {
  double lat = 0, lon = 0;
  std::optional<double> alt;
};

// --home LAT,LON[,ALT]; nullopt for anything else.
std::optional<Home> parse_home(const std::string& text) {
  std::vector<double> v;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    try {
      std::size_t used = 0;
      const std::string f = text.substr(start, comma - start);
      v.push_back(std::stod(f, &used));
      if (used != f.size() || !std::isfinite(v.back())) return std::nullopt;
    } catch (const std::exception&) {
      return std::nullopt;
    }
    start = comma + 1;
  }
  if (v.size() < 2 || v.size() > 3 || std::fabs(v[0]) > 90 || std::fabs(v[1]) > 180) return std::nullopt;
  return Home{v[0], v[1], v.size() == 3 ? std::optional(v[2]) : std::nullopt};
}

bool is_list(const std::string& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

// The z of the takeoff for RelativeAltitude: --home's ALT, else the surface under it.
double home_z(const PhotoInputs& in, const Site& site, const io::Georeference& g, std::vector<std::string>& notes) {
  const Home h = *parse_home(in.home);
  const Vec3 p = g.local_from_wgs84(h.lat, h.lon, h.alt.value_or(0.0));
  if (h.alt) {
    notes.push_back(fmt::format("takeoff from --home {}: z {:.2f} (ALT m above sea level, the site's datum)", in.home, p.z()));
    return p.z();
  }
  const auto s = site.surface_query()(p.x(), p.y());
  if (!s) throw_input_error(in.path, 0, "`home` " + in.home + ": no surface under the takeoff; give its altitude as LAT,LON,ALT");
  notes.push_back(fmt::format("takeoff from --home {}: on the surface, z {:.2f}", in.home, *s));
  return *s;
}

// The photo's altitude by --photo-altitude, or why there is none.
std::optional<double> chosen_altitude(const io::PhotoMetadata& m, const std::string& mode) {
  if (mode == "relative") return m.relative_altitude_m;
  if (mode == "absolute") return m.absolute_altitude_m;
  return m.gps_altitude_m;
}

// What a photo source is: photos (EXIF/XMP), a camera list (geo.txt, CSV) or a flight log.
enum class Source { kPhotos, kList, kLog };

std::string missing_altitude(const std::string& mode, Source src) {
  if (src == Source::kLog) return "no altitude: the log's camera event has none for --photo-altitude " + mode;
  const bool list = src == Source::kList;
  if (mode == "relative") return "no altitude: no drone-dji:RelativeAltitude (--photo-altitude relative)";
  if (mode == "absolute") return "no altitude: no drone-dji:AbsoluteAltitude (--photo-altitude absolute)";
  return list ? "no altitude: the line has no z"
              : "no altitude: no EXIF GPSAltitude (--photo-altitude gps; try relative or absolute)";
}

std::string altitude_note(const std::string& mode, Source src) {
  if (src == Source::kLog)
    return mode == "relative" ? "photo altitudes: the log's altitude above home (--photo-altitude relative) + the takeoff's z"
                              : "photo altitudes: the log's, for --photo-altitude " + mode + " (see the log's note on its datum)";
  const bool list = src == Source::kList;
  if (list)
    return "photo altitudes: the list's z, metres in its CRS's vertical datum, taken as the site's (no geoid offset applied)";
  if (mode == "relative")
    return "photo altitudes: DJI RelativeAltitude above the takeoff (--photo-altitude relative) + the takeoff's z";
  if (mode == "absolute")
    return "photo altitudes: DJI AbsoluteAltitude (--photo-altitude absolute), taken as metres in the site's vertical datum "
           "(no geoid offset applied)";
  return "photo altitudes: EXIF GPSAltitude, metres above sea level (GPSAltitudeRef), taken as the site's vertical datum (no "
         "geoid "
         "offset applied; --photo-altitude relative|absolute for DJI's XMP altitudes)";
}

double outside_distance(const Vec3& p, const std::pair<Vec2, Vec2>& box) {
  const double dx = std::max({box.first.x() - p.x(), 0.0, p.x() - box.second.x()});
  const double dy = std::max({box.first.y() - p.y(), 0.0, p.y() - box.second.y()});
  return std::hypot(dx, dy);
}

std::string base_name(const std::string& file) { return fs::path(file).filename().string(); }

// The most common camera (focal, 35 mm focal, image size, make, model) of the used photos.
PhotoIntrinsics intrinsics_of(const std::vector<const io::PhotoMetadata*>& photos) {
  using Key = std::tuple<double, double, int, int, std::string, std::string>;
  std::map<Key, std::size_t> counts;
  for (const auto* m : photos)
    ++counts[Key{m->focal_mm.value_or(0), m->focal_35mm.value_or(0), m->width_px, m->height_px, m->make, m->model}];
  PhotoIntrinsics in;
  if (counts.empty()) return in;
  const auto best =
      std::max_element(counts.begin(), counts.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
  const auto& [f, f35, w, h, make, model] = best->first;
  in.photos = best->second;
  in.other_camera_photos = photos.size() - best->second;
  if (f > 0) in.focal_mm = f;
  if (w > 0 && h > 0) {
    in.image_px = std::pair(std::max(w, h), std::min(w, h));
    in.portrait = h > w;
  }
  if (f > 0 && f35 > 0 && in.image_px) {
    const double diag = kFilmDiagonal_mm * f / f35;
    const double W = in.image_px->first, H = in.image_px->second, d = std::hypot(W, H);
    in.sensor_mm = std::pair(diag * W / d, diag * H / d);
  }
  const std::string name = make.empty() && model.empty() ? "unnamed camera" : make + " " + model;
  in.description = fmt::format("{}: focal {}, 35 mm focal {}, image {}", name, f > 0 ? fmt::format("{:g} mm", f) : "not stated",
                               f35 > 0 ? fmt::format("{:g} mm", f35) : "not stated",
                               in.image_px ? fmt::format("{} x {} px", w, h) : "size not stated");
  if (in.sensor_mm) in.description += fmt::format(" -> sensor {:.2f} x {:.2f} mm", in.sensor_mm->first, in.sensor_mm->second);
  return in;
}

}  // namespace

void PhotoInputs::validate() const {
  if (altitude != "gps" && altitude != "relative" && altitude != "absolute")
    throw_usage_error("`photo_altitude` must be gps, relative or absolute");
  if (globs.empty() || std::any_of(globs.begin(), globs.end(), [](const std::string& g) { return g.empty(); }))
    throw_usage_error("`photos_glob` must not be empty");
  if (altitude == "relative" && !parse_home(home))
    throw_usage_error("`photo_altitude` relative adds DJI RelativeAltitude to the takeoff's altitude: give `home` LAT,LON[,ALT]");
}

std::vector<Waypoint> LoadedPhotos::cameras() const {
  std::vector<Waypoint> w;
  w.reserve(used.size());
  for (const auto& p : used) w.push_back(p.pose);
  return w;
}

LoadedPhotos load_photos(const PhotoInputs& in, const Site& site) {
  in.validate();
  LoadedPhotos out;
  out.source = in.path;
  std::error_code ec;
  if (!fs::exists(in.path, ec)) throw_io_error(in.path, "`photos`: no such file or folder");
  const bool list = is_list(in.path);
  const Source src = !list ? Source::kPhotos : io::is_camera_log(in.path) ? Source::kLog : Source::kList;
  out.kind = src == Source::kLog ? "flight log" : src == Source::kList ? "camera list" : "photos";
  std::vector<io::PhotoMetadata> meta;
  if (src == Source::kLog) {
    io::CameraLog log = io::read_camera_log(in.path);
    meta = std::move(log.events);
    out.skipped = std::move(log.skipped);
    for (auto& n : log.notes) out.notes.push_back(std::move(n));
  } else if (list) {
    if (in.altitude != "gps")
      throw_usage_error("`photo_altitude` " + in.altitude + " reads DJI XMP from photos; " + in.path +
                        " is a list whose z is absolute");
    const std::string ext = fs::path(in.path).extension().string();
    meta = (ext == ".csv" || ext == ".CSV") ? io::read_photo_csv(in.path) : io::read_geo_txt(in.path);
  } else {
    std::size_t ignored = 0;
    const std::vector<std::string> files = io::find_photo_files(in.path, in.globs, &ignored);
    if (ignored > 0)
      out.notes.push_back(fmt::format("{} file(s) in {} do not match --photos-glob and were not read", ignored, in.path));
    io::PhotoReadResult r = io::read_photo_files(files);
    meta = std::move(r.photos);
    out.skipped = std::move(r.skipped);
    if (files.empty()) {
      std::string globs;
      for (const auto& glob : in.globs) globs += (globs.empty() ? "" : ",") + glob;
      throw_input_error(in.path, 0, "no photo file in the folder (`photos_glob` " + globs + ")");
    }
  }
  const io::Georeference* g = site.georeference();
  if (!g) throw_input_error(in.path, 0, "photos are placed in lat/lon but the site has no CRS; give `crs`/`origin`");
  out.notes.push_back(altitude_note(in.altitude, src));
  const double base_z = in.altitude == "relative" ? home_z(in, site, *g, out.notes) : 0.0;

  // Positions in the local frame, one PROJ operation per CRS (EXIF and CSV: WGS84).
  const auto box = site.area.bounds();
  const double lowest = site.scene.bounds().empty() ? 0.0 : site.scene.bounds().min.z();
  // A list in a projected CRS: one PROJ operation for all its points, not one per photo.
  std::map<const io::PhotoMetadata*, Vec2> projected;
  std::map<std::string, std::vector<const io::PhotoMetadata*>> by_crs;
  for (const io::PhotoMetadata& m : meta)
    if (m.xy && m.crs != "EPSG:4326") by_crs[m.crs].push_back(&m);
  for (const auto& [crs, photos] : by_crs) {
    std::vector<Vec2> xy;
    for (const auto* m : photos) xy.push_back(*m->xy);
    std::vector<Vec2> local;
    try {
      local = g->local_from_other_crs(crs, xy);
    } catch (const Error& e) {
      throw_input_error(in.path, 0, e.what());
    }
    for (std::size_t k = 0; k < photos.size(); ++k) projected[photos[k]] = local[k];
  }
  std::vector<const io::PhotoMetadata*> used_meta;
  for (const io::PhotoMetadata& m : meta) {
    const auto skip = [&](const char* kind, const std::string& why) { out.skipped.push_back({m.file, kind, why}); };
    if (!m.xy) {
      skip("no GPS", "no GPS position (EXIF GPSLatitude/GPSLongitude with their refs)");
      continue;
    }
    if (m.crs == "EPSG:4326" && !(std::fabs(m.xy->y()) <= 90.0 && std::fabs(m.xy->x()) <= 180.0)) {
      skip("no GPS", fmt::format("no GPS position: latitude {} / longitude {} out of range", m.xy->y(), m.xy->x()));
      continue;
    }
    const auto alt = chosen_altitude(m, in.altitude);
    if (!alt) {
      skip("no altitude", missing_altitude(in.altitude, src));
      continue;
    }
    Vec3 p;
    if (m.crs == "EPSG:4326") {
      p = g->local_from_wgs84(m.xy->y(), m.xy->x(), *alt);
    } else {
      const Vec2 q = projected.at(&m);
      p = Vec3(q.x(), q.y(), *alt - g->origin().z());
    }
    if (in.altitude == "relative") p.z() = base_z + *alt;
    const double off = outside_distance(p, box), margin = std::max(kOutsideMinimum_m, kOutsideHeights * (p.z() - lowest));
    if (off > margin) {
      skip("outside the site", fmt::format("outside the site: {:.0f} m from the area (more than {:.0f} m)", off, margin));
      continue;
    }
    PhotoCamera c;
    c.file = m.file, c.time = m.time, c.source = m.source;
    c.pose.position = p;
    c.pose.yaw_deg = m.yaw_deg, c.pose.pitch_deg = m.pitch_deg, c.pose.roll_deg = m.roll_deg;
    c.pose.yaw_source = m.yaw_source, c.pose.pitch_source = m.pitch_source, c.pose.roll_source = m.roll_source;
    c.pose.altitude_reference = AltitudeReference::kLocal;
    const auto dup = std::find_if(out.used.begin(), out.used.end(), [&](const PhotoCamera& u) {
      return (u.pose.position - p).norm() <= kDuplicateDistance_m &&
             ((!u.time.empty() && u.time == c.time) || base_name(u.file) == base_name(c.file));
    });
    if (dup != out.used.end()) {
      skip("duplicate", "duplicate of " + dup->file + " (same position and time or name)");
      continue;
    }
    out.used.push_back(std::move(c));
    used_meta.push_back(&m);
  }
  for (const auto& s : out.skipped) ++out.skip_counts[s.kind];
  if (out.used.empty()) {
    std::string why;
    for (const auto& [kind, n] : out.skip_counts) why += fmt::format("{}{} {}", why.empty() ? "" : ", ", n, kind);
    throw_input_error(in.path, 0, "no usable photo (" + (why.empty() ? std::string("none read") : why) + ")");
  }
  out.intrinsics = intrinsics_of(used_meta);
  std::stable_sort(out.used.begin(), out.used.end(), [](const PhotoCamera& a, const PhotoCamera& b) {
    return std::tie(a.time, a.file) < std::tie(b.time, b.file);
  });
  return out;
}

camera::FrustumCamera photo_frustum(const PhotoIntrinsics& in, camera::FrustumCamera f, bool keep_focal, bool keep_sensor,
                                    bool keep_image, bool keep_orientation) {
  if (!keep_focal && in.focal_mm) f.focal_mm = *in.focal_mm;
  if (!keep_sensor && in.sensor_mm) std::tie(f.sensor_width_mm, f.sensor_height_mm) = *in.sensor_mm;
  if (!keep_image && in.image_px) std::tie(f.image_width_px, f.image_height_px) = *in.image_px;
  if (!keep_orientation) f.portrait = in.portrait;
  f.validate();
  return f;
}

}  // namespace vantage::site
