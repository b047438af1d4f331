// What a mesh file declares against what assimp returns (issue 33): nothing lost or made up in
// silence, NaN/Inf and indices out of range refused with the element, memory bounded by the
// file, and the messages for files that hold no surface.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>

#include "support/mesh_files.hpp"
#include "support/scenes.hpp"
#include "vantage/core/budget.hpp"
#include "vantage/core/error.hpp"
#include "vantage/io/mesh.hpp"

using namespace vantage;
using vantage::testing::temp_dir;
using vantage::testing::mesh_load_error;
using vantage::testing::write_bytes;

namespace {

#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << (text)

std::string base64(const std::string& in) {
  static const char* tbl = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < in.size(); i += 3) {
    unsigned v = static_cast<unsigned char>(in[i]) << 16;
    if (i + 1 < in.size()) v |= static_cast<unsigned char>(in[i + 1]) << 8;
    if (i + 2 < in.size()) v |= static_cast<unsigned char>(in[i + 2]);
    out += tbl[(v >> 18) & 63], out += tbl[(v >> 12) & 63];
    out += i + 1 < in.size() ? tbl[(v >> 6) & 63] : '=';
    out += i + 2 < in.size() ? tbl[v & 63] : '=';
  }
  return out;
}

// A glTF of one indexed triangle primitive (or two), positions and 16-bit indices in a data URI.
std::string gltf(const std::vector<float>& pos, const std::vector<std::uint16_t>& idx, const std::string& extra = "") {
  std::string buf(reinterpret_cast<const char*>(pos.data()), pos.size() * 4);
  const std::size_t pos_bytes = buf.size();
  buf.append(reinterpret_cast<const char*>(idx.data()), idx.size() * 2);
  return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)" + extra +
         R"("meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],
      "accessors":[{"bufferView":0,"componentType":5126,"count":)" + std::to_string(pos.size() / 3) +
         R"(,"type":"VEC3"},
                   {"bufferView":1,"componentType":5123,"count":)" + std::to_string(idx.size()) +
         R"(,"type":"SCALAR"}],
      "bufferViews":[{"buffer":0,"byteLength":)" + std::to_string(pos_bytes) +
         R"(},{"buffer":0,"byteOffset":)" + std::to_string(pos_bytes) + R"(,"byteLength":)" + std::to_string(idx.size() * 2) +
         R"(}],
      "buffers":[{"byteLength":)" + std::to_string(buf.size()) + R"(,"uri":"data:application/octet-stream;base64,)" +
         base64(buf) + R"("}]})";
}

const std::vector<float> kTwoTriangles = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
}  // namespace

TEST(MeshDeclared, GltfNanVertexAndIndexOutOfRangeAreNamed) {
  const auto dir = temp_dir("mesh_declared_gltf");
  ASSERT_EQ(io::load_mesh(write_bytes(dir, "ok.gltf", gltf(kTwoTriangles, {0, 1, 2, 0, 2, 3}))).mesh.triangle_count(), 2u);
  // assimp 5.2.5 merges the NaN vertex away (JoinIdenticalVertices) and drops the triangle with
  // index 9 before any check of ours saw them: the audit then reported half the surface.
  auto nan = kTwoTriangles;
  nan[7] = std::numeric_limits<float>::quiet_NaN();
  const auto n = mesh_load_error(write_bytes(dir, "nan.gltf", gltf(nan, {0, 1, 2, 0, 2, 3})));
  EXPECT_HAS(n, "mesh 0 primitive 0: POSITION vertex 2 (accessor 0) is NaN or infinite");
  auto inf = kTwoTriangles;
  inf[0] = std::numeric_limits<float>::infinity();
  EXPECT_HAS(mesh_load_error(write_bytes(dir, "inf.gltf", gltf(inf, {0, 1, 2, 0, 2, 3}))), "vertex 0 (accessor 0) is NaN or infinite");
  const auto i = mesh_load_error(write_bytes(dir, "idx.gltf", gltf(kTwoTriangles, {0, 1, 2, 0, 2, 9})));
  EXPECT_HAS(i, "mesh 0 primitive 0: index 5 (accessor 1) is 9, out of range of its 4 vertices");
}

TEST(MeshDeclared, GltfCompressionAssimpCannotDecodeIsNamed) {
  const auto dir = temp_dir("mesh_declared_meshopt");
  for (const char* ext : {"EXT_meshopt_compression", "KHR_meshopt_compression", "KHR_draco_mesh_compression"}) {
    const std::string decl = std::string(R"("extensionsUsed":[")") + ext + R"("],"extensionsRequired":[")" + ext + R"("],)";
    const auto m = mesh_load_error(write_bytes(dir, std::string(ext) + ".gltf", gltf(kTwoTriangles, {0, 1, 2, 0, 2, 3}, decl)));
    EXPECT_HAS(m, std::string("is compressed with ") + ext);
    EXPECT_HAS(m, "decompress it first");
  }
  // Used but not required: the file carries uncompressed data, which is read.
  const std::string used = R"("extensionsUsed":["EXT_meshopt_compression"],)";
  EXPECT_EQ(io::load_mesh(write_bytes(dir, "fallback.gltf", gltf(kTwoTriangles, {0, 1, 2, 0, 2, 3}, used))).mesh.triangle_count(),
            2u);
}

TEST(MeshDeclared, OffIndicesCornersAndCountsAssimpWouldBendAreRefused) {
  const auto dir = temp_dir("mesh_declared_off");
  const std::string head = "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n";
  ASSERT_EQ(io::load_mesh(write_bytes(dir, "ok.off", head + "3 0 1 2\n3 0 2 3\n")).mesh.triangle_count(), 2u);
  // assimp clamps index 7 to the last vertex: a different triangle, silently.
  EXPECT_HAS(mesh_load_error(write_bytes(dir, "idx.off", head + "3 0 1 2\n3 0 2 7\n")), "idx.off:8: face 2 refers to vertex '7' (0-based) of 4");
  // assimp drops a face of 0 (or more than 9) corners and lowers the count.
  EXPECT_HAS(mesh_load_error(write_bytes(dir, "zero.off", head + "3 0 1 2\n0\n")), "zero.off:8: face 2 has 0 corners");
  // Vertex lines missing: assimp reads the face lines as vertices.
  EXPECT_HAS(mesh_load_error(write_bytes(dir, "short.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n3 0 1 2\n")), "face");
  EXPECT_HAS(mesh_load_error(write_bytes(dir, "few.off", head + "3 0 1 2\n")), "OFF declares 2 faces, the file has 1");
  EXPECT_HAS(mesh_load_error(write_bytes(dir, "nan.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n")),
             "nan.off:4: vertex 2 is NaN or infinite");
  // The 309-byte OFF of the issue grew to 10–15 GB inside assimp: now refused by its declaration.
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_HAS(mesh_load_error(write_bytes(dir, "huge.off", "OFF\n3 1000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")),
             "OFF declares 3 vertices and 1000000000 faces, more than its");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);  // hang guard
}

TEST(MeshDeclared, PlyAndStlCountsAreCompared) {
  const auto dir = temp_dir("mesh_declared_ply");
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                           "element face 2\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n1 1 0\n";
  // Two faces declared, one written: assimp 5.2.5 makes up the second.
  EXPECT_HAS(mesh_load_error(write_bytes(dir, "short.ply", head + "3 0 1 2\n")),
             "PLY declares 5 elements (one per line in ASCII) but its body has 4 lines");
  // A point cloud (vertices, no faces) is no surface.
  const auto pc = mesh_load_error(write_bytes(
      dir, "cloud.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                        "end_header\n0 0 0\n1 0 0\n0 1 0\n"));
  EXPECT_HAS(pc, "is a point cloud (3 points, no faces): not a surface");
  // Binary STL: 84 bytes and 50 per declared triangle.
  std::string stl(80, ' ');
  const std::uint32_t n = 3;
  stl.append(reinterpret_cast<const char*>(&n), 4);
  const float tri[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0};
  for (int k = 0; k < 2; ++k) stl.append(reinterpret_cast<const char*>(tri), sizeof tri).append(2, '\0');
  EXPECT_HAS(mesh_load_error(write_bytes(dir, "cut.stl", stl)), "binary STL declares 3 triangles (234 bytes) but the file has 184 bytes");
  // A NaN corner in a binary STL: refused naming the mesh and the vertex, before any merging.
  std::string nan_stl(80, ' ');
  const std::uint32_t one = 1;
  nan_stl.append(reinterpret_cast<const char*>(&one), 4);
  float bad[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0};
  bad[7] = std::numeric_limits<float>::quiet_NaN();
  nan_stl.append(reinterpret_cast<const char*>(bad), sizeof bad).append(2, '\0');
  EXPECT_HAS(mesh_load_error(write_bytes(dir, "nan.stl", nan_stl)), "vertex 2 is NaN or infinite");
}

TEST(MeshDeclared, ImportMemoryIsBoundedByTheFileSize) {
  const auto dir = temp_dir("mesh_declared_memory");
  // 100 bytes of DirectX .x declaring 200 million vertices: assimp allocates them (2.3 GB, 17 s
  // on this machine) before it finds three. The import limit for a file this small is 1 GB.
  const std::string x = "xof 0302txt 0032\nMesh m {\n 200000000;\n 0.0;0.0;0.0;,\n 1.0;0.0;0.0;,\n 0.0;1.0;0.0;;\n 1;\n 3;0,1,2;;\n}\n";
  const auto p = write_bytes(dir, "big.x", x);
  ASSERT_EQ(x.size(), 100u);
  // The default budget: no --max-memory.
  const auto t0 = std::chrono::steady_clock::now();
  const auto m = mesh_load_error(p);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_HAS(m, "reading it needs more than 1.0 GB of memory; 1.0 GB is the import limit for a 100 B file");
  EXPECT_HAS(m, "raise it with `max_memory`");
  EXPECT_LT(seconds, 25.0) << m;  // hang guard: stopped by the memory limit, well before the 30 s import clock
  // With --max-memory given, the budget is the limit and the message names it.
  const auto b = mesh_load_error(p, Budget(0.0, 0.0, std::size_t(300) << 20));
  EXPECT_HAS(b, "of memory; `max_memory` is 300 MB");
}

TEST(MeshDeclared, FilesWithoutASurfaceSayWhatTheyHold) {
  const auto dir = temp_dir("mesh_declared_nosurface");
  // BVH motion capture: a skeleton and its motion, which assimp draws as a bone mesh.
  const auto bvh = mesh_load_error(write_bytes(dir, "walk.bvh",
                                          "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Xposition Yposition Zposition\n"
                                          "  End Site\n  {\n    OFFSET 0 1 0\n  }\n}\nMOTION\nFrames: 2\nFrame Time: 0.04\n0 0 0\n0 1 0\n"));
  EXPECT_HAS(bvh, "holds animation only (1 animation and its skeleton), no surface");
  // Only degenerate triangles: the count says why nothing is left.
  const auto deg = mesh_load_error(write_bytes(dir, "flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\nf 1 2 1\n"));
  EXPECT_HAS(deg, "mesh has no triangles: all 2 of its triangles are degenerate (zero area)");
  // Content no reader recognises.
  EXPECT_HAS(mesh_load_error(write_bytes(dir, "notes.xyzzy", "hello")), "format not supported (.xyzzy)");
  EXPECT_HAS(mesh_load_error(write_bytes(dir, "notes", "hello")), "format not supported (no extension)");
}
