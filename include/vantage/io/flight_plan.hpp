#pragma once
/// A neutral flight-plan model with readers and writers for the mission formats vantage meets:
/// QGroundControl .plan, MAVLink "QGC WPL 110" text, KML / KMZ, Litchi CSV, DJI WPML KMZ and a
/// local `x,y,z[,yaw]` CSV. Readers keep each format's altitude semantics (AltitudeFrame);
/// plan_resolve.hpp turns them into local z. Format notes: shared/reference/flight-plan-formats.md.
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vantage/core/budget.hpp"

namespace vantage::io {

enum class PlanFormat {
  kQgcPlan,    ///< QGroundControl .plan (JSON)
  kWpl,        ///< MAVLink text waypoints, "QGC WPL 110" (Mission Planner .waypoints)
  kKml,        ///< KML: Placemark Points, else LineString vertices
  kKmz,        ///< zipped KML (doc.kml, else the first .kml inside)
  kLitchiCsv,  ///< Litchi Mission Hub CSV
  kDjiWpml,    ///< DJI WPML KMZ (wpmz/template.kml + wpmz/waylines.wpml)
  kLocalCsv,   ///< x,y,z[,yaw] in the input's local frame (metres, degrees)
};

/// What an item's altitude is measured from.
enum class AltitudeFrame {
  kAmsl,            ///< metres above mean sea level = the input's vertical datum (georeference.hpp)
  kRelativeToHome,  ///< metres above the home / takeoff point
  kAboveTerrain,    ///< metres above the surface under the item
  kClampToGround,   ///< on the surface; the altitude value is ignored (KML clampToGround)
  kLocal,           ///< local z of the input frame (metres); only with local positions
};

enum class PositionKind {
  kNone,        ///< a command without a vehicle position (camera trigger, speed, RTL, …)
  kGeographic,  ///< WGS84 lat/lon in degrees
  kLocal,       ///< x east / y north in the input's local frame, metres
};

/// Home / takeoff point. The altitude is AMSL (metres); unknown when the format stores none.
struct HomePosition {
  double lat_deg = 0;
  double lon_deg = 0;
  std::optional<double> alt_amsl_m;
};

/// A camera action a format attaches to a waypoint (Litchi actions and photo intervals, DJI WPML
/// action groups). MAVLink plans carry theirs as command items instead (206, 214, 2000, 203, …);
/// camera_events.hpp turns both into camera positions.
struct CameraAction {
  enum class Kind {
    kPhoto,          ///< one photo on reaching the item
    kStartDistance,  ///< a photo now and every `value` metres from this item on
    kStartTime,      ///< a photo now and every `value` seconds from this item on
    kStopInterval,   ///< ends kStartDistance / kStartTime
    kStartVideo,     ///< recording from this item on
    kStopVideo,      ///< recording ends here
    kHover,          ///< the aircraft stays `value` seconds at the item
    kSetHeading,     ///< the aircraft turns to heading `value` (degrees clockwise from north)
    kSetPitch,       ///< the gimbal tilts to pitch `value` (degrees, −90 nadir)
  };
  Kind kind = Kind::kPhoto;
  double value = 0;  ///< metres (kStartDistance), seconds (kStartTime, kHover) or degrees (kSetHeading, kSetPitch)
  /// For kSetHeading / kSetPitch: the format's name of the action ("action 5", "gimbalRotate").
  std::string source = {};
};

/// One mission item. Position items carry lat/lon (or local x/y) and an altitude in `frame`;
/// other items carry only what is needed to write them back (MAVLink command and params).
struct PlanItem {
  PositionKind position = PositionKind::kNone;
  double lat_deg = 0;     ///< when position == kGeographic
  double lon_deg = 0;     ///< when position == kGeographic
  double x_m = 0;         ///< when position == kLocal
  double y_m = 0;         ///< when position == kLocal
  double altitude_m = 0;  ///< in `frame` (metres)
  AltitudeFrame frame = AltitudeFrame::kAmsl;
  /// Camera attitude in force at this item, as the aircraft flies it: heading (degrees clockwise
  /// from north), gimbal pitch (0 horizontal, −90 nadir) and roll. Readers apply each format's
  /// state rules (a MAVLink CONDITION_YAW or DO_MOUNT_CONTROL holds for the following
  /// waypoints until changed; Litchi gimbal modes; WPML heading modes); unset when the plan
  /// does not say. MAVLink writers write param 4 only where the yaw is not what the commands
  /// already give, and insert a DO_MOUNT_CONTROL where the pitch or roll changes.
  std::optional<double> yaw_deg;
  std::optional<double> pitch_deg;
  std::optional<double> roll_deg;
  /// Where each angle came from, in the format's words ("NAV_WAYPOINT", "CONDITION_YAW",
  /// "DO_MOUNT_CONTROL", "gimbalpitchangle", "action 5", "poi", "gimbalRotate", "csv", …).
  std::string yaw_source, pitch_source, roll_source;
  /// Speed to fly to this item at, m/s, when the exported plan sets one: written as a
  /// DO_CHANGE_SPEED before it (QGC, WPL; only where it changes), Litchi's speed column, WPML's
  /// waypointSpeed. Read back from Litchi (speed > 0) and WPML (waypointSpeed); MAVLink plans
  /// keep their DO_CHANGE_SPEED items instead.
  std::optional<double> speed_mps;
  /// Camera actions on reaching this item, in the order the aircraft performs them (Litchi, WPML).
  std::vector<CameraAction> camera_actions;
  std::optional<int> mav_command;  ///< MAV_CMD where the format has one (QGC, WPL)
  int mav_frame = 0;               ///< MAV_FRAME as read (non-position items keep it on write)
  /// MAVLink params 1–7 as read (NaN = unset). For position items 4 (yaw) and 5–7 are rewritten
  /// from yaw_deg and the position on output.
  std::array<double, 7> mav_params{0, 0, 0, NAN, 0, 0, 0};
  bool auto_continue = true;
  std::string name;         ///< KML placemark name and the like; may be empty
  std::string description;  ///< KML placemark description (kept on a KML round trip); may be empty
  /// .plan pass-through: the item's original JSON (re-serialised, same values and key order)
  /// and its JSON pointer in FlightPlan::source_document. Empty for other formats.
  std::string source_json;
  std::string source_pointer;
  /// Where the item came from, for messages: "item 3", "item 2 (survey) row 5", "line 7".
  std::string source_location;

  bool has_position() const { return position != PositionKind::kNone; }
};

/// A mission in one neutral form. Built by read_flight_plan or plan_from_waypoints.
struct FlightPlan {
  std::vector<PlanItem> items;
  std::optional<HomePosition> home;  ///< the format's home (QGC plannedHomePosition, WPL row 0)
  /// The plan's own flight speed, m/s: QGC hoverSpeed (multirotor) or cruiseSpeed (fixed wing),
  /// WPML autoFlightSpeed. Time-triggered cameras are placed with it (camera_events.hpp).
  std::optional<double> speed_mps;
  /// The camera orientation a QGC survey / corridor scan states (CameraCalc.Landscape false:
  /// portrait, the sensor's long side along the track), with the item that says so; unset when
  /// the plan does not say. The audit's frustum follows it unless --orientation is given.
  std::optional<bool> camera_portrait;
  std::string camera_portrait_source;
  /// WPL: the home row's CURRENT column as read (written back as read; 1 when absent).
  std::optional<int> home_current;
  std::optional<PlanFormat> source_format;
  std::string source_path;  ///< the file read, for messages
  /// .plan pass-through: the whole original document. The .plan writer starts from it, so that
  /// geofence, rally points, complex items and every item vantage did not move stay as they were.
  std::string source_document;
  /// Assumptions the reader made that a report must state (DJI "relativeToGround" read as
  /// takeoff-relative, swapped lat/lon columns, ignored LineStrings, …).
  std::vector<std::string> notes;

  /// Number of items with a position. O(items).
  std::size_t position_count() const;
};

/// How DJI-legacy KML's "relativeToGround" is read (the format notes, §3.3).
enum class KmlRelativeMode {
  kAuto,               ///< takeoff-relative when the file uses the DJI "mis" namespace, else terrain
  kAboveTerrain,       ///< KML's own meaning: above the terrain under each point
  kRelativeToTakeoff,  ///< what DJI Pilot / GS Pro mean
};

struct PlanReadOptions {
  std::optional<PlanFormat> format;  ///< nullopt: detect_plan_format
  KmlRelativeMode kml_relative = KmlRelativeMode::kAuto;
  /// KML whose coordinates carry no altitude at all (lon,lat only): fly every point this many
  /// metres above the terrain (above takeoff with kml_relative kRelativeToTakeoff). Unset: such a
  /// KML is refused.
  std::optional<double> altitude_default_m;
  /// The memory the reading may take (a KMZ entry is inflated under it).
  Budget budget;
};

/// Format of an existing file, from its extension and, where that is ambiguous or missing, its
/// content (.kmz is opened to tell WPML from plain KMZ; .csv is told by its header). Throws
/// vantage::Error (kInput) "unknown flight-plan format" naming the file.
PlanFormat detect_plan_format(const std::string& path);

/// Format for writing `path`, from its extension only (.plan .waypoints .txt .kml .kmz .csv);
/// .kmz gives kKmz and .csv kLocalCsv (pass kDjiWpml / kLitchiCsv explicitly). nullopt if unknown.
std::optional<PlanFormat> plan_format_from_extension(const std::string& path);

/// Every format `path`'s extension may mean when written, the default first: one for .plan,
/// .waypoints/.txt/.wpl (WPL) and .kml; two for .kmz (plain KMZ, DJI WPML) and .csv (waypoint
/// CSV, Litchi CSV); none for an unknown extension. O(1).
std::vector<PlanFormat> plan_formats_for_extension(const std::string& path);

/// The format an output plan `path` is written in, from its extension; where that is ambiguous
/// (.csv, .kmz) the input plan's own format `input` is kept (a KML input gives KMZ), and with no
/// input the extension's default (waypoint CSV, KMZ). Throws a usage error naming the choices
/// (give --plan-format) when the extension is unknown or the input is neither candidate. O(1).
PlanFormat plan_format_for_output(const std::string& path, std::optional<PlanFormat> input);

/// Short names for the CLI: "qgc", "wpl", "kml", "kmz", "litchi", "wpml", "csv".
std::optional<PlanFormat> plan_format_from_name(std::string_view name);
std::string_view plan_format_name(PlanFormat format);
/// The format in words for messages: "a Litchi CSV", "the waypoint CSV x,y,z", "a DJI WPML KMZ", …
std::string_view plan_format_description(PlanFormat format);
std::string_view altitude_frame_name(AltitudeFrame frame);

/// Whether `format` can store positions of `kind` with altitudes in `frame`.
bool plan_format_supports(PlanFormat format, PositionKind kind, AltitudeFrame frame);

/// The frame a new plan in `format` is written in when the caller does not choose one
/// (AMSL for MAVLink and KML, takeoff-relative for Litchi and WPML, local for local CSV).
AltitudeFrame default_altitude_frame(PlanFormat format);

/// Reads a flight plan. Throws vantage::Error (kInput) naming the file and line or item for
/// malformed content, unsupported items or frames, and a plan with no position item; kIo when
/// the file cannot be read.
FlightPlan read_flight_plan(const std::string& path, const PlanReadOptions& options = {});

/// What writing `plan` as `format` would drop, one line each (empty: nothing): a .plan's
/// geofence and rally points and its survey items (flattened to their rows) in another format,
/// MAVLink command items (camera triggers, speed changes) in a format without commands, camera
/// actions in one without them. Callers warn with these before writing. O(items + document).
std::vector<std::string> plan_write_losses(const FlightPlan& plan, PlanFormat format);

/// Flight speed a DJI WPML file states when the plan has none (autoFlightSpeed, and waypointSpeed
/// of waypoints without their own), m/s: a cautious survey speed. plan_write_losses says when it
/// is used, since a reader then takes it as the plan's speed for time triggers.
constexpr double kWpmlDefaultSpeed_mps = 5.0;

/// Writes `plan` as `format`, atomically (temporary file + rename). Throws vantage::Error
/// (kUsage) when an item cannot be stored in that format (see plan_format_supports), kInput
/// for an empty plan, kIo on write failure. A .plan read earlier is written back from its
/// source_document, changing only the position and altitude of items whose values changed.
/// Rows of a complex item (survey) are patched inside its TransectStyleComplexItem.Items;
/// QGroundControl regenerates them if the survey is edited there. Formats without commands
/// (KML, Litchi, WPML, CSV) drop non-position items; Litchi and WPML write one photo per waypoint.
/// Numbers are written with the fewest digits that read back to the same double (shortest round
/// trip), so read → write → read keeps coordinates, altitudes and speeds bit for bit. WPML's
/// autoFlightSpeed is the plan's speed, else the first waypoint speed, else kWpmlDefaultSpeed_mps;
/// Litchi waypoints without a speed of their own get the plan's speed (0 = cruise when none).
void write_flight_plan(const std::string& path, const FlightPlan& plan, PlanFormat format);

}  // namespace vantage::io
