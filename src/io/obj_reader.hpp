#pragma once
// A double-precision Wavefront OBJ reader. assimp (as built by Debian) parses OBJ into float32,
// which rounds national-grid coordinates such as RD New (x ≈ 85 000, y ≈ 447 000) to 3 cm and
// collapses small triangles; this reader keeps every digit.
#include <string>

#include "vantage/geometry/triangle_mesh.hpp"

namespace vantage::io::detail {

struct ObjReadStats {
  std::size_t objects = 0;
  std::size_t polygons = 0;
  std::size_t non_triangles_dropped = 0;  // points and lines
};

/// Reads v and f records (f in any of the v, v/vt, v//vn, v/vt/vn forms, negative indices
/// allowed); polygons are fan-triangulated. Throws vantage::Error naming file and line.
geometry::TriangleMesh read_obj(const std::string& path, ObjReadStats& stats);

}  // namespace vantage::io::detail
