#pragma once
/// The target of a coverage computation: surface samples with normals and area weights.
/// By default a 2.5D XY raster: cell (i, j) has its centre at (x0 + (i+0.5)·r, y0 + (j+0.5)·r), and
/// its sample is the highest surface under that centre (the top-surface query).
#include <cstdint>
#include <vector>

#include "vantage/core/types.hpp"

namespace vantage::coverage {

/// What a raster cell holds.
enum class CellState : std::uint8_t {
  kOutside = 0,    ///< outside the area of interest
  kNoSurface = 1,  ///< inside the area but no surface under it (a gap, nodata): not a target
  kTarget = 2,     ///< holds one target sample
};

/// What a 3D surface sample lies on (--target surface): by its normal, and by its height above
/// the lowest surface under it.
enum class SurfaceClass : std::uint8_t { kGround = 0, kRoof = 1, kFacade = 2 };

/// Structure-of-arrays target. Positions in the input's coordinates (metres); normals unit length.
struct Target {
  // Raster description (nx = ny = 0 for a target of free samples, e.g. facades or tests).
  double x0 = 0.0, y0 = 0.0;  ///< corner (min x, min y) of the area's bounding box
  double resolution_m = 0.0;  ///< cell size r
  int nx = 0, ny = 0;
  /// A band of a larger raster (a tile of a tiled audit): its rows are rows row0 … row0 + ny − 1
  /// of the raster whose south-west corner is (x0, y0), so that its cell centres are the same
  /// doubles as the whole raster's. 0 for a whole raster.
  int row0 = 0;
  std::vector<CellState> cell_state;      ///< nx·ny, index j·nx + i
  std::vector<std::int32_t> cell_sample;  ///< nx·ny sample index or -1

  // Samples.
  std::vector<double> x, y, z;
  std::vector<float> nx_, ny_, nz_;  ///< surface normal (faces the open side)
  std::vector<float> area_m2;        ///< area weight of the sample
  std::vector<std::int32_t> cell;    ///< raster cell index of the sample or -1
  // 3D surface targets only (empty for a raster): the mesh triangle and the class of each sample.
  std::vector<std::uint32_t> face;
  std::vector<SurfaceClass> surface_class;
  std::size_t faces = 0;  ///< triangles of the sampled mesh (coverage.ply's faces)

  std::size_t size() const { return x.size(); }
  bool is_raster() const { return nx > 0 && ny > 0; }
  bool is_surface() const { return !face.empty(); }
  double total_area_m2() const;
  /// Appends a free sample (not tied to a raster cell).
  void add_sample(const Vec3& p, const Vec3& normal, double area_m2);
  /// Cell centre of raster cell (i, j).
  Vec2 cell_centre(int i, int j) const { return {x0 + (i + 0.5) * resolution_m, y0 + (row0 + j + 0.5) * resolution_m}; }
  /// South edge of this raster's first row (y0 for a whole raster).
  double band_y0() const { return y0 + row0 * resolution_m; }
};

}  // namespace vantage::coverage
