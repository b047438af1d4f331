#pragma once
/// The 3D surface target (--target surface): area-weighted samples on every triangle of the
/// mesh — roofs, walls, the ground under overhangs — each with the normal of its triangle, for
/// oblique cameras that see what a top-surface raster cannot hold.
#include <cstdint>
#include <optional>

#include "vantage/coverage/target.hpp"
#include "vantage/geometry/polygon.hpp"
#include "vantage/geometry/triangle_mesh.hpp"
#include "vantage/scene/scene.hpp"
#include "vantage/site/site.hpp"

namespace vantage::coverage {

struct SurfaceSamplingOptions {
  double resolution_m = 0.0;                   ///< sample spacing; 0 = default_resolution() of the mesh area
  std::uint64_t seed = 1;                      ///< the jitter of the stratified samples
  std::optional<geometry::MultiPolygon> area;  ///< only triangles whose centroid lies inside
  std::size_t max_samples = 20'000'000;        ///< refuse finer sampling (memory guard)
  /// Samples whose normal is within 60° of horizontal (|n_z| < 0.5) are facades; the others are
  /// roofs when at least this far above the lowest surface under them, else ground.
  double roof_min_height_m = 2.0;
};

/// Samples every triangle of `mesh` (triangle t gets m² samples, m = ceil(sqrt(area_t) / r): its
/// m² congruent sub-triangles each hold one uniform random point, with area_t / m² each, so the
/// sample areas sum to the mesh area). Normals follow the triangles' winding (counter-clockwise
/// seen from the open side). `scene` (holding the mesh) gives the height above the ground for
/// the classes. A triangle facing down onto a surface less than 10 cm below it, or lying within
/// 10 cm of the scene's bottom with nothing below (the floor of a closed building on the
/// ground), is not sampled: no camera can see it. Deterministic for a seed on any thread count. O(samples). Throws a usage error
/// naming --resolution for a non-positive value or too many samples, and kInput when no
/// triangle lies in the area.
Target build_surface_target(const scene::Scene& scene, const geometry::TriangleMesh& mesh, const SurfaceSamplingOptions& options);

/// build_surface_target on a site's mesh (its meshes, prisms and flat ground; a DEM is not
/// sampled) with its area and --resolution. Throws a usage error when the site has no mesh.
Target build_site_surface_target(const site::Site& site, std::uint64_t seed = 1);

/// Per mesh triangle, the first of its samples (size target.faces + 1; a triangle's samples are
/// contiguous, in the order build_surface_target makes them). O(samples).
std::vector<std::uint64_t> surface_face_offsets(const Target& target);

/// The sample of triangle `face` whose stratum holds the point with barycentric coordinates
/// (b1, b2) (weights of the triangle's second and third vertex); -1 when the triangle has no
/// samples. O(1).
std::int64_t surface_sample_of(const std::vector<std::uint64_t>& face_offsets, std::uint32_t face, double b1, double b2);

/// The name of a class in coverage.json ("ground", "roof", "facade").
const char* surface_class_name(SurfaceClass c);

}  // namespace vantage::coverage
