#pragma once
/// Mesh import through assimp: every mesh of the scene graph with its node transform applied,
/// triangulated, in double precision.
#include <string>

#include "vantage/geometry/triangle_mesh.hpp"

namespace vantage::io {

enum class UpAxis { kZ, kY };

struct MeshLoadOptions {
  UpAxis up = UpAxis::kZ;  ///< kY rotates Y-up files (glTF) to Z-up: (x, y, z) → (x, -z, y)
  double scale = 1.0;      ///< multiplies every coordinate after the up rotation
  void validate() const;
};

struct MeshLoadResult {
  geometry::TriangleMesh mesh;
  std::size_t meshes = 0;               ///< assimp meshes read
  std::size_t degenerate_dropped = 0;   ///< zero-area triangles removed
  std::size_t non_triangles_dropped = 0;  ///< points and lines removed
};

/// Loads any format assimp reads (OBJ, PLY, STL, glTF/GLB, DAE, 3DS, FBX …).
/// Throws vantage::Error naming the file: missing/unreadable/empty file, unknown format, no
/// triangles, NaN/Inf vertices.
MeshLoadResult load_mesh(const std::string& path, const MeshLoadOptions& options = {});

}  // namespace vantage::io
