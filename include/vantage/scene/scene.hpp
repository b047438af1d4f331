#pragma once
/// The ray-tracing scene: an Embree BVH over all loaded geometry. Geometry is given in the
/// input's (double) coordinates and stored in float relative to origin(), so that floats keep
/// centimetre precision on national-grid coordinates. Every query takes and returns input
/// coordinates, except the packet call, which works in the float frame.
/// Queries are const and thread-safe after commit().
#include <memory>
#include <optional>
#include <vector>

#include "vantage/core/budget.hpp"
#include "vantage/core/types.hpp"
#include "vantage/geometry/height_field.hpp"
#include "vantage/geometry/triangle_mesh.hpp"
#include "vantage/scene/ray_packet.hpp"

namespace vantage::scene {

class HeightFieldOccluder;  // scene/height_field_occluder.hpp: only its users pay for the header

struct Hit {
  Vec3 position;  ///< input coordinates
  Vec3 normal;    ///< unit geometric normal, turned to face the query's origin
  double distance = 0.0;
  std::uint32_t geometry = 0;   ///< index of the geometry in the order it was added
  std::uint32_t primitive = 0;  ///< triangle index within that geometry
};

class Scene {
 public:
  Scene();
  ~Scene();
  Scene(Scene&&) noexcept;
  Scene& operator=(Scene&&) noexcept;

  /// Adds a triangle mesh (taken by value: move it in). Before commit() only.
  void add_mesh(geometry::TriangleMesh mesh);
  /// Adds a DEM as Embree grid geometry (RTC_GEOMETRY_TYPE_GRID): tiles without nodata become
  /// grid primitives over one shared vertex buffer (12 bytes a sample, no index buffer); tiles
  /// with nodata become triangles for their complete cells only, so nodata is a hole.
  void add_height_field(geometry::HeightField field);
  /// Builds the BVH. Throws vantage::Error when the scene is empty, or when `budget` runs out
  /// (Embree's build is cancelled from its progress callback).
  void commit(const Budget& budget = {});

  /// Float-frame origin: input = origin + float-frame coordinates.
  const Vec3& origin() const;
  /// Bounds of all geometry, input coordinates.
  const Aabb3& bounds() const;
  /// Triangles of meshes plus two per complete DEM cell.
  std::size_t triangle_count() const;

  /// True when the open segment from `from` to `to` hits any geometry.
  bool occluded(const Vec3& from, const Vec3& to) const;
  /// Closest hit along origin + t·dir, t in (0, t_max]. `dir` need not be unit.
  std::optional<Hit> closest_hit(const Vec3& ray_origin, const Vec3& dir, double t_max = INFINITY) const;
  /// The highest surface under (x, y): a vertical ray from above the scene. Normal faces up.
  std::optional<Hit> top_surface(double x, double y) const;
  /// Top surface at many points (parallel). Writes z (NaN when no surface) and the up-facing unit
  /// normal per point. Arrays of size n. Checks `budget` once per 4096 queries.
  void top_surface_many(std::size_t n, const double* x, const double* y, double* z, float* nx, float* ny, float* nz,
                        const Budget& budget = {}) const;
  /// Distance from p to the nearest surface point, searched up to max_radius (returns
  /// max_radius when nothing is nearer). Exact for triangles (Embree point query).
  double clearance(const Vec3& p, double max_radius) const;

  /// Traces a packet of occlusion rays in the float frame; lanes with valid = -1 whose ray hits
  /// something get tfar = -inf. `coherent` sets Embree's COHERENT flag (rays from one camera).
  void occluded16(const PacketMask16& mask, RayPacket16& packet, bool coherent) const;

  /// When the scene is one DEM and nothing else (no meshes), the exact height-field occlusion
  /// test over that DEM (same surface as Embree's, see HeightFieldOccluder), built by commit();
  /// otherwise nullptr. Valid as long as the scene.
  const HeightFieldOccluder* height_field_occluder() const;

  /// Buildings on terrain: when the scene is one DEM and meshes, the height-field occlusion test
  /// over the DEM alone (terrain_occluder) and occluded16 over the meshes alone
  /// (occluded16_meshes, a second BVH of the same mesh geometry); a ray is occluded when either
  /// says so, exactly when occluded16 over the whole scene would. nullptr / not callable
  /// otherwise. Valid as long as the scene.
  const HeightFieldOccluder* terrain_occluder() const;
  void occluded16_meshes(const PacketMask16& mask, RayPacket16& packet, bool coherent) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vantage::scene
