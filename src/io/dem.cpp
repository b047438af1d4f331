#include "vantage/io/dem.hpp"

#include <fmt/format.h>
#include <gdal_priv.h>
#include <gdalwarper.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <memory>
#include <vector>

#include "vantage/core/budget.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/isolated.hpp"

namespace vantage::io {

namespace {

// A geographic DEM (cells in degrees) is warped on the fly to the UTM zone of its centre with
// bilinear resampling, so that everything downstream works in metres.
GDALDataset* warp_to_utm(GDALDataset* src, const std::string& path, int& epsg) {
  double gt[6];
  src->GetGeoTransform(gt);
  const double lon = gt[0] + 0.5 * src->GetRasterXSize() * gt[1];
  const double lat = gt[3] + 0.5 * src->GetRasterYSize() * gt[5];
  // One UTM zone is 6° wide and ends at 84° N / 80° S: beyond either the single-zone projection
  // of the centre distorts lengths by percents (a whole-globe DEM warps to 2.5× the Earth).
  const double lon_span = src->GetRasterXSize() * gt[1];
  const double lat_north = gt[3], lat_south = gt[3] + src->GetRasterYSize() * gt[5];
  if (lon_span > 6.0)
    throw_input_error(
        path, 0,
        fmt::format("geographic DEM spans {:.1f}° of longitude, more than one UTM zone (6°); clip it or warp it to a "
                    "projected CRS first (gdalwarp -t_srs)",
                    lon_span));
  if (lat_north > 84.0 || lat_south < -80.0)
    throw_input_error(path, 0,
                      fmt::format("geographic DEM reaches {:.1f}° latitude, beyond UTM (84° N to 80° S); warp it to a polar "
                                  "stereographic CRS (EPSG:3413 or EPSG:3031) first",
                                  lat_north > 84.0 ? lat_north : lat_south));
  const int zone = std::clamp(static_cast<int>(std::floor((lon + 180.0) / 6.0)) + 1, 1, 60);
  epsg = (lat >= 0 ? 32600 : 32700) + zone;
  OGRSpatialReference utm;
  utm.importFromEPSG(epsg);
  char* dst_wkt = nullptr;
  utm.exportToWkt(&dst_wkt);
  char* src_wkt = nullptr;
  src->GetSpatialRef()->exportToWkt(&src_wkt);
  GDALWarpOptions* wo = GDALCreateWarpOptions();
  wo->nBandCount = 1;
  wo->panSrcBands = static_cast<int*>(CPLMalloc(sizeof(int)));
  wo->panDstBands = static_cast<int*>(CPLMalloc(sizeof(int)));
  wo->panSrcBands[0] = wo->panDstBands[0] = 1;
  int has_nodata = 0;
  const double nodata = src->GetRasterBand(1)->GetNoDataValue(&has_nodata);
  // Cells outside the source, and source nodata, stay nodata after the warp.
  const double dst_nodata = has_nodata ? nodata : -32768.0;
  if (has_nodata) {
    wo->padfSrcNoDataReal = static_cast<double*>(CPLMalloc(sizeof(double)));
    wo->padfSrcNoDataReal[0] = nodata;
  }
  wo->padfDstNoDataReal = static_cast<double*>(CPLMalloc(sizeof(double)));
  wo->padfDstNoDataReal[0] = dst_nodata;
  wo->papszWarpOptions = CSLSetNameValue(wo->papszWarpOptions, "INIT_DEST", "NO_DATA");
  GDALDatasetH vrt = GDALAutoCreateWarpedVRT(GDALDataset::ToHandle(src), src_wkt, dst_wkt, GRA_Bilinear, 0.125, wo);
  GDALDestroyWarpOptions(wo);
  CPLFree(src_wkt);
  CPLFree(dst_wkt);
  if (!vrt) throw_input_error(path, 0, "cannot reproject the geographic DEM to UTM: " + std::string(CPLGetLastErrorMsg()));
  GDALDataset* out = GDALDataset::FromHandle(vrt);
  out->GetRasterBand(1)->SetNoDataValue(dst_nodata);
  return out;
}

}  // namespace

void probe_raster(const std::string& path, const Budget& budget) {
  // In the child: open, read the metadata, decode band 1 block row by block row into one reused
  // buffer (GDAL's drivers crash on truncated strips and bad offsets while decoding, not only
  // while opening). Its errors are not reported from here: the parent's own open and read meet
  // them again and say so in their usual words.
  (void)run_isolated(
      [&]() -> std::string {
        GDALAllRegister();
        CPLSetErrorHandler(CPLQuietErrorHandler);
        std::unique_ptr<GDALDataset> ds(static_cast<GDALDataset*>(GDALOpen(path.c_str(), GA_ReadOnly)));
        if (!ds || ds->GetRasterCount() < 1) return {};
        double gt[6];
        (void)ds->GetGeoTransform(gt);
        (void)ds->GetSpatialRef();
        GDALRasterBand* band = ds->GetRasterBand(1);
        int has_nodata = 0;
        (void)band->GetNoDataValue(&has_nodata);
        const int w = ds->GetRasterXSize(), h = ds->GetRasterYSize();
        // Sizes the parent refuses (--max-memory) are not decoded here either.
        if (w <= 0 || h <= 0 || static_cast<double>(w) * h * 16.0 > static_cast<double>(budget.memory_bytes())) return {};
        int bx = 0, by = 0;
        band->GetBlockSize(&bx, &by);
        const int rows =
            std::clamp(by, 1, std::max(1, static_cast<int>((std::size_t(64) << 20) / (sizeof(float) * std::size_t(w)))));
        std::vector<float> buf(static_cast<std::size_t>(w) * rows);
        for (int r = 0; r < h; r += rows) {
          const int n = std::min(rows, h - r);
          if (band->RasterIO(GF_Read, 0, r, w, n, buf.data(), w, n, GDT_Float32, 0, 0, nullptr) != CE_None) return {};
        }
        return "ok";
      },
      path, "GDAL", IsolationLimits{0, 0.0, {}, budget});
}

namespace {

// The Dem as bytes for the pipe from the isolated reader (all but the in-process keepalive).
template <class T>
void put(std::string& b, const T& v) {
  b.append(reinterpret_cast<const char*>(&v), sizeof v);
}
void put_text(std::string& b, const std::string& t) {
  put(b, t.size());
  b += t;
}
std::string serialize(const Dem& d) {
  std::string b;
  const auto& h = d.heights;
  put(b, h.x0), put(b, h.y0), put(b, h.dx), put(b, h.dy), put(b, h.nx), put(b, h.ny);
  put(b, d.grid);
  put(b, d.reprojected_to_epsg), put(b, d.nodata_cells);
  put_text(b, d.crs_wkt), put_text(b, d.reprojected_from);
  put(b, h.z.size());
  b.append(reinterpret_cast<const char*>(h.z.data()), h.z.size() * sizeof(float));
  return b;
}
struct Reader {
  const std::string& b;
  std::size_t at = 0;
  template <class T>
  void get(T& v) {
    if (b.size() - at < sizeof v) throw Error(ErrorCategory::kInternal, "DEM reader: truncated result from the child process");
    std::memcpy(&v, b.data() + at, sizeof v);
    at += sizeof v;
  }
  void get_text(std::string& t) {
    std::size_t n = 0;
    get(n);
    if (b.size() - at < n) throw Error(ErrorCategory::kInternal, "DEM reader: truncated result from the child process");
    t.assign(b, at, n);
    at += n;
  }
};
Dem deserialize(const std::string& bytes, const std::string& path) {
  Dem d;
  d.path = path;
  Reader r{bytes};
  auto& h = d.heights;
  r.get(h.x0), r.get(h.y0), r.get(h.dx), r.get(h.dy), r.get(h.nx), r.get(h.ny);
  r.get(d.grid);
  r.get(d.reprojected_to_epsg), r.get(d.nodata_cells);
  r.get_text(d.crs_wkt), r.get_text(d.reprojected_from);
  std::size_t n = 0;
  r.get(n);
  if (n != static_cast<std::size_t>(h.nx) * static_cast<std::size_t>(h.ny) || (bytes.size() - r.at) / sizeof(float) != n)
    throw Error(ErrorCategory::kInternal, "DEM reader: malformed result from the child process");
  h.z.resize(n);
  std::memcpy(h.z.data(), bytes.data() + r.at, n * sizeof(float));
  return d;
}

Dem read_dem(const std::string& path, const Budget& budget);

}  // namespace

Dem load_dem(const std::string& path, const Budget& budget) {
  // GDAL's virtual file systems (/vsimem/, /vsizip/, /vsicurl/ …) are not on the disk.
  const bool virtual_path = path.rfind("/vsi", 0) == 0;
  if (!virtual_path && !std::filesystem::exists(path)) throw_io_error(path, "no such file");
  // /vsimem/ files are our own (tests, benchmarks), in this process's memory. A user's file is
  // read (and warped) by GDAL in a child process: a crash or hang in a driver becomes one line,
  // and the heights come back through a pipe (one copy; measured in the README).
  if (path.rfind("/vsimem/", 0) == 0) return read_dem(path, budget);
  IsolationLimits limits;
  limits.budget = budget;
  return deserialize(run_isolated([&] { return serialize(read_dem(path, budget)); }, path, "GDAL", limits), path);
}

namespace {
Dem read_dem(const std::string& path, const Budget& budget) {
  GDALAllRegister();
  CPLPushErrorHandler(CPLQuietErrorHandler);  // GDAL's messages become our one-line errors
  std::unique_ptr<GDALDataset> ds(static_cast<GDALDataset*>(GDALOpen(path.c_str(), GA_ReadOnly)));
  CPLPopErrorHandler();
  if (!ds) throw_input_error(path, 0, "GDAL cannot read it as a raster: " + std::string(CPLGetLastErrorMsg()));
  if (ds->GetRasterCount() < 1) throw_input_error(path, 0, "raster has no band");
  Dem dem;
  if (const OGRSpatialReference* srs = ds->GetSpatialRef(); srs && srs->IsGeographic()) {
    const char* name = srs->GetName();
    dem.reprojected_from = name ? name : "geographic";
    int epsg = 0;
    std::unique_ptr<GDALDataset> warped(warp_to_utm(ds.get(), path, epsg));
    // The VRT references the source dataset; keep both alive in the right order.
    warped.swap(ds);
    dem.keepalive_ = std::shared_ptr<void>(warped.release(), [](void* p) { GDALClose(static_cast<GDALDatasetH>(p)); });
    dem.reprojected_to_epsg = epsg;
  }
  dem.path = path;
  const int w = ds->GetRasterXSize(), h = ds->GetRasterYSize();
  std::array<double, 6> gt{};
  if (ds->GetGeoTransform(gt.data()) != CE_None) throw_input_error(path, 0, "raster has no geotransform (not georeferenced)");
  if (!std::all_of(gt.begin(), gt.end(), [](double v) { return std::isfinite(v); }))
    throw_input_error(path, 0, "raster geotransform is NaN or infinite");
  // Degrees audited as metres are nonsense: a raster without a CRS whose cells are a few
  // thousandths wide and whose corners are valid longitudes/latitudes is in degrees.
  if (ds->GetSpatialRef() == nullptr && std::abs(gt[1]) < 0.01 && std::abs(gt[0]) <= 180.0 && std::abs(gt[3]) <= 90.0 &&
      std::abs(gt[0] + w * gt[1]) <= 180.0 && std::abs(gt[3] + h * gt[5]) <= 90.0)
    throw_input_error(path, 0,
                      fmt::format("raster has no CRS and {:.3g}-unit cells at ({:.4f}, {:.4f}): that looks like degrees; assign "
                                  "its CRS (gdal_edit.py -a_srs EPSG:4326) so vantage can project it",
                                  gt[1], gt[0], gt[3]));
  if (gt[2] != 0.0 || gt[4] != 0.0) throw_input_error(path, 0, "rotated or sheared rasters are not supported; warp it north-up");
  if (!(gt[1] > 0.0) || !(gt[5] < 0.0)) throw_input_error(path, 0, "raster is not north-up (pixel height must be negative)");
  // GDAL: x = gt[0] + col·gt[1], y = gt[3] + row·gt[5] with row 0 in the north (gt[5] < 0).
  dem.grid = {gt[0], gt[3] + h * gt[5], gt[1], -gt[5], w, h};
  if (const OGRSpatialReference* srs = ds->GetSpatialRef()) {
    char* wkt = nullptr;
    srs->exportToWkt(&wkt);
    if (wkt) dem.crs_wkt = wkt;
    CPLFree(wkt);
  }
  GDALRasterBand* band = ds->GetRasterBand(1);
  int has_nodata = 0;
  const double nodata = band->GetNoDataValue(&has_nodata);
  auto& hf = dem.heights;
  hf.nx = w;
  hf.ny = h;
  hf.dx = gt[1];
  hf.dy = -gt[5];
  hf.x0 = gt[0] + 0.5 * gt[1];
  hf.y0 = gt[3] + (h - 0.5) * gt[5];  // centre of the last (southern) row
  // The heights, and the scene's and the target's copies per cell downstream.
  budget.check_memory(static_cast<double>(w) * h * 16.0, fmt::format("{}: its {} x {} cells", path, w, h));
  hf.z.resize(static_cast<std::size_t>(w) * h);
  // Straight into place, south row first, with a negative line spacing: no second copy of a
  // 4000 × 4000 DEM at the peak.
  const auto line = static_cast<GSpacing>(w) * static_cast<GSpacing>(sizeof(float));
  if (band->RasterIO(GF_Read, 0, 0, w, h, hf.z.data() + static_cast<std::size_t>(h - 1) * w, w, h, GDT_Float32, sizeof(float),
                     -line, nullptr) != CE_None)
    throw_input_error(path, 0, "cannot read band 1: " + std::string(CPLGetLastErrorMsg()));
  const float nd = static_cast<float>(nodata);
  for (float& v : hf.z)
    if (!std::isfinite(v) || (has_nodata && (v == nd || (std::isnan(nd) && std::isnan(v))))) {
      v = NAN;
      ++dem.nodata_cells;
    }
  if (dem.nodata_cells == hf.z.size()) throw_input_error(path, 0, "DEM is all nodata");
  return dem;
}
}  // namespace

void quiet_gdal() { CPLSetErrorHandler(CPLQuietErrorHandler); }

}  // namespace vantage::io
