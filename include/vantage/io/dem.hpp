#pragma once
/// DEM input through GDAL: GeoTIFF, ASCII grid, DTED, SRTM .hgt — whatever GDAL reads.
#include <cmath>
#include <memory>
#include <string>

#include "vantage/core/budget.hpp"
#include "vantage/geometry/height_field.hpp"

namespace vantage::io {

/// The DEM's cells in its CRS, north-up: cell (i, j), column i from the west and row j from the
/// south, covers [west_m + i·cell_x_m, west_m + (i+1)·cell_x_m] × [south_m + j·cell_y_m, …].
/// (GDAL's geotransform order and its negative row step stay inside io/dem.cpp.)
struct DemGrid {
  double west_m = 0.0, south_m = 0.0;     ///< the raster's south-west corner (CRS units, metres)
  double cell_x_m = 0.0, cell_y_m = 0.0;  ///< cell size, both positive
  int width = 0, height = 0;              ///< cells west-east and south-north
  double east_m() const { return west_m + width * cell_x_m; }
  double north_m() const { return south_m + height * cell_y_m; }
  /// True when cells are square to 1e-9 (a coverage raster can then use them as they are).
  bool square_cells() const { return std::abs(cell_x_m - cell_y_m) <= 1e-9 * cell_x_m; }
};

struct Dem {
  geometry::HeightField heights;  ///< sample (i, j) at the DEM cell centre, row 0 south
  DemGrid grid;                   ///< the file's cells (kept when `heights` moves into a scene)
  std::string crs_wkt;            ///< the file's CRS (empty when it has none)
  std::string reprojected_from;   ///< set when a geographic (degree) DEM was warped to UTM
  int reprojected_to_epsg = 0;    ///< that UTM zone's EPSG code
  std::size_t nodata_cells = 0;
  std::string path;
  std::shared_ptr<void> keepalive_;  ///< internal: a source dataset the reading needed
};

/// Opens `path` with GDAL in a forked child process (core/isolated.hpp, under --max-memory and
/// the run's time budget), reads its metadata and decodes band 1, so that a file on which GDAL's
/// drivers crash or hang (truncated strips, absurd sizes, bad offsets) becomes a one-line
/// vantage::Error ("<file>: GDAL crashed on it (SIGSEGV)…", "… did not finish within N s")
/// before this process opens it (GdalRaster, which keeps the dataset open here). Errors GDAL
/// reports itself are left to the caller's own open. Cost: a fork plus one decode of the raster.
void probe_raster(const std::string& path, const Budget& budget = {});

/// Reads band 1 — in a forked child process (core/isolated.hpp, under --max-memory and the
/// run's time budget) except for /vsimem/ paths, so that a crash or hang inside GDAL becomes a
/// one-line error; the heights come back through a pipe. A DEM in geographic coordinates (degrees) is warped to the UTM zone of
/// its centre (bilinear), so heights and cells are in metres; `reprojected_from` says so. Reads band 1; nodata (the band's nodata
/// value, and non-finite values) becomes NaN. Throws vantage::Error naming the file: unreadable, rotated geotransform, all
/// nodata. `path` may be a GDAL virtual path (/vsimem/…, /vsizip/…).
Dem load_dem(const std::string& path, const Budget& budget = {});

/// Routes GDAL's messages (warnings included) to nowhere for the whole process: its errors come
/// back through CPLGetLastErrorMsg into our one-line errors. Call once at start.
void quiet_gdal();

}  // namespace vantage::io
