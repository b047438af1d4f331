#pragma once
/// DEM input through GDAL: GeoTIFF, ASCII grid, DTED, SRTM .hgt — whatever GDAL reads.
#include <array>
#include <memory>
#include <string>

#include "vantage/geometry/height_field.hpp"

namespace vantage::io {

struct Dem {
  geometry::HeightField heights;          ///< sample (i, j) at the DEM cell centre, row 0 south
  std::array<double, 6> geotransform{};   ///< GDAL's, of the file (north-up)
  int width = 0, height = 0;              ///< raster size of the file
  std::string crs_wkt;                    ///< the file's CRS (empty when it has none)
  std::string reprojected_from;           ///< set when a geographic (degree) DEM was warped to UTM
  int reprojected_to_epsg = 0;            ///< that UTM zone's EPSG code
  std::size_t nodata_cells = 0;
  std::string path;
  std::shared_ptr<void> keepalive_;       ///< internal: a source dataset the reading needed
};

/// Reads band 1. A DEM in geographic coordinates (degrees) is warped to the UTM zone of its centre
/// (bilinear), so heights and cells are in metres; `reprojected_from` says so.
/// Reads band 1; nodata (the band's nodata value, and non-finite values) becomes NaN.
/// Throws vantage::Error naming the file: unreadable, rotated geotransform, all nodata.
/// `path` may be a GDAL virtual path (/vsimem/…, /vsizip/…).
Dem load_dem(const std::string& path);

}  // namespace vantage::io
