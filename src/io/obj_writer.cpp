#include "vantage/io/obj_writer.hpp"

#include <cstdio>
#include <ostream>
#include <sstream>

#include "vantage/io/atomic_file.hpp"

namespace vantage::io {

void write_obj(const std::string& path, const geometry::TriangleMesh& mesh, const std::string& comment) {
  write_file_atomically(path, [&](std::ostream& out) {
    std::istringstream lines(comment);
    for (std::string line; std::getline(lines, line);) out << "# " << line << '\n';
    char buf[128];
    for (const auto& v : mesh.vertices) {
      // %.3f: millimetres are far below any sampling resolution vantage uses.
      const int n = std::snprintf(buf, sizeof buf, "v %.3f %.3f %.3f\n", v.x(), v.y(), v.z());
      out.write(buf, n);
    }
    for (const auto& t : mesh.triangles) {
      const int n = std::snprintf(buf, sizeof buf, "f %u %u %u\n", t[0] + 1, t[1] + 1, t[2] + 1);
      out.write(buf, n);
    }
  });
}

}  // namespace vantage::io
