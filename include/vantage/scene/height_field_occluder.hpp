#pragma once
/// Exact line of sight over one DEM without a BVH: a segment is walked cell by cell over the
/// grid (a 2D DDA) and tested against the very triangles Embree's grid geometry intersects
/// (the same float-frame vertices, each cell split along its (i+1, j)–(i, j+1) diagonal, see
/// Scene::add_height_field). A pyramid of block maxima (blocks of 2^L × 2^L cells) skips runs of
/// cells the segment passes above, and the walk stops once the rest of the segment is above the
/// DEM's highest vertex. Rays from a terrain sample up to a camera leave the terrain's height
/// range after a few cells, which is why this beats a general BVH on height fields.
#include <cstddef>
#include <vector>

#include "vantage/core/types.hpp"
#include "vantage/geometry/height_field.hpp"
#include "vantage/scene/ray_packet.hpp"

namespace vantage::scene {

class HeightFieldOccluder {
 public:
  /// Builds the max pyramid of `field` in the float frame of `origin` (Scene::origin()): vertex
  /// (i, j) is at float(x0 + i·dx − origin.x), float(y0 + j·dy − origin.y),
  /// float(z(i, j) − origin.z), as Embree stores it. Nodata cells (any NaN corner) have no
  /// surface. `field` is referenced, not copied: it must outlive the occluder. O(cells) time,
  /// about 1/3 of a float per cell of memory. Throws vantage::Error when the field has fewer
  /// than 2 × 2 samples.
  HeightFieldOccluder(const geometry::HeightField& field, const Vec3& origin);

  /// True when the segment org + t·dir, t ∈ [t0, t1] (float frame, metres) crosses or touches
  /// the surface raised by `margin_m` (m, may be negative): margin 0 is occlusion as Embree
  /// sees it (a segment wholly under the surface crosses nothing). Evaluated in double on the
  /// float vertices, no epsilon; cost O(cells crossed) at worst, a few pyramid steps typically.
  /// Thread-safe.
  bool occluded(const Vec3& org, const Vec3& dir, double t0, double t1, double margin_m = 0.0) const;

  /// Occlusion for a packet, as Scene::occluded16 but without Embree: lanes with valid = -1
  /// whose segment org + t·dir, t ∈ [tnear, tfar], meets the surface get tfar = -inf.
  /// Thread-safe.
  void occluded16(const PacketMask16& mask, RayPacket16& packet) const;

  /// The least vertical clearance of the segment over the surface, m (negative: under it);
  /// +inf when no part of the segment is over the DEM. Walks every cell crossed (no pyramid):
  /// for diagnostics (grazing rays), not for the hot path.
  double min_clearance(const Vec3& org, const Vec3& dir, double t0, double t1) const;

  /// Bytes of the pyramid and the vertex coordinate tables.
  std::size_t memory_bytes() const;

 private:
  template <bool kMin>
  double walk(const Vec3& org, const Vec3& dir, double t0, double t1, double margin_m) const;
  int locate_x(double x) const;
  int locate_y(double y) const;
  double vz(int i, int j) const;

  const geometry::HeightField* field_;
  double oz_ = 0.0;                        // origin.z: float-frame z = float(z − oz_)
  int ncx_ = 0, ncy_ = 0;                  // cells
  double inv_dx_ = 1.0, inv_dy_ = 1.0;
  std::vector<double> xs_, ys_;            // float-frame vertex coordinates (float values)
  double zmax_ = 0.0;                      // highest valid vertex, float frame
  std::vector<std::vector<float>> level_;  // level_[L − 1]: max over blocks of 2^L × 2^L cells
  std::vector<int> level_w_;               // blocks per row of level L (index L − 1)
};

}  // namespace vantage::scene
