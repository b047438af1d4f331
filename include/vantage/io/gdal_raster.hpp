#pragma once
/// A single-band raster held open in GDAL, for comparing vantage with GDAL's own algorithms on
/// the very same cells (the DEM benchmark times GDALViewshedGenerate against the kernel). Scenes
/// read DEMs with load_dem; this is the reference side. Rows count from the north, as in GDAL.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "vantage/io/dem.hpp"

namespace vantage::io {

/// GDAL's visibility mask of one observer: a window of the raster's cells.
class Viewshed {
 public:
  Viewshed();
  ~Viewshed();
  Viewshed(Viewshed&&) noexcept;
  Viewshed& operator=(Viewshed&&) noexcept;
  int col0 = 0, row0 = 0;  ///< the window's first raster column and row (row 0 north)
  int width = 0, height = 0;
  /// Row-major (north first) flags of the window: 1 where GDAL sees the cell. Throws kInternal
  /// when GDAL cannot read its result.
  std::vector<std::uint8_t> visible() const;
  /// Frees GDAL's result now (it is part of the cost of a viewshed, so timers include it).
  void close();

 private:
  friend class GdalRaster;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class GdalRaster {
 public:
  /// Opens band 1 of `path` read-only. Throws kInput naming the file when GDAL cannot read it.
  static GdalRaster open(const std::string& path);
  /// `source` resampled to size × size cells (bilinear, Float32, tiled GeoTIFF) at `out_path`,
  /// e.g. a /vsimem/ path, which is removed again when the returned raster is destroyed. The
  /// source must have a projected (metric) CRS. Throws kInput naming `source`.
  static GdalRaster resample(const std::string& source, int size, const std::string& out_path);
  ~GdalRaster();
  GdalRaster(GdalRaster&&) noexcept;
  GdalRaster& operator=(GdalRaster&&) noexcept;

  int width() const;
  int height() const;
  /// The raster's cells in its CRS (as io::Dem has them).
  DemGrid grid() const;
  /// Heights of the window [col0, col0 + w) × [row0, row0 + h), north row first. Throws
  /// kInternal when GDAL cannot read it.
  std::vector<float> read(int col0, int row0, int w, int h) const;
  /// GDAL's viewshed (GDALViewshedGenerate, in memory, one thread) of an observer at (x, y) in
  /// the raster's CRS, `observer_height_m` above the ground under it, targets on the ground, no
  /// earth curvature, GDAL's default edge mode, out to `max_distance_m`.
  Viewshed viewshed(double x, double y, double observer_height_m, double max_distance_m) const;

 private:
  GdalRaster();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vantage::io
