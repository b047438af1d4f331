// MAVLink text waypoints "QGC WPL 110" (Mission Planner .waypoints); format notes §3.2.
#include <cmath>
#include <sstream>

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

  FlightPlan plan;
  bool swapped = false;
  bool first_row = true;
  for (std::size_t n = first + 1; n < lines.size(); ++n) {
    const long line = static_cast<long>(n + 1);
    const auto fields = split_blanks(lines[n]);  // tabs by the spec; some tools write spaces
    if (fields.empty()) continue;
    if (fields.size() != kColumns) {
      throw_input_error(path, line, "expected 12 columns, found " + std::to_string(fields.size()));
    }
    double v[kColumns];
    for (std::size_t c = 0; c < kColumns; ++c) {
      if (!parse_number(fields[c], v[c])) {
        throw_input_error(path, line,
                          "column " + std::to_string(c + 1) + " ('" + std::string(fields[c]) + "') is not a number");
      }
    }
    PlanItem item;
    item.mav_frame = static_cast<int>(v[2]);
    item.mav_command = static_cast<int>(v[3]);
    for (int k = 0; k < 7; ++k) item.mav_params[static_cast<std::size_t>(k)] = v[4 + k];
    item.auto_continue = v[11] != 0.0;
    item.source_location = "line " + std::to_string(line);
    // Old MAVLink docs put longitude first; ArduPilot and QGC write latitude first.
    if (mav_command_has_position(*item.mav_command) && std::fabs(v[8]) > 90.0 && std::fabs(v[9]) <= 90.0) {
      std::swap(item.mav_params[4], item.mav_params[5]);
      swapped = true;
    }
    const bool home_row = first_row && v[0] == 0.0 && item.mav_frame == 0 && *item.mav_command == kMavCmdNavWaypoint;
    first_row = false;
    if (home_row) {
      // ArduPilot convention: row 0 is HOME, AMSL; the vehicle overwrites it on upload.
      if (item.mav_params[4] != 0.0 || item.mav_params[5] != 0.0) {
        plan.home = HomePosition{item.mav_params[4], item.mav_params[5], item.mav_params[6]};
      }
      continue;
    }
    const std::string err = position_from_mav_params(item);
    if (!err.empty()) throw_input_error(path, line, err);
    plan.items.push_back(std::move(item));
  }
  if (swapped)
    plan.notes.push_back("latitude and longitude columns were swapped (longitude first) and read as lon, lat");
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
  out << "0\t1\t0\t16\t0\t0\t0\t0\t" << format_number(home[0]) << '\t' << format_number(home[1]) << '\t'
      << format_number(home[2]) << "\t1\n";
  int index = 1;
  for (const PlanItem& item : with_speed_commands(plan.items)) {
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
