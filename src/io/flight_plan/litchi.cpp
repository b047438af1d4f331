// Litchi Mission Hub CSV: columns mapped by header name, units from the suffix; notes §3.5.
#include <cmath>
#include <map>
#include <optional>
#include <sstream>

#include "io/flight_plan/formats.hpp"
#include "io/input_text.hpp"
#include "vantage/core/error.hpp"

namespace vantage::io::detail {
namespace {
constexpr double kMetresPerFoot = 0.3048;
constexpr int kActionSlots = 15;  // actiontype1 … actiontype15

// Columns of a Litchi header row, found by name.
struct LitchiColumns {
  std::size_t lat = 0, lon = 0, alt = 0;
  double alt_scale = 1.0;  // feet to metres for altitude(ft)
  std::optional<std::size_t> heading, mode;
};

LitchiColumns litchi_columns(const std::vector<std::string_view>& header, const std::string& path, long header_line) {
  std::map<std::string, std::size_t> column;
  for (std::size_t c = 0; c < header.size(); ++c) column[to_lower(trim(header[c]))] = c;
  const auto require = [&](const std::string& name) {
    const auto it = column.find(name);
    if (it == column.end()) throw_input_error(path, header_line, "missing column '" + name + "'");
    return it->second;
  };
  const auto find_column = [&](const std::string& name) -> std::optional<std::size_t> {
    const auto it = column.find(name);
    return it == column.end() ? std::nullopt : std::optional<std::size_t>(it->second);
  };
  LitchiColumns cols;
  cols.lat = require("latitude");
  cols.lon = require("longitude");
  if (const auto m = find_column("altitude(m)")) {
    cols.alt = *m;
  } else if (const auto ft = find_column("altitude(ft)")) {
    cols.alt = *ft;
    cols.alt_scale = kMetresPerFoot;
  } else {
    throw_input_error(path, header_line, "missing column 'altitude(m)' or 'altitude(ft)'");
  }
  cols.heading = find_column("heading(deg)");
  cols.mode = find_column("altitudemode");
  return cols;
}
}  // namespace

FlightPlan read_litchi_csv(const std::string& path, const std::string& text) {
  const auto lines = lines_of(strip_bom(text));
  std::size_t n = 0;
  while (n < lines.size() && trim(lines[n]).empty()) ++n;
  if (n == lines.size()) throw_input_error(path, 0, "empty file");
  const auto header = split(lines[n], ',');
  const LitchiColumns cols = litchi_columns(header, path, static_cast<long>(n + 1));

  FlightPlan plan;
  for (++n; n < lines.size(); ++n) {
    const long line = static_cast<long>(n + 1);
    if (trim(lines[n]).empty()) continue;
    const auto fields = split(lines[n], ',');
    if (fields.size() != header.size()) {
      throw_input_error(
          path, line, "expected " + std::to_string(header.size()) + " columns, found " + std::to_string(fields.size()));
    }
    const auto number = [&](std::size_t c) {
      double v = 0;
      if (!parse_number(fields[c], v)) {
        throw_input_error(path, line,
                          std::string(trim(header[c])) + " '" + std::string(fields[c]) + "' is not a number");
      }
      return v;
    };
    PlanItem item;
    item.position = PositionKind::kGeographic;
    item.lat_deg = number(cols.lat);
    item.lon_deg = number(cols.lon);
    if (std::abs(item.lat_deg) > 90.0 || std::abs(item.lon_deg) > 180.0) {
      throw_input_error(path, line, "latitude/longitude out of range");
    }
    item.altitude_m = number(cols.alt) * cols.alt_scale;
    // altitudemode 0: relative to the takeoff point; 1: above ground.
    const double mode = cols.mode ? number(*cols.mode) : 0.0;
    item.frame = mode == 1.0 ? AltitudeFrame::kAboveTerrain : AltitudeFrame::kRelativeToHome;
    if (cols.heading) item.yaw_deg = number(*cols.heading);
    item.source_location = "line " + std::to_string(line);
    plan.items.push_back(std::move(item));
  }
  if (cols.heading) {
    plan.notes.push_back("Litchi headings apply only in custom heading mode, which the CSV does not record");
  }
  return plan;
}

std::string write_litchi_csv(const FlightPlan& plan) {
  std::ostringstream out;
  out << "latitude,longitude,altitude(m),heading(deg),curvesize(m),rotationdir,gimbalmode,gimbalpitchangle";
  for (int k = 1; k <= kActionSlots; ++k) out << ",actiontype" << k << ",actionparam" << k;
  out << ",altitudemode,speed(m/s),poi_latitude,poi_longitude,poi_altitude(m),poi_altitudemode,"
         "photo_timeinterval,photo_distinterval\n";
  for (const PlanItem& item : plan.items) {
    if (!item.has_position()) continue;
    // Gimbal interpolated at nadir; one photo (action 1) at each waypoint, since vantage's
    // waypoints are photo positions.
    out << format_number(item.lat_deg) << ',' << format_number(item.lon_deg) << ',' << format_number(item.altitude_m)
        << ',' << format_number(item.yaw_deg.value_or(0.0)) << ",0,0,2,-90,1,0";
    for (int k = 2; k <= kActionSlots; ++k) out << ",-1,0";
    // Speed 0 is Litchi's "cruise speed of the mission".
    out << ',' << (item.frame == AltitudeFrame::kAboveTerrain ? 1 : 0) << ',' << format_number(item.speed_mps.value_or(0.0))
        << ",0,0,0,0,-1,-1\n";
  }
  return out.str();
}

}  // namespace vantage::io::detail
