#include "vantage/io/gdal_raster.hpp"

#include <gdal_alg.h>
#include <gdal_priv.h>
#include <gdal_utils.h>

#include <array>
#include <cmath>

#include "vantage/core/error.hpp"

namespace vantage::io {

namespace {
struct GdalCloser {
  void operator()(GDALDataset* d) const { GDALClose(GDALDataset::ToHandle(d)); }
};
using DatasetPtr = std::unique_ptr<GDALDataset, GdalCloser>;

DatasetPtr open_dataset(const std::string& path) {
  if (path.rfind("/vsimem/", 0) != 0) probe_raster(path);  // a user's file: a crash inside GDAL stays in a child
  GDALAllRegister();
  CPLPushErrorHandler(CPLQuietErrorHandler);
  DatasetPtr ds(GDALDataset::FromHandle(GDALOpen(path.c_str(), GA_ReadOnly)));
  CPLPopErrorHandler();
  if (!ds || ds->GetRasterCount() < 1)
    throw_input_error(path, 0, "GDAL cannot read it as a raster: " + std::string(CPLGetLastErrorMsg()));
  return ds;
}

std::array<double, 6> geotransform(GDALDataset& ds) {
  std::array<double, 6> gt{};
  ds.GetGeoTransform(gt.data());
  return gt;
}
}  // namespace

struct Viewshed::Impl {
  DatasetPtr ds;
};

Viewshed::Viewshed() = default;
Viewshed::~Viewshed() = default;
Viewshed::Viewshed(Viewshed&&) noexcept = default;
Viewshed& Viewshed::operator=(Viewshed&&) noexcept = default;

std::vector<std::uint8_t> Viewshed::visible() const {
  std::vector<std::uint8_t> v(static_cast<std::size_t>(width) * height);
  if (!impl_ || !impl_->ds ||
      impl_->ds->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, width, height, v.data(), width, height, GDT_Byte, 0, 0) != CE_None)
    throw Error(ErrorCategory::kInternal, "cannot read a viewshed");
  for (auto& b : v) b = b == 255 ? 1 : 0;  // GDAL writes the visible value given below
  return v;
}

void Viewshed::close() {
  if (impl_) impl_->ds.reset();
}

struct GdalRaster::Impl {
  DatasetPtr ds;
  GDALRasterBand* band = nullptr;
  std::array<double, 6> gt{};
  std::string owned_file;  // removed on destruction (a resampled copy)
  ~Impl() {
    ds.reset();
    if (!owned_file.empty()) VSIUnlink(owned_file.c_str());
  }
};

GdalRaster::GdalRaster() : impl_(std::make_unique<Impl>()) {}
GdalRaster::~GdalRaster() = default;
GdalRaster::GdalRaster(GdalRaster&&) noexcept = default;
GdalRaster& GdalRaster::operator=(GdalRaster&&) noexcept = default;

GdalRaster GdalRaster::open(const std::string& path) {
  GdalRaster r;
  r.impl_->ds = open_dataset(path);
  r.impl_->band = r.impl_->ds->GetRasterBand(1);
  r.impl_->gt = geotransform(*r.impl_->ds);
  return r;
}

GdalRaster GdalRaster::resample(const std::string& source, int size, const std::string& out_path) {
  const DatasetPtr src = open_dataset(source);
  if (const OGRSpatialReference* srs = src->GetSpatialRef(); !srs || !srs->IsProjected())
    throw_input_error(source, 0, "needs a DEM in a projected (metric) CRS; warp it first (gdalwarp -t_srs EPSG:326xx)");
  const std::string n = std::to_string(size);
  const char* argv[] = {"-of",      "GTiff", "-outsize", n.c_str(), n.c_str(),   "-r",
                        "bilinear", "-ot",   "Float32",  "-co",     "TILED=YES", nullptr};
  GDALTranslateOptions* opts = GDALTranslateOptionsNew(const_cast<char**>(argv), nullptr);
  int usage_error = 0;
  DatasetPtr out(GDALDataset::FromHandle(GDALTranslate(out_path.c_str(), GDALDataset::ToHandle(src.get()), opts, &usage_error)));
  GDALTranslateOptionsFree(opts);
  if (!out) throw_input_error(source, 0, "cannot resample: " + std::string(CPLGetLastErrorMsg()));
  out.reset();  // written out completely before anyone (load_dem) reads the file
  GdalRaster r = open(out_path);
  r.impl_->owned_file = out_path;
  return r;
}

int GdalRaster::width() const { return impl_->ds->GetRasterXSize(); }
int GdalRaster::height() const { return impl_->ds->GetRasterYSize(); }

DemGrid GdalRaster::grid() const {
  const auto& gt = impl_->gt;
  return {gt[0], gt[3] + height() * gt[5], gt[1], -gt[5], width(), height()};
}

std::vector<float> GdalRaster::read(int col0, int row0, int w, int h) const {
  std::vector<float> z(static_cast<std::size_t>(w) * h);
  if (impl_->band->RasterIO(GF_Read, col0, row0, w, h, z.data(), w, h, GDT_Float32, 0, 0) != CE_None)
    throw Error(ErrorCategory::kInternal, "cannot read raster cells: " + std::string(CPLGetLastErrorMsg()));
  return z;
}

Viewshed GdalRaster::viewshed(double x, double y, double observer_height_m, double max_distance_m) const {
  Viewshed v;
  v.impl_ = std::make_unique<Viewshed::Impl>();
  // Visible 255, invisible 0, out of range 0; target height 0 (the ground), curvature 0.
  v.impl_->ds.reset(GDALDataset::FromHandle(GDALViewshedGenerate(GDALRasterBand::ToHandle(impl_->band), "MEM", "", nullptr, x, y,
                                                                 observer_height_m, 0.0, 255.0, 0.0, 0.0, -1.0, 0.0, GVM_Edge,
                                                                 max_distance_m, nullptr, nullptr, GVOT_NORMAL, nullptr)));
  if (!v.impl_->ds) throw Error(ErrorCategory::kInternal, "GDALViewshedGenerate failed: " + std::string(CPLGetLastErrorMsg()));
  const auto vgt = geotransform(*v.impl_->ds);
  const auto& gt = impl_->gt;
  v.width = v.impl_->ds->GetRasterXSize();
  v.height = v.impl_->ds->GetRasterYSize();
  v.col0 = static_cast<int>(std::lround((vgt[0] - gt[0]) / gt[1]));
  v.row0 = static_cast<int>(std::lround((vgt[3] - gt[3]) / gt[5]));
  return v;
}

}  // namespace vantage::io
