#include "vantage/io/obj_writer.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <ostream>
#include <sstream>

#include "vantage/io/atomic_file.hpp"

namespace vantage::io {

void write_obj(const std::string& path, const geometry::TriangleMesh& mesh, const std::string& comment) {
  write_file_atomically(path, [&](std::ostream& out) {
    std::istringstream lines(comment);
    for (std::string line; std::getline(lines, line);) out << "# " << line << '\n';
    // {:.3f}: millimetres are far below any sampling resolution vantage uses.
    for (const auto& v : mesh.vertices) fmt::print(out, "v {:.3f} {:.3f} {:.3f}\n", v.x(), v.y(), v.z());
    for (const auto& t : mesh.triangles) fmt::print(out, "f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
  });
}

}  // namespace vantage::io
