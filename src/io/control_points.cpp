#include "vantage/io/control_points.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <set>

#include "input_text.hpp"
#include "vantage/core/error.hpp"

namespace vantage::io {

namespace {

using detail::to_lower;
using detail::trim;

// The column of each of id, x, y, z (-1: absent).
using Columns = std::array<int, 4>;
constexpr const char* kField[] = {"id", "x", "y", "z"};

char separator_of(std::string_view row) {
  for (const char c : {'\t', ';', ','})
    if (row.find(c) != std::string_view::npos) return c;
  return ',';
}

int field_of_name(const std::string& name) {
  static const std::array<std::set<std::string>, 4> kNames = {
      std::set<std::string>{"id", "name", "label", "gcp", "gcp_id", "point"},
      {"x", "easting", "east", "e", "lon", "long", "longitude"},
      {"y", "northing", "north", "n", "lat", "latitude"},
      {"z", "elevation", "elev", "alt", "altitude", "height", "h"}};
  for (int f = 0; f < 4; ++f)
    if (kNames[f].count(name)) return f;
  return -1;
}

Columns header_columns(const std::vector<std::string_view>& cells, const std::string& path, std::size_t line) {
  Columns c{-1, -1, -1, -1};
  for (std::size_t k = 0; k < cells.size(); ++k) {
    const int f = field_of_name(to_lower(trim(cells[k])));
    if (f >= 0 && c[f] < 0) c[f] = static_cast<int>(k);
  }
  for (int f = 1; f <= 2; ++f)
    if (c[f] < 0)
      throw_input_error(
          path, static_cast<long>(line),
          std::string("the header names no ") + kField[f] + " column (id,x,y[,z]; easting/northing or lon/lat also read)");
  return c;
}

bool is_number(std::string_view s) {
  double v = 0;
  return detail::parse_number(trim(s), v) && std::isfinite(v);
}

double number(const std::vector<std::string_view>& cells, int column, const char* field, const std::string& path,
              std::size_t line) {
  if (column < 0 || static_cast<std::size_t>(column) >= cells.size())
    throw_input_error(path, static_cast<long>(line), std::string("no ") + field + " (expected id,x,y[,z])");
  double v = 0;
  const std::string_view text = trim(cells[static_cast<std::size_t>(column)]);
  if (!detail::parse_number(text, v) || !std::isfinite(v))
    throw_input_error(path, static_cast<long>(line), std::string(field) + " '" + std::string(text) + "' is not a finite number");
  return v;
}

}  // namespace

std::vector<ControlPoint> read_control_points(const std::string& path) {
  const std::string bytes = detail::read_file_bytes(path, "the control points");
  const std::vector<std::string_view> rows = detail::lines_of(detail::strip_bom(bytes));
  std::vector<ControlPoint> out;
  std::optional<Columns> columns;
  char sep = 0;
  std::set<std::string> ids;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const std::string_view row = trim(rows[r]);
    const std::size_t line = r + 1;
    if (row.empty() || row.front() == '#') continue;
    if (!sep) sep = separator_of(row);
    const std::vector<std::string_view> cells = detail::split(row, sep);
    if (!columns) {
      // The first row: a header unless its x and y read as numbers.
      const bool data = cells.size() >= 3 && is_number(cells[1]) && is_number(cells[2]);
      columns = data ? Columns{0, 1, 2, cells.size() >= 4 ? 3 : -1} : header_columns(cells, path, line);
      if (!data) continue;
    }
    const Columns& c = *columns;
    ControlPoint p;
    p.line = line;
    p.id = c[0] >= 0 && static_cast<std::size_t>(c[0]) < cells.size() ? std::string(trim(cells[static_cast<std::size_t>(c[0])]))
                                                                      : std::to_string(out.size() + 1);
    if (p.id.empty()) throw_input_error(path, static_cast<long>(line), "empty id");
    p.x = number(cells, c[1], "x", path, line);
    p.y = number(cells, c[2], "y", path, line);
    // A z column present but empty on a row: that point has no z (its surface's height is used).
    if (c[3] >= 0 && static_cast<std::size_t>(c[3]) < cells.size() && !trim(cells[static_cast<std::size_t>(c[3])]).empty())
      p.z = number(cells, c[3], "z", path, line);
    if (!ids.insert(p.id).second) throw_input_error(path, static_cast<long>(line), "duplicate id '" + p.id + "'");
    out.push_back(std::move(p));
  }
  if (out.empty()) throw_input_error(path, 0, "no control point (expected rows id,x,y[,z])");
  return out;
}

}  // namespace vantage::io
