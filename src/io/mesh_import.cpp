#include "mesh_import.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>
#include <assimp/Importer.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <new>
#include <utility>
#include <vector>

#include "vantage/core/budget.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/isolated.hpp"
#include "vantage/core/process_memory.hpp"

namespace vantage::io::detail {
namespace fs = std::filesystem;

namespace {

Eigen::Matrix4d to_eigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d e;
  e << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3, m.d4;
  return e;
}

// Nodes visited at most: a scene graph with more is malformed (or a cycle), not a site model.
constexpr std::size_t kMaxNodes = 10'000'000;

// Walks assimp's result defensively: importers of valid files leave null children (RAW) and
// malformed files leave indices past the arrays, so every pointer and index is checked.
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

  // Iterative, not recursive: a file can nest nodes deeper than the stack.
  void visit(const aiNode* root) {
    std::vector<std::pair<const aiNode*, Eigen::Matrix4d>> stack{{root, Eigen::Matrix4d::Identity()}};
    std::size_t visited = 0;
    while (!stack.empty()) {
      const auto [node, parent] = stack.back();
      stack.pop_back();
      if (node == nullptr) continue;
      if (++visited > kMaxNodes) throw_input_error(path, 0, "scene graph has more than 10 million nodes (a cycle?)");
      const Eigen::Matrix4d transform = parent * to_eigen(node->mTransformation);
      if (!transform.allFinite()) throw_input_error(path, 0, "a node transform is NaN or infinite");
      if (node->mNumMeshes > 0 && node->mMeshes == nullptr) throw_input_error(path, 0, "a node's mesh list is missing");
      for (unsigned k = 0; k < node->mNumMeshes; ++k) {
        const unsigned index = node->mMeshes[k];
        if (index >= scene->mNumMeshes || scene->mMeshes == nullptr)
          throw_input_error(path, 0,
                            "a node refers to mesh " + std::to_string(index) + " of " + std::to_string(scene->mNumMeshes));
        if (scene->mMeshes[index] != nullptr) add_mesh(*scene->mMeshes[index], transform);
      }
      if (node->mNumChildren > 0 && node->mChildren != nullptr)
        for (unsigned c = node->mNumChildren; c-- > 0;) stack.emplace_back(node->mChildren[c], transform);
    }
  }

  void add_mesh(const aiMesh& mesh, const Eigen::Matrix4d& transform) {
    ++out.meshes;
    auto& m = out.mesh;
    if (mesh.mNumVertices > 0 && mesh.mVertices == nullptr) throw_input_error(path, 0, "a mesh has no vertex array");
    if (mesh.mNumFaces > 0 && mesh.mFaces == nullptr) throw_input_error(path, 0, "a mesh has no face array");
    if (m.vertices.size() + mesh.mNumVertices > std::numeric_limits<std::uint32_t>::max())
      throw_input_error(path, 0, "more than 4 billion vertices");
    const auto base = static_cast<std::uint32_t>(m.vertices.size());
    m.vertices.reserve(m.vertices.size() + mesh.mNumVertices);
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const Vec3 p = convert(transform, mesh.mVertices[v]);
      if (!p.allFinite()) throw_input_error(path, 0, "vertex " + std::to_string(v + 1) + " is NaN or infinite");
      m.vertices.push_back(p);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) {
        ++out.non_triangles_dropped;
        continue;
      }
      if (face.mIndices == nullptr) throw_input_error(path, 0, "face " + std::to_string(f + 1) + " has no index array");
      for (unsigned k = 0; k < 3; ++k)
        if (face.mIndices[k] >= mesh.mNumVertices)
          throw_input_error(path, 0,
                            "face " + std::to_string(f + 1) + " refers to vertex " + std::to_string(face.mIndices[k]) + " of " +
                                std::to_string(mesh.mNumVertices));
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

// The result travels from the import child as raw arrays.
struct WireHeader {
  std::uint64_t meshes, degenerate, non_triangles, vertices, triangles;
  std::uint64_t raw_vertices, raw_faces, raw_triangles;
};

std::string serialize(const ImportResult& in) {
  const MeshLoadResult& r = in.result;
  const WireHeader h{
      r.meshes,        r.degenerate_dropped, r.non_triangles_dropped, r.mesh.vertices.size(), r.mesh.triangles.size(),
      in.raw.vertices, in.raw.faces,         in.raw.triangles};
  std::string out(sizeof h + h.vertices * 3 * sizeof(double) + h.triangles * 3 * sizeof(std::uint32_t), '\0');
  char* p = out.data();
  std::memcpy(p, &h, sizeof h);
  p += sizeof h;
  for (const Vec3& v : r.mesh.vertices) {
    const double xyz[3] = {v.x(), v.y(), v.z()};
    std::memcpy(p, xyz, sizeof xyz);
    p += sizeof xyz;
  }
  for (const auto& t : r.mesh.triangles) {
    std::memcpy(p, t.data(), 3 * sizeof(std::uint32_t));
    p += 3 * sizeof(std::uint32_t);
  }
  return out;
}

ImportResult deserialize(const std::string& data, const std::string& path) {
  WireHeader h{};
  if (data.size() < sizeof h) throw Error(ErrorCategory::kInternal, path + ": mesh import returned a short result");
  std::memcpy(&h, data.data(), sizeof h);
  if (data.size() != sizeof h + h.vertices * 3 * sizeof(double) + h.triangles * 3 * sizeof(std::uint32_t))
    throw Error(ErrorCategory::kInternal, path + ": mesh import returned a truncated result");
  ImportResult out;
  out.raw = {h.raw_vertices, h.raw_faces, h.raw_triangles};
  MeshLoadResult& r = out.result;
  r.meshes = h.meshes;
  r.degenerate_dropped = h.degenerate;
  r.non_triangles_dropped = h.non_triangles;
  const char* p = data.data() + sizeof h;
  r.mesh.vertices.resize(h.vertices);
  for (auto& v : r.mesh.vertices) {
    double xyz[3];
    std::memcpy(xyz, p, sizeof xyz);
    p += sizeof xyz;
    v = Vec3(xyz[0], xyz[1], xyz[2]);
  }
  r.mesh.triangles.resize(h.triangles);
  for (auto& t : r.mesh.triangles) {
    std::memcpy(t.data(), p, 3 * sizeof(std::uint32_t));
    p += 3 * sizeof(std::uint32_t);
  }
  return out;
}

std::string mesh_name(const aiMesh& mesh, unsigned index) {
  const std::string name = mesh.mName.length > 0 ? std::string(mesh.mName.C_Str()) : std::string();
  return "mesh " + std::to_string(index + 1) + (name.empty() ? "" : " (\"" + printable_excerpt(name, 40) + "\")");
}

// assimp's SkeletonMeshBuilder draws the bones of a motion file (BVH, CSM, MD5 anim) as a mesh
// with this material: it is no surface.
bool is_skeleton_mesh(const aiScene& scene, const aiMesh& mesh) {
  if (scene.mMaterials == nullptr || mesh.mMaterialIndex >= scene.mNumMaterials || !scene.mMaterials[mesh.mMaterialIndex])
    return false;
  aiString name;
  return scene.mMaterials[mesh.mMaterialIndex]->Get(AI_MATKEY_NAME, name) == AI_SUCCESS &&
         std::strcmp(name.C_Str(), "SkeletonMaterial") == 0;
}

// What the importer returned before post-processing, and what post-processing would hide or
// refuse with a message naming no element: non-finite coordinates (JoinIdenticalVertices merges
// NaN vertices away), indices past the vertex array, a file that holds no surface at all.
ImportCounts scan_raw(const aiScene& scene, const std::string& path) {
  ImportCounts c;
  std::uint64_t points = 0, lines = 0, skeleton_meshes = 0;
  for (unsigned m = 0; m < scene.mNumMeshes && scene.mMeshes != nullptr; ++m) {
    const aiMesh* mesh = scene.mMeshes[m];
    if (mesh == nullptr) continue;
    if (scene.mNumAnimations > 0 && is_skeleton_mesh(scene, *mesh)) {
      ++skeleton_meshes;
      continue;
    }
    if (mesh->mNumVertices > 0 && mesh->mVertices == nullptr)
      throw_input_error(path, 0, mesh_name(*mesh, m) + " has no vertex array");
    if (mesh->mNumFaces > 0 && mesh->mFaces == nullptr) throw_input_error(path, 0, mesh_name(*mesh, m) + " has no face array");
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& p = mesh->mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw_input_error(path, 0, mesh_name(*mesh, m) + ": vertex " + std::to_string(v + 1) + " is NaN or infinite");
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices > 0 && face.mIndices == nullptr)
        throw_input_error(path, 0, mesh_name(*mesh, m) + ": face " + std::to_string(f + 1) + " has no index array");
      for (unsigned k = 0; k < face.mNumIndices; ++k)
        if (face.mIndices[k] >= mesh->mNumVertices)
          throw_input_error(path, 0,
                            mesh_name(*mesh, m) + ": face " + std::to_string(f + 1) + " refers to vertex " +
                                std::to_string(std::uint64_t(face.mIndices[k]) + 1) + " of " +
                                std::to_string(mesh->mNumVertices));
      points += face.mNumIndices == 1;
      lines += face.mNumIndices == 2;
      c.triangles += face.mNumIndices == 3;
    }
    c.vertices += mesh->mNumVertices;
    c.faces += mesh->mNumFaces;
  }
  const std::uint64_t surfaces = c.faces - points - lines;
  if (surfaces == 0 && scene.mNumAnimations > 0)
    throw_input_error(path, 0,
                      fmt::format("holds animation only ({} animation{}{}), no surface", scene.mNumAnimations,
                                  scene.mNumAnimations == 1 ? "" : "s", skeleton_meshes > 0 ? " and its skeleton" : ""));
  if (surfaces == 0 && lines > 0)
    throw_input_error(path, 0, fmt::format("holds only lines ({} segments), no faces: not a surface", lines));
  if (surfaces == 0 && lines == 0 && c.vertices == 0)
    throw_input_error(path, 0, "holds no mesh: nothing assimp read is a surface");
  if (surfaces == 0 && c.vertices > 0)
    throw_input_error(path, 0,
                      fmt::format("is a point cloud ({} points, no faces): not a surface; mesh it first (e.g. Poisson "
                                  "reconstruction in CloudCompare or MeshLab)",
                                  c.vertices));
  return c;
}

// Runs in the import child: the only place assimp's code runs.
ImportResult import_with_assimp(const std::string& path, const MeshLoadOptions& options) {
  Assimp::Importer importer;
  const auto refuse = [&](std::string why) {
    if (why.empty()) why = "assimp could not read it";
    // assimp turns the child's address-space limit into an error string: report it as memory.
    if (why.find("bad_alloc") != std::string::npos) throw std::bad_alloc();
    if (why.find("No suitable reader found") != std::string::npos) {
      const std::string ext = fs::path(path).extension().string();
      throw_input_error(path, 0,
                        "format not supported (" + printable_excerpt(ext.empty() ? "no extension" : ext, 16) +
                            "): none of assimp's readers recognises it");
    }
    throw_input_error(path, 0, "cannot load mesh: " + printable_excerpt(why));
  };
  // Read without post-processing first, so that what the importer returned can be counted and
  // checked before the steps below merge, split or drop anything.
  const aiScene* raw = importer.ReadFile(path, 0);
  if (raw == nullptr) refuse(importer.GetErrorString());
  ImportResult out;
  out.raw = scan_raw(*raw, path);
  // Points and lines are split off and skipped (SortByPType); we drop degenerates ourselves to
  // count them. ValidateDataStructure runs first and rejects indices past the arrays.
  const unsigned flags =
      aiProcess_ValidateDataStructure | aiProcess_Triangulate | aiProcess_SortByPType | aiProcess_JoinIdenticalVertices;
  const aiScene* scene = importer.ApplyPostProcessing(flags);
  if (scene == nullptr) refuse(importer.GetErrorString());
  if (scene->mRootNode != nullptr) {
    Collector collector{scene, options, path, out.result};
    collector.visit(scene->mRootNode);
  }
  return out;
}

// Zip (3MF, .zae, .ifczip) and gzip containers inflate: their import takes more per file byte.
bool is_compressed_container(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[4] = {0, 0, 0, 0};
  in.read(magic, 4);
  return (magic[0] == 'P' && magic[1] == 'K' && magic[2] == 3 && magic[3] == 4) ||
         (static_cast<unsigned char>(magic[0]) == 0x1f && static_cast<unsigned char>(magic[1]) == 0x8b);
}

}  // namespace

ImportResult import_isolated(const std::string& path, const MeshLoadOptions& options) {
  const double file_bytes = static_cast<double>(fs::file_size(path));
  // Found by make fuzz: a PLY with a corrupt property type ("flo+t") loops inside assimp 5.2.5.
  // Imports run at tens of MB/s, so 30 s + 2 s/MB is far beyond any honest file.
  double seconds = options.import_seconds;
  if (!(seconds > 0.0)) seconds = 30.0 + 2.0 * file_bytes / double(1 << 20);
  seconds = std::min(seconds, std::max(1.0, options.budget.seconds_left()));
  IsolationLimits limits{0, seconds, {}, options.budget};
  // A malformed file of a few hundred bytes can declare billions of elements: the import gets
  // memory in proportion to the file (0 = the budget left, which run_isolated works out).
  if (!options.budget.memory_given()) {
    const bool zipped = is_compressed_container(path);
    const double k = zipped ? kImportBytesPerZippedByte : kImportBytesPerFileByte;
    const double relative = std::max(kImportMinimumBytes, k * file_bytes);
    const double budget = static_cast<double>(options.budget.memory_bytes()), used = static_cast<double>(resident_memory_bytes());
    if (relative < budget - used) {
      limits.memory_bytes = static_cast<std::size_t>(relative);
      limits.memory_rule = fmt::format("the import limit for a {} {}file (the larger of 1 GB and {:.0f} x its size)",
                                       size_text(file_bytes), zipped ? "compressed " : "", k);
    }
  }
  return deserialize(run_isolated([&] { return serialize(import_with_assimp(path, options)); }, path, "assimp", limits), path);
}

}  // namespace vantage::io::detail
