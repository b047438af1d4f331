// Litchi Mission Hub CSV: columns mapped by header name, units from the suffix; notes §3.5.
#include <cmath>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "io/flight_plan/formats.hpp"
#include "io/input_text.hpp"
#include "vantage/core/error.hpp"

namespace vantage::io::detail {
namespace {
constexpr double kMetresPerFoot = 0.3048;
constexpr double kMpsPerMph = 0.44704;  // 1609.344 m / 3600 s
constexpr int kActionSlots = 15;        // actiontype1 … actiontype15

// Columns of a Litchi header row, found by name; each quantity's unit comes from the name's
// suffix: altitude(m) or altitude(ft), speed(m/s), speed(km/h) or speed(mph).
struct LitchiColumns {
  std::size_t lat = 0, lon = 0, alt = 0;
  double alt_scale = 1.0;    // to metres
  double speed_scale = 1.0;  // to m/s
  double dist_scale = 1.0;   // photo_distinterval to metres
  std::string speed_name = "speed(m/s)";
  std::optional<std::size_t> heading, mode, speed, photo_time, photo_dist;
  std::optional<std::size_t> gimbal_mode, gimbal_pitch, poi_lat, poi_lon, poi_alt, poi_mode;
  double poi_alt_scale = 1.0;
  std::vector<std::pair<std::size_t, std::size_t>> actions;  // (actiontypeN, actionparamN)
};

// A header cell split into its name and its unit: "speed(mph)" → ("speed", "mph").
std::pair<std::string, std::string> name_and_unit(std::string_view cell) {
  const std::string lower = to_lower(trim(cell));
  const auto open = lower.find('(');
  if (open == std::string::npos || lower.back() != ')') return {lower, ""};
  return {std::string(trim(std::string_view(lower).substr(0, open))), lower.substr(open + 1, lower.size() - open - 2)};
}

LitchiColumns litchi_columns(const std::vector<std::string_view>& header, const std::string& path, long header_line) {
  struct Column {
    std::size_t index;
    std::string unit, cell;
  };
  std::map<std::string, Column> column;
  for (std::size_t c = 0; c < header.size(); ++c) {
    auto [name, unit] = name_and_unit(header[c]);
    column.emplace(name, Column{c, unit, std::string(trim(header[c]))});
  }
  const auto find_column = [&](const std::string& name) -> const Column* {
    const auto it = column.find(name);
    return it == column.end() ? nullptr : &it->second;
  };
  const auto require = [&](const std::string& name, const std::string& shown) {
    const Column* c = find_column(name);
    if (!c) throw_input_error(path, header_line, "missing column '" + shown + "'");
    return c;
  };
  // A unit vantage does not know is an error naming the column, never a silent metre.
  const auto length_scale = [&](const Column& c) {
    if (c.unit == "m" || (c.unit.empty() && c.cell.find('(') == std::string::npos)) return 1.0;
    if (c.unit == "ft") return kMetresPerFoot;
    throw_input_error(path, header_line, "column '" + c.cell + "': unknown length unit '" + c.unit + "' (m or ft)");
  };
  const auto speed_scale = [&](const Column& c) {
    if (c.unit == "m/s" || (c.unit.empty() && c.cell.find('(') == std::string::npos)) return 1.0;
    if (c.unit == "km/h" || c.unit == "kmh" || c.unit == "kph") return 1.0 / 3.6;
    if (c.unit == "mph") return kMpsPerMph;
    throw_input_error(path, header_line, "column '" + c.cell + "': unknown speed unit '" + c.unit + "' (m/s, km/h or mph)");
  };
  LitchiColumns cols;
  cols.lat = require("latitude", "latitude")->index;
  cols.lon = require("longitude", "longitude")->index;
  const Column* alt = require("altitude", "altitude(m)' or 'altitude(ft)");
  cols.alt = alt->index;
  cols.alt_scale = length_scale(*alt);
  if (const Column* c = find_column("heading")) cols.heading = c->index;
  if (const Column* c = find_column("altitudemode")) cols.mode = c->index;
  if (const Column* c = find_column("speed")) {
    cols.speed = c->index;
    cols.speed_scale = speed_scale(*c);
    cols.speed_name = c->cell;
  }
  if (const Column* c = find_column("photo_timeinterval")) cols.photo_time = c->index;
  if (const Column* c = find_column("photo_distinterval")) {
    cols.photo_dist = c->index;
    cols.dist_scale = length_scale(*c);
  }
  if (const Column* c = find_column("gimbalmode")) cols.gimbal_mode = c->index;
  if (const Column* c = find_column("gimbalpitchangle")) cols.gimbal_pitch = c->index;
  if (const Column* c = find_column("poi_latitude")) cols.poi_lat = c->index;
  if (const Column* c = find_column("poi_longitude")) cols.poi_lon = c->index;
  if (const Column* c = find_column("poi_altitudemode")) cols.poi_mode = c->index;
  if (const Column* c = find_column("poi_altitude")) {
    cols.poi_alt = c->index;
    cols.poi_alt_scale = length_scale(*c);
  }
  for (int k = 1; k <= kActionSlots; ++k) {
    const Column* type = find_column("actiontype" + std::to_string(k));
    const Column* param = find_column("actionparam" + std::to_string(k));
    if (type && param) cols.actions.emplace_back(type->index, param->index);
  }
  return cols;
}
// Litchi's documented ranges: gimbal pitch −90 (nadir) to 30 degrees, heading 0 to 360.
constexpr double kMinPitch_deg = -90.0, kMaxPitch_deg = 30.0;

// The gimbal pitch that points the camera from the waypoint at the POI (gimbalmode 1): both
// heights above the takeoff point, the horizontal distance on a local tangent plane.
double pitch_towards_poi(const PlanItem& wp, double poi_lat, double poi_lon, double poi_alt_m) {
  constexpr double kEarthRadius_m = 6378137.0;
  constexpr double kDeg = M_PI / 180.0;
  const double dn = (poi_lat - wp.lat_deg) * kDeg * kEarthRadius_m;
  const double de = (poi_lon - wp.lon_deg) * kDeg * kEarthRadius_m * std::cos(wp.lat_deg * kDeg);
  return std::atan2(poi_alt_m - wp.altitude_m, std::hypot(de, dn)) / kDeg;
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
  // The photo interval in force on the leg leaving the previous waypoint (Litchi shoots every
  // photo_distinterval metres / photo_timeinterval seconds from a waypoint to the next).
  double prev_dist = -1, prev_time = -1;
  // The pitch the last "tilt camera" action left: the gimbal stays there while gimbalmode is 0.
  std::optional<double> held_pitch;
  std::string held_pitch_source;
  for (++n; n < lines.size(); ++n) {
    const long line = static_cast<long>(n + 1);
    if (trim(lines[n]).empty()) continue;
    const auto fields = split(lines[n], ',');
    if (fields.size() != header.size()) {
      throw_input_error(path, line,
                        "expected " + std::to_string(header.size()) + " columns, found " + std::to_string(fields.size()));
    }
    const auto number = [&](std::size_t c) {
      double v = 0;
      if (!parse_finite(fields[c], v)) {
        throw_input_error(path, line, std::string(trim(header[c])) + " '" + std::string(fields[c]) + "' is not a finite number");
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
    if (cols.heading) {
      item.yaw_deg = number(*cols.heading);
      if (!(*item.yaw_deg >= 0.0 && *item.yaw_deg <= 360.0))
        throw_input_error(path, line, "heading(deg) " + format_number(*item.yaw_deg) + " is outside 0-360");
      item.yaw_source = "heading(deg)";
    }
    // gimbalmode 0: Litchi leaves the gimbal alone (where the last action 5 put it); 1: it points
    // at the POI; 2: it interpolates gimbalpitchangle between waypoints.
    const double gmode = cols.gimbal_mode ? number(*cols.gimbal_mode) : 0.0;
    if (gmode == 2.0) {
      if (!cols.gimbal_pitch) throw_input_error(path, line, "gimbalmode 2 (interpolate) needs the gimbalpitchangle column");
      const double pitch = number(*cols.gimbal_pitch);
      if (!(pitch >= kMinPitch_deg && pitch <= kMaxPitch_deg))
        throw_input_error(path, line, "gimbalpitchangle " + format_number(pitch) + " is outside -90 to 30");
      item.pitch_deg = pitch, item.pitch_source = "gimbalpitchangle";
    } else if (gmode == 1.0) {
      if (!cols.poi_lat || !cols.poi_lon || !cols.poi_alt)
        throw_input_error(path, line, "gimbalmode 1 (focus POI) needs the poi_latitude, poi_longitude and poi_altitude columns");
      const double plat = number(*cols.poi_lat), plon = number(*cols.poi_lon), palt = number(*cols.poi_alt) * cols.poi_alt_scale;
      if (plat == 0.0 && plon == 0.0)
        throw_input_error(path, line, "gimbalmode 1 (focus POI) but the row has no POI (poi_latitude/longitude 0)");
      if (std::abs(plat) > 90.0 || std::abs(plon) > 180.0)
        throw_input_error(path, line, "poi_latitude/poi_longitude out of range");
      const double pmode = cols.poi_mode ? number(*cols.poi_mode) : 0.0;
      // Both heights must share a reference for the angle: above takeoff for both (mode 0).
      if (pmode != 0.0 || mode != 0.0)
        throw_input_error(path, line,
                          "gimbalmode 1 (focus POI): the gimbal pitch needs the waypoint and the POI above "
                          "takeoff (altitudemode and poi_altitudemode 0); vantage has no terrain for the other");
      const double pitch = pitch_towards_poi(item, plat, plon, palt);
      if (pitch < kMinPitch_deg)
        throw_input_error(path, line, "gimbalmode 1: the POI is straight below; the pitch would be below -90");
      item.pitch_deg = std::min(pitch, kMaxPitch_deg), item.pitch_source = "poi";
    } else if (gmode == 0.0) {
      if (held_pitch) item.pitch_deg = held_pitch, item.pitch_source = held_pitch_source;
    } else {
      throw_input_error(path, line,
                        "gimbalmode " + format_number(gmode) + " is not 0 (disabled), 1 (focus POI) or 2 (interpolate)");
    }
    item.source_location = "line " + std::to_string(line);
    if (cols.speed) {
      const double v = number(*cols.speed) * cols.speed_scale;
      if (!std::isfinite(v) || v < 0 || v > 100)
        throw_input_error(path, line, cols.speed_name + " must be 0 (cruise) to 100 m/s");
      if (v > 0) item.speed_mps = v;
    }
    double dist = cols.photo_dist ? number(*cols.photo_dist) : -1.0;
    if (dist > 0) dist *= cols.dist_scale;
    const double time = cols.photo_time ? number(*cols.photo_time) : -1.0;
    if (!std::isfinite(dist) || !std::isfinite(time)) throw_input_error(path, line, "photo interval is not a finite number");
    const bool dist_on = dist > 0, time_on = time > 0;
    const bool changes = (dist_on ? dist : -1.0) != prev_dist || (time_on ? time : -1.0) != prev_time;
    using Kind = CameraAction::Kind;
    if (changes && (prev_dist > 0 || prev_time > 0)) item.camera_actions.push_back({Kind::kStopInterval, 0});
    for (const auto& [type_col, param_col] : cols.actions) {
      const double type = number(type_col), param = number(param_col);
      if (type == 0) item.camera_actions.push_back({Kind::kHover, param / 1000.0});  // stay, ms
      if (type == 1) item.camera_actions.push_back({Kind::kPhoto, 0});
      if (type == 2) item.camera_actions.push_back({Kind::kStartVideo, 0});
      if (type == 3) item.camera_actions.push_back({Kind::kStopVideo, 0});
      if (type == 4) {
        if (!(param >= 0.0 && param <= 360.0))
          throw_input_error(path, line, "action 4 (rotate aircraft) heading " + format_number(param) + " is outside 0-360");
        item.camera_actions.push_back({Kind::kSetHeading, param, "action 4"});
      }
      if (type == 5) {
        if (!(param >= kMinPitch_deg && param <= kMaxPitch_deg))
          throw_input_error(path, line, "action 5 (tilt camera) pitch " + format_number(param) + " is outside -90 to 30");
        item.camera_actions.push_back({Kind::kSetPitch, param, "action 5"});
        held_pitch = param, held_pitch_source = "action 5";
      }
    }
    if (changes && dist_on) item.camera_actions.push_back({Kind::kStartDistance, dist});
    if (changes && time_on) item.camera_actions.push_back({Kind::kStartTime, time});
    prev_dist = dist_on ? dist : -1.0;
    prev_time = time_on ? time : -1.0;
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
  // A plan that carries camera actions (read from Litchi or WPML) keeps them; otherwise one photo
  // (action 1) at each waypoint, since vantage's waypoints are photo positions.
  bool has_actions = false;
  for (const PlanItem& item : plan.items) has_actions = has_actions || !item.camera_actions.empty();
  double dist = -1, time = -1;  // the interval in force from this waypoint on
  for (const PlanItem& item : plan.items) {
    if (!item.has_position()) continue;
    std::vector<std::pair<int, double>> actions;
    if (!has_actions) actions.emplace_back(1, 0);
    for (const CameraAction& a : item.camera_actions) {
      switch (a.kind) {
        case CameraAction::Kind::kPhoto: actions.emplace_back(1, 0); break;
        case CameraAction::Kind::kStartVideo: actions.emplace_back(2, 0); break;
        case CameraAction::Kind::kStopVideo: actions.emplace_back(3, 0); break;
        case CameraAction::Kind::kHover: actions.emplace_back(0, std::round(a.value * 1000.0)); break;
        case CameraAction::Kind::kStopInterval: dist = time = -1; break;
        case CameraAction::Kind::kStartDistance: dist = a.value; break;
        case CameraAction::Kind::kStartTime: time = a.value; break;
        case CameraAction::Kind::kSetHeading: actions.emplace_back(4, a.value); break;
        case CameraAction::Kind::kSetPitch: actions.emplace_back(5, a.value); break;
      }
    }
    if (actions.size() > static_cast<std::size_t>(kActionSlots))
      throw_usage_error("Litchi holds at most 15 actions per waypoint; " + item.source_location + " has " +
                        std::to_string(actions.size()));
    // Gimbal interpolated to the item's pitch (nadir when it has none). Litchi's ranges.
    const double pitch = item.pitch_deg.value_or(-90.0);
    if (!(pitch >= kMinPitch_deg && pitch <= kMaxPitch_deg))
      throw_usage_error("Litchi's gimbal pitch runs from -90 to 30 degrees; " + item.source_location + " has " +
                        format_number(pitch));
    // Only headings outside 0-360 are wrapped: adding 360 to one inside would round away its last bits.
    double heading = item.yaw_deg.value_or(0.0);
    if (!(heading >= 0.0 && heading <= 360.0)) heading = std::fmod(std::fmod(heading, 360.0) + 360.0, 360.0);
    out << format_number(item.lat_deg) << ',' << format_number(item.lon_deg) << ',' << format_number(item.altitude_m) << ','
        << format_number(heading) << ",0,0,2," << format_number(pitch);
    for (std::size_t k = 0; k < static_cast<std::size_t>(kActionSlots); ++k) {
      if (k < actions.size()) out << ',' << actions[k].first << ',' << format_number(actions[k].second);
      else out << ",-1,0";
    }
    // Speed 0 is Litchi's "cruise speed of the mission", which the CSV does not hold: the plan's
    // own speed is written instead where it has one, so time triggers keep their spacing.
    const double speed = item.speed_mps ? *item.speed_mps : plan.speed_mps.value_or(0.0);
    out << ',' << (item.frame == AltitudeFrame::kAboveTerrain ? 1 : 0) << ',' << format_number(speed) << ",0,0,0,0,"
        << format_number(time) << ',' << format_number(dist) << "\n";
  }
  return out.str();
}

}  // namespace vantage::io::detail
