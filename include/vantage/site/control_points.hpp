#pragma once
/// Ground control points placed on the site (audit --gcps).
#include <string>
#include <vector>

#include "vantage/core/types.hpp"
#include "vantage/site/site.hpp"

namespace vantage::site {

struct PlacedControlPoint {
  std::string id;
  Vec3 position;                 ///< local frame
  Vec3 normal = Vec3::UnitZ();   ///< of the surface under it (the kernel's facing and incidence tests)
  bool z_from_surface = false;   ///< the file gave no z: the surface's height there
  double above_surface_m = 0.0;  ///< its z less the surface's height there (a GCP lies on the ground)
};

/// The points of `path` (io::read_control_points) in the site's local frame: as written (the
/// frame of --waypoints) or, with `crs` (an EPSG code, WKT or PROJ string; geographic CRSs in
/// longitude, latitude order), from that CRS through the site's georeference, their z then in
/// the input's vertical datum. A point without z lies on the surface. Throws kUsage for `crs`
/// without a georeference; kInput naming the file and row for a point outside the site's area
/// or with no surface under it.
std::vector<PlacedControlPoint> load_control_points(const std::string& path, const std::string& crs, const Site& site);

}  // namespace vantage::site
