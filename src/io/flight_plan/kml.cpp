// KML and KMZ: Placemark Points, else LineString vertices; format notes §3.3.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "io/flight_plan/formats.hpp"
#include "io/flight_plan/xml.hpp"

namespace vantage::io::detail {
namespace {

struct KmlContext {
  const std::string& file;
  const std::string& text;
  bool relative_is_takeoff;
  bool used_takeoff_reading = false;
  bool any_altitude = false;  // some tuple has lon,lat,alt
};

AltitudeFrame frame_of(const pugi::xml_node& geometry, KmlContext& ctx) {
  const pugi::xml_node mode = child_named(geometry, "altitudeMode");  // kml: or gx:
  const std::string value = mode ? text_of(mode) : "clampToGround";   // KML's default
  if (value == "clampToGround" || value == "clampToSeaFloor") return AltitudeFrame::kClampToGround;
  if (value == "absolute") return AltitudeFrame::kAmsl;
  if (value == "relativeToGround" || value == "relativeToSeaFloor") {
    if (ctx.relative_is_takeoff) {
      ctx.used_takeoff_reading = true;
      return AltitudeFrame::kRelativeToHome;
    }
    return AltitudeFrame::kAboveTerrain;
  }
  throw_input_error(ctx.file, line_of(mode, ctx.text), "unknown altitudeMode '" + value + "'");
}

// Appends the geometry's points to `out`, reserved first: a LineString of a million points
// grows no copy of the items it already holds (issue 33: 10 GB for a 1 M-point path).
void items_of(const pugi::xml_node& geometry, const std::string& name, KmlContext& ctx, std::vector<PlanItem>& out) {
  const pugi::xml_node coords = child_named(geometry, "coordinates");
  const long line = line_of(coords ? coords : geometry, ctx.text);
  if (!coords) throw_input_error(ctx.file, line, std::string(local_name(geometry)) + " has no coordinates");
  const AltitudeFrame frame = frame_of(geometry, ctx);
  const auto tuples = split_blanks(coords.text().get());
  if (out.capacity() < out.size() + tuples.size()) out.reserve(std::max(out.size() + tuples.size(), 2 * out.capacity()));
  const std::string location = "line " + std::to_string(line);
  for (const auto tuple : tuples) {
    const auto parts = split(tuple, ',');
    double v[3] = {0, 0, 0};
    if (parts.size() != 2 && parts.size() != 3)
      throw_input_error(ctx.file, line, "bad coordinate tuple '" + std::string(tuple) + "' (expected lon,lat[,alt])");
    static const char* const kField[] = {"longitude", "latitude", "altitude"};
    for (std::size_t k = 0; k < parts.size(); ++k)
      if (!parse_finite(parts[k], v[k]))
        throw_input_error(ctx.file, line,
                          std::string(kField[k]) + " '" + std::string(parts[k]) + "' of coordinate tuple '" + std::string(tuple) +
                              "' is not a finite number");
    if (std::fabs(v[0]) > 180.0 || std::fabs(v[1]) > 90.0) {
      throw_input_error(ctx.file, line, "coordinate '" + std::string(tuple) + "' out of range (KML is lon,lat)");
    }
    ctx.any_altitude = ctx.any_altitude || parts.size() == 3;
    PlanItem item;
    item.position = PositionKind::kGeographic;
    item.lon_deg = v[0];
    item.lat_deg = v[1];
    item.altitude_m = v[2];
    item.frame = frame;
    item.name = name;
    item.source_location = location;
    out.push_back(std::move(item));
  }
  if (tuples.empty()) throw_input_error(ctx.file, line, "empty coordinates");
}

/// DJI legacy KML declares xmlns:mis="www.dji.com" (not the wpmz namespace of WPML).
bool declares_dji(const pugi::xml_node& node) {
  for (const pugi::xml_attribute a : node.attributes()) {
    const std::string_view value = a.value();
    if (std::string_view(a.name()).rfind("xmlns", 0) == 0 && value.find("dji.com") != std::string_view::npos &&
        value.find("wpmz") == std::string_view::npos) {
      return true;
    }
  }
  return false;
}

bool is_dji_legacy(const pugi::xml_node& root) { return declares_dji(root) || declares_dji(child_named(root, "Document")); }

std::string_view kml_mode(AltitudeFrame frame) {
  switch (frame) {
    case AltitudeFrame::kAmsl: return "absolute";
    case AltitudeFrame::kAboveTerrain: return "relativeToGround";
    default: return "clampToGround";
  }
}

std::string coordinate(const PlanItem& item) {
  return format_number(item.lon_deg) + "," + format_number(item.lat_deg) + "," + format_number(item.altitude_m);
}

}  // namespace

FlightPlan read_kml(const std::string& path, const std::string& text, const PlanReadOptions& options) {
  pugi::xml_document doc;
  load_xml(doc, path, text);
  const pugi::xml_node root = doc.document_element();
  if (local_name(root) != "kml") {
    throw_input_error(path, line_of(root, text), "not a KML document (root element <" + std::string(root.name()) + ">)");
  }
  const bool dji = is_dji_legacy(root);
  KmlContext ctx{
      path, text,
      options.kml_relative == KmlRelativeMode::kRelativeToTakeoff || (options.kml_relative == KmlRelativeMode::kAuto && dji)};

  std::vector<pugi::xml_node> placemarks;
  descendants_named(root, "Placemark", placemarks);
  std::vector<PlanItem> points, lines;
  for (const pugi::xml_node& pm : placemarks) {
    const std::string name = text_of(child_named(pm, "name"));
    const std::string description = text_of(child_named(pm, "description"));
    std::vector<pugi::xml_node> geometries;
    descendants_named(pm, "Point", geometries);
    for (const auto& g : geometries) {
      std::vector<PlanItem> items;
      items_of(g, name, ctx, items);
      items[0].description = description;
      if (items.size() != 1) throw_input_error(path, line_of(g, text), "Point with more than one coordinate");
      // DJI legacy: <mis:heading> (−180…180) and <mis:gimbalPitch> (−90…30) in ExtendedData.
      if (dji) {
        const auto angle = [&](const char* tag, double lo, double hi) -> std::optional<double> {
          std::vector<pugi::xml_node> found;
          descendants_named(pm, tag, found);
          if (found.empty()) return std::nullopt;
          double v = 0;
          if (!parse_finite(text_of(found.front()), v) || !(v >= lo && v <= hi))
            throw_input_error(path, line_of(found.front(), text),
                              std::string("mis:") + tag + " '" + text_of(found.front()) + "' is not a finite number from " +
                                  format_number(lo) + " to " + format_number(hi));
          return v;
        };
        if ((items[0].yaw_deg = angle("heading", -180.0, 360.0))) items[0].yaw_source = "mis:heading";
        if ((items[0].pitch_deg = angle("gimbalPitch", -90.0, 30.0))) items[0].pitch_source = "mis:gimbalPitch";
      }
      points.push_back(std::move(items[0]));
    }
    geometries.clear();
    descendants_named(pm, "LineString", geometries);
    for (const auto& g : geometries) items_of(g, name, ctx, lines);
  }
  FlightPlan plan;
  if (!points.empty()) {
    plan.items = std::move(points);
    if (!lines.empty()) plan.notes.push_back("KML LineString paths ignored: the Placemark Points are the waypoints");
  } else {
    plan.items = std::move(lines);
  }
  if (!ctx.any_altitude) {
    // A 2-D path (lon,lat only) says nothing about how high it is flown; guessing the ground
    // would audit cameras lying on it.
    if (!options.altitude_default_m) {
      throw_input_error(path, 0,
                        "2-D KML: no coordinate has an altitude; give `altitude_default` H (metres above the terrain, "
                        "or above takeoff with `kml_relative` takeoff)");
    }
    const AltitudeFrame frame = options.kml_relative == KmlRelativeMode::kRelativeToTakeoff ? AltitudeFrame::kRelativeToHome
                                                                                            : AltitudeFrame::kAboveTerrain;
    for (PlanItem& item : plan.items) {
      item.altitude_m = *options.altitude_default_m;
      item.frame = frame;
    }
    plan.notes.push_back("2-D KML: every point flown " + format_number(*options.altitude_default_m) + " m " +
                         (frame == AltitudeFrame::kRelativeToHome ? "above takeoff" : "above the terrain") +
                         " (--altitude-default)");
  }
  if (ctx.used_takeoff_reading) {
    plan.notes.push_back(dji ? "DJI KML 'relativeToGround' read as relative to takeoff (DJI's meaning), not above terrain"
                             : "KML 'relativeToGround' read as relative to takeoff, as requested");
  }
  return plan;
}

FlightPlan read_kmz(const std::string& path, const PlanReadOptions& options) {
  const std::vector<std::string> names = zip_entry_names(path);
  std::string entry;
  if (std::find(names.begin(), names.end(), "doc.kml") != names.end()) {
    entry = "doc.kml";
  } else {
    for (const std::string& n : names) {
      if (n.size() > 4 && to_lower(n.substr(n.size() - 4)) == ".kml") {
        entry = n;
        break;
      }
    }
  }
  if (entry.empty()) throw_input_error(path, 0, "KMZ holds no .kml document");
  // Messages name the entry inside the archive like a path: "route.kmz/doc.kml:12: …".
  return read_kml(path + "/" + entry, read_zip_entry(path, entry, options.budget), options);
}

std::string write_kml(const FlightPlan& plan) {
  pugi::xml_document doc;
  pugi::xml_node decl = doc.append_child(pugi::node_declaration);
  decl.append_attribute("version") = "1.0";
  decl.append_attribute("encoding") = "UTF-8";
  pugi::xml_node kml = doc.append_child("kml");
  kml.append_attribute("xmlns") = "http://www.opengis.net/kml/2.2";
  pugi::xml_node document = kml.append_child("Document");
  add_text(document, "name", "vantage flight plan");
  std::string path_coords;
  std::optional<AltitudeFrame> path_frame;
  bool one_frame = true;
  int n = 0;
  for (const PlanItem& item : plan.items) {
    if (!item.has_position()) continue;  // KML has no camera or speed commands
    ++n;
    pugi::xml_node pm = document.append_child("Placemark");
    add_text(pm, "name", item.name.empty() ? "WP" + std::to_string(n) : item.name);
    if (!item.description.empty()) add_text(pm, "description", item.description);
    pugi::xml_node point = pm.append_child("Point");
    add_text(point, "altitudeMode", std::string(kml_mode(item.frame)));
    add_text(point, "coordinates", coordinate(item));
    if (!path_coords.empty()) path_coords += ' ';
    path_coords += coordinate(item);
    if (path_frame && *path_frame != item.frame) one_frame = false;
    path_frame = item.frame;
  }
  // The path is for display; readers take the Points. A path needs one altitudeMode.
  if (one_frame && path_frame) {
    pugi::xml_node pm = document.append_child("Placemark");
    add_text(pm, "name", "path");
    pugi::xml_node line = pm.append_child("LineString");
    add_text(line, "altitudeMode", std::string(kml_mode(*path_frame)));
    add_text(line, "coordinates", path_coords);
  }
  std::ostringstream out;
  doc.save(out, "  ", pugi::format_default, pugi::encoding_utf8);
  return out.str();
}

void write_kmz(const FlightPlan& plan, const std::string& tmp_path) { write_zip(tmp_path, {{"doc.kml", write_kml(plan)}}); }

}  // namespace vantage::io::detail
