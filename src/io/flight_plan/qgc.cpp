// QGroundControl .plan (JSON). Items keep their original JSON so that the writer changes only
// the positions and altitudes that moved (format notes §3.1).
#include <array>
#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "io/flight_plan/formats.hpp"
#include "io/input_text.hpp"
#include "vantage/core/error.hpp"

namespace vantage::io::detail {
namespace {

using Json = nlohmann::ordered_json;  // ordered: a written-back plan keeps QGC's key order

/// QGC's AltitudeMode for a frame (QGC source: 1 Relative, 2 Absolute, 4 TerrainFrame).
int qgc_altitude_mode(AltitudeFrame frame) {
  switch (frame) {
    case AltitudeFrame::kRelativeToHome: return 1;
    case AltitudeFrame::kAboveTerrain: return 4;
    default: return 2;
  }
}

Json param_json(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

/// Visits every SimpleItem of mission.items, descending into complex items' generated Items.
/// A complex item with only VisualTransectPoints goes to `regenerate` (may be empty: then it is
/// skipped). `fail(location, message)` reports a malformed item and must throw.
void walk_items(const Json& items, const std::function<void(const Json&, const std::string&, const std::string&)>& visit,
                const std::function<void(const std::string&, const std::string&)>& fail,
                const std::function<void(const Json&, const std::string&)>& regenerate = {}) {
  for (std::size_t k = 0; k < items.size(); ++k) {
    const Json& item = items[k];
    const std::string loc = "item " + std::to_string(k + 1);
    const std::string pointer = "/mission/items/" + std::to_string(k);
    if (!item.is_object() || !item.contains("type") || !item["type"].is_string()) fail(loc, "missing type");
    const std::string type = item["type"].get<std::string>();
    if (type == "SimpleItem") {
      visit(item, pointer, loc);
    } else if (type == "ComplexItem") {
      const std::string kind = item.contains("complexItemType") && item["complexItemType"].is_string()
                                   ? item["complexItemType"].get<std::string>()
                                   : std::string("complex item");
      const Json* generated = nullptr;
      const Json* visual = nullptr;
      if (item.contains("TransectStyleComplexItem") && item["TransectStyleComplexItem"].is_object()) {
        const Json& t = item["TransectStyleComplexItem"];
        if (t.contains("Items")) generated = &t["Items"];
        if (t.contains("VisualTransectPoints") && t["VisualTransectPoints"].is_array() && !t["VisualTransectPoints"].empty())
          visual = &t["VisualTransectPoints"];
      }
      // A structure scan stores no rows at all (QGC generates them on upload): laid out here.
      const bool structure = kind == "StructureScan" && !generated;
      if (((!generated || !generated->is_array() || generated->empty()) && visual) || structure) {
        if (regenerate) regenerate(item, loc + " (" + kind + ")");
        continue;
      }
      if (!generated || !generated->is_array() || generated->empty()) {
        fail(loc, kind +
                      " carries no generated waypoints (TransectStyleComplexItem.Items or VisualTransectPoints) and vantage "
                      "does not regenerate QGroundControl's " +
                      kind +
                      " pattern; save the plan with QGroundControl 4.2 or "
                      "later, or export the mission as QGC WPL");
      }
      for (std::size_t j = 0; j < generated->size(); ++j) {
        const Json& inner = (*generated)[j];
        const std::string inner_loc = loc + " (" + kind + ") row " + std::to_string(j + 1);
        if (!inner.is_object()) fail(inner_loc, "not an object");
        visit(inner, pointer + "/TransectStyleComplexItem/Items/" + std::to_string(j), inner_loc);
      }
    } else {
      fail(loc, "unknown item type '" + type + "'");
    }
  }
}

double number_or(const Json& j, const char* key, double fallback) {
  return j.is_object() && j.contains(key) && j[key].is_number() ? j[key].get<double>() : fallback;
}
bool bool_or(const Json& j, const char* key, bool fallback) {
  return j.is_object() && j.contains(key) && j[key].is_boolean() ? j[key].get<bool>() : fallback;
}

/// The MAVLink rows of a complex item vantage lays out itself (a survey without its Items, a
/// structure scan): NAV_WAYPOINTs in one frame and commands, each named after the item.
struct GeneratedRows {
  std::string loc, what;  // "item 2 (survey)", "regenerated point"
  int mav_frame = 3;
  std::vector<PlanItem> out;
  int points = 0;

  void waypoint(double lat, double lon, double alt, double hold_s = 0) {
    PlanItem w;
    w.mav_command = kMavCmdNavWaypoint;
    w.mav_frame = mav_frame;
    w.mav_params = {hold_s, 0, 0, NAN, lat, lon, alt};
    position_from_mav_params(w);
    w.source_location = loc + " " + what + " " + std::to_string(++points);
    out.push_back(std::move(w));
  }
  void command(int cmd, std::array<double, 7> params) {
    PlanItem c;
    c.mav_command = cmd;
    c.mav_frame = 2;
    c.mav_params = params;
    c.source_location = out.empty() ? loc : out.back().source_location;
    out.push_back(std::move(c));
  }
};

/// The waypoints and camera triggers of a survey / corridor scan saved without its Items,
/// rebuilt from VisualTransectPoints (consecutive pairs: each transect's entry and exit) the way
/// QGC lays them out: turnaround points TurnAroundDistance beyond both ends, a 206 trigger at
/// AdjustedFootprintFrontal from each entry to each exit (or over the whole pattern with
/// CameraTriggerInTurnAround), or with HoverAndCapture a stop and a photo every trigger distance.
std::vector<PlanItem> regenerated_items(const Json& item, const std::string& loc, const std::string& path) {
  const Json& t = item["TransectStyleComplexItem"];
  const Json& points = t["VisualTransectPoints"];
  const Json empty = Json::object();
  const Json& cc = t.contains("CameraCalc") && t["CameraCalc"].is_object() ? t["CameraCalc"] : empty;
  const double alt = number_or(cc, "DistanceToSurface", NAN);
  if (!std::isfinite(alt)) throw_input_error(path, 0, loc + ": CameraCalc.DistanceToSurface is missing or not a number");
  int mav_frame = 3;
  if (cc.contains("DistanceMode") && cc["DistanceMode"].is_number_integer()) {
    const int mode = cc["DistanceMode"].get<int>();  // QGC AltMode: 1 relative, 2 absolute, 3/4 above terrain
    mav_frame = mode == 2 ? 0 : (mode == 3 || mode == 4) ? 10 : 3;
  } else if (!bool_or(cc, "DistanceToSurfaceRelative", true)) {
    mav_frame = 0;
  }
  const double trigger = number_or(cc, "AdjustedFootprintFrontal", 0.0);
  const double turnaround = std::max(0.0, number_or(t, "TurnAroundDistance", 0.0));
  const bool in_turns = bool_or(t, "CameraTriggerInTurnAround", true);
  const bool hover = bool_or(t, "HoverAndCapture", false);
  if (!std::isfinite(trigger) || trigger < 0)
    throw_input_error(path, 0, loc + ": CameraCalc.AdjustedFootprintFrontal is not a distance");
  if (points.size() % 2 != 0)
    throw_input_error(path, 0, loc + ": VisualTransectPoints must hold an entry and an exit per transect (an even count)");
  std::vector<std::array<double, 2>> ll;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Json& p = points[k];
    if (!p.is_array() || p.size() < 2 || !p[0].is_number() || !p[1].is_number())
      throw_input_error(path, 0, loc + ": VisualTransectPoints[" + std::to_string(k) + "] is not [lat, lon]");
    const double lat = p[0].get<double>(), lon = p[1].get<double>();
    if (!std::isfinite(lat) || !std::isfinite(lon) || std::fabs(lat) > 90 || std::fabs(lon) > 180)
      throw_input_error(path, 0, loc + ": VisualTransectPoints[" + std::to_string(k) + "] is out of range");
    ll.push_back({lat, lon});
  }
  GeneratedRows rows{loc, "regenerated point", mav_frame, {}, 0};
  const auto waypoint = [&](double lat, double lon, double hold_s) { rows.waypoint(lat, lon, alt, hold_s); };
  const auto command = [&](int cmd, std::array<double, 7> params) { rows.command(cmd, params); };
  constexpr double kEarthRadius_m = 6378137.0;
  constexpr double kDeg = M_PI / 180.0;
  const bool triggers = trigger > 0 && !hover;
  if (triggers && in_turns) command(206, {trigger, 0, 1, 0, 0, 0, 0});
  for (std::size_t k = 0; k + 1 < ll.size(); k += 2) {
    const auto& a = ll[k];
    const auto& b = ll[k + 1];
    // Local east/north metres about the entry: exact enough over a turnaround distance.
    const double c = std::cos(a[0] * kDeg);
    const double dx = (b[1] - a[1]) * kDeg * kEarthRadius_m * c, dy = (b[0] - a[0]) * kDeg * kEarthRadius_m;
    const double len = std::hypot(dx, dy);
    const double ux = len > 0 ? dx / len : 0, uy = len > 0 ? dy / len : 0;
    const auto offset = [&](const std::array<double, 2>& p, double along) {
      return std::array<double, 2>{p[0] + along * uy / (kEarthRadius_m * kDeg), p[1] + along * ux / (kEarthRadius_m * kDeg * c)};
    };
    if (turnaround > 0) {
      const auto p = offset(a, -turnaround);
      waypoint(p[0], p[1], 0);
    }
    if (hover && trigger > 0) {
      const auto steps = static_cast<std::size_t>(std::floor(len / trigger + 1e-9));
      for (std::size_t s = 0; s <= steps; ++s) {
        const auto p = offset(a, static_cast<double>(s) * trigger);
        waypoint(p[0], p[1], 0);
        command(2000, {0, 0, 1, 0, 0, 0, 0});
      }
    } else {
      waypoint(a[0], a[1], 0);
      if (triggers && !in_turns) command(206, {trigger, 0, 1, 0, 0, 0, 0});
      waypoint(b[0], b[1], 0);
      if (triggers && !in_turns) command(206, {0, 0, 0, 0, 0, 0, 0});
    }
    if (turnaround > 0) {
      const auto p = offset(b, turnaround);
      waypoint(p[0], p[1], 0);
    }
  }
  if (triggers && in_turns) command(206, {0, 0, 0, 0, 0, 0, 0});
  return rows.out;
}

/// A number member of a structure scan, or an error naming it and what to do.
double structure_number(const Json& j, const char* key, const std::string& where, const std::string& loc,
                        const std::string& path) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number() || !std::isfinite(j[key].get<double>()))
    throw_input_error(path, 0,
                      loc + ": " + where + key +
                          " is missing or not a number; save the structure scan with QGroundControl 4 or later, or "
                          "export the mission as QGC WPL");
  return j[key].get<double>();
}

/// The waypoints and camera triggers of a StructureScan (version 3), laid out as QGroundControl
/// flies it: the structure polygon offset outward by CameraCalc.DistanceToSurface (each edge
/// moved along its normal, neighbouring edges intersected; QGC's polygons are clockwise, so its
/// left-hand offset is outward), an entrance waypoint on the first offset vertex at
/// EntranceAltitude, DO_SET_ROI_WPNEXT_OFFSET (gimbal pitch, yaw 90° towards the structure), then
/// per layer a loop over every offset vertex back to the first at that layer's height, with a 206
/// trigger every AdjustedFootprintSide metres (firing at once) after the loop's first waypoint
/// and a 206 stop after its last; layers AdjustedFootprintFrontal apart starting half a layer
/// above ScanBottomAlt (below StructureHeight with StartFromTop); DO_SET_ROI_NONE and an exit
/// waypoint on the entrance. All heights relative to home, as QGC writes them (frame 3).
std::vector<PlanItem> structure_scan_items(const Json& item, const std::string& loc, const std::string& path) {
  const int version = item.contains("version") && item["version"].is_number_integer() ? item["version"].get<int>() : 0;
  if (version != 3)
    throw_input_error(path, 0,
                      loc + ": structure scan version " + std::to_string(version) +
                          " (vantage lays out version 3, QGroundControl 4); re-save the plan with QGroundControl 4 or "
                          "later, or export the mission as QGC WPL");
  const Json empty = Json::object();
  const Json& cc = item.contains("CameraCalc") && item["CameraCalc"].is_object() ? item["CameraCalc"] : empty;
  const double entrance = structure_number(item, "EntranceAltitude", "", loc, path);
  const double bottom = structure_number(item, "ScanBottomAlt", "", loc, path);
  const double height = structure_number(item, "StructureHeight", "", loc, path);
  const double layers_value = structure_number(item, "Layers", "", loc, path);
  const double pitch = structure_number(item, "GimbalPitch", "", loc, path);
  const double distance = structure_number(cc, "DistanceToSurface", "CameraCalc.", loc, path);
  const double frontal = structure_number(cc, "AdjustedFootprintFrontal", "CameraCalc.", loc, path);
  const double side = structure_number(cc, "AdjustedFootprintSide", "CameraCalc.", loc, path);
  const bool from_top = bool_or(item, "StartFromTop", false);
  constexpr int kMaxLayers = 1000;  // QGC's editor stops far below; more is damage
  if (layers_value < 1 || layers_value > kMaxLayers || layers_value != std::floor(layers_value))
    throw_input_error(path, 0, loc + ": Layers must be a whole number 1-" + std::to_string(kMaxLayers));
  if (!(frontal > 0))
    throw_input_error(path, 0, loc + ": CameraCalc.AdjustedFootprintFrontal (the layer height) must be positive");
  if (side < 0 || distance < 0)
    throw_input_error(path, 0, loc + ": CameraCalc.AdjustedFootprintSide and DistanceToSurface must not be negative");
  if (!item.contains("polygon") || !item["polygon"].is_array() || item["polygon"].size() < 3)
    throw_input_error(path, 0, loc + ": polygon must hold at least 3 [lat, lon] vertices (the structure's outline)");
  std::vector<std::array<double, 2>> ll;  // lat, lon
  for (std::size_t k = 0; k < item["polygon"].size(); ++k) {
    const Json& p = item["polygon"][k];
    if (!p.is_array() || p.size() < 2 || !p[0].is_number() || !p[1].is_number() || std::fabs(p[0].get<double>()) > 90 ||
        std::fabs(p[1].get<double>()) > 180)
      throw_input_error(path, 0, loc + ": polygon[" + std::to_string(k) + "] is not [lat, lon]");
    ll.push_back({p[0].get<double>(), p[1].get<double>()});
  }
  // East/north metres on the WGS84 tangent plane at vertex 0 (radii of curvature there): over a
  // structure's size this differs from QGC's LocalCartesian by well under a millimetre.
  constexpr double kA = 6378137.0, kE2 = 6.69437999014e-3, kDeg = M_PI / 180.0;
  const double sin0 = std::sin(ll[0][0] * kDeg), w = 1.0 - kE2 * sin0 * sin0;
  const double north_m = kA * (1.0 - kE2) / (w * std::sqrt(w)) * kDeg;
  const double east_m = kA / std::sqrt(w) * std::cos(ll[0][0] * kDeg) * kDeg;
  const std::size_t n = ll.size();
  std::vector<std::array<double, 2>> xy(n);
  double area2 = 0;
  for (std::size_t k = 0; k < n; ++k) xy[k] = {(ll[k][1] - ll[0][1]) * east_m, (ll[k][0] - ll[0][0]) * north_m};
  for (std::size_t k = 0; k < n; ++k) area2 += xy[k][0] * xy[(k + 1) % n][1] - xy[(k + 1) % n][0] * xy[k][1];
  const double outward = area2 > 0 ? -1.0 : 1.0;  // left of each edge for clockwise, right for counter-clockwise
  // Offset edge k: through xy[k] + D·normal_k, along xy[k] → xy[k+1]; vertex k = edges k−1 ∩ k.
  std::vector<std::array<double, 4>> edges(n);  // point x, y, direction x, y
  for (std::size_t k = 0; k < n; ++k) {
    const double dx = xy[(k + 1) % n][0] - xy[k][0], dy = xy[(k + 1) % n][1] - xy[k][1], len = std::hypot(dx, dy);
    if (len == 0) throw_input_error(path, 0, loc + ": polygon[" + std::to_string(k) + "] repeats the next vertex");
    edges[k] = {xy[k][0] - outward * dy / len * distance, xy[k][1] + outward * dx / len * distance, dx / len, dy / len};
  }
  std::vector<std::array<double, 2>> flight(n);  // lat, lon of the offset polygon
  for (std::size_t k = 0; k < n; ++k) {
    const auto& a = edges[(k + n - 1) % n];
    const auto& b = edges[k];
    const double cross = a[2] * b[3] - a[3] * b[2];
    double x = b[0], y = b[1];  // collinear neighbours: the vertex moves along the shared normal
    if (std::fabs(cross) > 1e-12) {
      const double t = ((b[0] - a[0]) * b[3] - (b[1] - a[1]) * b[2]) / cross;
      x = a[0] + t * a[2];
      y = a[1] + t * a[3];
    }
    flight[k] = {ll[0][0] + y / north_m, ll[0][1] + x / east_m};
  }
  GeneratedRows rows{loc, "laid-out point", 3, {}, 0};
  const auto waypoint = [&](const std::array<double, 2>& p, double alt) { rows.waypoint(p[0], p[1], alt); };
  const auto command = [&](int cmd, std::array<double, 7> params) { rows.command(cmd, params); };
  constexpr int kDoSetRoiWpnextOffset = 195, kDoSetRoiNone = 197, kDoSetCamTriggDist = 206;
  waypoint(flight[0], entrance);
  command(kDoSetRoiWpnextOffset, {0, 0, 0, 0, pitch, 0, 90});
  const int layers = static_cast<int>(layers_value);
  const double step = from_top ? -frontal : frontal;
  for (int layer = 0; layer < layers; ++layer) {
    const double alt = (from_top ? height : bottom) + step / 2.0 + layer * step;
    for (std::size_t k = 0; k <= n; ++k) {
      waypoint(flight[k % n], alt);
      if (k == 0) command(kDoSetCamTriggDist, {side, 0, 1, 0, 0, 0, 0});
    }
    command(kDoSetCamTriggDist, {0, 0, 0, 0, 0, 0, 0});
  }
  command(kDoSetRoiNone, {0, 0, 0, 0, 0, 0, 0});
  waypoint(flight[0], entrance);
  return rows.out;
}

/// Deepest nesting vantage reads: a .plan nests 6 levels; this leaves room and keeps dump()
/// and the JSON library's recursion far from the stack's end.
constexpr int kMaxJsonDepth = 64;

Json parse_bounded(const std::string& text, const std::string& path) {
  int deepest = 0;
  const auto depth_check = [&](int depth, nlohmann::json::parse_event_t, Json&) {
    if (depth > kMaxJsonDepth) {
      deepest = depth;
      throw std::length_error("nesting");
    }
    return true;
  };
  try {
    return Json::parse(text, depth_check);
  } catch (const Json::parse_error& e) {
    throw_input_error(path, line_of_offset(text, e.byte), "malformed JSON (" + std::string(e.what()) + ")");
  } catch (const std::length_error&) {
    throw_input_error(path, 0,
                      "JSON nested more than " + std::to_string(kMaxJsonDepth) + " levels deep; not a QGroundControl plan");
  } catch (const Json::exception& e) {
    // e.g. out_of_range 406: a number beyond the double range (found by fuzz_qgc).
    throw_input_error(path, 0, "unreadable JSON value (" + std::string(e.what()) + ")");
  }
}

/// A SimpleItem's MAVLink content; returns an error message, empty when fine.
std::string parse_simple(const Json& j, PlanItem& item) {
  if (!j.contains("command") || !j["command"].is_number_integer()) return "missing command";
  if (!j.contains("params") || !j["params"].is_array()) return "missing params";
  const Json& params = j["params"];
  // Version-1 items (QGC before 3.3): params 1-4 and "coordinate": [lat, lon, alt].
  const bool v1 = params.size() == 4 && j.contains("coordinate");
  if (v1 && (!j["coordinate"].is_array() || j["coordinate"].size() != 3))
    return "coordinate must be [lat, lon, alt] (a version-1 item)";
  if (params.size() != 7 && !v1) return "params must hold 7 values, found " + std::to_string(params.size());
  for (std::size_t k = 0; k < 7; ++k) {
    const Json& p = k < 4 || !v1 ? params[k] : j["coordinate"][k - 4];
    const std::string name = k < 4 || !v1 ? "params[" + std::to_string(k) + "]" : "coordinate[" + std::to_string(k - 4) + "]";
    if (p.is_null()) {
      item.mav_params[k] = NAN;  // QGC stores NaN as null
    } else if (p.is_number()) {
      item.mav_params[k] = p.get<double>();
    } else {
      return name + " is not a number";
    }
  }
  item.mav_command = j["command"].get<int>();
  if (j.contains("frame")) {
    if (!j["frame"].is_number_integer()) return "frame is not an integer";
    item.mav_frame = j["frame"].get<int>();
  } else if (mav_command_has_position(*item.mav_command)) {
    return "missing frame";
  } else {
    item.mav_frame = 2;  // MAV_FRAME_MISSION
  }
  if (j.contains("autoContinue") && j["autoContinue"].is_boolean()) item.auto_continue = j["autoContinue"].get<bool>();
  // AltitudeMode 3 (calculated above terrain): QGC fills params[6] with the AMSL it computed from
  // its terrain tiles; before it has (or when offline) the value is null and only Altitude, the
  // height above the terrain, is known. Then it is read as above our surface.
  const bool above_terrain = j.contains("AltitudeMode") && j["AltitudeMode"] == 3 && !std::isfinite(item.mav_params[6]) &&
                             j.contains("Altitude") && j["Altitude"].is_number();
  if (above_terrain) item.mav_params[6] = j["Altitude"].get<double>();
  const std::string err = position_from_mav_params(item);
  if (above_terrain) {
    item.mav_params[6] = NAN;
    if (item.has_position()) item.frame = AltitudeFrame::kAboveTerrain;
  }
  return err;
}

bool same_position(const PlanItem& a, const PlanItem& b) {
  constexpr double kDegTol = 1e-10;  // ~10 µm: below what any writer prints
  constexpr double kAltTol_m = 1e-6;
  const bool same_yaw =
      a.yaw_deg.has_value() == b.yaw_deg.has_value() && (!a.yaw_deg || std::fabs(*a.yaw_deg - *b.yaw_deg) < 1e-9);
  return a.position == b.position && a.frame == b.frame && std::fabs(a.lat_deg - b.lat_deg) < kDegTol &&
         std::fabs(a.lon_deg - b.lon_deg) < kDegTol && std::fabs(a.altitude_m - b.altitude_m) < kAltTol_m && same_yaw;
}

Json new_simple_item(const PlanItem& item) {
  Json j;
  if (item.has_position()) {
    j["AMSLAltAboveTerrain"] = nullptr;
    j["Altitude"] = item.altitude_m;
    j["AltitudeMode"] = qgc_altitude_mode(item.frame);
  }
  j["autoContinue"] = item.auto_continue;
  j["command"] = item.mav_command.value_or(kMavCmdNavWaypoint);
  j["doJumpId"] = 0;
  j["frame"] = item.has_position() ? mav_frame_for(item) : item.mav_frame;
  j["params"] = Json::array();
  for (const double p : item.mav_params) j["params"].push_back(param_json(p));
  j["type"] = "SimpleItem";
  return j;
}

/// The item's JSON with only its position, altitude, frame and yaw replaced, and only if they
/// changed, so an untouched item is written back exactly as it was read.
Json patched_item(const PlanItem& item) {
  if (item.source_json.empty()) {
    Json j = new_simple_item(item);
    if (item.has_position()) {
      j["params"][4] = item.lat_deg;
      j["params"][5] = item.lon_deg;
      j["params"][6] = item.altitude_m;
      if (mav_command_has_yaw(j["command"].get<int>())) j["params"][3] = param_json(item.yaw_deg.value_or(NAN));
    }
    return j;
  }
  Json j = Json::parse(item.source_json);
  if (!item.has_position()) return j;
  PlanItem original;
  if (!parse_simple(j, original).empty() || !original.has_position()) original = PlanItem{};
  if (same_position(original, item)) return j;
  PlanItem with_frame = item;
  with_frame.mav_frame = original.mav_frame;
  j["frame"] = mav_frame_for(with_frame);
  if (j["params"].size() == 4 && j.contains("coordinate")) {
    j["coordinate"] = Json::array({item.lat_deg, item.lon_deg, item.altitude_m});  // a version-1 item
  } else {
    j["params"][4] = item.lat_deg;
    j["params"][5] = item.lon_deg;
    j["params"][6] = item.altitude_m;
  }
  if (mav_command_has_yaw(j["command"].get<int>())) j["params"][3] = param_json(item.yaw_deg.value_or(NAN));
  if (j.contains("Altitude")) {
    // QGC's editor fields: the altitude in its mode; AMSLAltAboveTerrain only for mode 3, which
    // a moved item no longer is.
    j["Altitude"] = item.altitude_m;
    j["AltitudeMode"] = qgc_altitude_mode(item.frame);
    j["AMSLAltAboveTerrain"] = nullptr;
  }
  return j;
}

Json skeleton(const FlightPlan& plan) {
  int mode = -1;
  for (const PlanItem& item : plan.items) {
    if (!item.has_position()) continue;
    const int m = qgc_altitude_mode(item.frame);
    mode = (mode < 0 || mode == m) ? m : 0;  // 0 = Mixed
  }
  Json doc;
  doc["fileType"] = "Plan";
  doc["geoFence"] = {{"circles", Json::array()}, {"polygons", Json::array()}, {"version", 2}};
  doc["groundStation"] = "vantage";
  Json mission;
  mission["cruiseSpeed"] = 15;
  mission["firmwareType"] = 12;  // PX4; QGC asks nothing of it for plain waypoint missions
  mission["globalPlanAltitudeMode"] = mode < 0 ? 1 : mode;
  mission["hoverSpeed"] = plan.speed_mps.value_or(5.0);  // vehicleType 2: QGC plans with the hover speed
  mission["items"] = Json::array();
  mission["plannedHomePosition"] = Json::array({0, 0, 0});
  mission["vehicleType"] = 2;
  mission["version"] = 2;
  doc["mission"] = mission;
  doc["rallyPoints"] = {{"points", Json::array()}, {"version", 2}};
  doc["version"] = 1;
  return doc;
}

/// CameraCalc.Landscape of the survey / corridor items: one camera flies the plan, so items that
/// disagree are refused.
void read_camera_orientation(const Json& items, const std::string& path, FlightPlan& plan) {
  for (std::size_t k = 0; k < items.size(); ++k) {
    const Json& item = items[k];
    if (!item.is_object() || !item.contains("TransectStyleComplexItem") || !item["TransectStyleComplexItem"].is_object())
      continue;
    const Json& t = item["TransectStyleComplexItem"];
    if (!t.contains("CameraCalc") || !t["CameraCalc"].is_object() || !t["CameraCalc"].contains("Landscape")) continue;
    const Json& l = t["CameraCalc"]["Landscape"];
    const std::string loc = "item " + std::to_string(k + 1);
    if (!l.is_boolean()) throw_input_error(path, 0, loc + ": CameraCalc.Landscape is not true or false");
    if (plan.camera_portrait && *plan.camera_portrait != !l.get<bool>())
      throw_input_error(
          path, 0,
          loc + ": CameraCalc.Landscape differs from " + plan.camera_portrait_source + "'s; vantage audits one camera per plan");
    if (!plan.camera_portrait) plan.camera_portrait = !l.get<bool>(), plan.camera_portrait_source = loc;
  }
}

/// A version-1 .mission item (QGroundControl before 3.2: "type" "missionItem", "param1".."param4"
/// and "coordinate" [lat, lon, alt] for params 5-7, "id" its sequence number) as the SimpleItem
/// QGroundControl's own loader turns it into (MissionItem::_convertJsonV1ToV2, then V2ToV3).
Json simple_item_from_v1(const Json& item, const std::string& loc, const std::string& path) {
  if (!item.is_object()) throw_input_error(path, 0, loc + ": not an object");
  if (!item.contains("type") || item["type"] != "missionItem")
    throw_input_error(path, 0, loc + ": type must be \"missionItem\" (a QGroundControl 3.1 .mission item)");
  Json params = Json::array();
  for (const char* key : {"param1", "param2", "param3", "param4"}) {
    if (!item.contains(key) || !(item[key].is_number() || item[key].is_null()))
      throw_input_error(path, 0, loc + ": " + key + " is missing or not a number");
    params.push_back(item[key]);
  }
  const Json& c = item.contains("coordinate") ? item["coordinate"] : Json();
  if (!c.is_array() || c.size() != 3) throw_input_error(path, 0, loc + ": coordinate must be [lat, lon, alt]");
  for (std::size_t k = 0; k < 3; ++k) {
    if (!(c[k].is_number() || c[k].is_null()))
      throw_input_error(path, 0, loc + ": coordinate[" + std::to_string(k) + "] is not a number");
    params.push_back(c[k]);
  }
  Json out;
  out["autoContinue"] = item.contains("autoContinue") ? item["autoContinue"] : Json(true);
  if (item.contains("command")) out["command"] = item["command"];
  if (item.contains("id")) out["doJumpId"] = item["id"];
  if (item.contains("frame")) out["frame"] = item["frame"];
  out["params"] = std::move(params);
  out["type"] = "SimpleItem";
  return out;
}

/// A .mission document (fileType "Mission", QGroundControl 2.x-3.1; version 1 may carry no
/// fileType, version "1.0") as the .plan document QGroundControl 3.2+ would save from it:
/// version 2 holds the .plan's mission object at the top level; version 1 holds "items" of
/// missionItem, an object plannedHomePosition (itself an item) and "complexItems" (surveys).
Json plan_from_mission(const Json& doc, const std::string& path) {
  const Json& v = doc.contains("version") ? doc["version"] : Json();
  const int version = v.is_string() && v == "1.0" ? 1 : v.is_number_integer() ? v.get<int>() : 0;
  if (version != 1 && version != 2)
    throw_input_error(path, 0, "QGroundControl .mission version " + v.dump() + " (versions \"1.0\"/1 and 2 are read)");
  Json mission;
  if (version == 2) {
    mission = doc;
    for (const char* key : {"fileType", "groundStation", "version"}) mission.erase(key);
    mission["version"] = 2;
  } else {
    if (!doc.contains("items") || !doc["items"].is_array()) throw_input_error(path, 0, "mission: missing items");
    if (doc.contains("complexItems") && doc["complexItems"].is_array() && !doc["complexItems"].empty())
      throw_input_error(path, 0,
                        "complexItems: the " + std::to_string(doc["complexItems"].size()) +
                            " survey item(s) of a version-1 .mission are not laid out by vantage; open the mission in "
                            "QGroundControl and save it as .plan, or export it as QGC WPL");
    Json items = Json::array();
    for (std::size_t k = 0; k < doc["items"].size(); ++k)
      items.push_back(simple_item_from_v1(doc["items"][k], "item " + std::to_string(k + 1), path));
    mission["items"] = std::move(items);
    if (doc.contains("plannedHomePosition")) {
      const Json home = simple_item_from_v1(doc["plannedHomePosition"], "plannedHomePosition", path);
      mission["plannedHomePosition"] = Json::array({home["params"][4], home["params"][5], home["params"][6]});
    }
    if (doc.contains("MAV_AUTOPILOT")) mission["firmwareType"] = doc["MAV_AUTOPILOT"];
    mission["version"] = 2;
  }
  Json plan;
  plan["fileType"] = "Plan";
  plan["geoFence"] = {{"circles", Json::array()}, {"polygons", Json::array()}, {"version", 2}};
  plan["groundStation"] = doc.contains("groundStation") ? doc["groundStation"] : Json("QGroundControl");
  plan["mission"] = std::move(mission);
  plan["rallyPoints"] = {{"points", Json::array()}, {"version", 2}};
  plan["version"] = 1;
  return plan;
}

}  // namespace

FlightPlan read_qgc_plan(const std::string& path, const std::string& text) {
  Json doc = parse_bounded(std::string(strip_bom(text)), path);
  if (!doc.is_object()) throw_input_error(path, 0, "not a QGroundControl plan (expected a JSON object)");
  // QGroundControl's .mission (before 3.2) as its loader reads it: fileType "Mission", or no
  // fileType with top-level items (version 1 wrote none).
  const bool mission_file =
      doc.contains("fileType") ? doc["fileType"] == "Mission" : !doc.contains("mission") && doc.contains("items");
  if (mission_file) doc = plan_from_mission(doc, path);
  if (doc.contains("fileType") && doc["fileType"] != "Plan")
    throw_input_error(path, 0, "not a QGroundControl plan (fileType " + doc["fileType"].dump() + ")");
  if (!doc.contains("mission") || !doc["mission"].is_object()) throw_input_error(path, 0, "missing mission");
  const Json& mission = doc["mission"];
  if (!mission.contains("items") || !mission["items"].is_array()) throw_input_error(path, 0, "mission: missing items");

  FlightPlan plan;
  // A .mission is kept as the .plan it reads as, so that writing it back as .plan gives one.
  plan.source_document = mission_file ? doc.dump(4) + "\n" : text;
  if (mission_file) plan.notes.push_back("read as QGroundControl's .mission format (before QGroundControl 3.2)");
  if (mission.contains("plannedHomePosition")) {
    const Json& h = mission["plannedHomePosition"];
    if (!h.is_array() || h.size() != 3 || !h[0].is_number() || !h[1].is_number()) {
      throw_input_error(path, 0, "mission: plannedHomePosition must be [lat, lon, alt]");
    }
    const double lat = h[0].get<double>(), lon = h[1].get<double>();
    if (lat != 0.0 || lon != 0.0) {
      plan.home = HomePosition{lat, lon, h[2].is_number() ? std::optional<double>(h[2].get<double>()) : std::nullopt};
    }
  }
  // The speed QGC plans with: hover speed for multirotors, cruise speed for fixed wing and VTOL.
  const int vehicle =
      mission.contains("vehicleType") && mission["vehicleType"].is_number_integer() ? mission["vehicleType"].get<int>() : 2;
  const bool fixed_wing = vehicle == 1 || (vehicle >= 19 && vehicle <= 25);
  const double speed = number_or(mission, fixed_wing ? "cruiseSpeed" : "hoverSpeed", NAN);
  if (std::isfinite(speed) && speed > 0) plan.speed_mps = speed;
  walk_items(
      mission["items"],
      [&](const Json& j, const std::string& pointer, const std::string& loc) {
        PlanItem item;
        const std::string err = parse_simple(j, item);
        if (!err.empty()) throw_input_error(path, 0, loc + ": " + err);
        item.source_json = j.dump();
        item.source_pointer = pointer;
        item.source_location = loc;
        plan.items.push_back(std::move(item));
      },
      [&](const std::string& loc, const std::string& message) { throw_input_error(path, 0, loc + ": " + message); },
      [&](const Json& complex, const std::string& loc) {
        if (complex.contains("complexItemType") && complex["complexItemType"] == "StructureScan" &&
            !complex.contains("TransectStyleComplexItem")) {
          for (PlanItem& item : structure_scan_items(complex, loc, path)) plan.items.push_back(std::move(item));
          plan.notes.push_back(loc +
                               ": QGroundControl stores no rows for a structure scan; its layers, waypoints and "
                               "camera triggers were laid out as QGroundControl generates them");
          return;
        }
        for (PlanItem& item : regenerated_items(complex, loc, path)) plan.items.push_back(std::move(item));
        plan.notes.push_back(loc +
                             " has no TransectStyleComplexItem.Items; its waypoints and camera triggers were "
                             "regenerated from VisualTransectPoints (approximate: QGroundControl's own turnarounds may differ)");
      });
  apply_mav_attitudes(plan, path);
  read_camera_orientation(mission["items"], path, plan);
  return plan;
}

QgcExtras qgc_extras(const std::string& source_document) {
  QgcExtras x;
  if (source_document.empty()) return x;
  Json doc;
  try {
    doc = parse_bounded(std::string(strip_bom(source_document)), "");
  } catch (const Error&) {
    return x;
  }
  const auto size_of = [](const Json& j, const char* a, const char* b) -> std::size_t {
    return j.is_object() && j.contains(a) && j[a].is_object() && j[a].contains(b) && j[a][b].is_array() ? j[a][b].size() : 0;
  };
  x.fence_shapes = size_of(doc, "geoFence", "polygons") + size_of(doc, "geoFence", "circles");
  x.rally_points = size_of(doc, "rallyPoints", "points");
  if (doc.contains("mission") && doc["mission"].is_object() && doc["mission"].contains("items") &&
      doc["mission"]["items"].is_array())
    for (const Json& item : doc["mission"]["items"])
      x.complex_items += item.is_object() && item.contains("type") && item["type"] == "ComplexItem" ? 1 : 0;
  return x;
}

std::string write_qgc_plan(const FlightPlan& plan) {
  const bool from_source = plan.source_format == PlanFormat::kQgcPlan && !plan.source_document.empty();
  Json doc = from_source ? Json::parse(strip_bom(plan.source_document)) : skeleton(plan);

  std::vector<std::string> doc_pointers;
  walk_items(
      doc["mission"]["items"], [&](const Json&, const std::string& p, const std::string&) { doc_pointers.push_back(p); },
      [](const std::string& loc, const std::string& message) {
        throw Error(ErrorCategory::kInternal, "source plan no longer parses: " + loc + ": " + message);
      });
  // Param 4 only where the commands do not already give the heading; a DO_MOUNT_CONTROL where
  // the pitch changes (none for a plan as read).
  const std::vector<PlanItem> items_out = with_attitude_commands(plan.items, plan.home);
  std::vector<std::string> plan_pointers;
  for (const PlanItem& item : items_out) plan_pointers.push_back(item.source_pointer);

  if (from_source && doc_pointers == plan_pointers) {
    // Same items as read: patch each in place; complex items, fences and rally points stay.
    for (const PlanItem& item : items_out) doc[Json::json_pointer(item.source_pointer)] = patched_item(item);
  } else {
    // Items were added or removed: rebuild the list as SimpleItems (a complex item whose rows
    // survive is flattened into them), renumbering doJumpId.
    Json items = Json::array();
    int jump_id = 1;
    for (const PlanItem& item : with_speed_commands(items_out)) {
      if (!item.has_position() && !item.mav_command && item.source_json.empty()) continue;
      Json j = patched_item(item);
      j["doJumpId"] = jump_id++;
      items.push_back(std::move(j));
    }
    doc["mission"]["items"] = std::move(items);
  }

  Json& home = doc["mission"]["plannedHomePosition"];
  if (plan.home) {
    const double alt = plan.home->alt_amsl_m.value_or(0.0);
    const bool same = home.is_array() && home.size() == 3 && home[0].is_number() && home[1].is_number() && home[2].is_number() &&
                      std::fabs(home[0].get<double>() - plan.home->lat_deg) < 1e-10 &&
                      std::fabs(home[1].get<double>() - plan.home->lon_deg) < 1e-10 &&
                      std::fabs(home[2].get<double>() - alt) < 1e-6;
    if (!same) home = Json::array({plan.home->lat_deg, plan.home->lon_deg, alt});
  } else if (!from_source) {
    // QGC requires a planned home; without one, put it under the first item at 0 m, which
    // matters only for relative items (refused below).
    for (const PlanItem& item : plan.items) {
      if (item.frame == AltitudeFrame::kRelativeToHome && item.has_position()) {
        throw_usage_error("a relative-to-home plan needs a home position to be written as .plan");
      }
    }
    for (const PlanItem& item : plan.items) {
      if (item.has_position()) {
        home = Json::array({item.lat_deg, item.lon_deg, 0.0});
        break;
      }
    }
  }
  return doc.dump(4) + "\n";
}

}  // namespace vantage::io::detail
