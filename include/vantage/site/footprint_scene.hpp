#pragma once
/// `vantage mesh extrude`: a scene mesh from building footprints — prisms on a ground plane
/// z = 0 over an area, or standing on a DEM — for `audit --mesh` and the other commands.
#include <cstddef>
#include <string>
#include <vector>

#include "vantage/geometry/extrude.hpp"
#include "vantage/geometry/height_field.hpp"
#include "vantage/geometry/triangle_mesh.hpp"
#include "vantage/io/obstacles.hpp"

namespace vantage::site {

struct FootprintSceneInputs {
  std::string footprints;  ///< GeoJSON footprints with height / levels
  std::string area;        ///< optional GeoJSON area: the ground's extent (default: the footprints' bounds)
  std::string dem;         ///< optional DEM: the ground, with each prism on the lowest ground under it
  double margin_m = 10.0;  ///< the ground plane extends this far beyond the area
  double level_height_m = io::kDefaultLevelHeight_m;
  /// Throws a usage error for a negative or non-finite margin or level height.
  void validate() const;
};

struct FootprintScene {
  geometry::TriangleMesh mesh;
  std::vector<geometry::Prism> prisms;
  Vec2 ground_min = Vec2::Zero(), ground_max = Vec2::Zero();  ///< the ground plane (without a DEM)
  std::size_t outside_area = 0;                               ///< footprints not inside --area
  double top_z_m = 0.0;                                       ///< the highest roof
  std::string ground;                                         ///< "a ground plane z = 0" or "the DEM <file>"
};

/// Reads the inputs and builds the mesh. Throws vantage::Error naming the file (a malformed
/// footprint or area, a footprint off the DEM).
FootprintScene build_footprint_scene(const FootprintSceneInputs& inputs);

/// Sets each prism's base to the lowest DEM height under its footprint (so that its walls reach
/// the ground on every side). Throws kInput naming the prism and `dem_path` when one lies off it.
void stand_on_dem(std::vector<geometry::Prism>& prisms, const geometry::HeightField& dem, const std::string& dem_path);

}  // namespace vantage::site
