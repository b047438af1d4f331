#pragma once
// GDAL pieces shared by the georeferenced writers of report/ (coverage.tif, holes.geojson,
// coverage.gpkg). Private to src/report: GDAL stays behind the report wall.
#include <gdal_priv.h>
#include <ogrsf_frmts.h>

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "vantage/coverage/metrics.hpp"
#include "vantage/report/georaster.hpp"

namespace vantage::report::detail {

// The CRS as GDAL wants it (traditional GIS axis order); nullopt without one. Throws kInput
// naming `path` when GDAL cannot read frame.crs_wkt.
std::optional<OGRSpatialReference> spatial_ref(const GeoFrame& frame, const std::string& path);

// The uncovered 8-connected regions of a raster target as polygons in the frame's CRS: an
// in-memory layer with field 0 `rank` (1 = largest, as find_holes orders them) and `holes`,
// find_holes' regions (holes[rank − 1]).
struct HolePolygons {
  std::unique_ptr<GDALDataset> dataset;
  OGRLayer* layer = nullptr;
  std::vector<coverage::Hole> holes;
  std::vector<std::int32_t> labels;  ///< per raster cell: hole index (rank − 1) or -1
};
HolePolygons hole_polygons(const coverage::Target& target, std::span<const std::uint32_t> count, const GeoFrame& frame);

}  // namespace vantage::report::detail
