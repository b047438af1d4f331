#pragma once
/// Builds the default 2.5D raster target: one sample per XY cell the area covers, at the cell centre on the
/// highest surface, weighted by the exact area of polygon ∩ cell (the area's own area at any resolution).
#include <optional>

#include "vantage/coverage/target.hpp"
#include "vantage/geometry/polygon.hpp"
#include "vantage/scene/scene.hpp"
#include "vantage/site/site.hpp"

namespace vantage::coverage {

/// A fixed raster frame (corner, cell size, size), e.g. a DEM's own cells.
struct RasterFrame {
  double x0 = 0.0, y0 = 0.0, resolution_m = 1.0;
  int nx = 0, ny = 0;
};

struct SamplingOptions {
  double resolution_m = 0.0;                   ///< cell size; 0 = default_resolution()
  std::optional<geometry::MultiPolygon> area;  ///< area of interest; default: the frame's extent, else the scene's XY bounds
  std::size_t max_samples = 50'000'000;        ///< refuse finer rasters (memory guard)
  std::optional<RasterFrame> frame;            ///< use this raster (resolution_m is then ignored)
  Budget budget;                               ///< checked between rows of the raster
};

/// A round cell size (1, 2 or 5 × 10^k m) giving at most about 250 000 cells over `area_m2`:
/// fine enough for metre-scale holes on a city block, a second of tracing per few cameras.
double default_resolution(double area_m2);

/// The raster build_raster_target samples on: the area of interest (the default one filled in),
/// its frame, and its size as doubles (before they are known to fit an int).
struct RasterPlan {
  geometry::MultiPolygon area;
  RasterFrame frame;
  double nx = 0.0, ny = 0.0;
  Budget budget;  ///< SamplingOptions::budget
};
/// The raster of SamplingOptions, checked (the area is not empty, the resolution positive, at
/// most max_samples cells) but not sampled. O(area vertices). Throws a usage error as
/// build_raster_target does.
RasterPlan plan_raster(const scene::Scene& scene, const SamplingOptions& options);
/// Rows [row0, row0 + rows) of the raster (clamped to it) as a band target, Target::row0 = row0:
/// its samples are bit for bit the samples build_raster_target gives in those rows. A band with no
/// surface is a target without samples, not an error. O(cells of the band) top-surface queries.
Target build_raster_band(const scene::Scene& scene, const RasterPlan& plan, int row0, int rows);

/// Samples the area on the raster of SamplingOptions. Cells the area covers without surface
/// under their centre are kNoSurface. Throws vantage::Error when the resolution is not positive, the raster would be
/// too large, or no cell of the area has a surface ("area misses the mesh").
Target build_raster_target(const scene::Scene& scene, const SamplingOptions& options);
/// Whether build_raster_target's memory check would pass: false when the whole raster needs more
/// than the budget allows, where an audit traces in tiles instead (coverage/tiled_audit.hpp). A
/// raster over options.max_samples cells counts as fitting: build_raster_target refuses it by its
/// cell limit, as before. Throws what plan_raster throws.
bool raster_target_fits(const scene::Scene& scene, const SamplingOptions& options);

/// The sampling every command uses on a site: its area, its --resolution, else the DEM's own
/// cells when it has a DEM with square cells, else default_resolution().
SamplingOptions site_sampling(const site::Site& site);

/// build_raster_target(site.scene, site_sampling(site)): the one raster of a site, the same for
/// audit, optimize and plan.
Target build_site_target(const site::Site& site);

}  // namespace vantage::coverage
