#include "vantage/report/coverage_ply.hpp"

#include <cstring>
#include <ostream>

#include "vantage/core/error.hpp"
#include "vantage/io/atomic_file.hpp"

namespace vantage::report {

namespace {
template <class T>
void put(std::ostream& out, T v) {
  static_assert(std::is_trivially_copyable_v<T>);
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));  // the hosts we build on are little-endian, as the header says
  out.write(b, sizeof(T));
}
}  // namespace

std::array<std::uint8_t, 3> multiplicity_rgb(std::uint32_t k) {
  switch (k) {
    case 0: return {205, 45, 45};
    case 1: return {245, 185, 55};
    case 2: return {150, 205, 95};
    default: return {35, 140, 70};
  }
}

void write_coverage_ply(const std::string& path, const geometry::TriangleMesh& mesh, const std::vector<std::uint32_t>& seen,
                        const std::vector<float>& coverage, const std::vector<std::uint32_t>* colour_count) {
  const auto& colour = colour_count ? *colour_count : seen;
  if (seen.size() != mesh.triangles.size() || coverage.size() != mesh.triangles.size() || colour.size() != seen.size())
    throw Error(ErrorCategory::kInternal, "write_coverage_ply: one seen_count and coverage per triangle");
  io::write_file_atomically(path, [&](std::ostream& out) {
    out << "ply\nformat binary_little_endian 1.0\ncomment vantage coverage: colour by cameras seeing each face\n"
        << "element vertex " << mesh.vertices.size() << "\nproperty double x\nproperty double y\nproperty double z\n"
        << "element face " << mesh.triangles.size() << "\nproperty list uchar int vertex_indices\n"
        << "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty int seen_count\nproperty float coverage\n"
        << "end_header\n";
    for (const Vec3& v : mesh.vertices) put(out, v.x()), put(out, v.y()), put(out, v.z());
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
      put<std::uint8_t>(out, 3);
      for (auto i : mesh.triangles[f]) put(out, static_cast<std::int32_t>(i));
      for (auto c : multiplicity_rgb(colour[f])) put(out, c);
      put(out, static_cast<std::int32_t>(seen[f]));
      put(out, coverage[f]);
    }
  });
}

}  // namespace vantage::report
