#pragma once
/// The site: everything a command stands on, loaded once and the same way for every command —
/// the surface (meshes, a DEM, prism obstacles, or the flat ground z = 0), its georeference, the
/// area of interest in the local frame, and the raster the coverage is sampled on. Commands
/// (audit, optimize, plan …) never build scenes themselves: they call load_site.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "vantage/core/types.hpp"
#include "vantage/geometry/extrude.hpp"
#include "vantage/geometry/polygon.hpp"
#include "vantage/io/dem.hpp"
#include "vantage/io/georeference.hpp"
#include "vantage/io/obstacles.hpp"
#include "vantage/io/plan_resolve.hpp"
#include "vantage/scene/scene.hpp"

namespace vantage::site {

/// What the user gave for the site (the CLI binds its options here; all optional).
struct SiteInputs {
  std::vector<std::string> meshes;  ///< files assimp reads (OBJ by vantage's own double reader)
  std::string dem;                  ///< a raster GDAL reads; with meshes: buildings on terrain
  std::string up = "z";             ///< up axis of the mesh files: "z" or "y"
  double scale = 1.0;               ///< factor on mesh coordinates
  std::string obstacles;            ///< GeoJSON footprints with height/levels, extruded as prisms
  double level_height_m = io::kDefaultLevelHeight_m;
  double ground_margin_m = 10.0;       ///< without meshes or DEM: the ground plane extends this far beyond the area
  std::string crs;                     ///< CRS of the local coordinates (EPSG:…, WKT, PROJ); empty = sidecar / DEM
  std::vector<double> origin;          ///< where local (0,0,0) lies in `crs`: E,N[,U]
  std::string area;                    ///< GeoJSON area of interest (empty = the surface's XY bounds)
  std::string area_crs;                ///< CRS of `area`'s coordinates ("local" = the input's)
  std::optional<double> resolution_m;  ///< target sample spacing (unset = the DEM's cells, else a default)
  /// The budget of loading (the import children, the scene build), kept as Site::budget.
  Budget budget;

  /// Throws a usage error naming the option: no surface and no area, a non-positive scale or
  /// resolution, a negative ground margin or level height, --origin without --crs, --area-crs
  /// without --area.
  void validate() const;
};

/// The DEM's cells used as the coverage raster (square cells, no --resolution given).
struct SampleGrid {
  double x0 = 0.0, y0 = 0.0;  ///< south-west corner, local frame
  double cell_m = 1.0;
  int nx = 0, ny = 0;
};

/// A loaded site. Move-only (it owns the Embree scene).
struct Site {
  scene::Scene scene;                      ///< committed
  std::optional<io::Dem> dem;              ///< the DEM's metadata (its heights moved into the scene)
  std::optional<io::Georeference> georef;  ///< --crs/--origin, else the first mesh's sidecar, else the DEM's CRS
  geometry::MultiPolygon area;             ///< area of interest, local frame (never empty)
  bool area_given = false;                 ///< false: the surface's XY bounds (or the DEM's extent)
  std::vector<geometry::Prism> obstacles;  ///< prisms from SiteInputs::obstacles, standing on their base
  std::optional<double> resolution_m;      ///< as given
  std::optional<SampleGrid> grid;          ///< the raster to sample on, when it is fixed by the DEM
  std::vector<std::string> inputs;         ///< every surface file, in load order
  std::string label;                       ///< short name for titles ("rainier.tif + city.obj")
  bool terrain = false;                    ///< a mesh, a DEM or prisms: heatmaps draw a hillshade under the colours
  bool flat_ground = false;                ///< no mesh or DEM: the ground is the plane z = 0
  std::size_t triangles = 0;
  std::size_t degenerate_dropped = 0;
  /// Every triangle of the meshes, prisms and flat ground (not the DEM), input coordinates, in
  /// scene order: primitive p of the scene's mesh geometry g (Hit::geometry) is triangle
  /// mesh_first_face[g] + p. The --target surface samples and coverage.ply's faces.
  geometry::TriangleMesh mesh;
  std::vector<std::uint32_t> mesh_first_face;
  std::vector<std::string> log;       ///< one line per loaded input and assumption, for a verbose CLI
  std::vector<std::string> warnings;  ///< problems that do not stop the run (obstacles outside the area …)
  /// The budget the site was loaded under (SiteInputs::budget): the target sampling of the site
  /// (coverage::site_sampling) checks it too.
  Budget budget;

  /// The georeference or nullptr.
  const io::Georeference* georeference() const { return georef ? &*georef : nullptr; }
  /// Height of the top surface under local (x, y) (nullopt off the surface). Holds a reference
  /// to this site's scene: the site must outlive it.
  io::SurfaceQuery surface_query() const;
};

/// Loads and commits the site. Throws vantage::Error naming the file (unreadable or malformed
/// input, an obstacle off the DEM, an area that misses the surface) or the option (usage).
Site load_site(const SiteInputs& inputs);

}  // namespace vantage::site
