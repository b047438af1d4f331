#pragma once
// What a mesh file declares, read by vantage itself before assimp imports it: assimp silently
// clamps OFF indices, drops glTF triangles with a bad index, reads PLY `nan` as 0 and fills
// missing PLY faces, so the declaration is checked here and compared with what assimp returns.
#include <cstdint>
#include <optional>
#include <string>

#include "mesh_import.hpp"

namespace vantage::io::detail {

struct Declared {
  std::string format;                      ///< "PLY", "OFF", "STL", "glTF"; empty = nothing declared
  std::optional<std::uint64_t> vertices;   ///< OFF
  std::optional<std::uint64_t> faces;      ///< PLY, OFF, STL: faces of any number of corners
  std::optional<std::uint64_t> triangles;  ///< glTF: triangles of its triangle, strip and fan primitives
};

/// Reads the declaration of a PLY, OFF, STL or glTF/GLB file (by extension; PLY, OFF and GLB also
/// by content when the extension is missing) and refuses, naming the file and the line or
/// element, what it can tell without assimp: counts the data cannot hold, values that are not
/// numbers or not finite, indices out of range, OFF faces assimp would drop, glTF compression
/// assimp cannot decode (meshopt, Draco). Other formats: an empty Declared. Reads the file once,
/// O(size).
Declared check_declared(const std::string& path, const Budget& budget);

/// Refuses a result whose counts differ from the declaration ("OFF declares 5 faces; assimp read
/// 4"): the difference would be surface silently lost or made up. O(1).
void compare_declared(const Declared& declared, const ImportCounts& raw, const std::string& path);

}  // namespace vantage::io::detail
