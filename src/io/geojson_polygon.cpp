#include "vantage/io/geojson_polygon.hpp"

#include <nlohmann/json.hpp>

#include <cmath>

#include "io/input_text.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/isolated.hpp"

namespace vantage::io {
namespace {
using nlohmann::json;

// "type" as a string; "" when missing or not a string (reported as an unknown type, not as a
// JSON library exception).
std::string type_of(const json& j) {
  if (!j.is_object()) return "";
  const auto it = j.find("type");
  return it != j.end() && it->is_string() ? it->get<std::string>() : "";
}

// j[key], or null when j has no such member (or is no object).
const json& member(const json& j, const char* key) {
  static const json kNull;
  const auto it = j.find(key);
  return it == j.end() ? kNull : *it;
}

geometry::Ring parse_ring(const json& j, const std::string& path, const std::string& where) {
  if (!j.is_array()) throw_input_error(path, 0, where + ": a ring must be an array of positions");
  geometry::Ring ring;
  for (const auto& p : j) {
    if (!p.is_array() || p.size() < 2 || !p[0].is_number() || !p[1].is_number())
      throw_input_error(path, 0, where + ": a position must be [x, y]");
    const Vec2 v(p[0].get<double>(), p[1].get<double>());
    if (!v.allFinite()) throw_input_error(path, 0, where + ": coordinate is not finite");
    // A repeated position adds an edge of length zero, which no later test sees.
    if (ring.empty() || ring.back() != v) ring.push_back(v);
  }
  // GeoJSON repeats the first position at the end; our rings close implicitly.
  if (ring.size() > 1 && ring.front() == ring.back()) ring.pop_back();
  if (ring.size() < 3) throw_input_error(path, 0, where + ": a ring needs at least three distinct points");
  if (geometry::ring_self_intersects(ring)) throw_input_error(path, 0, where + ": ring intersects itself");
  // Written so that a NaN area (coordinates near the double range) is refused too.
  if (!(std::abs(geometry::signed_area(ring)) > 0.0)) throw_input_error(path, 0, where + ": ring has zero area");
  return ring;
}

GeoJsonPolygon parse_polygon(const json& rings, const std::string& path, const std::string& where) {
  if (!rings.is_array() || rings.empty()) throw_input_error(path, 0, where + ": polygon has no rings");
  GeoJsonPolygon out;
  out.where = where;
  out.polygon.outer = parse_ring(rings[0], path, where + " outer ring");
  for (std::size_t k = 1; k < rings.size(); ++k)
    out.polygon.holes.push_back(parse_ring(rings[k], path, where + " hole " + std::to_string(k)));
  // A hole crossing its shell, outside it or inside another hole makes the even-odd fill wrong.
  if (const std::string why = geometry::polygon_topology_error(out.polygon); !why.empty())
    throw_input_error(path, 0, where + ": " + why);
  return out;
}

void parse_geometry(const json& g, const std::string& path, const std::string& where, std::vector<GeoJsonPolygon>& out) {
  if (!g.is_object()) throw_input_error(path, 0, where + ": expected a GeoJSON object");
  const std::string type = type_of(g);
  if (type == "Polygon") {
    out.push_back(parse_polygon(member(g, "coordinates"), path, where));
  } else if (type == "MultiPolygon") {
    const json& c = member(g, "coordinates");
    if (!c.is_array()) throw_input_error(path, 0, where + ": MultiPolygon without coordinates");
    for (std::size_t k = 0; k < c.size(); ++k) out.push_back(parse_polygon(c[k], path, where + " polygon " + std::to_string(k)));
  } else {
    throw_input_error(path, 0, where + ": geometry type \"" + type + "\" is not a Polygon or MultiPolygon");
  }
}

GeoJsonProperties parse_properties(const json& feature) {
  GeoJsonProperties out;
  const json& props = member(feature, "properties");
  if (!props.is_object()) return out;
  for (const auto& [key, value] : props.items()) {
    if (value.is_null()) continue;
    if (value.is_number()) {
      out.emplace(key, value.get<double>());
    } else if (value.is_string()) {
      out.emplace(key, value.get<std::string>());
    } else {
      out.emplace(key, GeoJsonOther{value.dump()});
    }
  }
  return out;
}

// One entry where a Feature may stand: a Feature, or (unless Features are required) a bare
// Polygon / MultiPolygon.
GeoJsonFeature parse_entry(const json& j, const std::string& path, const std::string& where, const GeoJsonReadOptions& options) {
  const bool features_only = options.require_features.has_value();
  if (!j.is_object() || (features_only && type_of(j) != "Feature")) {
    throw_input_error(path, 0, where + (features_only ? ": expected a GeoJSON Feature" : ": expected a GeoJSON object"));
  }
  GeoJsonFeature f;
  f.where = where;
  if (type_of(j) == "Feature") {
    const json& g = member(j, "geometry");
    if (g.is_null()) throw_input_error(path, 0, where + ": feature has no geometry");
    parse_geometry(g, path, where, f.polygons);
    f.properties = parse_properties(j);
  } else {
    parse_geometry(j, path, where, f.polygons);
  }
  return f;
}

void parse_crs(const json& j, GeoJsonDocument& doc) {
  if (!j.is_object() || !j.contains("crs")) return;
  const json& c = j["crs"];
  const json& name = member(member(c, "properties"), "name");
  if (c.is_string()) {
    doc.crs = c.get<std::string>();
  } else if (name.is_string()) {
    doc.crs = name.get<std::string>();
  } else {
    doc.crs_malformed = true;
  }
}

}  // namespace

geometry::MultiPolygon GeoJsonDocument::all_polygons() const {
  geometry::MultiPolygon out;
  for (const auto& f : features)
    for (const auto& p : f.polygons) out.polygons.push_back(p.polygon);
  return out;
}

GeoJsonDocument parse_geojson_polygons(std::string_view text, const std::string& path, const GeoJsonReadOptions& options) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    // nlohmann's what() starts with its tag "[json.exception.parse_error.101] ": not for users.
    std::string what = e.what();
    if (const auto close = what.find("] "); what.rfind("[json.exception", 0) == 0 && close != std::string::npos)
      what.erase(0, close + 2);
    throw_input_error(path, 0, "malformed JSON: " + printable_excerpt(what, 160));
  }
  GeoJsonDocument doc;
  const std::string type = type_of(j);
  if (type == "FeatureCollection") {
    const json& features = member(j, "features");
    if (!features.is_array()) throw_input_error(path, 0, "FeatureCollection without features");
    for (std::size_t k = 0; k < features.size(); ++k)
      doc.features.push_back(parse_entry(features[k], path, "feature " + std::to_string(k), options));
  } else if (options.require_features && type != "Feature") {
    throw_input_error(path, 0, *options.require_features);
  } else {
    doc.features.push_back(parse_entry(j, path, options.top_level_name, options));
  }
  parse_crs(j, doc);
  return doc;
}

GeoJsonDocument read_geojson_polygons(const std::string& path, const GeoJsonReadOptions& options) {
  return parse_geojson_polygons(detail::read_file_bytes(path, options.file_kind), path, options);
}

}  // namespace vantage::io
