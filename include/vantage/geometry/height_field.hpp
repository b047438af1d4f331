#pragma once
/// A regular height grid (a DEM): z(i, j) at the point (x0 + i·dx, y0 + j·dy), row j = 0 in the
/// south. NaN marks nodata (no surface there).
#include <cmath>
#include <vector>

#include "vantage/core/types.hpp"

namespace vantage::geometry {

struct HeightField {
  double x0 = 0.0, y0 = 0.0;  ///< position of sample (0, 0): the centre of the south-west DEM cell
  double dx = 1.0, dy = 1.0;  ///< spacing (m), both positive
  int nx = 0, ny = 0;
  std::vector<float> z;  ///< nx·ny heights, index j·nx + i; NaN = nodata

  float at(int i, int j) const { return z[static_cast<std::size_t>(j) * nx + i]; }
  bool valid(int i, int j) const { return !std::isnan(at(i, j)); }
  Vec3 point(int i, int j) const { return {x0 + i * dx, y0 + j * dy, static_cast<double>(at(i, j))}; }
  std::size_t valid_count() const;
  /// Bounds of the valid samples.
  Aabb3 bounds() const;
};

}  // namespace vantage::geometry
