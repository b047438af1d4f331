#pragma once
/// The photos a flight took, as their files say: EXIF/XMP of JPEG/TIFF/DNG photos (read with
/// exiv2 in an isolated child process, so that a file that crashes the library is one skipped
/// photo), an OpenDroneMap geo.txt, or a CSV camera list. Nothing here converts frames: the
/// positions are WGS84 (or the list's CRS) and altitudes as written; site/photo_source.hpp
/// places them in the site's local frame.
#include <optional>
#include <string>
#include <vector>

#include "vantage/core/types.hpp"

namespace vantage::io {

/// What one photo's metadata (or its line in a list) says.
struct PhotoMetadata {
  std::string file;    ///< path as found (a list's image name as written)
  std::string source;  ///< "exif", "geo.txt" or "csv" (with the list's file and line: "geo.txt:3")
  /// Horizontal position: lon/lat degrees (x = lon, y = lat) in `crs` = "EPSG:4326" for EXIF and
  /// CSV; a geo.txt's x, y in its own CRS. Unset: the photo has no position.
  std::optional<Vec2> xy;
  std::string crs = "EPSG:4326";
  std::optional<double> gps_altitude_m;       ///< EXIF GPSAltitude signed by GPSAltitudeRef (m above sea level); a list's z
  std::optional<double> relative_altitude_m;  ///< DJI XMP drone-dji:RelativeAltitude, m above the takeoff
  std::optional<double> absolute_altitude_m;  ///< DJI XMP drone-dji:AbsoluteAltitude, m
  /// Camera attitude (frustum.hpp conventions: yaw clockwise from north, pitch −90 nadir, 0
  /// horizontal) and the tag each angle came from ("drone-dji:GimbalPitchDegree", "geo.txt" …).
  std::optional<double> yaw_deg, pitch_deg, roll_deg;
  std::string yaw_source, pitch_source, roll_source;
  std::string time;  ///< ISO 8601 local time of EXIF DateTimeOriginal (+ SubSecTimeOriginal, OffsetTimeOriginal); "" when absent
  std::optional<double> focal_mm;    ///< EXIF FocalLength
  std::optional<double> focal_35mm;  ///< EXIF FocalLengthIn35mmFilm
  int width_px = 0, height_px = 0;   ///< EXIF PixelX/YDimension, else the image's own header (never decoded); 0 = unknown
  std::string make, model;
};

/// A photo that is not used, and why ("no GPS position …", "unreadable: …", "outside the site …", "duplicate of …").
struct PhotoSkip {
  std::string file;
  std::string kind;  ///< "unreadable", "no GPS", "no altitude", "outside the site" or "duplicate": the warning's count
  std::string why;   ///< the reason in full, for coverage.json
};

struct PhotoReadResult {
  std::vector<PhotoMetadata> photos;  ///< in the order of the files given
  std::vector<PhotoSkip> skipped;     ///< unreadable files (not images, truncated, crashing the library)
};

/// Default of --photos-glob: the photo types exiv2 reads that drones write.
inline const std::vector<std::string> kDefaultPhotoGlobs = {"*.jpg", "*.jpeg", "*.tif", "*.tiff", "*.dng"};

/// True when `name` (a file name, no folder) matches `pattern` (`*` any run, `?` one
/// character), ignoring ASCII case. O(|name|·|pattern|).
bool photo_glob_match(const std::string& pattern, const std::string& name);

/// Regular files under `folder` (recursively, symlinks not followed) whose names match one of
/// `globs`, sorted by path. `ignored` (may be null) gets how many other files were seen.
/// Throws kIo naming the folder when it cannot be listed.
std::vector<std::string> find_photo_files(const std::string& folder, const std::vector<std::string>& globs,
                                          std::size_t* ignored = nullptr);

/// The metadata of one photo file (exiv2, in this process). Throws vantage::Error (kInput)
/// "<file>: …" for a file exiv2 cannot read. Reads the metadata segments only, never the pixels.
PhotoMetadata read_photo_metadata(const std::string& path);

/// read_photo_metadata of every file, in isolated child processes (core/isolated.hpp) of
/// kPhotoBatch files each: a file that throws is skipped with exiv2's message; a batch whose
/// child crashes or hangs is read again one file per child, so that only the culprit is
/// skipped. Cost: one fork per batch plus exiv2's reading (~0.2 ms per photo).
PhotoReadResult read_photo_files(const std::vector<std::string>& files);
inline constexpr std::size_t kPhotoBatch = 256;

/// An OpenDroneMap geo.txt: first line the CRS (EPSG:xxxx, a PROJ string, or "WGS84 UTM 16N"),
/// then `image x y [z [yaw pitch roll [hacc vacc [extras]]]]`, blank-separated; # comments.
/// Angles as the photos' (pitch −90 nadir). Throws kInput naming the file and line.
std::vector<PhotoMetadata> read_geo_txt(const std::string& path);

/// A camera list CSV `image,lat,lon,alt[,yaw,pitch,roll]` (WGS84 degrees, metres; a header
/// line of names is skipped). Throws kInput naming the file and line.
std::vector<PhotoMetadata> read_photo_csv(const std::string& path);

/// Writes a small blank JPEG at `path` carrying `m`'s tags as a drone writes them (EXIF GPS,
/// time, focal lengths, make/model, image size; DJI XMP attitude and altitudes), for the
/// benchmarks and examples. Throws kIo naming the file.
void write_geotagged_jpeg(const std::string& path, const PhotoMetadata& m);

}  // namespace vantage::io
