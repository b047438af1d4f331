#include "vantage/io/tsplib.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <optional>

#include "input_text.hpp"
#include "vantage/core/error.hpp"

namespace vantage::io {

namespace {

using detail::trim;

bool parse_integer(std::string_view field, long& value) {
  field = trim(field);
  if (field.empty()) return false;
  const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  return ec == std::errc() && ptr == field.data() + field.size();
}

std::string quoted(std::string_view s) {
  std::string q;  // appended, not "'" + s + "'": GCC 12 warns falsely (-Wrestrict) on that concatenation
  q.reserve(s.size() + 2);
  q.push_back('\'');
  q.append(s);
  q.push_back('\'');
  return q;
}

// The keyword of a header line ("DIMENSION : 280" → "DIMENSION", "280"); a section line has no
// colon and an empty value.
struct HeaderLine {
  std::string key;
  std::string_view value;
  bool has_colon = false;
};

HeaderLine header_line(std::string_view line) {
  HeaderLine h;
  const std::size_t colon = line.find(':');
  h.has_colon = colon != std::string_view::npos;
  h.key = std::string(trim(line.substr(0, h.has_colon ? colon : line.size())));
  if (h.has_colon) h.value = trim(line.substr(colon + 1));
  return h;
}

}  // namespace

TsplibInstance read_tsplib(const std::string& path) {
  const std::string bytes = detail::read_file_bytes(path);
  const std::vector<std::string_view> lines = detail::lines_of(detail::strip_bom(bytes));
  TsplibInstance inst;
  std::optional<long> dimension;
  long dimension_line = 0;
  std::string edge_weight_type;
  std::vector<std::optional<Vec2>> nodes;
  std::size_t coord_line = 0;  // index of NODE_COORD_SECTION's line, 0 = not seen
  std::size_t k = 0;
  for (; k < lines.size() && coord_line == 0; ++k) {
    const long line_no = static_cast<long>(k + 1);
    if (trim(lines[k]).empty()) continue;
    const HeaderLine h = header_line(lines[k]);
    if (h.key == "EOF") break;
    if (h.key == "NAME") {
      inst.name = std::string(h.value);
    } else if (h.key == "TYPE") {
      if (h.value != "TSP") throw_input_error(path, line_no, "TYPE " + std::string(h.value) + " is not supported (only TSP)");
    } else if (h.key == "DIMENSION") {
      long d = 0;
      if (!parse_integer(h.value, d) || d < 1)
        throw_input_error(path, line_no, "DIMENSION " + quoted(h.value) + " is not a positive integer");
      dimension = d;
      dimension_line = line_no;
    } else if (h.key == "EDGE_WEIGHT_TYPE") {
      edge_weight_type = std::string(h.value);
      if (edge_weight_type != "EUC_2D")
        throw_input_error(path, line_no, "EDGE_WEIGHT_TYPE " + edge_weight_type + " is not supported (only EUC_2D)");
    } else if (h.key == "NODE_COORD_SECTION") {
      if (!dimension) throw_input_error(path, line_no, "NODE_COORD_SECTION before DIMENSION");
      if (edge_weight_type.empty()) throw_input_error(path, line_no, "NODE_COORD_SECTION before EDGE_WEIGHT_TYPE");
      coord_line = k + 1;
    } else if (h.key.size() > 8 && h.key.compare(h.key.size() - 8, 8, "_SECTION") == 0) {
      throw_input_error(path, line_no, h.key + " is not supported (only NODE_COORD_SECTION)");
    } else if (!h.has_colon) {
      throw_input_error(path, line_no, "expected 'KEY : value' or a section name, found " + quoted(trim(lines[k])));
    }
    // Other keys (COMMENT, NODE_COORD_TYPE, DISPLAY_DATA_TYPE, …) do not change the cities.
  }
  if (coord_line == 0) throw_input_error(path, 0, "no NODE_COORD_SECTION");
  nodes.assign(static_cast<std::size_t>(*dimension), std::nullopt);
  long count = 0;
  for (; k < lines.size(); ++k) {
    const long line_no = static_cast<long>(k + 1);
    const std::string_view line = trim(lines[k]);
    if (line.empty()) continue;
    if (line == "EOF") break;
    const std::vector<std::string_view> f = detail::split_blanks(line);
    if (f.size() != 3)
      throw_input_error(path, line_no, "node line needs 'id x y', found " + std::to_string(f.size()) + " fields");
    long id = 0;
    if (!parse_integer(f[0], id)) throw_input_error(path, line_no, "node id " + quoted(f[0]) + " is not an integer");
    if (id < 1 || id > *dimension)
      throw_input_error(path, line_no,
                        "node id " + std::to_string(id) + " is outside 1.." + std::to_string(*dimension) + " (DIMENSION)");
    double xy[2];
    for (int c = 0; c < 2; ++c) {
      const char* axis = c == 0 ? "'x'" : "'y'";
      if (!detail::parse_number(f[1 + c], xy[c]))
        throw_input_error(path, line_no, std::string("node coordinate ") + axis + " is not a number");
      if (!std::isfinite(xy[c])) throw_input_error(path, line_no, std::string("node coordinate ") + axis + " is not finite");
    }
    auto& slot = nodes[static_cast<std::size_t>(id - 1)];
    if (slot) throw_input_error(path, line_no, "node id " + std::to_string(id) + " appears twice");
    slot = Vec2(xy[0], xy[1]);
    ++count;
  }
  if (count != *dimension)
    throw_input_error(
        path, dimension_line,
        "DIMENSION is " + std::to_string(*dimension) + " but NODE_COORD_SECTION has " + std::to_string(count) + " nodes");
  inst.points.reserve(nodes.size());
  for (const auto& p : nodes) inst.points.push_back(*p);
  if (inst.name.empty()) inst.name = std::filesystem::path(path).stem().string();
  return inst;
}

std::map<std::string, long> read_tsplib_optima(const std::string& path) {
  const std::string bytes = detail::read_file_bytes(path);
  const std::vector<std::string_view> lines = detail::lines_of(detail::strip_bom(bytes));
  std::map<std::string, long> out;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const long line_no = static_cast<long>(k + 1);
    const std::string_view line = trim(lines[k]);
    if (line.empty() || line.front() == '#') continue;
    const HeaderLine h = header_line(line);
    long value = 0;
    if (!h.has_colon || h.key.empty()) throw_input_error(path, line_no, "expected 'name : length'");
    if (!parse_integer(h.value, value) || value < 0)
      throw_input_error(path, line_no, "length " + quoted(h.value) + " of " + h.key + " is not a non-negative integer");
    if (!out.emplace(h.key, value).second) throw_input_error(path, line_no, h.key + " is listed twice");
  }
  return out;
}

long tsplib_length(const std::vector<Vec2>& points, const std::vector<std::size_t>& order) {
  long sum = 0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const std::size_t a = order[i], b = order[(i + 1) % order.size()];
    if (a >= points.size() || b >= points.size())
      throw Error(ErrorCategory::kInternal, "tsplib_length: the order names a point that does not exist");
    sum += static_cast<long>(std::floor((points[a] - points[b]).norm() + 0.5));
  }
  return sum;
}

}  // namespace vantage::io
