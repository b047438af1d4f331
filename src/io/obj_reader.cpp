#include "obj_reader.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <string_view>
#include <vector>

#include "vantage/core/error.hpp"

namespace vantage::io::detail {

namespace {
void skip_space(std::string_view& s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
}

bool parse_double(std::string_view& s, double& v) {
  skip_space(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc()) return false;
  s.remove_prefix(static_cast<std::size_t>(r.ptr - s.data()));
  return true;
}
}  // namespace

geometry::TriangleMesh read_obj(const std::string& path, ObjReadStats& stats) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_io_error(path, "cannot open for reading");
  geometry::TriangleMesh mesh;
  std::string line;
  long lineno = 0;
  std::vector<long> face;
  while (std::getline(in, line)) {
    ++lineno;
    std::string_view s(line);
    if (!s.empty() && s.back() == '\r') s.remove_suffix(1);
    skip_space(s);
    if (s.size() < 2) continue;
    if (s[0] == 'v' && (s[1] == ' ' || s[1] == '\t')) {
      s.remove_prefix(2);
      double x, y, z;
      if (!parse_double(s, x) || !parse_double(s, y) || !parse_double(s, z))
        throw_input_error(path, lineno, "vertex needs three numbers");
      if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
        throw_input_error(path, lineno, "vertex coordinate is NaN or infinite");
      mesh.vertices.emplace_back(x, y, z);
    } else if (s[0] == 'f' && (s[1] == ' ' || s[1] == '\t')) {
      s.remove_prefix(2);
      face.clear();
      while (true) {
        skip_space(s);
        if (s.empty()) break;
        long idx = 0;
        const auto r = std::from_chars(s.data(), s.data() + s.size(), idx);
        if (r.ec != std::errc() || idx == 0) throw_input_error(path, lineno, "bad face index");
        s.remove_prefix(static_cast<std::size_t>(r.ptr - s.data()));
        while (!s.empty() && s.front() != ' ' && s.front() != '\t') s.remove_prefix(1);  // /vt/vn
        const long n = static_cast<long>(mesh.vertices.size());
        const long v = idx > 0 ? idx - 1 : n + idx;  // negative: relative to the end
        if (v < 0 || v >= n)
          throw_input_error(path, lineno, "face refers to vertex " + std::to_string(idx) + " that does not exist");
        face.push_back(v);
      }
      ++stats.polygons;
      if (face.size() < 3) {
        ++stats.non_triangles_dropped;
        continue;
      }
      for (std::size_t k = 1; k + 1 < face.size(); ++k)
        mesh.triangles.push_back(
            {static_cast<std::uint32_t>(face[0]), static_cast<std::uint32_t>(face[k]), static_cast<std::uint32_t>(face[k + 1])});
    } else if (s[0] == 'o' && (s[1] == ' ' || s[1] == '\t')) {
      ++stats.objects;
    }
  }
  if (in.bad()) throw_io_error(path, "read error");
  return mesh;
}

}  // namespace vantage::io::detail
