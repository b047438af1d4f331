#pragma once
/// Wavefront OBJ output for meshes the project generates.
#include <string>

#include "vantage/geometry/triangle_mesh.hpp"

namespace vantage::io {

/// Writes `mesh` as OBJ (v / f lines, 1-based, millimetre precision), atomically.
/// `comment` lines are written as a '#' header.
void write_obj(const std::string& path, const geometry::TriangleMesh& mesh, const std::string& comment = {});

}  // namespace vantage::io
