#pragma once
/// The local waypoint CSV: `x,y,z[,yaw]` per line in the input's coordinates (metres, yaw in
/// degrees clockwise from north), header optional, '#' comments and blank lines ignored.
#include <string>
#include <vector>

#include "vantage/core/types.hpp"

namespace vantage::io {

/// Throws vantage::Error naming the file and line for a bad row, and for a file with no rows.
std::vector<Waypoint> read_waypoints_csv(const std::string& path);

/// Writes `x,y,z[,yaw]` with a header, millimetre precision, atomically.
void write_waypoints_csv(const std::string& path, const std::vector<Waypoint>& waypoints);

}  // namespace vantage::io
