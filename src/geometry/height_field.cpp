#include "vantage/geometry/height_field.hpp"

namespace vantage::geometry {

std::size_t HeightField::valid_count() const {
  std::size_t n = 0;
  for (float v : z) n += std::isnan(v) ? 0 : 1;
  return n;
}

Aabb3 HeightField::bounds() const {
  Aabb3 b;
  float lo = INFINITY, hi = -INFINITY;
  int i0 = nx, i1 = -1, j0 = ny, j1 = -1;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const float v = at(i, j);
      if (std::isnan(v)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      i0 = std::min(i0, i), i1 = std::max(i1, i), j0 = std::min(j0, j), j1 = std::max(j1, j);
    }
  if (i1 < 0) return b;
  b.extend(Vec3(x0 + i0 * dx, y0 + j0 * dy, lo));
  b.extend(Vec3(x0 + i1 * dx, y0 + j1 * dy, hi));
  return b;
}

}  // namespace vantage::geometry
