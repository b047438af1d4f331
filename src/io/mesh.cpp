#include "vantage/io/mesh.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include "mesh_declared.hpp"
#include "mesh_import.hpp"
#include "obj_reader.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/isolated.hpp"

namespace vantage::io {
namespace fs = std::filesystem;

void MeshLoadOptions::validate() const {
  if (!(scale > 0.0) || !std::isfinite(scale)) throw_usage_error("`scale` must be a positive number");
}

namespace {

// OBJ goes through our double-precision reader; the same up/scale/degenerate rules apply.
MeshLoadResult load_obj(const std::string& path, const MeshLoadOptions& options) {
  detail::ObjReadStats stats;
  geometry::TriangleMesh raw = detail::read_obj(path, stats);
  MeshLoadResult result;
  result.meshes = std::max<std::size_t>(1, stats.objects);
  result.non_triangles_dropped = stats.non_triangles_dropped;
  auto& m = result.mesh;
  m.vertices.reserve(raw.vertices.size());
  for (const Vec3& v : raw.vertices) {
    const Vec3 q = (options.up == UpAxis::kY ? Vec3(v.x(), -v.z(), v.y()) : v) * options.scale;
    if (!q.allFinite()) throw_input_error(path, 0, "a vertex is infinite after `scale`");
    m.vertices.push_back(q);
  }
  m.triangles.reserve(raw.triangles.size());
  for (const auto& t : raw.triangles) {
    if (!(geometry::twice_area(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]) > 1e-12)) {
      ++result.degenerate_dropped;
      continue;
    }
    m.triangles.push_back(t);
  }
  return result;
}

// Earth-centred coordinates (3D Tiles, some photogrammetry exports) put every vertex about one
// Earth radius from the origin with z far from any terrain height: audited with z up they give
// nonsense. A projected CRS has |z| below 10 km.
void check_not_ecef(const geometry::TriangleMesh& mesh, const std::string& path) {
  if (mesh.vertices.empty()) return;
  const Aabb3 b = mesh.bounds();
  const Vec3 c = 0.5 * (b.min + b.max);
  const double r = c.norm();
  if (r > 6.30e6 && r < 6.42e6 && std::abs(c.z()) > 1.0e4 && (b.max - b.min).norm() < 1.0e5)
    throw_input_error(path, 0,
                      fmt::format("coordinates look Earth-centred (ECEF: {:.0f} km from the origin, z = {:.0f} km); "
                                  "convert the mesh to a projected CRS (e.g. UTM) with z up first",
                                  r / 1000.0, c.z() / 1000.0));
}

}  // namespace

MeshLoadResult load_mesh(const std::string& path, const MeshLoadOptions& options) {
  options.validate();
  std::error_code ec;
  if (!fs::exists(path, ec)) throw_io_error(path, "no such file");
  if (fs::is_directory(path, ec)) throw_io_error(path, "is a directory, not a mesh file");
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw_io_error(path, "cannot open for reading");
  }
  if (fs::file_size(path, ec) == 0) throw_input_error(path, 0, "file is empty");

  std::string ext = fs::path(path).extension().string();
  if (!ext.empty()) ext.erase(0, 1);
  for (auto& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  MeshLoadResult result;
  if (ext == "obj") {
    result = load_obj(path, options);
  } else {
    // Every format assimp reads: the import child bounds what a malformed file can do, and
    // what the file declares is checked before and compared after.
    const detail::Declared declared = detail::check_declared(path, options.budget);
    detail::ImportResult imported = detail::import_isolated(path, options);
    detail::compare_declared(declared, imported.raw, path);
    result = std::move(imported.result);
  }
  check_not_ecef(result.mesh, path);
  if (result.mesh.triangles.empty()) {
    std::string why;
    if (result.degenerate_dropped > 0)
      why = fmt::format(": all {} of its triangles are degenerate (zero area)", result.degenerate_dropped);
    if (result.non_triangles_dropped > 0)
      why += fmt::format("{} {} points or lines dropped", why.empty() ? ":" : ";", result.non_triangles_dropped);
    throw_input_error(path, 0, "mesh has no triangles" + why);
  }
  return result;
}

}  // namespace vantage::io
