// DJI WPML KMZ: wpmz/template.kml (the editable template) and wpmz/waylines.wpml (the route
// the aircraft executes); format notes §3.4.
#include <fmt/format.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "io/flight_plan/formats.hpp"
#include "io/flight_plan/xml.hpp"

namespace vantage::io::detail {
namespace {

constexpr const char* kTemplateEntry = "wpmz/template.kml";
constexpr const char* kWaylinesEntry = "wpmz/waylines.wpml";
constexpr const char* kWpmlNamespace = "http://www.dji.com/wpmz/1.0.2";

struct Source {
  std::string file;  // "mission.kmz/wpmz/template.kml", for messages
  std::string text;
};

double number_of(const pugi::xml_node& node, const Source& src, std::string_view what) {
  double v = 0;
  if (!node) throw_input_error(src.file, 0, "missing " + std::string(what));
  if (!parse_finite(text_of(node), v)) {
    throw_input_error(src.file, line_of(node, src.text), std::string(what) + " '" + text_of(node) + "' is not a finite number");
  }
  return v;
}

/// DJI headings run −180…180, clockwise from north; ours 0…360.
double yaw_from_dji(double angle_deg) { return angle_deg < 0 ? angle_deg + 360.0 : angle_deg; }
double dji_from_yaw(double yaw_deg) {
  const double a = std::fmod(yaw_deg, 360.0);
  return a > 180.0 ? a - 360.0 : (a <= -180.0 ? a + 360.0 : a);
}

// An angle element in [lo, hi] degrees, else an error naming it and its line.
double angle_of(const pugi::xml_node& node, const Source& src, std::string_view what, double lo, double hi) {
  const double v = number_of(node, src, what);
  if (!(v >= lo && v <= hi))
    throw_input_error(src.file, line_of(node, src.text), fmt::format("{} {} is outside [{}, {}] degrees", what, v, lo, hi));
  return v;
}
// DJI's headings run −180…180 (waypointHeadingAngle, aircraftHeading, gimbalYawRotateAngle); the
// gimbal's pitch −120…45 covers every payload DJI lists (−90 nadir).
constexpr double kMinPitch_deg = -120.0, kMaxPitch_deg = 45.0;

/// The heading a waypointHeadingParam gives, with its source; nullopt for followWayline (the
/// route's direction: the audit's along-track) and manually (the pilot's: unknown, noted).
std::optional<double> heading_of(const pugi::xml_node& param, const Source& src, const PlanItem& at, std::string& source,
                                 FlightPlan& plan) {
  source.clear();
  if (!param) return std::nullopt;
  const std::string mode = text_of(child_named(param, "waypointHeadingMode"));
  if (mode == "followWayline" || mode.empty()) return std::nullopt;
  if (mode == "manually") {
    plan.notes.push_back(src.file + " line " + std::to_string(line_of(param, src.text)) +
                         ": waypointHeadingMode manually (the pilot's heading) is audited along the track");
    return std::nullopt;
  }
  if (mode == "towardPOI") {
    // The nose points at waypointPoiPoint "lat,lon,alt": the bearing from the waypoint.
    const pugi::xml_node poi = child_named(param, "waypointPoiPoint");
    const std::string text = text_of(poi);
    const auto parts = split(text, ',');
    double lat = 0, lon = 0;
    if (!poi || parts.size() < 2 || !parse_finite(parts[0], lat) || !parse_finite(parts[1], lon) || std::fabs(lat) > 90 ||
        std::fabs(lon) > 180 || (lat == 0 && lon == 0))
      throw_input_error(src.file, line_of(param, src.text),
                        "waypointHeadingMode towardPOI needs a waypointPoiPoint \"lat,lon,alt\"");
    constexpr double kDeg = M_PI / 180.0;
    const double de = (lon - at.lon_deg) * std::cos(at.lat_deg * kDeg), dn = lat - at.lat_deg;
    if (std::hypot(de, dn) < 1e-12)
      throw_input_error(src.file, line_of(param, src.text), "waypointHeadingMode towardPOI: the POI is at the waypoint");
    source = "towardPOI";
    return yaw_from_dji(std::atan2(de, dn) / kDeg);
  }
  if (mode != "fixed" && mode != "smoothTransition")
    throw_input_error(src.file, line_of(param, src.text),
                      "unknown waypointHeadingMode '" + mode + "' (followWayline, manually, fixed, smoothTransition, towardPOI)");
  const pugi::xml_node angle = child_named(param, "waypointHeadingAngle");
  if (!angle)
    throw_input_error(src.file, line_of(param, src.text), "waypointHeadingMode " + mode + " needs a waypointHeadingAngle");
  source = "waypointHeadingParam";
  return yaw_from_dji(angle_of(angle, src, "waypointHeadingAngle", -180.0, 180.0));
}

AltitudeFrame frame_of_mode(const std::string& mode, const pugi::xml_node& node, const Source& src) {
  if (mode == "EGM96") return AltitudeFrame::kAmsl;
  if (mode == "relativeToStartPoint") return AltitudeFrame::kRelativeToHome;
  if (mode == "aboveGroundLevel" || mode == "realTimeFollowSurface") return AltitudeFrame::kAboveTerrain;
  if (mode == "WGS84") {
    throw_input_error(src.file, line_of(node, src.text),
                      "height mode WGS84 (ellipsoidal heights) needs a geoid model, which vantage does not apply");
  }
  throw_input_error(src.file, line_of(node, src.text), "unknown height mode '" + mode + "'");
}

struct Indexed {
  double index;
  PlanItem item;
};

PlanItem placemark_item(const pugi::xml_node& pm, const Source& src) {
  const pugi::xml_node coords = child_named(child_named(pm, "Point"), "coordinates");
  if (!coords) throw_input_error(src.file, line_of(pm, src.text), "Placemark has no Point coordinates");
  const std::string text = text_of(coords);  // split() returns views into it
  const auto parts = split(text, ',');
  double lon = 0, lat = 0;
  if (parts.size() < 2 || !parse_finite(parts[0], lon) || !parse_finite(parts[1], lat) || std::fabs(lat) > 90.0 ||
      std::fabs(lon) > 180.0) {
    throw_input_error(src.file, line_of(coords, src.text), "bad coordinates '" + text_of(coords) + "' (expected lon,lat)");
  }
  PlanItem item;
  item.position = PositionKind::kGeographic;
  item.lat_deg = lat;
  item.lon_deg = lon;
  item.source_location = "line " + std::to_string(line_of(pm, src.text));
  return item;
}

/// One wpml:actionGroup: camera actions between two waypoint indices.
struct ActionGroup {
  double start = 0, end = 0;
  std::string trigger;  // reachPoint, multipleDistance, multipleTiming, betweenAdjacentPoints
  double trigger_param = 0;
  std::vector<std::pair<std::string, double>> actions;  // actionActuatorFunc, hover time (s)
  std::vector<CameraAction> turns;  // gimbalRotate / gimbalEvenlyRotate / rotateYaw as set-pitch / set-heading
  std::string where;
};

void read_action_groups(const pugi::xml_node& pm, const Source& src, std::vector<ActionGroup>& groups) {
  for (pugi::xml_node g = pm.first_child(); g; g = g.next_sibling()) {
    if (g.type() != pugi::node_element || local_name(g) != "actionGroup") continue;
    ActionGroup a;
    a.where = src.file + " line " + std::to_string(line_of(g, src.text));
    a.start = number_of(child_named(g, "actionGroupStartIndex"), src, "actionGroupStartIndex");
    a.end = number_of(child_named(g, "actionGroupEndIndex"), src, "actionGroupEndIndex");
    const pugi::xml_node trigger = child_named(g, "actionTrigger");
    a.trigger = text_of(child_named(trigger, "actionTriggerType"));
    if (a.trigger == "multipleDistance" || a.trigger == "multipleTiming") {
      a.trigger_param = number_of(child_named(trigger, "actionTriggerParam"), src, "actionTriggerParam");
      if (!(a.trigger_param > 0) || !std::isfinite(a.trigger_param))
        throw_input_error(src.file, line_of(trigger, src.text), "actionTriggerParam must be a positive number");
    }
    for (pugi::xml_node act = g.first_child(); act; act = act.next_sibling()) {
      if (act.type() != pugi::node_element || local_name(act) != "action") continue;
      const std::string func = text_of(child_named(act, "actionActuatorFunc"));
      double hover_s = 0;
      const pugi::xml_node fp = child_named(act, "actionActuatorFuncParam");
      if (func == "hover") {
        hover_s = number_of(child_named(fp, "hoverTime"), src, "hoverTime");
      }
      using Kind = CameraAction::Kind;
      if (func == "gimbalRotate" || func == "gimbalEvenlyRotate") {
        // Pitch when enabled (gimbalEvenlyRotate has no enable flag); a yaw only from north
        // (gimbalHeadingYawBase north), since a yaw from the nose needs the aircraft's heading.
        const bool evenly = func == "gimbalEvenlyRotate";
        if (evenly || text_of(child_named(fp, "gimbalPitchRotateEnable")) == "1")
          a.turns.push_back(
              {Kind::kSetPitch,
               angle_of(child_named(fp, "gimbalPitchRotateAngle"), src, "gimbalPitchRotateAngle", kMinPitch_deg, kMaxPitch_deg),
               func});
        if (!evenly && text_of(child_named(fp, "gimbalYawRotateEnable")) == "1") {
          const double yaw = angle_of(child_named(fp, "gimbalYawRotateAngle"), src, "gimbalYawRotateAngle", -180.0, 180.0);
          if (text_of(child_named(fp, "gimbalHeadingYawBase")) != "north" && yaw != 0.0)
            throw_input_error(src.file, line_of(act, src.text),
                              "gimbalRotate turns the gimbal's yaw from the aircraft's nose, whose heading vantage does not "
                              "know here; use gimbalHeadingYawBase north");
          if (text_of(child_named(fp, "gimbalHeadingYawBase")) == "north")
            a.turns.push_back({Kind::kSetHeading, yaw_from_dji(yaw), func});
        }
      }
      if (func == "rotateYaw")
        a.turns.push_back({Kind::kSetHeading,
                           yaw_from_dji(angle_of(child_named(fp, "aircraftHeading"), src, "aircraftHeading", -180.0, 180.0)),
                           func});
      a.actions.emplace_back(func, hover_s);
    }
    groups.push_back(std::move(a));
  }
}

/// Camera actions of `groups` on the items with those wpml:index values.
void attach_actions(std::vector<Indexed>& items, const std::vector<ActionGroup>& groups, FlightPlan& plan) {
  using Kind = CameraAction::Kind;
  const auto at = [&](double index) -> PlanItem* {
    for (auto& e : items)
      if (e.index == index) return &e.item;
    return nullptr;
  };
  for (const ActionGroup& g : groups) {
    PlanItem* first = at(g.start);
    PlanItem* last = at(g.end);
    if (!first || !last) throw_input_error(g.where, 0, "actionGroup names a waypoint index the route does not have");
    std::size_t turn = 0;  // g.turns in action order
    for (const auto& [func, hover_s] : g.actions) {
      if (func == "gimbalRotate" || func == "gimbalEvenlyRotate" || func == "rotateYaw") {
        // Turns happen at the group's first waypoint, in order with its photos; an even rotation
        // is reached at the next waypoint (photos on the way keep the starting pitch).
        while (turn < g.turns.size() && g.turns[turn].source == func) {
          PlanItem* on = first;
          if (func == "gimbalEvenlyRotate") {
            const Indexed* next = nullptr;
            for (const auto& e : items)
              if (e.index > g.start && (!next || e.index < next->index)) next = &e;
            if (next) on = at(next->index);
          }
          on->camera_actions.push_back(g.turns[turn++]);
        }
        continue;
      }
      if (g.trigger == "multipleDistance" || g.trigger == "multipleTiming") {
        if (func != "takePhoto") continue;
        first->camera_actions.push_back(
            {g.trigger == "multipleDistance" ? Kind::kStartDistance : Kind::kStartTime, g.trigger_param});
        last->camera_actions.push_back({Kind::kStopInterval, 0});
      } else if (g.trigger == "reachPoint" || g.trigger.empty()) {
        if (func == "takePhoto") first->camera_actions.push_back({Kind::kPhoto, 0});
        if (func == "startRecord") first->camera_actions.push_back({Kind::kStartVideo, 0});
        if (func == "stopRecord") first->camera_actions.push_back({Kind::kStopVideo, 0});
        if (func == "hover") first->camera_actions.push_back({Kind::kHover, hover_s});
      } else if (func == "takePhoto" || func == "startRecord") {
        plan.notes.push_back(g.where + ": " + func + " with trigger " + g.trigger + " is not modelled as a camera event");
      }
    }
  }
}

/// The gimbal pitch in force at each waypoint, in index order: the Placemark's gimbalPitchAngle
/// when the Folder's gimbalPitchMode is usePointSetting (the default), else where the last
/// gimbalRotate / gimbalEvenlyRotate left it; the gimbal holds until the next change.
void carry_gimbal_pitch(std::vector<Indexed>& items, bool point_setting) {
  std::optional<double> held;
  std::string source;
  for (auto& e : items) {
    PlanItem& item = e.item;
    if (point_setting && item.pitch_deg) {
      held = item.pitch_deg, source = item.pitch_source;
    } else {
      item.pitch_deg = held, item.pitch_source = held ? source : std::string();
    }
    for (const CameraAction& a : item.camera_actions)
      if (a.kind == CameraAction::Kind::kSetPitch) held = a.value, source = a.source;
  }
}

void append_in_index_order(std::vector<Indexed>& folder_items, FlightPlan& plan, const std::vector<ActionGroup>& groups,
                           bool point_pitch) {
  std::stable_sort(folder_items.begin(), folder_items.end(),
                   [](const Indexed& a, const Indexed& b) { return a.index < b.index; });
  attach_actions(folder_items, groups, plan);
  carry_gimbal_pitch(folder_items, point_pitch);
  for (auto& e : folder_items) plan.items.push_back(std::move(e.item));
}

// A Placemark's gimbalPitchAngle (template.kml), when it has one.
void read_point_pitch(const pugi::xml_node& pm, const Source& src, PlanItem& item) {
  const pugi::xml_node pitch = child_named(pm, "gimbalPitchAngle");
  if (!pitch) return;
  item.pitch_deg = angle_of(pitch, src, "gimbalPitchAngle", kMinPitch_deg, kMaxPitch_deg);
  item.pitch_source = "gimbalPitchAngle";
}

/// A folder's autoFlightSpeed as the plan's speed (the first folder that states one).
void read_flight_speed(const pugi::xml_node& folder, const Source& src, FlightPlan& plan) {
  const pugi::xml_node speed = child_named(folder, "autoFlightSpeed");
  if (!speed || plan.speed_mps) return;
  const double v = number_of(speed, src, "autoFlightSpeed");
  if (v > 0 && std::isfinite(v)) plan.speed_mps = v;
}

std::optional<double> waypoint_speed(const pugi::xml_node& pm, const Source& src) {
  const pugi::xml_node speed = child_named(pm, "waypointSpeed");
  if (!speed) return std::nullopt;
  const double v = number_of(speed, src, "waypointSpeed");
  return v > 0 && std::isfinite(v) ? std::optional<double>(v) : std::nullopt;
}

void read_template(const Source& src, FlightPlan& plan) {
  pugi::xml_document doc;
  load_xml(doc, src.file, src.text);
  const pugi::xml_node document = child_named(doc.document_element(), "Document");
  // takeOffRefPoint is "lat,lon,ellipsoidHeight": the position is home, the height is not AMSL.
  const pugi::xml_node ref = child_named(child_named(document, "missionConfig"), "takeOffRefPoint");
  if (ref) {
    const std::string text = text_of(ref);
    const auto parts = split(text, ',');
    double lat = 0, lon = 0;
    if (!text.empty() && (parts.size() < 2 || !parse_finite(parts[0], lat) || !parse_finite(parts[1], lon) ||
                          std::fabs(lat) > 90.0 || std::fabs(lon) > 180.0))
      throw_input_error(src.file, line_of(ref, src.text), "takeOffRefPoint '" + text + "' is not lat,lon,height in range");
    if (parts.size() >= 2) {
      plan.home = HomePosition{lat, lon, std::nullopt};
      plan.notes.push_back("WPML takeOffRefPoint gives the home position; its ellipsoidal height is not used");
    }
  }
  std::vector<pugi::xml_node> folders;
  descendants_named(document, "Folder", folders);
  for (const auto& folder : folders) {
    const pugi::xml_node mode = child_named(child_named(folder, "waylineCoordinateSysParam"), "heightMode");
    std::vector<pugi::xml_node> placemarks;
    descendants_named(folder, "Placemark", placemarks);
    if (placemarks.empty()) continue;  // mapping templates: the route is in waylines.wpml
    if (!mode) throw_input_error(src.file, line_of(folder, src.text), "Folder has no waylineCoordinateSysParam/heightMode");
    const AltitudeFrame frame = frame_of_mode(text_of(mode), mode, src);
    // wpmz 1.0.0 put globalHeight inside waylineCoordinateSysParam; later versions in the Folder.
    pugi::xml_node global_height = child_named(folder, "globalHeight");
    if (!global_height) global_height = child_named(child_named(folder, "waylineCoordinateSysParam"), "globalHeight");
    const pugi::xml_node global_heading = child_named(folder, "globalWaypointHeadingParam");
    const std::string pitch_mode = text_of(child_named(folder, "gimbalPitchMode"));
    if (!pitch_mode.empty() && pitch_mode != "manual" && pitch_mode != "usePointSetting")
      throw_input_error(src.file, line_of(folder, src.text),
                        "gimbalPitchMode '" + pitch_mode + "' is not manual or usePointSetting");
    read_flight_speed(folder, src, plan);
    std::vector<Indexed> items;
    std::vector<ActionGroup> groups;
    for (const auto& pm : placemarks) {
      PlanItem item = placemark_item(pm, src);
      read_action_groups(pm, src, groups);
      if (text_of(child_named(pm, "useGlobalSpeed")) != "1") item.speed_mps = waypoint_speed(pm, src);
      const bool use_global = text_of(child_named(pm, "useGlobalHeight")) == "1";
      // No height here at all: NaN, filled from waylines.wpml's executeHeight by read_dji_wpml.
      const pugi::xml_node height = use_global ? global_height : child_named(pm, "height");
      item.altitude_m = height ? number_of(height, src, use_global ? "globalHeight" : "height") : NAN;
      item.frame = frame;
      const bool global = text_of(child_named(pm, "useGlobalHeadingParam")) == "1";
      item.yaw_deg =
          heading_of(global ? global_heading : child_named(pm, "waypointHeadingParam"), src, item, item.yaw_source, plan);
      read_point_pitch(pm, src, item);
      const pugi::xml_node index = child_named(pm, "index");
      items.push_back({index ? number_of(index, src, "index") : static_cast<double>(items.size()), std::move(item)});
    }
    append_in_index_order(items, plan, groups, pitch_mode != "manual");
  }
}

void read_waylines(const Source& src, FlightPlan& plan) {
  pugi::xml_document doc;
  load_xml(doc, src.file, src.text);
  std::vector<pugi::xml_node> folders;
  descendants_named(doc.document_element(), "Folder", folders);
  for (const auto& folder : folders) {
    const pugi::xml_node mode = child_named(folder, "executeHeightMode");
    if (!mode) throw_input_error(src.file, line_of(folder, src.text), "Folder has no executeHeightMode");
    const AltitudeFrame frame = frame_of_mode(text_of(mode), mode, src);
    std::vector<pugi::xml_node> placemarks;
    descendants_named(folder, "Placemark", placemarks);
    read_flight_speed(folder, src, plan);
    std::vector<Indexed> items;
    std::vector<ActionGroup> groups;
    for (const auto& pm : placemarks) {
      PlanItem item = placemark_item(pm, src);
      read_action_groups(pm, src, groups);
      item.speed_mps = waypoint_speed(pm, src);
      item.altitude_m = number_of(child_named(pm, "executeHeight"), src, "executeHeight");
      item.frame = frame;
      item.yaw_deg = heading_of(child_named(pm, "waypointHeadingParam"), src, item, item.yaw_source, plan);
      const pugi::xml_node index = child_named(pm, "index");
      items.push_back({index ? number_of(index, src, "index") : static_cast<double>(items.size()), std::move(item)});
    }
    // The executable route carries its gimbal as gimbalRotate / gimbalEvenlyRotate actions.
    append_in_index_order(items, plan, groups, false);
  }
}

void add_mission_config(pugi::xml_node document) {
  pugi::xml_node config = document.append_child("wpml:missionConfig");
  add_text(config, "wpml:flyToWaylineMode", "safely");
  add_text(config, "wpml:finishAction", "goHome");
  add_text(config, "wpml:exitOnRCLost", "executeLostAction");
  add_text(config, "wpml:executeRCLostAction", "goBack");
  add_text(config, "wpml:takeOffSecurityHeight", "20");
  add_text(config, "wpml:globalTransitionalSpeed", "8");
  // The aircraft is not known to vantage; 77/0 (Mavic 3 Enterprise) as in DJI's own examples.
  pugi::xml_node drone = config.append_child("wpml:droneInfo");
  add_text(drone, "wpml:droneEnumValue", "77");
  add_text(drone, "wpml:droneSubEnumValue", "0");
}

pugi::xml_node new_document(pugi::xml_document& doc) {
  pugi::xml_node decl = doc.append_child(pugi::node_declaration);
  decl.append_attribute("version") = "1.0";
  decl.append_attribute("encoding") = "UTF-8";
  pugi::xml_node kml = doc.append_child("kml");
  kml.append_attribute("xmlns") = "http://www.opengis.net/kml/2.2";
  kml.append_attribute("xmlns:wpml") = kWpmlNamespace;
  return kml.append_child("Document");
}

void add_point(pugi::xml_node pm, const PlanItem& item, int index) {
  add_text(pm.append_child("Point"), "coordinates", format_number(item.lon_deg) + "," + format_number(item.lat_deg));
  add_text(pm, "wpml:index", std::to_string(index));
}

void add_heading(pugi::xml_node parent, const PlanItem& item) {
  // The full parameter set, as DJI's own files and other generators write it; the POI fields are
  // unused but expected.
  pugi::xml_node heading = parent.append_child("wpml:waypointHeadingParam");
  add_text(heading, "wpml:waypointHeadingMode", item.yaw_deg ? "smoothTransition" : "followWayline");
  add_text(heading, "wpml:waypointHeadingAngle", format_number(item.yaw_deg ? dji_from_yaw(*item.yaw_deg) : 0.0));
  add_text(heading, "wpml:waypointPoiPoint", "0.000000,0.000000,0.000000");
  add_text(heading, "wpml:waypointHeadingAngleEnable", item.yaw_deg ? "1" : "0");
  add_text(heading, "wpml:waypointHeadingPathMode", "followBadArc");
  add_text(heading, "wpml:waypointHeadingPoiIndex", "0");
}

pugi::xml_node add_action_group(pugi::xml_node pm, int id, int start, int end, const char* trigger,
                                std::optional<double> trigger_param) {
  pugi::xml_node group = pm.append_child("wpml:actionGroup");
  add_text(group, "wpml:actionGroupId", std::to_string(id));
  add_text(group, "wpml:actionGroupStartIndex", std::to_string(start));
  add_text(group, "wpml:actionGroupEndIndex", std::to_string(end));
  add_text(group, "wpml:actionGroupMode", "sequence");
  pugi::xml_node t = group.append_child("wpml:actionTrigger");
  add_text(t, "wpml:actionTriggerType", trigger);
  if (trigger_param) add_text(t, "wpml:actionTriggerParam", format_number(*trigger_param));
  return group;
}

void add_action(pugi::xml_node group, int id, const char* func, std::optional<double> hover_s = std::nullopt) {
  pugi::xml_node action = group.append_child("wpml:action");
  add_text(action, "wpml:actionId", std::to_string(id));
  add_text(action, "wpml:actionActuatorFunc", func);
  pugi::xml_node param = action.append_child("wpml:actionActuatorFuncParam");
  if (hover_s) add_text(param, "wpml:hoverTime", format_number(*hover_s));
  else add_text(param, "wpml:payloadPositionIndex", "0");
}

/// A gimbal pitch (gimbalRotate, absolute, from north) or aircraft heading (rotateYaw) action.
void add_turn_action(pugi::xml_node group, int id, const CameraAction& a) {
  const bool pitch = a.kind == CameraAction::Kind::kSetPitch;
  pugi::xml_node action = group.append_child("wpml:action");
  add_text(action, "wpml:actionId", std::to_string(id));
  add_text(action, "wpml:actionActuatorFunc", pitch ? "gimbalRotate" : "rotateYaw");
  pugi::xml_node param = action.append_child("wpml:actionActuatorFuncParam");
  if (pitch) {
    // The full parameter set DJI's own files carry; only the pitch is enabled.
    const std::pair<const char*, std::string> fields[] = {
        {"wpml:gimbalHeadingYawBase", "north"}, {"wpml:gimbalRotateMode", "absoluteAngle"},
        {"wpml:gimbalPitchRotateEnable", "1"},  {"wpml:gimbalPitchRotateAngle", format_number(a.value)},
        {"wpml:gimbalRollRotateEnable", "0"},   {"wpml:gimbalRollRotateAngle", "0"},
        {"wpml:gimbalYawRotateEnable", "0"},    {"wpml:gimbalYawRotateAngle", "0"},
        {"wpml:gimbalRotateTimeEnable", "0"},   {"wpml:gimbalRotateTime", "0"},
        {"wpml:payloadPositionIndex", "0"}};
    for (const auto& [tag, value] : fields) add_text(param, tag, value);
  } else {
    add_text(param, "wpml:aircraftHeading", format_number(dji_from_yaw(a.value)));
    add_text(param, "wpml:aircraftPathMode", "clockwise");
  }
}

/// The camera actions of waypoint `i` as action groups: its reachPoint actions, and a
/// multipleDistance / multipleTiming takePhoto group from here to the waypoint that stops it.
/// Without any camera action in the plan, each vantage waypoint is a photo position: one photo
/// on reaching it.
void add_camera_actions(pugi::xml_node pm, const std::vector<const PlanItem*>& items, std::size_t i, bool plan_has_actions,
                        int& group_id, bool pitch_actions = false) {
  const int index = static_cast<int>(i);
  using Kind = CameraAction::Kind;
  pugi::xml_node reach;
  int action_id = 0;
  // waylines.wpml has no per-point pitch: the gimbal turns where the pitch changes.
  const auto pitch_at = [&](std::size_t k) { return items[k]->pitch_deg; };
  if (pitch_actions && pitch_at(i) && (i == 0 || pitch_at(i - 1) != pitch_at(i))) {
    reach = add_action_group(pm, group_id++, index, index, "reachPoint", std::nullopt);
    add_turn_action(reach, action_id++, {Kind::kSetPitch, *pitch_at(i), "gimbalRotate"});
  }
  if (!plan_has_actions) {
    if (!reach) reach = add_action_group(pm, group_id++, index, index, "reachPoint", std::nullopt);
    add_action(reach, action_id++, "takePhoto");
    return;
  }
  for (const CameraAction& a : items[i]->camera_actions) {
    if (a.kind == Kind::kSetPitch || a.kind == Kind::kSetHeading) {
      if (!reach) reach = add_action_group(pm, group_id++, index, index, "reachPoint", std::nullopt);
      add_turn_action(reach, action_id++, a);
      continue;
    }
    const char* func = a.kind == Kind::kPhoto        ? "takePhoto"
                       : a.kind == Kind::kStartVideo ? "startRecord"
                       : a.kind == Kind::kStopVideo  ? "stopRecord"
                       : a.kind == Kind::kHover      ? "hover"
                                                     : nullptr;
    if (func) {
      if (!reach) reach = add_action_group(pm, group_id++, index, index, "reachPoint", std::nullopt);
      add_action(reach, action_id++, func, a.kind == Kind::kHover ? std::optional<double>(a.value) : std::nullopt);
      continue;
    }
    if (a.kind != Kind::kStartDistance && a.kind != Kind::kStartTime) continue;
    std::size_t end = items.size() - 1;  // the waypoint whose kStopInterval (or next start) ends it
    for (std::size_t j = i + 1; j < items.size() && end == items.size() - 1; ++j)
      for (const CameraAction& b : items[j]->camera_actions)
        if (b.kind == Kind::kStopInterval || b.kind == Kind::kStartDistance || b.kind == Kind::kStartTime) end = j;
    add_action(add_action_group(pm, group_id++, index, static_cast<int>(end),
                                a.kind == Kind::kStartDistance ? "multipleDistance" : "multipleTiming", a.value),
               0, "takePhoto");
  }
}

bool has_camera_actions(const std::vector<const PlanItem*>& items) {
  for (const PlanItem* item : items)
    if (!item->camera_actions.empty()) return true;
  return false;
}

std::string saved(const pugi::xml_document& doc) {
  std::ostringstream out;
  doc.save(out, "  ", pugi::format_default, pugi::encoding_utf8);
  return out.str();
}

/// A Placemark for waypoint `index` with its position and its height under `height_tag`.
pugi::xml_node add_placemark(pugi::xml_node folder, const PlanItem& item, int index, const char* height_tag) {
  pugi::xml_node pm = folder.append_child("Placemark");
  add_point(pm, item, index);
  add_text(pm, height_tag, format_number(item.altitude_m));
  return pm;
}

/// The route's autoFlightSpeed (flight_plan.hpp): the plan's speed, else the first waypoint's.
double flight_speed(const FlightPlan& plan, const std::vector<const PlanItem*>& items) {
  if (plan.speed_mps) return *plan.speed_mps;
  for (const PlanItem* item : items)
    if (item->speed_mps) return *item->speed_mps;
  return kWpmlDefaultSpeed_mps;
}

/// wpmz/template.kml: the route as DJI Pilot 2 edits it.
std::string template_kml(const std::vector<const PlanItem*>& items, double speed_mps) {
  const std::string now_ms = std::to_string(
      std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
  pugi::xml_document tpl;
  pugi::xml_node tdoc = new_document(tpl);
  add_text(tdoc, "wpml:author", "vantage");
  add_text(tdoc, "wpml:createTime", now_ms);
  add_text(tdoc, "wpml:updateTime", now_ms);
  add_mission_config(tdoc);
  pugi::xml_node tfolder = tdoc.append_child("Folder");
  add_text(tfolder, "wpml:templateType", "waypoint");
  add_text(tfolder, "wpml:templateId", "0");
  pugi::xml_node sys = tfolder.append_child("wpml:waylineCoordinateSysParam");
  add_text(sys, "wpml:coordinateMode", "WGS84");
  add_text(sys, "wpml:heightMode", "relativeToStartPoint");  // the only mode written (flight_plan.cpp)
  add_text(tfolder, "wpml:autoFlightSpeed", format_number(speed_mps));
  add_text(tfolder, "wpml:globalHeight", format_number(items.front()->altitude_m));
  add_text(tfolder, "wpml:gimbalPitchMode", "usePointSetting");
  add_text(tfolder, "wpml:globalWaypointTurnMode", "toPointAndStopWithDiscontinuityCurvature");
  add_text(tfolder, "wpml:globalUseStraightLine", "1");
  const bool actions = has_camera_actions(items);
  int group_id = 0;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const int index = static_cast<int>(i);
    pugi::xml_node pm = add_placemark(tfolder, *items[i], index, "wpml:height");
    add_text(pm, "wpml:useGlobalHeight", "0");
    add_text(pm, "wpml:useGlobalSpeed", items[i]->speed_mps ? "0" : "1");
    if (items[i]->speed_mps) add_text(pm, "wpml:waypointSpeed", format_number(*items[i]->speed_mps));
    add_text(pm, "wpml:useGlobalHeadingParam", "0");
    add_heading(pm, *items[i]);
    add_text(pm, "wpml:useGlobalTurnParam", "1");
    add_text(pm, "wpml:gimbalPitchAngle", format_number(items[i]->pitch_deg.value_or(-90.0)));
    add_camera_actions(pm, items, i, actions, group_id);
  }
  return saved(tpl);
}

/// wpmz/waylines.wpml: the route as the aircraft executes it.
std::string waylines_wpml(const std::vector<const PlanItem*>& items, double speed_mps) {
  pugi::xml_document way;
  pugi::xml_node wdoc = new_document(way);
  add_mission_config(wdoc);
  pugi::xml_node wfolder = wdoc.append_child("Folder");
  add_text(wfolder, "wpml:templateId", "0");
  add_text(wfolder, "wpml:executeHeightMode", "relativeToStartPoint");
  add_text(wfolder, "wpml:waylineId", "0");
  add_text(wfolder, "wpml:autoFlightSpeed", format_number(speed_mps));
  const bool actions = has_camera_actions(items);
  int group_id = 0;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const int index = static_cast<int>(i);
    pugi::xml_node pm = add_placemark(wfolder, *items[i], index, "wpml:executeHeight");
    add_text(pm, "wpml:waypointSpeed", format_number(items[i]->speed_mps.value_or(speed_mps)));
    add_heading(pm, *items[i]);
    pugi::xml_node turn = pm.append_child("wpml:waypointTurnParam");
    add_text(turn, "wpml:waypointTurnMode", "toPointAndStopWithDiscontinuityCurvature");
    add_text(turn, "wpml:waypointTurnDampingDist", "0");
    add_text(pm, "wpml:useStraightLine", "1");
    add_camera_actions(pm, items, i, actions, group_id, true);
  }
  return saved(way);
}

}  // namespace

FlightPlan read_dji_wpml(const std::string& path, const Budget& budget) {
  const std::vector<std::string> names = zip_entry_names(path);
  const auto has = [&](const char* n) { return std::find(names.begin(), names.end(), n) != names.end(); };
  if (!has(kTemplateEntry) && !has(kWaylinesEntry)) {
    throw_input_error(path, 0, std::string("not a DJI WPML package (no ") + kTemplateEntry + " or " + kWaylinesEntry + ")");
  }
  FlightPlan plan;
  // Pilot 2 regenerates the route from the template when the two disagree, so the template
  // wins; mapping templates carry no Placemarks and then the executable route is read.
  if (has(kTemplateEntry)) read_template({path + "/" + kTemplateEntry, read_zip_entry(path, kTemplateEntry, budget)}, plan);
  if (plan.position_count() == 0 && has(kWaylinesEntry)) {
    read_waylines({path + "/" + kWaylinesEntry, read_zip_entry(path, kWaylinesEntry, budget)}, plan);
  }
  // Template points without a height: the executable route's executeHeight, point for point.
  std::size_t missing = 0;
  for (const PlanItem& item : plan.items) missing += item.has_position() && std::isnan(item.altitude_m) ? 1 : 0;
  if (missing > 0) {
    const std::string where = path + "/" + kTemplateEntry;
    if (!has(kWaylinesEntry))
      throw_input_error(where, 0, "a Placemark has no height (wpml:height or globalHeight) and there is no waylines.wpml");
    FlightPlan route;
    read_waylines({path + "/" + kWaylinesEntry, read_zip_entry(path, kWaylinesEntry, budget)}, route);
    if (route.items.size() != plan.items.size())
      throw_input_error(where, 0, "a Placemark has no height and waylines.wpml holds a different number of points");
    for (std::size_t k = 0; k < plan.items.size(); ++k) {
      if (!std::isnan(plan.items[k].altitude_m)) continue;
      plan.items[k].altitude_m = route.items[k].altitude_m;
      plan.items[k].frame = route.items[k].frame;
    }
    plan.notes.push_back(std::to_string(missing) + " template point(s) without a height took waylines.wpml's executeHeight");
  }
  return plan;
}

void write_dji_wpml(const FlightPlan& plan, const std::string& tmp_path) {
  std::vector<const PlanItem*> items;
  for (const PlanItem& item : plan.items) {
    if (item.has_position()) items.push_back(&item);
  }
  const double speed_mps = flight_speed(plan, items);
  write_zip(tmp_path, {{kTemplateEntry, template_kml(items, speed_mps)}, {kWaylinesEntry, waylines_wpml(items, speed_mps)}});
}

}  // namespace vantage::io::detail
