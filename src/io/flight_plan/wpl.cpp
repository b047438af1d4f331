// MAVLink text waypoints "QGC WPL 110" (Mission Planner .waypoints); format notes §3.2.
#include <cmath>
#include <sstream>
#include <vector>

#include "io/flight_plan/formats.hpp"
#include "io/input_text.hpp"
#include "vantage/core/error.hpp"

namespace vantage::io::detail {
namespace {
constexpr std::size_t kColumns = 12;  // INDEX CURRENT FRAME COMMAND P1..P7 AUTOCONTINUE
}

FlightPlan read_wpl(const std::string& path, const std::string& text) {
  const auto lines = lines_of(strip_bom(text));
  std::size_t first = 0;
  while (first < lines.size() && trim(lines[first]).empty()) ++first;
  if (first == lines.size() || trim(lines[first]).rfind("QGC WPL", 0) != 0) {
    throw_input_error(path, static_cast<long>(first + 1), "not a MAVLink waypoint file (expected 'QGC WPL 110')");
  }
  const auto version = split_blanks(lines[first]);
  if (version.size() != 3 || (version[2] != "110" && version[2] != "120")) {
    throw_input_error(path, static_cast<long>(first + 1), "unsupported WPL version (110 and 120 are read)");
  }

  // Rows first, so that the longitude-first reading is decided for the whole file.
  struct Row {
    long line;
    double v[kColumns];
  };
  std::vector<Row> rows;
  for (std::size_t n = first + 1; n < lines.size(); ++n) {
    const long line = static_cast<long>(n + 1);
    const std::string_view content = trim(lines[n]);
    if (content.empty() || content.front() == '#') continue;  // blank and comment lines, as pymavlink skips them
    const auto fields = split_blanks(lines[n]);               // tabs by the spec; some tools write spaces
    if (fields.size() != kColumns) {
      throw_input_error(path, line, "expected 12 columns, found " + std::to_string(fields.size()));
    }
    Row row{line, {}};
    static const char* const kColumnNames[] = {"INDEX",           "CURRENT",          "FRAME",           "COMMAND",
                                               "PARAM1",          "PARAM2",           "PARAM3",          "PARAM4",
                                               "PARAM5 latitude", "PARAM6 longitude", "PARAM7 altitude", "AUTOCONTINUE"};
    for (std::size_t c = 0; c < kColumns; ++c) {
      const std::string column = "column " + std::to_string(c + 1) + " ('" + std::string(fields[c]) + "'";
      if (!parse_number(fields[c], row.v[c])) throw_input_error(path, line, column + ") is not a number");
      // NaN in a param is MAVLink's "unset" (QGroundControl writes "nan" there); an infinity
      // is never a value, nor NaN in the flag column.
      if (std::isinf(row.v[c]) || (c == kColumns - 1 && std::isnan(row.v[c])))
        throw_input_error(path, line, column + ", " + kColumnNames[c] + ") is not a finite number");
    }
    // Integer columns are checked before the cast: 1e10 or NaN there is damage, not a command.
    static const char* const kIntColumns[] = {"INDEX", "CURRENT", "FRAME", "COMMAND"};
    for (std::size_t c = 0; c < 4; ++c) {
      const double x = row.v[c];
      if (!std::isfinite(x) || x < 0 || x > 65535 || x != std::floor(x))
        throw_input_error(path, line,
                          std::string(kIntColumns[c]) + " '" + std::string(fields[c]) + "' is not an integer 0-65535");
    }
    rows.push_back(row);
  }
  // Old MAVLink docs put longitude first; ArduPilot and QGC write latitude first. Swap only when
  // every position row reads as lon, lat: one row that works only swapped is an error.
  std::size_t positioned = 0, only_swapped = 0;
  long first_swapped = 0;
  for (const Row& r : rows) {
    if (!mav_command_has_position(static_cast<int>(r.v[3])) || (r.v[8] == 0.0 && r.v[9] == 0.0)) continue;
    ++positioned;
    if (std::fabs(r.v[8]) > 90.0 && std::fabs(r.v[9]) <= 90.0) {
      if (only_swapped++ == 0) first_swapped = r.line;
    }
  }
  const bool swapped = only_swapped > 0 && only_swapped == positioned;
  if (only_swapped > 0 && !swapped)
    throw_input_error(path, first_swapped,
                      "latitude out of range, and only this row (of " + std::to_string(positioned) +
                          " with a position) would read as longitude first; fix the row");

  FlightPlan plan;
  bool first_row = true;
  for (const Row& r : rows) {
    const double* v = r.v;
    PlanItem item;
    item.mav_frame = static_cast<int>(v[2]);
    item.mav_command = static_cast<int>(v[3]);
    for (int k = 0; k < 7; ++k) item.mav_params[static_cast<std::size_t>(k)] = v[4 + k];
    item.auto_continue = v[11] != 0.0;
    item.source_location = "line " + std::to_string(r.line);
    if (swapped && mav_command_has_position(*item.mav_command)) std::swap(item.mav_params[4], item.mav_params[5]);
    // Mission Planner writes some home rows with command 0; pymavlink's loader reads row 0 with
    // command 0 as the NAV_WAYPOINT home, and so does this one.
    if (first_row && v[0] == 0.0 && *item.mav_command == 0) item.mav_command = kMavCmdNavWaypoint;
    const bool home_row = first_row && v[0] == 0.0 && item.mav_frame == 0 && *item.mav_command == kMavCmdNavWaypoint;
    first_row = false;
    if (home_row) {
      // ArduPilot convention: row 0 is HOME, AMSL; the vehicle overwrites it on upload.
      if (!std::isfinite(item.mav_params[4]) || !std::isfinite(item.mav_params[5]) || !std::isfinite(item.mav_params[6]))
        throw_input_error(path, r.line, "home row: latitude, longitude and altitude must be numbers");
      if (item.mav_params[4] != 0.0 || item.mav_params[5] != 0.0) {
        plan.home = HomePosition{item.mav_params[4], item.mav_params[5], item.mav_params[6]};
      }
      plan.home_current = static_cast<int>(v[1]);
      continue;
    }
    const std::string err = position_from_mav_params(item);
    if (!err.empty()) throw_input_error(path, r.line, err);
    plan.items.push_back(std::move(item));
  }
  // Mission Planner writes 0 in every unused param, param 4 (yaw) of each waypoint too, and
  // ArduPilot ignores that param; a file whose every waypoint says 0 is read as stating no yaw.
  std::size_t yaw_rows = 0, zero_rows = 0;
  for (const PlanItem& item : plan.items)
    if (item.has_position() && mav_command_has_yaw(*item.mav_command) && std::isfinite(item.mav_params[3]))
      ++yaw_rows, zero_rows += item.mav_params[3] == 0.0 ? 1 : 0;
  if (yaw_rows > 1 && zero_rows == yaw_rows) {
    for (PlanItem& item : plan.items)
      if (item.has_position() && mav_command_has_yaw(*item.mav_command)) item.mav_params[3] = NAN, item.yaw_deg.reset();
    plan.notes.push_back("every waypoint's yaw (param 4) is 0, as Mission Planner writes an unused param; read as no yaw");
  }
  apply_mav_attitudes(plan, path);
  if (swapped) plan.notes.push_back("latitude and longitude columns were swapped (longitude first) and read as lon, lat");
  return plan;
}

std::string write_wpl(const FlightPlan& plan) {
  std::ostringstream out;
  out << "QGC WPL 110\n";
  // Row 0 is HOME (AMSL). Without a home it is written as zeros, which the autopilot replaces
  // with its own home on upload; relative items then have nothing to refer to.
  double home[3] = {0, 0, 0};
  if (plan.home) {
    home[0] = plan.home->lat_deg;
    home[1] = plan.home->lon_deg;
    home[2] = plan.home->alt_amsl_m.value_or(0.0);
  } else {
    for (const PlanItem& item : plan.items) {
      if (item.has_position() && item.frame == AltitudeFrame::kRelativeToHome) {
        throw_usage_error("a relative-to-home plan needs a home position to be written as QGC WPL");
      }
    }
  }
  out << "0\t" << plan.home_current.value_or(1) << "\t0\t16\t0\t0\t0\t0\t" << format_number(home[0]) << '\t'
      << format_number(home[1]) << '\t' << format_number(home[2]) << "\t1\n";
  int index = 1;
  for (const PlanItem& item : with_speed_commands(with_attitude_commands(plan.items, plan.home))) {
    if (!item.has_position() && !item.mav_command) continue;
    std::array<double, 7> p = item.mav_params;
    const int command = item.mav_command.value_or(kMavCmdNavWaypoint);
    int frame = item.mav_frame;
    if (item.has_position()) {
      p[4] = item.lat_deg;
      p[5] = item.lon_deg;
      p[6] = item.altitude_m;
      if (mav_command_has_yaw(command)) p[3] = item.yaw_deg.value_or(NAN);
      frame = mav_frame_for(item);
    }
    out << index++ << "\t0\t" << frame << '\t' << command;
    // NaN is written as "nan", as QGroundControl writes it; other params keep their value.
    for (const double v : p) out << '\t' << format_number(v);
    out << '\t' << (item.auto_continue ? 1 : 0) << '\n';
  }
  return out.str();
}

}  // namespace vantage::io::detail
