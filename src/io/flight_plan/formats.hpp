#pragma once
// Private: one reader and one writer per flight-plan format (one file each in this folder),
// plus the MAVLink, XML and ZIP helpers they share. flight_plan.cpp dispatches to them.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "vantage/io/flight_plan.hpp"

namespace vantage::io::detail {

// Readers: `text` is the whole file; `path` names it in messages. Each returns the items and
// home it finds; read_flight_plan checks emptiness and fills source_path/format.
FlightPlan read_qgc_plan(const std::string& path, const std::string& text);
FlightPlan read_wpl(const std::string& path, const std::string& text);
FlightPlan read_kml(const std::string& path, const std::string& text, const PlanReadOptions& options);
FlightPlan read_kmz(const std::string& path, const PlanReadOptions& options);
FlightPlan read_dji_wpml(const std::string& path, const Budget& budget);
FlightPlan read_litchi_csv(const std::string& path, const std::string& text);
FlightPlan read_local_csv(const std::string& path, const std::string& text);

// Writers: the text formats return the file's bytes; the ZIP formats write `tmp_path`.
// Items were checked against plan_format_supports before these are called.
std::string write_qgc_plan(const FlightPlan& plan);
std::string write_wpl(const FlightPlan& plan);
std::string write_kml(const FlightPlan& plan);
void write_kmz(const FlightPlan& plan, const std::string& tmp_path);
void write_dji_wpml(const FlightPlan& plan, const std::string& tmp_path);
std::string write_litchi_csv(const FlightPlan& plan);
std::string write_local_csv(const FlightPlan& plan);

/// A .plan document's geofence shapes, rally points and complex items (0 when it does not parse).
struct QgcExtras {
  std::size_t fence_shapes = 0, rally_points = 0, complex_items = 0;
};
QgcExtras qgc_extras(const std::string& source_document);

/// parse_number for a field that must hold a finite value (every number of the KML, Litchi and
/// WPML formats): false for junk, NaN and infinities, so that readers name the file, line and
/// field instead of letting a NaN travel on.
bool parse_finite(std::string_view field, double& value);

// --- MAVLink (QGC .plan and WPL) ---
constexpr int kMavCmdNavWaypoint = 16;
constexpr int kMavCmdDoChangeSpeed = 178;
/// The items with a DO_CHANGE_SPEED (param 1 = 1: ground speed, param 2 = the speed, param 3 = −1:
/// throttle unchanged) before every position item whose speed_mps differs by more than 0.05 m/s
/// from the last one set: how a MAVLink mission carries a speed profile.
std::vector<PlanItem> with_speed_commands(const std::vector<PlanItem>& items);
constexpr int kMavCmdConditionYaw = 115;
constexpr int kMavCmdDoMountControl = 205;
constexpr int kMavCmdDoGimbalManagerPitchYaw = 1000;

/// The camera attitude a MAVLink mission commands, replayed item by item as the autopilot runs
/// it: CONDITION_YAW sets the vehicle's heading and DO_MOUNT_CONTROL / DO_GIMBAL_MANAGER_PITCHYAW
/// the gimbal's pitch, roll and yaw, each holding until changed; a NAV_WAYPOINT's param 4 sets
/// the heading at that waypoint only (NaN there keeps the heading mode in force).
/// Shared by the readers (which fill PlanItem yaw/pitch/roll) and the writers (which emit
/// commands only where the items differ from what the replay gives).
class MavAttitudeState {
 public:
  /// Applies one item (a command, or a position item's own param 4). Returns an error message
  /// naming the field (empty when fine, or when the item is no attitude command).
  std::string apply(const PlanItem& item);
  /// The camera attitude now, with sources, into `item` (yaw, pitch, roll left unset when the
  /// mission has not said). Returns an error message when the gimbal's yaw is relative to a
  /// vehicle heading the mission never states.
  std::string fill(PlanItem& item) const;
  /// The heading CONDITION_YAW holds (nullopt: the autopilot's heading mode) and the gimbal's yaw
  /// offset from it (0 when none).
  std::optional<double> vehicle_yaw_deg() const { return vehicle_yaw_; }
  double gimbal_yaw_offset_deg() const { return gimbal_earth_ ? 0.0 : gimbal_yaw_.value_or(0.0); }
  bool gimbal_yaw_absolute() const { return gimbal_earth_ && gimbal_yaw_.has_value(); }
  /// The course the vehicle flies while the next commands run (degrees clockwise from north:
  /// the leg from the position item before them to the one after), or nullopt when there is no
  /// such leg. A relative CONDITION_YAW with no heading stated before it turns from this course,
  /// as the autopilot's default heading mode faces along the leg (ArduPilot WP_YAW_BEHAVIOR,
  /// PX4 MPC_YAW_MODE). Set by the replays before each command.
  void set_course(std::optional<double> course_deg, std::string leg) { course_ = course_deg, course_leg_ = std::move(leg); }
  std::optional<double> pitch_deg() const { return pitch_; }
  std::optional<double> roll_deg() const { return roll_; }

 private:
  std::optional<double> vehicle_yaw_, gimbal_yaw_, pitch_, roll_;
  std::optional<double> nav_yaw_;          // the current waypoint's own param 4
  std::optional<double> current_heading_;  // the last heading stated, for a relative CONDITION_YAW
  std::optional<double> course_;           // the leg being flown (set_course)
  std::string course_leg_;                 // its items, for the source: "item 2 to item 4"
  bool gimbal_earth_ = false;
  std::string vehicle_yaw_source_, gimbal_yaw_source_, pitch_source_, roll_source_;
};
/// For each item, the course of the leg flown while it runs when it is a command (the bearing
/// from the position item before it, or `home` before the first, to the one after it) and the
/// leg's items in words; nullopt for position items and where no leg is known. O(items).
std::vector<std::pair<std::optional<double>, std::string>> command_courses(const std::vector<PlanItem>& items,
                                                                           const std::optional<HomePosition>& home);
/// Replays `plan` and fills each position item's yaw/pitch/roll and their sources. Throws kInput
/// naming `path` and the item for an out-of-range or unreadable attitude param.
void apply_mav_attitudes(FlightPlan& plan, const std::string& path);
/// The items as a MAVLink writer stores them: a DO_MOUNT_CONTROL (mode 2, MAVLink targeting)
/// before each position item whose pitch or roll differs from what the commands before it give,
/// and each position item's yaw_deg reduced to what its param 4 must hold (unset where the
/// commands already give that heading). O(items).
std::vector<PlanItem> with_attitude_commands(const std::vector<PlanItem>& items, const std::optional<HomePosition>& home = {});

/// NAV commands whose params 5–7 are the vehicle's lat/lon/alt.
bool mav_command_has_position(int command);
/// Commands whose param 4 is the yaw angle.
bool mav_command_has_yaw(int command);
/// MAV_FRAME 0/5 (AMSL), 3/6 (relative), 10/11 (terrain); nullopt for others.
std::optional<AltitudeFrame> altitude_frame_from_mav(int mav_frame);
/// MAV_FRAME to write for a position item: its own when that still means item.frame.
int mav_frame_for(const PlanItem& item);
/// Fills lat/lon/alt/yaw of `item` from its params when the command carries a position. Lat and
/// lon both zero mean "the current position" to ArduPilot and PX4, so they give no position.
/// Returns an error message (empty when fine).
std::string position_from_mav_params(PlanItem& item);

// --- ZIP (KMZ, WPML), via libzip ---
bool looks_like_zip(const std::string& bytes);
std::vector<std::string> zip_entry_names(const std::string& path);
/// Throws kInput naming `path` and `entry` when it is missing, or when the entry inflates past
/// what `budget`'s memory holds.
std::string read_zip_entry(const std::string& path, const std::string& entry, const Budget& budget);
void write_zip(const std::string& path, const std::vector<std::pair<std::string, std::string>>& entries);

}  // namespace vantage::io::detail
