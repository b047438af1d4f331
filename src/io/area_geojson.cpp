#include "vantage/io/area_geojson.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>

#include "vantage/core/error.hpp"

namespace vantage::io {

namespace {
using nlohmann::json;

geometry::Ring parse_ring(const json& j, const std::string& path, const std::string& where) {
  if (!j.is_array()) throw_input_error(path, 0, where + ": a ring must be an array of positions");
  geometry::Ring ring;
  for (const auto& p : j) {
    if (!p.is_array() || p.size() < 2 || !p[0].is_number() || !p[1].is_number())
      throw_input_error(path, 0, where + ": a position must be [x, y]");
    const Vec2 v(p[0].get<double>(), p[1].get<double>());
    if (!v.allFinite()) throw_input_error(path, 0, where + ": coordinate is not finite");
    ring.push_back(v);
  }
  // GeoJSON repeats the first position at the end; our rings close implicitly.
  if (ring.size() > 1 && ring.front() == ring.back()) ring.pop_back();
  if (ring.size() < 3) throw_input_error(path, 0, where + ": a ring needs at least three distinct points");
  if (geometry::ring_self_intersects(ring)) throw_input_error(path, 0, where + ": ring intersects itself");
  if (std::abs(geometry::signed_area(ring)) <= 0.0) throw_input_error(path, 0, where + ": ring has zero area");
  return ring;
}

geometry::Polygon parse_polygon(const json& rings, const std::string& path, const std::string& where) {
  if (!rings.is_array() || rings.empty()) throw_input_error(path, 0, where + ": polygon has no rings");
  geometry::Polygon poly;
  poly.outer = parse_ring(rings[0], path, where + " outer ring");
  for (std::size_t k = 1; k < rings.size(); ++k)
    poly.holes.push_back(parse_ring(rings[k], path, where + " hole " + std::to_string(k)));
  return poly;
}

void collect(const json& j, const std::string& path, geometry::MultiPolygon& out, const std::string& where) {
  if (!j.is_object()) throw_input_error(path, 0, where + ": expected a GeoJSON object");
  const std::string type = j.value("type", "");
  if (type == "FeatureCollection") {
    if (!j.contains("features") || !j["features"].is_array()) throw_input_error(path, 0, "FeatureCollection without features");
    std::size_t k = 0;
    for (const auto& f : j["features"]) collect(f, path, out, "feature " + std::to_string(k++));
  } else if (type == "Feature") {
    if (!j.contains("geometry") || j["geometry"].is_null()) throw_input_error(path, 0, where + ": feature has no geometry");
    collect(j["geometry"], path, out, where);
  } else if (type == "Polygon") {
    out.polygons.push_back(parse_polygon(j.value("coordinates", json()), path, where));
  } else if (type == "MultiPolygon") {
    const json& c = j.value("coordinates", json());
    if (!c.is_array()) throw_input_error(path, 0, where + ": MultiPolygon without coordinates");
    std::size_t k = 0;
    for (const auto& p : c) out.polygons.push_back(parse_polygon(p, path, where + " polygon " + std::to_string(k++)));
  } else {
    throw_input_error(path, 0, where + ": geometry type \"" + type + "\" is not a Polygon or MultiPolygon");
  }
}
}  // namespace

geometry::MultiPolygon read_area_geojson(const std::string& path) { return read_area_file(path).area; }

AreaFile read_area_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw_io_error(path, "cannot open area file");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::parse_error& e) {
    throw_input_error(path, 0, std::string("malformed JSON: ") + e.what());
  }
  AreaFile f;
  collect(j, path, f.area, "area");
  if (f.area.empty()) throw_input_error(path, 0, "no polygon in area file");
  if (j.is_object() && j.contains("crs")) {
    const json& c = j["crs"];
    if (c.is_string()) {
      f.crs = c.get<std::string>();
    } else if (c.is_object() && c.contains("properties") && c["properties"].is_object() &&
               c["properties"].contains("name") && c["properties"]["name"].is_string()) {
      f.crs = c["properties"]["name"].get<std::string>();
    } else {
      throw_input_error(path, 0, "crs member must be {\"type\": \"name\", \"properties\": {\"name\": \"EPSG:…\"}}");
    }
  }
  return f;
}

geometry::MultiPolygon area_in_local_frame(const AreaFile& file, const std::string& path, const std::string& crs_override,
                                           const Georeference* georef, const Aabb3& scene_xy, std::string* note) {
  std::string crs = !crs_override.empty() ? crs_override : file.crs;
  const auto [lo, hi] = file.area.bounds();
  if (crs.empty() && georef) {
    const bool lonlat = lo.x() >= -180.0 && hi.x() <= 180.0 && lo.y() >= -90.0 && hi.y() <= 90.0;
    const bool on_scene = lo.x() <= scene_xy.max.x() && hi.x() >= scene_xy.min.x() && lo.y() <= scene_xy.max.y() &&
                          hi.y() >= scene_xy.min.y();
    if (lonlat && !on_scene) crs = "OGC:CRS84";
  }
  if (crs.empty() || crs == "local") {
    if (note) *note = "in the input coordinates";
    return file.area;
  }
  if (!georef)
    throw_input_error(path, 0, "area is in " + crs +
                                   " but the inputs have no CRS; give --crs/--origin (or a georef sidecar), or --area-crs local");
  auto map_ring = [&](const geometry::Ring& r) {
    try {
      return georef->local_from_other_crs(crs, r);
    } catch (const Error& e) {
      throw_input_error(path, 0, e.what());
    }
  };
  geometry::MultiPolygon out;
  for (const auto& poly : file.area.polygons) {
    geometry::Polygon q;
    q.outer = map_ring(poly.outer);
    for (const auto& h : poly.holes) q.holes.push_back(map_ring(h));
    out.polygons.push_back(std::move(q));
  }
  if (note) *note = (crs == "OGC:CRS84" && crs_override.empty() && file.crs.empty() ? "in WGS84 longitude/latitude (RFC 7946)"
                                                                                    : "in " + crs) +
                    std::string(", converted to ") + georef->crs_name();
  return out;
}

}  // namespace vantage::io
