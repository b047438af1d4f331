#include "vantage/io/mesh.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include "obj_reader.hpp"
#include "vantage/core/error.hpp"

namespace vantage::io {
namespace fs = std::filesystem;

void MeshLoadOptions::validate() const {
  if (!(scale > 0.0) || !std::isfinite(scale)) throw_usage_error("--scale must be a positive number");
}

namespace {

Eigen::Matrix4d to_eigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d e;
  e << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3, m.d4;
  return e;
}

struct Collector {
  const aiScene* scene;
  const MeshLoadOptions& options;
  const std::string& path;
  MeshLoadResult& out;

  Vec3 convert(const Eigen::Matrix4d& transform, const aiVector3D& v) const {
    const Eigen::Vector4d p = transform * Eigen::Vector4d(v.x, v.y, v.z, 1.0);
    Vec3 q(p.x(), p.y(), p.z());
    if (options.up == UpAxis::kY) q = Vec3(q.x(), -q.z(), q.y());
    return q * options.scale;
  }

  void visit(const aiNode* node, const Eigen::Matrix4d& parent) {
    const Eigen::Matrix4d transform = parent * to_eigen(node->mTransformation);
    for (unsigned k = 0; k < node->mNumMeshes; ++k) add_mesh(scene->mMeshes[node->mMeshes[k]], transform);
    for (unsigned c = 0; c < node->mNumChildren; ++c) visit(node->mChildren[c], transform);
  }

  void add_mesh(const aiMesh* mesh, const Eigen::Matrix4d& transform) {
    ++out.meshes;
    auto& m = out.mesh;
    const auto base = static_cast<std::uint32_t>(m.vertices.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const Vec3 p = convert(transform, mesh->mVertices[v]);
      if (!p.allFinite()) throw_input_error(path, 0, "vertex " + std::to_string(v) + " is NaN or infinite");
      m.vertices.push_back(p);
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) {
        ++out.non_triangles_dropped;
        continue;
      }
      const std::array<std::uint32_t, 3> t{base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]};
      // Zero-area triangles (real data has them) carry no surface and upset normals.
      const double a2 = geometry::twice_area(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]);
      if (!(a2 > 1e-12)) {
        ++out.degenerate_dropped;
        continue;
      }
      m.triangles.push_back(t);
    }
  }
};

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
    Vec3 q = options.up == UpAxis::kY ? Vec3(v.x(), -v.z(), v.y()) : v;
    m.vertices.push_back(q * options.scale);
  }
  m.triangles.reserve(raw.triangles.size());
  for (const auto& t : raw.triangles) {
    if (!(geometry::twice_area(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]) > 1e-12)) {
      ++result.degenerate_dropped;
      continue;
    }
    m.triangles.push_back(t);
  }
  if (m.triangles.empty()) throw_input_error(path, 0, "mesh has no triangles");
  return result;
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
  for (auto& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (ext == ".obj") return load_obj(path, options);

  Assimp::Importer importer;
  // Points and lines are split off and skipped (SortByPType); we drop degenerates ourselves to count them.
  const unsigned flags = aiProcess_Triangulate | aiProcess_SortByPType | aiProcess_JoinIdenticalVertices;
  const aiScene* scene = importer.ReadFile(path, flags);
  if (scene == nullptr) {
    std::string why = importer.GetErrorString();
    if (why.empty()) why = "assimp could not read it";
    throw_input_error(path, 0, "cannot load mesh: " + why);
  }
  MeshLoadResult result;
  if (scene->mRootNode != nullptr) {
    Collector collector{scene, options, path, result};
    collector.visit(scene->mRootNode, Eigen::Matrix4d::Identity());
  }
  if (result.mesh.triangles.empty()) throw_input_error(path, 0, "mesh has no triangles");
  return result;
}

}  // namespace vantage::io
