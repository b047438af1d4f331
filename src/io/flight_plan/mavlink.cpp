// MAVLink mission-item conventions shared by the QGC .plan and WPL readers and writers.
#include <fmt/format.h>
#include <cmath>

#include "vantage/core/error.hpp"

#include "io/flight_plan/formats.hpp"

namespace vantage::io::detail {

bool mav_command_has_position(int command) {
  switch (command) {
    case 16:  // NAV_WAYPOINT
    case 17:  // NAV_LOITER_UNLIM
    case 18:  // NAV_LOITER_TURNS
    case 19:  // NAV_LOITER_TIME
    case 21:  // NAV_LAND
    case 22:  // NAV_TAKEOFF
    case 31:  // NAV_LOITER_TO_ALT
    case 82:  // NAV_SPLINE_WAYPOINT
    case 84:  // NAV_VTOL_TAKEOFF
    case 85:  // NAV_VTOL_LAND
      return true;
    default:
      // DO_SET_ROI (201) and friends carry a location too, but of a target, not of the vehicle.
      return false;
  }
}

bool mav_command_has_yaw(int command) {
  switch (command) {
    case 16:
    case 17:
    case 21:
    case 22:
    case 84:
    case 85: return true;
    default: return false;  // LOITER_TURNS/TIME/TO_ALT use param 4 for the cross-track exit, SPLINE not at all
  }
}

std::optional<AltitudeFrame> altitude_frame_from_mav(int mav_frame) {
  switch (mav_frame) {
    case 0:  // GLOBAL
    case 5:  // GLOBAL_INT: degrees·1e7 on the wire, degrees in files
      return AltitudeFrame::kAmsl;
    case 3:  // GLOBAL_RELATIVE_ALT
    case 6: return AltitudeFrame::kRelativeToHome;
    case 10:  // GLOBAL_TERRAIN_ALT
    case 11: return AltitudeFrame::kAboveTerrain;
    default: return std::nullopt;
  }
}

int mav_frame_for(const PlanItem& item) {
  if (altitude_frame_from_mav(item.mav_frame) == item.frame) return item.mav_frame;
  switch (item.frame) {
    case AltitudeFrame::kRelativeToHome: return 3;
    case AltitudeFrame::kAboveTerrain: return 10;
    default: return 0;
  }
}

std::string position_from_mav_params(PlanItem& item) {
  item.position = PositionKind::kNone;
  if (!item.mav_command || !mav_command_has_position(*item.mav_command)) return {};
  const double lat = item.mav_params[4];
  const double lon = item.mav_params[5];
  const double alt = item.mav_params[6];
  if (std::isinf(lat) || std::isinf(lon)) return "latitude/longitude (params 5/6) is infinite";
  // NaN (QGC's null) or 0, 0 mean "where the vehicle is" for takeoff, land and loiter; a
  // waypoint without its position is a damaged item, never a silent skip.
  const bool needs_position = *item.mav_command == 16 || *item.mav_command == 82;
  if (std::isnan(lat) != std::isnan(lon))
    return std::isnan(lat) ? "latitude (param 5) is missing" : "longitude (param 6) is missing";
  if (std::isnan(lat) && needs_position) return "latitude/longitude (params 5/6) are missing";
  if (!std::isfinite(lat) || (lat == 0.0 && lon == 0.0)) return {};
  if (std::fabs(lat) > 90.0 || std::fabs(lon) > 180.0) {
    return "latitude/longitude out of range (" + std::to_string(lat) + ", " + std::to_string(lon) + ")";
  }
  const auto frame = altitude_frame_from_mav(item.mav_frame);
  if (!frame) {
    return "MAV_FRAME " + std::to_string(item.mav_frame) +
           " is not supported for a position item (0 AMSL, 3 relative to home, 10 terrain)";
  }
  if (!std::isfinite(alt)) return std::isinf(alt) ? "altitude (param 7) is infinite" : "altitude (param 7) is missing";
  item.position = PositionKind::kGeographic;
  item.lat_deg = lat;
  item.lon_deg = lon;
  item.altitude_m = alt;
  item.frame = *frame;
  if (mav_command_has_yaw(*item.mav_command) && std::isfinite(item.mav_params[3])) {
    item.yaw_deg = item.mav_params[3];
    item.yaw_source = "NAV_WAYPOINT";
  }
  return {};
}

namespace {

double wrap_heading(double deg) {
  const double h = std::fmod(deg, 360.0);
  return h < 0 ? h + 360.0 : h;
}

// An angle param: NaN is "unchanged" (nullopt); out of [lo, hi] or infinite is an error.
std::string angle_param(double v, double lo, double hi, const char* what, std::optional<double>& out) {
  out.reset();
  if (std::isnan(v)) return {};
  if (!std::isfinite(v) || v < lo || v > hi) return fmt::format("{} {} is outside [{}, {}] degrees", what, v, lo, hi);
  out = v;
  return {};
}

}  // namespace

std::string MavAttitudeState::apply(const PlanItem& item) {
  if (item.has_position()) nav_yaw_.reset();  // a waypoint's own yaw holds at that waypoint only
  if (!item.mav_command) return {};
  const auto& p = item.mav_params;
  std::optional<double> a, b, c;
  std::string err;
  switch (*item.mav_command) {
    case kMavCmdConditionYaw: {
      // common.xml: param 1 angle [0, 360] deg, 2 rate, 3 direction (-1 ccw, 1 cw, 0 shortest),
      // 4 relative (0 absolute heading, 1 offset from the current heading).
      if (!(err = angle_param(p[0], 0.0, 360.0, "CONDITION_YAW angle (param 1)", a)).empty()) return err;
      if (!a) return "CONDITION_YAW angle (param 1) is missing";
      if (!(p[2] == -1.0 || p[2] == 0.0 || p[2] == 1.0))
        return fmt::format("CONDITION_YAW direction (param 3) {} is not -1, 0 or 1", p[2]);
      if (!(p[3] == 0.0 || p[3] == 1.0)) return fmt::format("CONDITION_YAW relative (param 4) {} is not 0 or 1", p[3]);
      if (p[3] == 1.0) {
        // Relative to the heading in force; the plan must have stated one (a vantage rule: the
        // heading an autopilot holds by default depends on its parameters, WP_YAW_BEHAVIOR).
        // Relative to the heading in force: the one the plan stated last, else the course of the
        // leg being flown, which is where the autopilot's default heading mode points the nose.
        const std::optional<double> from = current_heading_ ? current_heading_ : course_;
        if (!from)
          return "CONDITION_YAW is relative (param 4 = 1) but no heading is set before it and no leg is flown while it "
                 "runs (give an absolute CONDITION_YAW or a NAV_WAYPOINT yaw first, or a waypoint before and after it)";
        vehicle_yaw_ = wrap_heading(*from + (p[2] == -1.0 ? -*a : *a));  // ArduPilot reads 0 as cw
        vehicle_yaw_source_ = current_heading_ ? "CONDITION_YAW" : "CONDITION_YAW relative to the course " + course_leg_;
      } else {
        vehicle_yaw_ = wrap_heading(*a);
        vehicle_yaw_source_ = "CONDITION_YAW";
      }
      current_heading_ = vehicle_yaw_;
      return {};
    }
    case kMavCmdDoMountControl: {
      // param 1 pitch, 2 roll, 3 yaw (deg, the vehicle's frame), 7 MAV_MOUNT_MODE. ArduPilot
      // ignores param 7 and Mission Planner writes 0 there, so 0 (and NaN) read as "angles";
      // 2 is MAVLINK_TARGETING; retract, neutral, RC and ROI modes are refused.
      if (!std::isnan(p[6]) && p[6] != 0.0 && p[6] != 2.0)
        return fmt::format("DO_MOUNT_CONTROL mount mode (param 7) {} does not point the gimbal by angles (0 or 2 do)", p[6]);
      if (!(err = angle_param(p[0], -180.0, 180.0, "DO_MOUNT_CONTROL pitch (param 1)", a)).empty()) return err;
      if (!(err = angle_param(p[1], -180.0, 180.0, "DO_MOUNT_CONTROL roll (param 2)", b)).empty()) return err;
      if (!(err = angle_param(p[2], -180.0, 180.0, "DO_MOUNT_CONTROL yaw (param 3)", c)).empty()) return err;
      if (a) pitch_ = a, pitch_source_ = "DO_MOUNT_CONTROL";
      if (b) roll_ = b, roll_source_ = "DO_MOUNT_CONTROL";
      if (c) gimbal_yaw_ = c, gimbal_earth_ = false, gimbal_yaw_source_ = "DO_MOUNT_CONTROL";
      return {};
    }
    case kMavCmdDoGimbalManagerPitchYaw: {
      // param 1 pitch, 2 yaw [-180, 180] deg (NaN: unchanged), 5 GIMBAL_MANAGER_FLAGS: 1 retract,
      // 2 neutral, 16 yaw lock / 64 yaw in earth frame (yaw from north, else from the nose).
      const double flags = std::isfinite(p[4]) ? p[4] : 0.0;
      if (flags < 0 || flags != std::floor(flags) || flags > 65535)
        return fmt::format("DO_GIMBAL_MANAGER_PITCHYAW flags (param 5) {} is not a flag set", p[4]);
      const auto f = static_cast<unsigned>(flags);
      if (f & 3u) return "DO_GIMBAL_MANAGER_PITCHYAW flags (param 5) retract or neutral the gimbal; vantage needs its angles";
      if (!(err = angle_param(p[0], -180.0, 180.0, "DO_GIMBAL_MANAGER_PITCHYAW pitch (param 1)", a)).empty()) return err;
      if (!(err = angle_param(p[1], -180.0, 180.0, "DO_GIMBAL_MANAGER_PITCHYAW yaw (param 2)", c)).empty()) return err;
      if (a) pitch_ = a, pitch_source_ = "DO_GIMBAL_MANAGER_PITCHYAW";
      if (c) gimbal_yaw_ = c, gimbal_earth_ = (f & (16u | 64u)) != 0, gimbal_yaw_source_ = "DO_GIMBAL_MANAGER_PITCHYAW";
      return {};
    }
    default:
      if (item.has_position() && mav_command_has_yaw(*item.mav_command) && std::isfinite(p[3]))
        nav_yaw_ = current_heading_ = wrap_heading(p[3]);
      return {};
  }
}

std::string MavAttitudeState::fill(PlanItem& item) const {
  item.yaw_deg.reset(), item.pitch_deg.reset(), item.roll_deg.reset();
  item.yaw_source.clear(), item.pitch_source.clear(), item.roll_source.clear();
  if (gimbal_yaw_ && gimbal_earth_) {
    item.yaw_deg = wrap_heading(*gimbal_yaw_), item.yaw_source = gimbal_yaw_source_;
  } else if (nav_yaw_ || vehicle_yaw_) {
    const double offset = gimbal_yaw_.value_or(0.0);
    const std::string source = nav_yaw_ ? "NAV_WAYPOINT" : vehicle_yaw_source_;
    item.yaw_deg = wrap_heading(nav_yaw_.value_or(vehicle_yaw_.value_or(0.0)) + offset);
    item.yaw_source = offset != 0.0 ? source + "+" + gimbal_yaw_source_ : source;
  } else if (gimbal_yaw_ && *gimbal_yaw_ != 0.0) {
    return gimbal_yaw_source_ +
           " turns the gimbal relative to the vehicle's heading, which the plan does not state before "
           "this item (set a CONDITION_YAW or NAV_WAYPOINT yaw, or lock the gimbal's yaw to north)";
  }
  if (pitch_) item.pitch_deg = pitch_, item.pitch_source = pitch_source_;
  if (roll_) item.roll_deg = roll_, item.roll_source = roll_source_;
  return {};
}

std::vector<std::pair<std::optional<double>, std::string>> command_courses(const std::vector<PlanItem>& items,
                                                                           const std::optional<HomePosition>& home) {
  std::vector<std::pair<std::optional<double>, std::string>> out(items.size());
  constexpr double kDeg = M_PI / 180.0;
  const auto bearing = [&](double lat1, double lon1, double lat2, double lon2) -> std::optional<double> {
    const double p1 = lat1 * kDeg, p2 = lat2 * kDeg, dl = (lon2 - lon1) * kDeg;
    const double y = std::sin(dl) * std::cos(p2), x = std::cos(p1) * std::sin(p2) - std::sin(p1) * std::cos(p2) * std::cos(dl);
    if (std::hypot(x, y) < 1e-12) return std::nullopt;  // a leg of no length (under ~6 cm) has no course
    return wrap_heading(std::atan2(y, x) / kDeg);
  };
  // Initial great-circle bearing of each leg, from the last geographic position before a run of
  // commands (or home) to the first after it.
  std::optional<std::size_t> before;
  for (std::size_t k = 0; k < items.size(); ++k) {
    if (items[k].position == PositionKind::kGeographic) {
      before = k;
      continue;
    }
    if (items[k].has_position()) continue;
    std::size_t next = k + 1;
    while (next < items.size() && items[next].position != PositionKind::kGeographic) ++next;
    if (next == items.size() || (!before && !home)) continue;
    const PlanItem& b = items[next];
    const double lat0 = before ? items[*before].lat_deg : home->lat_deg, lon0 = before ? items[*before].lon_deg : home->lon_deg;
    const std::string from = before ? items[*before].source_location : std::string("home");
    out[k] = {bearing(lat0, lon0, b.lat_deg, b.lon_deg), "(" + from + " to " + b.source_location + ")"};
  }
  return out;
}

void apply_mav_attitudes(FlightPlan& plan, const std::string& path) {
  MavAttitudeState state;
  const auto courses = command_courses(plan.items, plan.home);
  for (std::size_t k = 0; k < plan.items.size(); ++k) {
    PlanItem& item = plan.items[k];
    state.set_course(courses[k].first, courses[k].second);
    std::string err = state.apply(item);
    if (err.empty() && item.has_position()) err = state.fill(item);
    if (!err.empty()) throw_input_error(path, 0, item.source_location + ": " + err);
  }
}

std::vector<PlanItem> with_attitude_commands(const std::vector<PlanItem>& items, const std::optional<HomePosition>& home) {
  std::vector<PlanItem> out;
  MavAttitudeState state;
  const auto courses = command_courses(items, home);
  constexpr double kSame_deg = 1e-9;
  const auto differs = [&](std::optional<double> want, std::optional<double> have) {
    return want && (!have || std::fabs(*want - *have) > kSame_deg);
  };
  for (std::size_t k = 0; k < items.size(); ++k) {
    const PlanItem& in = items[k];
    if (!in.has_position()) {
      state.set_course(courses[k].first, courses[k].second);
      state.apply(in);  // a command as read: its errors were reported when it was read
      out.push_back(in);
      continue;
    }
    if (differs(in.pitch_deg, state.pitch_deg()) || differs(in.roll_deg, state.roll_deg())) {
      PlanItem mount;
      mount.mav_command = kMavCmdDoMountControl;
      mount.mav_frame = 2;  // MAV_FRAME_MISSION
      // Yaw NaN: the gimbal keeps its yaw; mode 2: MAVLINK_TARGETING.
      mount.mav_params = {in.pitch_deg.value_or(NAN), in.roll_deg.value_or(NAN), NAN, 0.0, 0.0, 0.0, 2.0};
      mount.source_location = in.source_location;
      state.apply(mount);
      out.push_back(mount);
    }
    PlanItem item = in;
    const bool yaw_param = mav_command_has_yaw(in.mav_command.value_or(kMavCmdNavWaypoint));
    const bool own = yaw_param && in.mav_command && std::isfinite(in.mav_params[3]);
    const auto same = [&](double a, double b) { return std::fabs(wrap_heading(a - b + 180.0) - 180.0) <= kSame_deg; };
    // Param 4 carries the vehicle heading; it is written only where the commands before do not
    // already give this camera heading (an unchanged plan keeps its NaN there, or its own value).
    std::optional<double> expected;
    if (state.vehicle_yaw_deg()) expected = wrap_heading(*state.vehicle_yaw_deg() + state.gimbal_yaw_offset_deg());
    if (!in.yaw_deg) {
      item.yaw_deg.reset();
    } else if (state.gimbal_yaw_absolute()) {
      item.yaw_deg = own ? std::optional<double>(in.mav_params[3]) : std::nullopt;  // the gimbal's yaw is the camera's
    } else if (own && same(*in.yaw_deg - state.gimbal_yaw_offset_deg(), in.mav_params[3])) {
      item.yaw_deg = in.mav_params[3];
    } else if (!own && expected && same(*in.yaw_deg, *expected)) {
      item.yaw_deg.reset();
    } else {
      item.yaw_deg = wrap_heading(*in.yaw_deg - state.gimbal_yaw_offset_deg());
    }
    if (yaw_param) item.mav_params[3] = item.yaw_deg.value_or(NAN);
    state.apply(item);
    out.push_back(std::move(item));
  }
  return out;
}

std::vector<PlanItem> with_speed_commands(const std::vector<PlanItem>& items) {
  std::vector<PlanItem> out;
  std::optional<double> current;
  for (const PlanItem& item : items) {
    if (item.has_position() && item.speed_mps && (!current || std::fabs(*item.speed_mps - *current) > 0.05)) {
      PlanItem speed;
      speed.mav_command = kMavCmdDoChangeSpeed;
      speed.mav_frame = 2;  // MAV_FRAME_MISSION: a command without a position
      speed.mav_params = {1.0, *item.speed_mps, -1.0, 0.0, 0.0, 0.0, 0.0};
      speed.source_location = item.source_location;
      out.push_back(speed);
      current = item.speed_mps;
    }
    out.push_back(item);
  }
  return out;
}

}  // namespace vantage::io::detail
