#pragma once
/// Georeferenced outputs through GDAL: coverage.tif (seen count + best GSD per cell, a
/// Cloud-Optimized GeoTIFF) and holes.geojson (the uncovered regions as polygons).
#include <memory>
#include <string>
#include <vector>

#include "vantage/core/types.hpp"
#include "vantage/coverage/reachability.hpp"
#include "vantage/coverage/result.hpp"
#include "vantage/coverage/sampling.hpp"
#include "vantage/coverage/target.hpp"

namespace vantage::report {

/// Where the target's coordinates sit in a CRS: crs = input + offset (zero for DEM inputs, the
/// mesh origin for a georeferenced mesh). `crs_wkt` may be empty (no CRS written).
struct GeoFrame {
  std::string crs_wkt;
  Vec3 offset = Vec3::Zero();
};

/// Cloud-Optimized GeoTIFF (GDAL's COG driver: 512-pixel tiles, nearest-neighbour overviews,
/// deflate) of a raster target: band 1 = seen count, band 2 = best GSD in cm; nodata -1 (band 1:
/// not a target; band 2: unseen or not a target). Both bands are Float32 because GeoTIFF has one
/// sample type and one nodata value per file; counts are exact integers in Float32. North-up; geotransform
/// (x0, r, 0, y0 + ny·r, 0, −r) shifted by the frame's offset. With `recon` (one value per
/// target sample: audit --reconstructability) band 3 = reconstructability q. Written atomically.
void write_coverage_geotiff(const std::string& path, const coverage::Target& target, const coverage::CoverageResult& result,
                            const GeoFrame& frame, const std::vector<float>* recon = nullptr);

/// coverage.tif written tile by tile (a tiled audit, coverage/tiled_audit.hpp): cell for cell the
/// file write_coverage_geotiff writes for the whole raster, without holding it. The tiles fill a
/// hidden tiled GeoTIFF beside `path` that close() copies into the COG and removes. Write into a
/// staged directory (io/staged_directory.hpp): an unfinished file never appears under its final
/// name. Memory: GDAL's cache of the blocks being filled (one row of 256-row blocks at most).
class CoverageGeoTiffWriter {
 public:
  /// Creates the file for the whole raster `frame`. Throws vantage::Error (kIo) naming `path`.
  CoverageGeoTiffWriter(const std::string& path, const coverage::RasterFrame& frame, const GeoFrame& geo);
  ~CoverageGeoTiffWriter();
  CoverageGeoTiffWriter(const CoverageGeoTiffWriter&) = delete;
  CoverageGeoTiffWriter& operator=(const CoverageGeoTiffWriter&) = delete;
  /// Writes the rows of one band target (Target::row0 …) and its result. O(band cells).
  void write(const coverage::Target& band, const coverage::CoverageResult& result);
  /// Flushes and closes the file. Throws vantage::Error (kIo) when GDAL cannot.
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Cloud-Optimized GeoTIFF of the revisit of a raster target, in the frame of coverage.tif: band 1 = revisit
/// interval (longest gap between observations), band 2 = mean gap between visits, seconds;
/// −1 = not a target (nodata), −2 = never seen. Float32, written atomically. Throws
/// vantage::Error for a target that is not a raster or values not one per sample.
void write_revisit_geotiff(const std::string& path, const coverage::Target& target, const std::vector<float>& revisit_s,
                           const std::vector<float>& mean_gap_s, const GeoFrame& frame);

/// GeoJSON FeatureCollection of the uncovered 8-connected regions (GDAL polygonize), one
/// feature per region with `rank` (1 = largest), `area_m2` and `cells`; with `reach` (one per
/// sample, --reconstructability) also `class` — "unreachable" or "missed" when at least
/// kHoleClassShare of its area is, else "mixed" — and `unreachable_share`, `missed_share`.
/// Written atomically.
constexpr double kHoleClassShare = 0.9;
void write_holes_geojson(const std::string& path, const coverage::Target& target, const coverage::CoverageResult& result,
                         const GeoFrame& frame, const std::vector<coverage::Reach>* reach = nullptr);

/// Hillshade (0..1) per raster cell from the sample heights: sun from the north-west at 45°,
/// flat = cos 45°. Cells without a sample get 1.
std::vector<float> hillshade(const coverage::Target& target);

}  // namespace vantage::report
