#pragma once
/// The local waypoint CSV: `x,y,z[,yaw]` per line in the input's coordinates (metres, yaw in
/// degrees clockwise from north). One separator per file (',', ';' or tab); an optional header
/// row names the columns (x, y, z, yaw in any order and case; others are ignored); '#' comments,
/// blank lines, a UTF-8 BOM and CRLF line ends are accepted; numbers use a decimal point whatever
/// the locale. The same reader serves read_flight_plan for a local CSV (flight_plan.hpp).
#include <string>
#include <vector>

#include "vantage/core/types.hpp"

namespace vantage::io {

/// The waypoints of a local CSV, exactly as read_flight_plan + resolve_plan give them for the
/// same file. Throws vantage::Error (kInput) naming the file, line and column for a bad row
/// (not a number, not finite, missing, too many columns without a header, a separator other
/// than the file's), for a header without x, y or z, and "no waypoints in file" for a file
/// without rows; kIo when the file cannot be read.
std::vector<Waypoint> read_waypoints_csv(const std::string& path);

/// Writes `x,y,z[,yaw]` with a header, millimetre precision (yaw to 0.01°), atomically.
void write_waypoints_csv(const std::string& path, const std::vector<Waypoint>& waypoints);

}  // namespace vantage::io
