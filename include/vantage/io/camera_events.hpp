#pragma once
/// Camera positions of a flight plan as the autopilot fires them: MAVLink trigger commands
/// (206 distance, 214 interval, 2000/2001 image capture, 203 digicam, 2500/2501 video, 178 speed,
/// NAV_WAYPOINT / LOITER_TIME hold), Litchi and DJI WPML camera actions (flight_plan.hpp
/// CameraAction). The plan is replayed in item order along straight legs between its resolved
/// waypoints.
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vantage/core/types.hpp"
#include "vantage/io/flight_plan.hpp"
#include "vantage/io/plan_resolve.hpp"

namespace vantage::io {

/// The rule that placed a camera position.
enum class CameraRule {
  kWaypoint,    ///< a photo at a waypoint because the audit was asked for waypoints
  kPhoto,       ///< one commanded photo (203, 2000 with count 1, Litchi action 1, WPML takePhoto)
  kDistance,    ///< distance trigger (206, Litchi photo_distinterval, WPML multipleDistance)
  kTime,        ///< time trigger (214, 2000 with an interval, Litchi photo_timeinterval, WPML multipleTiming)
  kVideo,       ///< a video frame on a recording stretch (2500/2501, Litchi 2/3, WPML start/stopRecord)
  kAlongTrack,  ///< every STEP metres along the legs because the audit was asked for that
};

/// "waypoint", "photo", "distance", "time", "video", "along_track".
std::string_view camera_rule_name(CameraRule rule);

struct CameraEvent {
  Vec3 position = Vec3::Zero();  ///< local frame, metres
  CameraRule rule = CameraRule::kWaypoint;
  std::size_t item_index = 0;  ///< FlightPlan::items index of the command / action that set the rule
  /// The camera attitude the plan commands at this photo (degrees; Waypoint's conventions) and
  /// where it came from: the attitude in force (the last waypoint's, then the commands and
  /// actions since), and on a leg without a stated heading the leg's own ("transect"). Unset
  /// angles are left to the audit's defaults (nadir, along the track).
  std::optional<double> yaw_deg, pitch_deg, roll_deg;
  std::string yaw_source, pitch_source, roll_source;
};

struct CameraEventOptions {
  /// Speed for time triggers when the plan states none (--speed), m/s.
  std::optional<double> speed_mps;
  /// Spacing of the frames placed on a video stretch, metres.
  double video_step_m = 2.0;
};

struct CameraEvents {
  std::vector<CameraEvent> events;            ///< in flight order
  std::map<std::string, std::size_t> counts;  ///< events per camera_rule_name
  std::vector<std::string> notes;             ///< assumptions (speed used, triggers left on at the end, …)
};

/// Whether `plan` has any camera command or action (then `audit` uses its events by default).
/// O(items).
bool plan_has_camera_rules(const FlightPlan& plan);

/// Replays `plan` and returns the camera positions its triggers produce. `waypoints` and
/// `report` are resolve_plan's output for `plan` (one waypoint per position item, report.waypoints
/// naming the item). Distance triggers fire when the straight-line distance from the last photo
/// reaches the trigger distance, as ArduPilot and PX4 measure it (within 1 mm); 206 fires at once
/// when its param 3 is 1; Litchi and WPML intervals and IMAGE_START_CAPTURE fire at once. Time
/// triggers use, in this order, the last DO_CHANGE_SPEED, the item's speed, the plan's speed and
/// options.speed_mps; holds (NAV_WAYPOINT param 1, Litchi stay, WPML hover) add time at the
/// waypoint. Throws vantage::Error (kInput) naming the plan and item when a time trigger has no
/// speed ("give --speed"), or a trigger value is not a finite positive number. O(items + events).
CameraEvents plan_camera_events(const FlightPlan& plan, const std::vector<Waypoint>& waypoints, const ResolveReport& report,
                                const CameraEventOptions& options = {});

}  // namespace vantage::io
