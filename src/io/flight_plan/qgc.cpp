// QGroundControl .plan (JSON). Items keep their original JSON so that the writer changes only
// the positions and altitudes that moved (format notes §3.1).
#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>

#include "io/flight_plan/formats.hpp"
#include "io/input_text.hpp"
#include "vantage/core/error.hpp"

namespace vantage::io::detail {
namespace {

using Json = nlohmann::ordered_json;  // ordered: a written-back plan keeps QGC's key order

/// QGC's AltitudeMode for a frame (QGC source: 1 Relative, 2 Absolute, 4 TerrainFrame).
int qgc_altitude_mode(AltitudeFrame frame) {
  switch (frame) {
    case AltitudeFrame::kRelativeToHome:
      return 1;
    case AltitudeFrame::kAboveTerrain:
      return 4;
    default:
      return 2;
  }
}

Json param_json(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

/// Visits every SimpleItem of mission.items, descending into complex items' generated Items.
/// `fail(location, message)` reports a malformed item and must throw.
void walk_items(const Json& items,
                const std::function<void(const Json&, const std::string&, const std::string&)>& visit,
                const std::function<void(const std::string&, const std::string&)>& fail) {
  for (std::size_t k = 0; k < items.size(); ++k) {
    const Json& item = items[k];
    const std::string loc = "item " + std::to_string(k + 1);
    const std::string pointer = "/mission/items/" + std::to_string(k);
    if (!item.is_object() || !item.contains("type") || !item["type"].is_string()) fail(loc, "missing type");
    const std::string type = item["type"].get<std::string>();
    if (type == "SimpleItem") {
      visit(item, pointer, loc);
    } else if (type == "ComplexItem") {
      const std::string kind = item.value("complexItemType", std::string("complex item"));
      const Json* generated = nullptr;
      if (item.contains("TransectStyleComplexItem") && item["TransectStyleComplexItem"].is_object() &&
          item["TransectStyleComplexItem"].contains("Items")) {
        generated = &item["TransectStyleComplexItem"]["Items"];
      }
      if (!generated || !generated->is_array() || generated->empty()) {
        fail(loc, kind +
                      " carries no generated waypoints (TransectStyleComplexItem.Items) and vantage does not "
                      "regenerate QGroundControl's pattern; save the plan with QGroundControl 4.2 or later, "
                      "or export the mission as QGC WPL");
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

/// A SimpleItem's MAVLink content; returns an error message, empty when fine.
std::string parse_simple(const Json& j, PlanItem& item) {
  if (!j.contains("command") || !j["command"].is_number_integer()) return "missing command";
  if (!j.contains("params") || !j["params"].is_array()) return "missing params";
  const Json& params = j["params"];
  if (params.size() != 7) return "params must hold 7 values, found " + std::to_string(params.size());
  for (std::size_t k = 0; k < 7; ++k) {
    if (params[k].is_null()) {
      item.mav_params[k] = NAN;  // QGC stores NaN as null
    } else if (params[k].is_number()) {
      item.mav_params[k] = params[k].get<double>();
    } else {
      return "params[" + std::to_string(k) + "] is not a number";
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
  return position_from_mav_params(item);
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
  j["params"][4] = item.lat_deg;
  j["params"][5] = item.lon_deg;
  j["params"][6] = item.altitude_m;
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
  mission["hoverSpeed"] = 5;
  mission["items"] = Json::array();
  mission["plannedHomePosition"] = Json::array({0, 0, 0});
  mission["vehicleType"] = 2;
  mission["version"] = 2;
  doc["mission"] = mission;
  doc["rallyPoints"] = {{"points", Json::array()}, {"version", 2}};
  doc["version"] = 1;
  return doc;
}

}  // namespace

FlightPlan read_qgc_plan(const std::string& path, const std::string& text) {
  Json doc;
  try {
    doc = Json::parse(strip_bom(text));
  } catch (const Json::parse_error& e) {
    throw_input_error(path, line_of_offset(text, e.byte), "malformed JSON (" + std::string(e.what()) + ")");
  }
  if (!doc.is_object()) throw_input_error(path, 0, "not a QGroundControl plan (expected a JSON object)");
  if (doc.contains("fileType") && doc["fileType"] != "Plan") {
    throw_input_error(path, 0, "not a QGroundControl plan (fileType " + doc["fileType"].dump() + ")");
  }
  if (!doc.contains("mission") || !doc["mission"].is_object()) throw_input_error(path, 0, "missing mission");
  const Json& mission = doc["mission"];
  if (!mission.contains("items") || !mission["items"].is_array()) throw_input_error(path, 0, "mission: missing items");

  FlightPlan plan;
  plan.source_document = text;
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
      [&](const std::string& loc, const std::string& message) { throw_input_error(path, 0, loc + ": " + message); });
  return plan;
}

std::string write_qgc_plan(const FlightPlan& plan) {
  const bool from_source = plan.source_format == PlanFormat::kQgcPlan && !plan.source_document.empty();
  Json doc = from_source ? Json::parse(strip_bom(plan.source_document)) : skeleton(plan);

  std::vector<std::string> doc_pointers;
  walk_items(
      doc["mission"]["items"],
      [&](const Json&, const std::string& p, const std::string&) { doc_pointers.push_back(p); },
      [](const std::string& loc, const std::string& message) {
        throw Error(ErrorCategory::kInternal, "source plan no longer parses: " + loc + ": " + message);
      });
  std::vector<std::string> plan_pointers;
  for (const PlanItem& item : plan.items) plan_pointers.push_back(item.source_pointer);

  if (from_source && doc_pointers == plan_pointers) {
    // Same items as read: patch each in place; complex items, fences and rally points stay.
    for (const PlanItem& item : plan.items) doc[Json::json_pointer(item.source_pointer)] = patched_item(item);
  } else {
    // Items were added or removed: rebuild the list as SimpleItems (a complex item whose rows
    // survive is flattened into them), renumbering doJumpId.
    Json items = Json::array();
    int jump_id = 1;
    for (const PlanItem& item : with_speed_commands(plan.items)) {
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
    const bool same = home.is_array() && home.size() == 3 && home[0].is_number() && home[1].is_number() &&
                      home[2].is_number() && std::fabs(home[0].get<double>() - plan.home->lat_deg) < 1e-10 &&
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
