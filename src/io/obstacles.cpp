#include "vantage/io/obstacles.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <optional>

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
    if (ring.empty() || ring.back() != v) ring.push_back(v);
  }
  if (ring.size() > 1 && ring.front() == ring.back()) ring.pop_back();
  if (ring.size() < 3) throw_input_error(path, 0, where + ": a ring needs at least three distinct points");
  if (geometry::ring_self_intersects(ring)) throw_input_error(path, 0, where + ": ring intersects itself");
  if (!(std::abs(geometry::signed_area(ring)) > 0.0)) throw_input_error(path, 0, where + ": ring has zero area");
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

// A number, or a string that starts with one ("12", "12.5 m"), as OpenStreetMap tags are.
std::optional<double> number_property(const json& props, const char* key, const std::string& path,
                                      const std::string& where) {
  if (!props.contains(key) || props[key].is_null()) return std::nullopt;
  const json& v = props[key];
  if (v.is_number()) return v.get<double>();
  if (v.is_string()) {
    const std::string s = v.get<std::string>();
    char* end = nullptr;
    const double d = std::strtod(s.c_str(), &end);
    if (end != s.c_str()) return d;
  }
  throw_input_error(path, 0, where + ": property \"" + key + "\" is not a number");
}

double feature_height(const json& feature, const std::string& path, const std::string& where, double level_height_m) {
  const json props = feature.contains("properties") && feature["properties"].is_object() ? feature["properties"] : json::object();
  std::optional<double> h = number_property(props, "height", path, where);
  if (!h) {
    std::optional<double> levels = number_property(props, "levels", path, where);
    if (!levels) levels = number_property(props, "building:levels", path, where);
    if (levels) h = *levels * level_height_m;
  }
  if (!h) throw_input_error(path, 0, where + ": no \"height\" or \"levels\" property");
  if (!(*h > 0.0) || !std::isfinite(*h))
    throw_input_error(path, 0, where + ": height must be positive (got " + std::to_string(*h) + " m)");
  return *h;
}

void add_geometry(const json& g, double height, const std::string& path, const std::string& where,
                  std::vector<geometry::Prism>& out) {
  const std::string type = g.value("type", "");
  auto add = [&](const json& rings, const std::string& w) {
    geometry::Prism p;
    p.footprint = parse_polygon(rings, path, w);
    p.height_m = height;
    p.source = w;
    out.push_back(std::move(p));
  };
  if (type == "Polygon") {
    add(g.value("coordinates", json()), where);
  } else if (type == "MultiPolygon") {
    const json& c = g.value("coordinates", json());
    if (!c.is_array()) throw_input_error(path, 0, where + ": MultiPolygon without coordinates");
    for (std::size_t k = 0; k < c.size(); ++k) add(c[k], where + " polygon " + std::to_string(k));
  } else {
    throw_input_error(path, 0, where + ": geometry type \"" + type + "\" is not a Polygon or MultiPolygon");
  }
}

bool boxes_overlap(const geometry::Ring& a, const geometry::Ring& b) {
  Vec2 alo = Vec2::Constant(INFINITY), ahi = -alo, blo = alo, bhi = -alo;
  for (const Vec2& v : a) alo = alo.cwiseMin(v), ahi = ahi.cwiseMax(v);
  for (const Vec2& v : b) blo = blo.cwiseMin(v), bhi = bhi.cwiseMax(v);
  return alo.x() <= bhi.x() && blo.x() <= ahi.x() && alo.y() <= bhi.y() && blo.y() <= ahi.y();
}

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Closed segments share a point (touching counts: a footprint on the area's edge is not inside it).
bool segments_meet(const Vec2& p, const Vec2& q, const Vec2& r, const Vec2& s) {
  const double d1 = cross(q - p, r - p), d2 = cross(q - p, s - p), d3 = cross(s - r, p - r), d4 = cross(s - r, q - r);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  auto on = [](const Vec2& a, const Vec2& b, const Vec2& c, double d) {
    return d == 0 && std::min(a.x(), b.x()) <= c.x() && c.x() <= std::max(a.x(), b.x()) && std::min(a.y(), b.y()) <= c.y() &&
           c.y() <= std::max(a.y(), b.y());
  };
  return on(p, q, r, d1) || on(p, q, s, d2) || on(r, s, p, d3) || on(r, s, q, d4);
}

bool rings_meet(const geometry::Ring& a, const geometry::Ring& b) {
  if (!boxes_overlap(a, b)) return false;
  for (std::size_t i = 0, ni = a.size(); i < ni; ++i)
    for (std::size_t j = 0, nj = b.size(); j < nj; ++j)
      if (segments_meet(a[i], a[(i + 1) % ni], b[j], b[(j + 1) % nj])) return true;
  return false;
}

}  // namespace

std::vector<geometry::Prism> read_footprints_geojson(const std::string& path, double level_height_m) {
  if (!(level_height_m > 0.0)) throw_usage_error("--level-height must be positive");
  std::ifstream in(path);
  if (!in) throw_io_error(path, "cannot open footprints file");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::parse_error& e) {
    throw_input_error(path, 0, std::string("malformed JSON: ") + e.what());
  }
  std::vector<geometry::Prism> out;
  auto feature = [&](const json& f, const std::string& where) {
    if (!f.is_object() || f.value("type", "") != "Feature") throw_input_error(path, 0, where + ": expected a GeoJSON Feature");
    if (!f.contains("geometry") || f["geometry"].is_null()) throw_input_error(path, 0, where + ": feature has no geometry");
    add_geometry(f["geometry"], feature_height(f, path, where, level_height_m), path, where, out);
  };
  const std::string type = j.is_object() ? j.value("type", "") : "";
  if (type == "FeatureCollection") {
    if (!j.contains("features") || !j["features"].is_array()) throw_input_error(path, 0, "FeatureCollection without features");
    for (std::size_t k = 0; k < j["features"].size(); ++k) feature(j["features"][k], "feature " + std::to_string(k));
  } else if (type == "Feature") {
    feature(j, "feature 0");
  } else {
    throw_input_error(path, 0, "footprints must be a GeoJSON Feature or FeatureCollection (heights are properties)");
  }
  if (out.empty()) throw_input_error(path, 0, "no footprint polygon in the file");
  return out;
}

int containing_polygon(const geometry::Prism& prism, const geometry::MultiPolygon& area) {
  const Vec2& p = prism.footprint.outer.front();
  for (std::size_t k = 0; k < area.polygons.size(); ++k) {
    const auto& poly = area.polygons[k];
    if (!geometry::ring_contains(poly.outer, p)) continue;
    bool in_hole = false;
    for (const auto& h : poly.holes) in_hole = in_hole || geometry::ring_contains(h, p);
    if (!in_hole) return static_cast<int>(k);
  }
  return -1;
}

std::vector<std::string> check_obstacles_in_area(const std::vector<geometry::Prism>& prisms,
                                                 const geometry::MultiPolygon& area) {
  std::vector<std::string> problems;
  for (const auto& p : prisms) {
    const int k = containing_polygon(p, area);
    bool crosses = k < 0;
    if (!crosses) {
      const auto& poly = area.polygons[static_cast<std::size_t>(k)];
      crosses = rings_meet(p.footprint.outer, poly.outer);
      for (const auto& h : poly.holes) crosses = crosses || rings_meet(p.footprint.outer, h) ||
                                                 geometry::ring_contains(p.footprint.outer, h.front());
    }
    if (k < 0)
      problems.push_back(p.source + " lies outside the area");
    else if (crosses)
      problems.push_back(p.source + " crosses or touches the area's boundary");
  }
  for (std::size_t a = 0; a < prisms.size(); ++a)
    for (std::size_t b = a + 1; b < prisms.size(); ++b) {
      const auto& ra = prisms[a].footprint.outer;
      const auto& rb = prisms[b].footprint.outer;
      if (!boxes_overlap(ra, rb)) continue;
      if (rings_meet(ra, rb) || geometry::ring_contains(ra, rb.front()) || geometry::ring_contains(rb, ra.front()))
        problems.push_back(prisms[a].source + " and " + prisms[b].source + " overlap or touch");
    }
  return problems;
}

}  // namespace vantage::io
