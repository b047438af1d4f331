#pragma once
/// Exact line of sight over one DEM without a BVH: a segment is walked cell by cell over the
/// grid (a 2D DDA) and tested against the very triangles Embree's grid geometry intersects
/// (the same float-frame vertices, each cell split along its (i+1, j)–(i, j+1) diagonal, see
/// Scene::add_height_field). A pyramid of block maxima (blocks of 2^L × 2^L cells, each dilated
/// by its 3 × 3 neighbourhood) skips runs of cells the segment passes above, at least one cell
/// per skip, and the walk stops once the rest of the segment is above the DEM's highest vertex.
/// A second pyramid of the steepest triangle gradient lets a segment that is above the surface
/// and rises faster than the terrain around it skip on that bound alone (the gap can only grow).
/// Rays from a terrain sample up to a camera leave the terrain's height range after a few
/// cells, which is why this beats a general BVH on height fields.
#include <cstddef>
#include <vector>

#include "vantage/core/types.hpp"
#include "vantage/geometry/height_field.hpp"
#include "vantage/scene/ray_packet.hpp"

namespace vantage::scene {

class HeightFieldOccluder {
 public:
  /// Builds the max and slope pyramids of `field` in the float frame of `origin`
  /// (Scene::origin()): vertex (i, j) is at float(x0 + i·dx − origin.x), float(y0 + j·dy −
  /// origin.y), float(z(i, j) − origin.z), as Embree stores it. Nodata cells (any NaN corner)
  /// have no surface. The float-frame heights are copied (the walk reads them, not `field`).
  /// O(cells) time; memory about 1 2/3 floats per cell (the heights and the two dilated
  /// pyramids). Throws vantage::Error when the field has fewer than 2 × 2 samples.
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

  /// The surface height at (x, y) (float frame), on the cell's triangle as the walk sees it;
  /// NaN off the grid or over a nodata cell.
  double height_at(double x, double y) const;

  /// A gap this small is not taken as "above the surface" by the slope bounds: far above the
  /// rounding of a gap, far below anything an audit resolves.
  static constexpr double kAboveM = 1e-6;

  /// An upper bound of the terrain's slope |∇z| (rise per horizontal metre) under any segment
  /// that stays inside the box [xlo, xhi] × [ylo, yhi] (float frame), with a relative margin
  /// (1e-6) above the rounding of float arithmetic; +inf when the box is not wholly over the
  /// grid or holds a nodata cell. A segment that starts more than kAboveM above the surface,
  /// stays in the box and rises faster than this cannot meet the surface (the gap only grows).
  float slope_bound_box(double xlo, double ylo, double xhi, double yhi) const;

  /// The least vertical clearance of the segment over the surface, m (negative: under it);
  /// +inf when no part of the segment is over the DEM. Walks every cell crossed (no pyramid):
  /// for diagnostics (grazing rays), not for the hot path.
  double min_clearance(const Vec3& org, const Vec3& dir, double t0, double t1) const;

  /// What the walk of occluded() did for one segment (margin 0): its answer, the pyramid skips,
  /// the cells it stepped into one by one, and how many of those needed the exact triangle test
  /// (the others were cleared by their corners). For benchmarks and tests.
  struct WalkSteps {
    bool occluded = false;
    int skips = 0, cells = 0, exact_tests = 0;
  };
  WalkSteps walk_steps(const Vec3& org, const Vec3& dir, double t0, double t1) const;

  /// Cells of the grid.
  std::size_t cells() const { return static_cast<std::size_t>(ncx_) * static_cast<std::size_t>(ncy_); }

  /// Bytes of the heights, the pyramids and the vertex coordinate tables.
  std::size_t memory_bytes() const;

 private:
  template <class Count>
  bool walk(const Vec3& o, const Vec3& d, double t0, double t1, double margin_m, Count& count) const;
  double gap_at(int i, int j, const double (&z)[4], const Vec3& o, const Vec3& d, double oz, double dz, double t) const;
  bool cell_gaps(int i, int j, const double (&z)[4], const Vec3& o, const Vec3& d, double oz, double dz, double t, double te,
                 double& lo, double& hi, double& ge) const;
  float cell_slope(int i, int j, double a, double b, double c, double d) const;
  float slope_bound(int i0, int i1, int j0, int j1) const;
  static std::vector<std::vector<float>> dilated_pyramid(std::vector<float> l1, int w, int h, std::vector<int>& widths);
  struct Steps {
    int sx = 0, sy = 0;           // signs of dir.x, dir.y
    double inv_x = 0, inv_y = 0;  // their inverses (0 when the sign is 0)
  };
  bool clip(const Vec3& o, const Vec3& d, double& t0, double& t1, Steps& st) const;
  int locate_x(double x) const;
  int locate_y(double y) const;
  double vz(int i, int j) const;

  double oz_ = 0.0;        // origin.z: float-frame z = float(z − oz_)
  int ncx_ = 0, ncy_ = 0;  // cells
  double inv_dx_ = 1.0, inv_dy_ = 1.0;
  int guess_slack_ = 1;                      // cells between the spacing's guess of a cell and the table's, at most
  std::vector<double> xs_, ys_;              // float-frame vertex coordinates (float values)
  std::vector<double> inv_w_, inv_h_;        // 1 / cell width, height on those vertices
  std::vector<float> zf_;                    // float-frame vertex heights, NaN for nodata
  double zmax_ = 0.0;                        // highest valid vertex, float frame
  std::vector<int> level_w_;                 // blocks per row of level L (index L − 1); L = 1: 2 × 2 cells
  std::vector<std::vector<float>> dilated_;  // dilated_[L − 1]: max over the 3 × 3 blocks of level L around each
  std::vector<std::vector<float>> slope_;    // the same for the steepest triangle gradient |∇z| (+inf over holes)
};

}  // namespace vantage::scene
