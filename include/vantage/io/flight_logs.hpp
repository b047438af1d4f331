#pragma once
/// Camera events of flight logs, for `audit --photos LOG`: where the aircraft was when it fired
/// the camera, as the autopilot or the RTK receiver logged it. Each event is a PhotoMetadata
/// (io/photos.hpp) whose `file` is "<log>#<n>" (the log names no photo file). Readers follow the
/// formats' public definitions, and the definitions the files carry themselves (DataFlash FMT
/// records, ULog format messages), so that a firmware's extra or reordered fields read as well.
/// A value that cannot be read is an error naming the file, the byte offset (binary) or line
/// (text) and the field; a log that ends inside a message (the aircraft lost power) keeps the
/// events before it and says so in the notes.
#include <string>
#include <vector>

#include "vantage/io/photos.hpp"

namespace vantage::io {

struct CameraLog {
  std::string format;  ///< "DataFlash", "DataFlash text", "ULog" or "DJI MRK"
  std::vector<PhotoMetadata> events;
  std::vector<PhotoSkip> skipped;  ///< events that are no photo (a failed capture, no GPS fix), with why
  std::vector<std::string> notes;  ///< the altitudes' meaning and datum, the attitude's source, a truncated end
};

/// True when `path` is a flight log this module reads: by content (the DataFlash header bytes
/// A3 95 with a FMT record, ULog's magic) or by name (DataFlash text `.log` starting with a FMT
/// line, a DJI `*.MRK`). A missing or unreadable file is not a log (the caller reports it).
bool is_camera_log(const std::string& path);

/// The camera events of the log at `path` (the format as is_camera_log finds it):
/// - ArduPilot DataFlash (`.bin`, and the text `.log` Mission Planner writes): CAM messages,
///   else TRIG messages; Lat/Lng, Alt (m above sea level, the autopilot's estimate) as
///   gps_altitude_m, RelAlt (above home) as relative_altitude_m, GPSAlt (the receiver's) as
///   absolute_altitude_m; Yaw (R/P/Y or Roll/Pitch/Yaw: the vehicle's attitude, not the
///   camera's) as the camera's yaw only; the time from GPSWeek/GPSTime, in UTC.
/// - PX4 ULog (`.ulg`): camera_capture messages; lat/lon, alt (above sea level) as
///   gps_altitude_m; yaw, pitch and roll from q (the gimbal's attitude, or the vehicle's without
///   one, PX4 says); result 0 (a failed capture) is skipped; the time from timestamp_utc.
/// - DJI `Timestamp.MRK` (Phantom 4 RTK, M300/M350 with P1 or L1): the antenna's Lat/Lon/Ellh
///   moved to the camera sensor by the logged N/E/V offsets; Ellh (above the WGS84 ellipsoid) as
///   gps_altitude_m; the RTK quality flag in `source`.
/// Throws vantage::Error (kInput) naming the file and the offset or line and field; kIo when the
/// file cannot be read. Memory: the events only (binary logs are streamed).
CameraLog read_camera_log(const std::string& path);

/// UTC time "YYYY-MM-DDTHH:MM:SS.sssZ" of GPS week `week` and `seconds` into it (GPS time runs
/// ahead of UTC by the leap seconds since 1980: 18 s since 2017).
std::string utc_of_gps_time(int week, double seconds);

/// Camera yaw (clockwise from north), pitch (−90 nadir) and roll, degrees, of the rotation
/// q = (w, x, y, z) from the camera's body frame (x forward along the lens, y right, z down) to
/// north-east-down. Looking straight down (|pitch| within 0.01° of 90°) yaw and roll are one
/// rotation: yaw is then the heading of the image's top edge and roll 0.
struct Attitude {
  double yaw_deg = 0, pitch_deg = 0, roll_deg = 0;
};
Attitude attitude_of_quaternion(double w, double x, double y, double z);

}  // namespace vantage::io
