#pragma once
/// Mesh import through assimp: every mesh of the scene graph with its node transform applied,
/// triangulated, in double precision.
#include <string>

#include "vantage/core/budget.hpp"
#include "vantage/geometry/triangle_mesh.hpp"

namespace vantage::io {

enum class UpAxis { kZ, kY };

struct MeshLoadOptions {
  UpAxis up = UpAxis::kZ;  ///< kY rotates Y-up files (glTF) to Z-up: (x, y, z) → (x, -z, y)
  double scale = 1.0;      ///< multiplies every coordinate after the up rotation
  /// Wall-clock limit of the assimp import child, seconds; 0 = 30 s + 2 s per MB of file, and
  /// never past the run's --max-seconds. A malformed file can loop inside assimp for ever.
  double import_seconds = 0.0;
  Budget budget;  ///< the caller's: the import child never runs past its deadline
  void validate() const;
};

struct MeshLoadResult {
  geometry::TriangleMesh mesh;
  std::size_t meshes = 0;                 ///< assimp meshes read
  std::size_t degenerate_dropped = 0;     ///< zero-area triangles removed
  std::size_t non_triangles_dropped = 0;  ///< points and lines removed
};

/// Loads OBJ (vantage's own double-precision reader) or, through assimp in a child process,
/// every format assimp 5.2 reads (PLY, STL, glTF/GLB, DAE/.zae, FBX, 3DS, OFF, 3MF, X3D, DXF, AMF,
/// IFC, .x, AC3D, ASE, LightWave, Blender, B3D, MS3D, NFF, Ogre XML …), chosen by extension or,
/// without one, by content. The child's memory is max(1 GB, 64 × the file) (256 × for zip/gzip
/// containers) unless --max-memory is given; its time 30 s + 2 s/MB. Throws vantage::Error
/// (kInput/kIo) naming the file: missing/unreadable/empty file, a format no reader recognises,
/// animation only, a point cloud or lines without faces, a crash or runaway inside assimp,
/// declared counts the file or the budget cannot hold or that differ from what assimp read, no
/// triangles (saying how many were degenerate), NaN/Inf vertices, indices out of range,
/// meshopt/Draco-compressed glTF, Earth-centred (ECEF) coordinates. Cost: one fork plus the
/// import; O(file size) declaration checks; O(vertices + faces) validation and copy.
MeshLoadResult load_mesh(const std::string& path, const MeshLoadOptions& options = {});

}  // namespace vantage::io
