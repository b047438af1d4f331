#include "vantage/site/footprint_scene.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "vantage/core/error.hpp"
#include "vantage/io/area_geojson.hpp"
#include "vantage/io/dem.hpp"

namespace vantage::site {

void FootprintSceneInputs::validate() const {
  if (!(margin_m >= 0.0) || !std::isfinite(margin_m)) throw_usage_error("`margin_m` must be 0 or positive metres");
  if (!(level_height_m > 0.0) || !std::isfinite(level_height_m))
    throw_usage_error("`level_height` must be a positive number of metres");
}

void stand_on_dem(std::vector<geometry::Prism>& prisms, const geometry::HeightField& dem, const std::string& dem_path) {
  for (auto& p : prisms) {
    const double base = geometry::lowest_ground_under(dem, p.footprint);
    if (std::isnan(base)) throw Error(ErrorCategory::kInput, "obstacle " + p.source + " lies outside the DEM " + dem_path);
    p.base_z_m = base;
  }
}

FootprintScene build_footprint_scene(const FootprintSceneInputs& in) {
  in.validate();
  FootprintScene s;
  s.prisms = io::read_footprints_geojson(in.footprints, in.level_height_m);
  auto [lo, hi] = geometry::footprint_bounds(s.prisms);
  if (!in.area.empty()) {
    const auto area = io::read_area_geojson(in.area);
    std::tie(lo, hi) = area.bounds();
    for (const auto& p : s.prisms) s.outside_area += io::containing_polygon(p, area) < 0 ? 1 : 0;
  }
  s.ground_min = lo - Vec2::Constant(in.margin_m);
  s.ground_max = hi + Vec2::Constant(in.margin_m);
  if (!in.dem.empty()) {
    const io::Dem dem = io::load_dem(in.dem);
    stand_on_dem(s.prisms, dem.heights, in.dem);
    s.mesh = geometry::height_field_mesh(dem.heights);
    for (const auto& p : s.prisms) s.mesh.append(geometry::extrude_prism(p));
    s.ground = "the DEM " + in.dem;
  } else {
    s.mesh = geometry::extrude_scene(s.prisms, s.ground_min, s.ground_max, 0.0);
    s.ground = "a ground plane z = 0";
  }
  for (const auto& p : s.prisms) s.top_z_m = std::max(s.top_z_m, p.top_z_m());
  return s;
}

}  // namespace vantage::site
