#include "vantage/report/georaster.hpp"

#include <gdal_alg.h>
#include <gdal_priv.h>
#include <ogrsf_frmts.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <optional>
#include <string>

#include "gdal_support.hpp"
#include "vantage/core/error.hpp"
#include "vantage/coverage/metrics.hpp"
#include "vantage/io/atomic_file.hpp"

namespace vantage::report {

// frame.crs_wkt holds whatever named the CRS: a DEM's WKT, or the user's --crs ("EPSG:32631",
// a PROJ string); SetFromUserInput reads all of them.
std::optional<OGRSpatialReference> detail::spatial_ref(const GeoFrame& frame, const std::string& path) {
  if (frame.crs_wkt.empty()) return std::nullopt;
  OGRSpatialReference srs;
  CPLPushErrorHandler(CPLQuietErrorHandler);
  const OGRErr err = srs.SetFromUserInput(frame.crs_wkt.c_str());
  CPLPopErrorHandler();
  if (err != OGRERR_NONE) throw_input_error(path, 0, "GDAL cannot read the CRS '" + frame.crs_wkt + "'");
  srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return srs;
}

namespace {

using detail::spatial_ref;

// One nodata value for both bands: GeoTIFF stores a single TIFFTAG_GDAL_NODATA per file.
constexpr float kNoData = -1.0f;
// The bands of coverage.tif.
const std::vector<std::string> kCoverageBands = {"seen count", "best GSD (cm)"};
// A target cell no camera saw, in the revisit raster (a time is never negative).
constexpr float kNeverSeen = -2.0f;

void require_raster(const coverage::Target& t, const std::string& path) {
  if (!t.is_raster()) throw Error(ErrorCategory::kUsage, path + ": a georeferenced raster needs a raster target");
}

std::array<double, 6> geotransform(const coverage::Target& t, const GeoFrame& f) {
  return {t.x0 + f.offset.x(), t.resolution_m, 0.0, t.y0 + t.ny * t.resolution_m + f.offset.y(), 0.0, -t.resolution_m};
}

// Row r of the north-up output is target row ny-1-r.
std::size_t cell_of(const coverage::Target& t, int col, int row) { return static_cast<std::size_t>(t.ny - 1 - row) * t.nx + col; }

}  // namespace

namespace {

// Deflate at its fastest level (at the default level 6 compressing took 13 s of a 72 s audit of
// 36 M samples; the count and GSD bands, mostly runs of equal values, compress well at any level).
constexpr const char* kDeflateLevel = "1";

// Creation options of the block-by-block GeoTIFF a tiled audit fills before it becomes a COG:
// tiled, deflate. The caller frees the list.
char** compressed_tiled() {
  char** opts = nullptr;
  opts = CSLSetNameValue(opts, "COMPRESS", "DEFLATE");
  opts = CSLSetNameValue(opts, "ZLEVEL", kDeflateLevel);
  opts = CSLSetNameValue(opts, "TILED", "YES");
  return opts;
}

// `src` copied to `path` as a Cloud-Optimized GeoTIFF (GDAL's COG driver): 512-pixel tiles,
// overviews down to one tile, deflate, the IFDs and tile index ahead of the pixels so that a
// client reads a window with a few range requests. Overviews by nearest neighbour: an overview
// cell is one cell's count or GSD, never a blend that no cell has (and nodata stays nodata).
// `named` names the output in errors.
void write_cog(GDALDataset& src, const std::string& path, const std::string& named) {
  GDALDriver* cog = GetGDALDriverManager()->GetDriverByName("COG");
  if (!cog) throw Error(ErrorCategory::kInternal, "GDAL has no COG driver");
  char** opts = nullptr;
  opts = CSLSetNameValue(opts, "COMPRESS", "DEFLATE");
  opts = CSLSetNameValue(opts, "LEVEL", kDeflateLevel);
  opts = CSLSetNameValue(opts, "RESAMPLING", "NEAREST");
  opts = CSLSetNameValue(opts, "OVERVIEWS", "AUTO");
  opts = CSLSetNameValue(opts, "BIGTIFF", "IF_SAFER");  // beyond 4 GB a classic TIFF cannot address its tiles
  CPLErrorReset();
  std::unique_ptr<GDALDataset> out(cog->CreateCopy(path.c_str(), &src, FALSE, opts, nullptr, nullptr));
  CSLDestroy(opts);
  if (!out) throw_io_error(named, "cannot write the Cloud-Optimized GeoTIFF: " + std::string(CPLGetLastErrorMsg()));
  CPLErrorReset();
  out.reset();
  if (CPLGetLastErrorType() == CE_Failure)
    throw_io_error(named, "cannot finish the Cloud-Optimized GeoTIFF: " + std::string(CPLGetLastErrorMsg()));
}

// Band descriptions, nodata, geotransform and CRS of every raster written here.
void describe(GDALDataset& ds, const coverage::Target& t, const GeoFrame& frame, const std::vector<std::string>& names,
              const std::string& path) {
  auto gt = geotransform(t, frame);
  ds.SetGeoTransform(gt.data());
  if (const auto srs = spatial_ref(frame, path)) ds.SetSpatialRef(&*srs);
  for (std::size_t k = 0; k < names.size(); ++k) {
    GDALRasterBand* b = ds.GetRasterBand(int(k) + 1);
    b->SetDescription(names[k].c_str());
    b->SetNoDataValue(kNoData);
  }
}

// One Float32 COG of the raster with these bands (each nx·ny, north-up rows), nodata kNoData.
// GDAL's GeoTIFF has one sample type for all bands, so counts (exact integers) are Float32 like
// the other bands rather than UInt16. The bands are wrapped, not copied, by an in-memory dataset.
void write_float_bands(const std::string& path, const coverage::Target& t, const GeoFrame& frame,
                       const std::vector<std::vector<float>>& bands, const std::vector<std::string>& names) {
  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  if (!mem) throw Error(ErrorCategory::kInternal, "GDAL has no MEM driver");
  std::unique_ptr<GDALDataset> ds(mem->Create("", t.nx, t.ny, 0, GDT_Float32, nullptr));
  if (!ds) throw Error(ErrorCategory::kInternal, "GDAL cannot create an in-memory raster");
  for (const auto& band : bands) {
    char** bopts = CSLSetNameValue(nullptr, "DATAPOINTER", CPLSPrintf("%p", static_cast<const void*>(band.data())));
    const CPLErr e = ds->AddBand(GDT_Float32, bopts);
    CSLDestroy(bopts);
    if (e != CE_None) throw Error(ErrorCategory::kInternal, "GDAL cannot wrap a raster band");
  }
  describe(*ds, t, frame, names, path);
  io::write_path_atomically(path, [&](const std::string& tmp) { write_cog(*ds, tmp, path); });
}

}  // namespace

void write_coverage_geotiff(const std::string& path, const coverage::Target& t, const coverage::CoverageResult& r,
                            const GeoFrame& frame, const std::vector<float>* recon) {
  if (recon && recon->size() != t.size()) throw Error(ErrorCategory::kInternal, path + ": reconstructability of another target");
  require_raster(t, path);
  GDALAllRegister();
  std::vector<float> count(static_cast<std::size_t>(t.nx) * t.ny, kNoData);
  std::vector<float> gsd(count.size(), kNoData);
  for (int row = 0; row < t.ny; ++row)
    for (int col = 0; col < t.nx; ++col) {
      const std::int32_t s = t.cell_sample[cell_of(t, col, row)];
      if (s < 0) continue;
      const std::size_t o = static_cast<std::size_t>(row) * t.nx + col;
      count[o] = static_cast<float>(r.count[s]);  // exact below 2^24
      if (r.count[s] > 0 && std::isfinite(r.best_gsd_cm[s])) gsd[o] = r.best_gsd_cm[s];
    }
  if (!recon) return write_float_bands(path, t, frame, {count, gsd}, kCoverageBands);
  // --reconstructability: band 3, q per target cell (0 where fewer than two views).
  std::vector<float> q(count.size(), kNoData);
  for (int row = 0; row < t.ny; ++row)
    for (int col = 0; col < t.nx; ++col)
      if (const std::int32_t s = t.cell_sample[cell_of(t, col, row)]; s >= 0)
        q[static_cast<std::size_t>(row) * t.nx + col] = (*recon)[static_cast<std::size_t>(s)];
  std::vector<std::string> names = kCoverageBands;
  names.push_back("reconstructability q");
  write_float_bands(path, t, frame, {count, gsd, q}, names);
}

struct CoverageGeoTiffWriter::Impl {
  std::string path;
  std::string blocks;      // the tiled GeoTIFF filled block by block, copied into the COG by close()
  coverage::Target frame;  // the whole raster's frame, no samples
  std::unique_ptr<GDALDataset> ds;
  ~Impl() {
    ds.reset();
    if (!blocks.empty()) VSIUnlink(blocks.c_str());
  }
};

CoverageGeoTiffWriter::CoverageGeoTiffWriter(const std::string& path, const coverage::RasterFrame& f, const GeoFrame& geo)
    : impl_(std::make_unique<Impl>()) {
  GDALAllRegister();
  impl_->path = path;
  // A COG's tiles follow its overviews and index, so it cannot be written block by block: the
  // blocks go to a hidden GeoTIFF beside it, copied into the COG at close().
  const std::string::size_type slash = path.find_last_of('/');
  impl_->blocks = path.substr(0, slash + 1) + "." + path.substr(slash + 1) + ".blocks.tif";
  coverage::Target& t = impl_->frame;
  t.x0 = f.x0, t.y0 = f.y0, t.resolution_m = f.resolution_m, t.nx = f.nx, t.ny = f.ny;
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
  if (!drv) throw Error(ErrorCategory::kInternal, "GDAL has no GTiff driver");
  char** opts = compressed_tiled();
  // Beyond 4 GB a classic TIFF cannot address its blocks.
  opts = CSLSetNameValue(opts, "BIGTIFF", "IF_SAFER");
  // GDAL keeps written blocks in its cache (by default 5 % of RAM): a raster written by bands
  // needs only the blocks of the rows being filled, two 256-row block rows of both bands.
  const GIntBig block_rows = static_cast<GIntBig>(t.nx) * 256 * 4 * 2 * 2 + (GIntBig(8) << 20);
  if (GDALGetCacheMax64() > block_rows) GDALSetCacheMax64(block_rows);
  impl_->ds.reset(drv->Create(impl_->blocks.c_str(), t.nx, t.ny, 2, GDT_Float32, opts));
  CSLDestroy(opts);
  if (!impl_->ds) throw_io_error(path, "cannot create GeoTIFF: " + std::string(CPLGetLastErrorMsg()));
  describe(*impl_->ds, t, geo, kCoverageBands, path);
}

CoverageGeoTiffWriter::~CoverageGeoTiffWriter() = default;

void CoverageGeoTiffWriter::write(const coverage::Target& band, const coverage::CoverageResult& r) {
  if (!impl_->ds) throw Error(ErrorCategory::kInternal, impl_->path + ": GeoTIFF already closed");
  const int nx = band.nx, rows = band.ny;
  if (rows == 0) return;
  std::vector<float> count(static_cast<std::size_t>(nx) * rows, kNoData), gsd(count.size(), kNoData);
  for (int row = 0; row < rows; ++row)  // north-up: output row `row` is band row rows-1-row
    for (int col = 0; col < nx; ++col) {
      const std::int32_t s = band.cell_sample[cell_of(band, col, row)];
      if (s < 0) continue;
      const std::size_t o = static_cast<std::size_t>(row) * nx + col;
      count[o] = static_cast<float>(r.count[s]);
      if (r.count[s] > 0 && std::isfinite(r.best_gsd_cm[s])) gsd[o] = r.best_gsd_cm[s];
    }
  const int yoff = impl_->frame.ny - (band.row0 + rows);
  for (int k = 0; k < 2; ++k) {
    float* data = k == 0 ? count.data() : gsd.data();
    if (impl_->ds->GetRasterBand(k + 1)->RasterIO(GF_Write, 0, yoff, nx, rows, data, nx, rows, GDT_Float32, 0, 0) != CE_None)
      throw_io_error(impl_->path, "cannot write GeoTIFF rows: " + std::string(CPLGetLastErrorMsg()));
  }
}

void CoverageGeoTiffWriter::close() {
  if (!impl_->ds) return;
  CPLErrorReset();
  impl_->ds->FlushCache();
  impl_->ds.reset();  // writes the last blocks and the directory
  if (CPLGetLastErrorType() == CE_Failure)
    throw_io_error(impl_->path, "cannot finish the GeoTIFF: " + std::string(CPLGetLastErrorMsg()));
  std::unique_ptr<GDALDataset> blocks(GDALDataset::Open(impl_->blocks.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  if (!blocks) throw_io_error(impl_->path, "cannot reopen the GeoTIFF blocks: " + std::string(CPLGetLastErrorMsg()));
  write_cog(*blocks, impl_->path, impl_->path);
  blocks.reset();
  VSIUnlink(impl_->blocks.c_str());
  impl_->blocks.clear();
}

void write_revisit_geotiff(const std::string& path, const coverage::Target& t, const std::vector<float>& revisit_s,
                           const std::vector<float>& mean_gap_s, const GeoFrame& frame) {
  require_raster(t, path);
  if (revisit_s.size() != t.size() || mean_gap_s.size() != t.size())
    throw Error(ErrorCategory::kInternal, "revisit GeoTIFF: one value per target sample expected", path);
  GDALAllRegister();
  std::vector<float> revisit(static_cast<std::size_t>(t.nx) * t.ny, kNoData), gap(revisit.size(), kNoData);
  for (int row = 0; row < t.ny; ++row)
    for (int col = 0; col < t.nx; ++col) {
      const std::int32_t s = t.cell_sample[cell_of(t, col, row)];
      if (s < 0) continue;
      const std::size_t o = static_cast<std::size_t>(row) * t.nx + col;
      revisit[o] = std::isfinite(revisit_s[s]) ? revisit_s[s] : kNeverSeen;
      gap[o] = std::isfinite(mean_gap_s[s]) ? mean_gap_s[s] : kNeverSeen;
    }
  write_float_bands(path, t, frame, {revisit, gap}, {"revisit interval (s)", "mean gap between visits (s)"});
}

detail::HolePolygons detail::hole_polygons(const coverage::Target& t, std::span<const std::uint32_t> count,
                                           const GeoFrame& frame) {
  GDALAllRegister();
  HolePolygons out;
  std::vector<std::int32_t>& labels = out.labels;
  out.holes = coverage::find_holes(t, count, &labels);
  // Label raster (north-up) in memory: hole rank + 1, 0 elsewhere.
  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  std::unique_ptr<GDALDataset> ras(mem->Create("", t.nx, t.ny, 1, GDT_Int32, nullptr));
  std::vector<std::int32_t> north_up(labels.size(), 0);
  for (int row = 0; row < t.ny; ++row)
    for (int col = 0; col < t.nx; ++col) {
      const std::int32_t l = labels[cell_of(t, col, row)];
      north_up[static_cast<std::size_t>(row) * t.nx + col] = l >= 0 ? l + 1 : 0;
    }
  auto gt = geotransform(t, frame);
  ras->SetGeoTransform(gt.data());
  GDALRasterBand* band = ras->GetRasterBand(1);
  if (band->RasterIO(GF_Write, 0, 0, t.nx, t.ny, north_up.data(), t.nx, t.ny, GDT_Int32, 0, 0) != CE_None)
    throw Error(ErrorCategory::kInternal, "cannot fill the hole label raster");
  // Polygonize into memory (8-connected, like find_holes); the writers copy each polygon with
  // its hole's numbers into their files.
  GDALDriver* memv = GetGDALDriverManager()->GetDriverByName("Memory");
  out.dataset.reset(memv->Create("", 0, 0, 0, GDT_Unknown, nullptr));
  out.layer = out.dataset->CreateLayer("holes", nullptr, wkbPolygon, nullptr);
  OGRFieldDefn rank("rank", OFTInteger);
  out.layer->CreateField(&rank);
  char** popts = CSLSetNameValue(nullptr, "8CONNECTED", "8");
  const CPLErr perr = GDALPolygonize(band, band, out.layer, 0, popts, nullptr, nullptr);
  CSLDestroy(popts);
  if (perr != CE_None) throw Error(ErrorCategory::kInternal, "GDAL polygonize failed: " + std::string(CPLGetLastErrorMsg()));
  return out;
}

void write_holes_geojson(const std::string& path, const coverage::Target& t, const coverage::CoverageResult& r,
                         const GeoFrame& frame, const std::vector<coverage::Reach>* reach) {
  require_raster(t, path);
  const detail::HolePolygons polygons = detail::hole_polygons(t, r.count, frame);
  const auto& holes = polygons.holes;
  // Per hole: its unreachable and missed areas.
  std::vector<double> unreachable(holes.size(), 0.0), missed(holes.size(), 0.0);
  if (reach)
    for (std::size_t s = 0; s < t.size(); ++s) {
      const std::int32_t l = t.cell[s] >= 0 ? polygons.labels[static_cast<std::size_t>(t.cell[s])] : -1;
      if (l < 0 || static_cast<std::size_t>(l) >= holes.size()) continue;
      ((*reach)[s] == coverage::Reach::kUnreachable ? unreachable : missed)[static_cast<std::size_t>(l)] += t.area_m2[s];
    }
  OGRLayer* poly = polygons.layer;
  io::write_path_atomically(path, [&](const std::string& tmp) {
    GDALDriver* gj = GetGDALDriverManager()->GetDriverByName("GeoJSON");
    if (!gj) throw Error(ErrorCategory::kInternal, "GDAL has no GeoJSON driver");
    std::unique_ptr<GDALDataset> vec(gj->Create(tmp.c_str(), 0, 0, 0, GDT_Unknown, nullptr));
    if (!vec) throw_io_error(path, "cannot create GeoJSON");
    auto srs = spatial_ref(frame, path);
    // Coordinates stay in the input's CRS (like coverage.tif); GDAL names it in the "crs" member.
    OGRLayer* layer = vec->CreateLayer("holes", srs ? &*srs : nullptr, wkbPolygon, nullptr);
    if (!layer) throw_io_error(path, "cannot create GeoJSON layer");
    OGRFieldDefn f_rank("rank", OFTInteger), f_area("area_m2", OFTReal), f_cells("cells", OFTInteger64);
    layer->CreateField(&f_rank);
    layer->CreateField(&f_area);
    layer->CreateField(&f_cells);
    OGRFieldDefn f_class("class", OFTString), f_unreachable("unreachable_share", OFTReal), f_missed("missed_share", OFTReal);
    if (reach) layer->CreateField(&f_class), layer->CreateField(&f_unreachable), layer->CreateField(&f_missed);
    poly->ResetReading();
    while (OGRFeature* src = poly->GetNextFeature()) {
      const int k = src->GetFieldAsInteger(0);
      OGRFeature* dst = OGRFeature::CreateFeature(layer->GetLayerDefn());
      dst->SetField(0, k);
      if (k >= 1 && static_cast<std::size_t>(k) <= holes.size()) {
        dst->SetField(1, holes[static_cast<std::size_t>(k - 1)].area_m2);
        dst->SetField(2, static_cast<GIntBig>(holes[static_cast<std::size_t>(k - 1)].cells));
        if (reach) {
          const double u = unreachable[static_cast<std::size_t>(k - 1)], m = missed[static_cast<std::size_t>(k - 1)];
          const double us = u + m > 0 ? u / (u + m) : 0.0, ms = u + m > 0 ? m / (u + m) : 0.0;
          dst->SetField(3, us >= kHoleClassShare ? "unreachable" : ms >= kHoleClassShare ? "missed" : "mixed");
          dst->SetField(4, std::round(us * 1000) / 1000);
          dst->SetField(5, std::round(ms * 1000) / 1000);
        }
      }
      dst->SetGeometry(src->GetGeometryRef());
      const OGRErr e = layer->CreateFeature(dst);
      OGRFeature::DestroyFeature(dst);
      OGRFeature::DestroyFeature(src);
      if (e != OGRERR_NONE) throw_io_error(path, "cannot write a hole polygon");
    }
    vec.reset();
  });
}

std::vector<float> hillshade(const coverage::Target& t) {
  std::vector<float> shade(static_cast<std::size_t>(t.nx) * t.ny, 1.0f);
  if (!t.is_raster()) return shade;
  auto z = [&](int i, int j, double fallback) {
    i = std::clamp(i, 0, t.nx - 1);
    j = std::clamp(j, 0, t.ny - 1);
    const std::int32_t s = t.cell_sample[static_cast<std::size_t>(j) * t.nx + i];
    return s >= 0 ? t.z[s] : fallback;
  };
  // Horn's method with the sun at azimuth 315°, altitude 45° (the cartographic convention).
  const double az = 315.0 * M_PI / 180.0, alt = 45.0 * M_PI / 180.0;
  const double lx = std::sin(az) * std::cos(alt), ly = std::cos(az) * std::cos(alt), lz = std::sin(alt);
  const double r = t.resolution_m;
  for (int j = 0; j < t.ny; ++j)
    for (int i = 0; i < t.nx; ++i) {
      const std::int32_t s = t.cell_sample[static_cast<std::size_t>(j) * t.nx + i];
      if (s < 0) continue;
      const double c = t.z[s];
      const double dzdx = ((z(i + 1, j + 1, c) + 2 * z(i + 1, j, c) + z(i + 1, j - 1, c)) -
                           (z(i - 1, j + 1, c) + 2 * z(i - 1, j, c) + z(i - 1, j - 1, c))) /
                          (8 * r);
      const double dzdy = ((z(i - 1, j + 1, c) + 2 * z(i, j + 1, c) + z(i + 1, j + 1, c)) -
                           (z(i - 1, j - 1, c) + 2 * z(i, j - 1, c) + z(i + 1, j - 1, c))) /
                          (8 * r);
      const Vec3 n = Vec3(-dzdx, -dzdy, 1.0).normalized();
      shade[static_cast<std::size_t>(j) * t.nx + i] = static_cast<float>(std::max(0.0, n.x() * lx + n.y() * ly + n.z() * lz));
    }
  return shade;
}

}  // namespace vantage::report
