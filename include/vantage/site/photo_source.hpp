#pragma once
/// The photos side of `audit --photos`: the photos a flight took (a folder, an OpenDroneMap
/// geo.txt or a camera CSV; io/photos.hpp), placed in the site's local frame as posed cameras,
/// with every photo that cannot be used named and the reason given.
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "vantage/camera/frustum.hpp"
#include "vantage/core/types.hpp"
#include "vantage/io/photos.hpp"
#include "vantage/site/site.hpp"

namespace vantage::site {

/// --photos PATH, --photos-glob, --photo-altitude, and --home for relative altitudes.
struct PhotoInputs {
  std::string path;  ///< a folder of photos, a geo.txt (.txt), a camera CSV (.csv) or a flight log (io/flight_logs.hpp)
  std::vector<std::string> globs = io::kDefaultPhotoGlobs;
  /// Which altitude places a photo: "gps" (EXIF GPSAltitude above sea level; a list's z; the
  /// default), "relative" (DJI RelativeAltitude above the takeoff + the takeoff's z from --home)
  /// or "absolute" (DJI AbsoluteAltitude).
  std::string altitude = "gps";
  std::string home;  ///< --home LAT,LON[,ALT m AMSL] (ALT absent: the surface there)
  /// Throws a usage error naming the option: an unknown --photo-altitude, relative without
  /// --home LAT,LON[,ALT], an empty glob.
  void validate() const;
};

/// One photo used as a camera.
struct PhotoCamera {
  std::string file;
  Waypoint pose;       ///< local frame; yaw/pitch/roll where the photo states them (sources: the tags)
  std::string time;    ///< ISO 8601 local time, "" when the photo has none
  std::string source;  ///< "exif", "geo.txt:<line>", "csv:<line>"
};

/// The camera the photos' EXIF describes (the most common one when they differ).
struct PhotoIntrinsics {
  std::optional<double> focal_mm;
  std::optional<std::pair<double, double>> sensor_mm;  ///< long side first; from FocalLengthIn35mmFilm and the image size
  std::optional<std::pair<int, int>> image_px;         ///< long side first
  bool portrait = false;                               ///< the image is taller than wide
  std::string description;                             ///< one line for the log
  std::size_t photos = 0, other_camera_photos = 0;     ///< photos of this camera, of others
};

struct LoadedPhotos {
  std::string source;                              ///< the --photos path
  std::string kind = "photos";                     ///< what the path is: "photos", "camera list" or "flight log"
  std::vector<PhotoCamera> used;                   ///< by time, then file
  std::vector<io::PhotoSkip> skipped;              ///< in reading order
  std::map<std::string, std::size_t> skip_counts;  ///< per PhotoSkip::kind
  std::vector<std::string> notes;                  ///< the altitude and its datum, files the glob left out …
  PhotoIntrinsics intrinsics;
  /// The used photos' poses, in `used` order.
  std::vector<Waypoint> cameras() const;
};

/// Horizontal distance beyond the area's bounding box past which a photo counts as outside the
/// site: max(kOutsideMinimum_m, kOutsideHeights × its height above the site's lowest point) —
/// a camera 60° off nadir sees tan 60° ≈ 1.7 heights away, so 3 heights is past any oblique.
inline constexpr double kOutsideMinimum_m = 100.0, kOutsideHeights = 3.0;
/// Photos within this distance of an earlier one with the same time (or file name) are its duplicates.
inline constexpr double kDuplicateDistance_m = 0.01;

/// Reads the photos and places them in the site's frame. Throws vantage::Error: kUsage for a
/// list with --photo-altitude relative/absolute; kInput without a georeference, for a --home
/// with no surface under it, a malformed list, and when no photo is usable (naming the path and
/// the reasons); kIo when the path cannot be read.
LoadedPhotos load_photos(const PhotoInputs& inputs, const Site& site);

/// The frustum the photos describe: `base` with each of focal, sensor and image size replaced
/// by the photos' where `keep_*` is false and the photos state it. Validated.
camera::FrustumCamera photo_frustum(const PhotoIntrinsics& intrinsics, camera::FrustumCamera base, bool keep_focal,
                                    bool keep_sensor, bool keep_image, bool keep_orientation);

}  // namespace vantage::site
