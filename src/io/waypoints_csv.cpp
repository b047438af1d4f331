// Local CSV: x,y,z[,yaw[,pitch[,roll]]] in the input's local frame (metres; yaw in degrees
// clockwise from north, gimbal pitch in degrees with −90 nadir, roll in degrees). The one reader of the format: `--plan f.csv`
// (read_flight_plan) and `--waypoints f.csv` (read_waypoints_csv) both come here, so that one file gives one set of cameras.
//
// Accepted: a UTF-8 BOM, CRLF line ends, '#' comment lines and blank lines anywhere; one
// separator per file (',', ';' or tab, told by the first row); an optional header on the first
// row naming the columns (x, y, z, yaw, pitch, roll in any order and case; other columns are
// ignored). Without a header the columns are x, y, z and optional yaw, pitch, roll. Numbers are read
// locale-independently (a decimal point, never a comma).
#include <fmt/format.h>
#include <fmt/ostream.h>

#include <array>
#include <cmath>
#include <optional>
#include <ostream>
#include <sstream>

#include "io/flight_plan/formats.hpp"
#include "io/input_text.hpp"
#include "vantage/core/error.hpp"
#include "vantage/io/atomic_file.hpp"
#include "vantage/io/plan_resolve.hpp"
#include "vantage/io/waypoints_csv.hpp"

namespace vantage::io {
namespace detail {
namespace {

constexpr std::size_t kNoColumn = static_cast<std::size_t>(-1);
constexpr std::array<std::string_view, 6> kColumnNames = {"x", "y", "z", "yaw", "pitch", "roll"};
constexpr std::size_t kYaw = 3, kPitch = 4, kRoll = 5;

std::string separator_name(char sep) { return sep == '\t' ? "tab" : fmt::format("'{}'", sep); }

/// How the rows of one file are laid out: fixed by its first row.
struct CsvLayout {
  char separator = ',';
  std::array<std::size_t, 6> column = {0, 1, 2, 3, 4, 5};  ///< field index of each of kColumnNames (kNoColumn: none)
  long header_line = 0;                                    ///< 0 without a header
  std::size_t header_fields = 0;
};

// ';' or ',' where either splits the row; tab only when neither does, so that a tab next to a
// comma is white space.
char detect_separator(std::string_view row, const std::string& path, long line) {
  const bool comma = row.find(',') != std::string_view::npos;
  const bool semicolon = row.find(';') != std::string_view::npos;
  if (comma && semicolon) throw_input_error(path, line, "mixes ',' and ';' separators; use one per file");
  if (semicolon) return ';';
  if (comma) return ',';
  return row.find('\t') != std::string_view::npos ? '\t' : ',';
}

// A row split by another separator than the file's is refused rather than read as one field.
void check_separator(std::string_view row, const CsvLayout& layout, const std::string& path, long line) {
  for (const char other : {',', ';', '\t'}) {
    if (other == layout.separator || (other == '\t' && layout.separator != '\t')) continue;
    if (row.find(other) != std::string_view::npos) {
      throw_input_error(path, line,
                        "found " + separator_name(other) + " but the file's separator is " + separator_name(layout.separator) +
                            " (numbers take a decimal point)");
    }
  }
}

std::vector<std::string_view> fields_of(std::string_view row, char separator) {
  std::vector<std::string_view> fields = split(row, separator);
  for (auto& f : fields) f = trim(f);
  return fields;
}

bool is_header(const std::vector<std::string_view>& fields) {
  double v = 0;
  for (const auto f : fields) {
    if (parse_number(f, v)) return false;
  }
  return true;
}

void map_header(const std::vector<std::string_view>& fields, CsvLayout& layout, const std::string& path, long line) {
  layout.column.fill(kNoColumn);
  for (std::size_t c = 0; c < fields.size(); ++c) {
    const std::string name = to_lower(fields[c]);
    for (std::size_t k = 0; k < kColumnNames.size(); ++k) {
      if (name != kColumnNames[k]) continue;
      if (layout.column[k] != kNoColumn) {
        throw_input_error(path, line, "header names column '" + name + "' twice");
      }
      layout.column[k] = c;
    }
  }
  for (std::size_t k = 0; k < kYaw; ++k) {
    if (layout.column[k] == kNoColumn) {
      throw_input_error(path, line, "header has no column '" + std::string(kColumnNames[k]) + "'");
    }
  }
  layout.header_line = line;
  layout.header_fields = fields.size();
}

// Positional columns without a header: x, y, z and optional yaw, pitch, roll.
void check_width(const std::vector<std::string_view>& fields, const CsvLayout& layout, const std::string& path, long line) {
  const std::size_t n = fields.size();
  if (layout.header_line > 0) {
    if (n > layout.header_fields) {
      throw_input_error(
          path, line, fmt::format("{} columns, but the header (line {}) names {}", n, layout.header_line, layout.header_fields));
    }
    return;
  }
  if (n < 3) throw_input_error(path, line, fmt::format("expected x,y,z[,yaw[,pitch[,roll]]], found {} columns", n));
  if (n > 6) {
    throw_input_error(
        path, line,
        fmt::format("too many columns: expected x,y,z[,yaw[,pitch[,roll]]], found {} (a header row names extra ones)", n));
  }
}

// The value of column `k`; nullopt when the row leaves it empty.
std::optional<double> field_value(const std::vector<std::string_view>& fields, const CsvLayout& layout, std::size_t k,
                                  const std::string& path, long line) {
  const std::size_t c = layout.column[k];
  if (c == kNoColumn || c >= fields.size() || fields[c].empty()) return std::nullopt;
  const std::string name(kColumnNames[k]);
  double v = 0;
  if (!parse_number(fields[c], v)) {
    throw_input_error(path, line, fmt::format("{} '{}' is not a number (column {})", name, fields[c], c + 1));
  }
  if (!std::isfinite(v)) throw_input_error(path, line, fmt::format("{} is not finite (column {})", name, c + 1));
  // Gimbal pitch and roll in [-180, 180] (0 horizontal, -90 nadir); a heading is any angle.
  if (k >= kPitch && std::fabs(v) > 180.0)
    throw_input_error(path, line, fmt::format("{} {} is outside [-180, 180] degrees (column {})", name, v, c + 1));
  return v;
}

PlanItem read_row(const std::vector<std::string_view>& fields, const CsvLayout& layout, const std::string& path, long line) {
  check_width(fields, layout, path, line);
  double xyz[3];
  for (std::size_t k = 0; k < 3; ++k) {
    const auto v = field_value(fields, layout, k, path, line);
    if (!v) throw_input_error(path, line, std::string(kColumnNames[k]) + " is missing");
    xyz[k] = *v;
  }
  PlanItem item;
  item.position = PositionKind::kLocal;
  item.frame = AltitudeFrame::kLocal;
  item.x_m = xyz[0];
  item.y_m = xyz[1];
  item.altitude_m = xyz[2];
  item.yaw_deg = field_value(fields, layout, kYaw, path, line);
  item.pitch_deg = field_value(fields, layout, kPitch, path, line);
  item.roll_deg = field_value(fields, layout, kRoll, path, line);
  if (item.yaw_deg) item.yaw_source = "csv";
  if (item.pitch_deg) item.pitch_source = "csv";
  if (item.roll_deg) item.roll_source = "csv";
  item.source_location = "line " + std::to_string(line);
  return item;
}

}  // namespace

FlightPlan read_local_csv(const std::string& path, const std::string& text) {
  const auto lines = lines_of(strip_bom(text));
  FlightPlan plan;
  plan.items.reserve(lines.size());  // one item per line at most: no regrowth copies of a long plan
  std::optional<CsvLayout> layout;
  for (std::size_t n = 0; n < lines.size(); ++n) {
    const long line = static_cast<long>(n + 1);
    const auto row = trim(lines[n]);
    if (row.empty() || row.front() == '#') continue;
    if (!layout) {
      layout = CsvLayout{};
      layout->separator = detect_separator(row, path, line);
      const auto fields = fields_of(row, layout->separator);
      if (is_header(fields)) {
        map_header(fields, *layout, path, line);
        continue;
      }
    }
    check_separator(row, *layout, path, line);
    plan.items.push_back(read_row(fields_of(row, layout->separator), *layout, path, line));
  }
  if (plan.items.empty()) throw_input_error(path, 0, "no waypoints in file");
  return plan;
}

std::string write_local_csv(const FlightPlan& plan) {
  bool angles = false;  // pitch and roll columns only when some item has one
  for (const PlanItem& item : plan.items) angles = angles || item.pitch_deg || item.roll_deg;
  std::ostringstream out;
  out << (angles ? "x,y,z,yaw,pitch,roll\n" : "x,y,z,yaw\n");
  const auto cell = [&](const std::optional<double>& v) {
    if (v) out << format_number(*v);
  };
  for (const PlanItem& item : plan.items) {
    if (!item.has_position()) continue;
    out << format_number(item.x_m) << ',' << format_number(item.y_m) << ',' << format_number(item.altitude_m) << ',';
    cell(item.yaw_deg);
    if (angles) {
      out << ',';
      cell(item.pitch_deg);
      out << ',';
      cell(item.roll_deg);
    }
    out << '\n';
  }
  return out.str();
}

}  // namespace detail

std::vector<Waypoint> read_waypoints_csv(const std::string& path) {
  FlightPlan plan = detail::read_local_csv(path, detail::read_file_bytes(path, "waypoint file"));
  plan.source_path = path;
  plan.source_format = PlanFormat::kLocalCsv;
  // The same resolution as `--plan f.csv`: local z passes through, no georeference or surface.
  return resolve_plan(plan, nullptr, {});
}

void write_waypoints_csv(const std::string& path, const std::vector<Waypoint>& wps) {
  bool any_yaw = false, any_angle = false;
  for (const auto& w : wps) any_yaw = any_yaw || w.yaw_deg.has_value(), any_angle = any_angle || w.pitch_deg || w.roll_deg;
  write_file_atomically(path, [&](std::ostream& out) {
    out << (any_angle ? "x,y,z,yaw,pitch,roll\n" : any_yaw ? "x,y,z,yaw\n" : "x,y,z\n");
    // An unset angle is an empty cell: read back, it stays unset (the audit's default applies).
    const auto cell = [&](const std::optional<double>& v) {
      out << ',';
      if (v) fmt::print(out, "{:.2f}", *v);
    };
    for (const auto& w : wps) {
      fmt::print(out, "{:.3f},{:.3f},{:.3f}", w.position.x(), w.position.y(), w.position.z());
      if (any_angle) {
        cell(w.yaw_deg);
        cell(w.pitch_deg);
        cell(w.roll_deg);
      } else if (any_yaw) fmt::print(out, ",{:.2f}", w.yaw_deg.value_or(0.0));
      out << '\n';
    }
  });
}

}  // namespace vantage::io
