#include "vantage/io/obstacles.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <variant>

#include "vantage/core/error.hpp"
#include "vantage/io/geojson_polygon.hpp"

namespace vantage::io {

namespace {

// A number, or a string that starts with one ("12", "12.5 m"), as OpenStreetMap tags are.
std::optional<double> number_property(const io::GeoJsonProperties& props, const char* key, const std::string& path,
                                      const std::string& where) {
  const auto it = props.find(key);
  if (it == props.end()) return std::nullopt;
  if (const double* d = std::get_if<double>(&it->second)) return *d;
  if (const std::string* s = std::get_if<std::string>(&it->second)) {
    char* end = nullptr;
    const double d = std::strtod(s->c_str(), &end);
    if (end != s->c_str()) return d;
  }
  throw_input_error(path, 0, where + ": property \"" + key + "\" is not a number");
}

double feature_height(const io::GeoJsonFeature& feature, const std::string& path, double level_height_m) {
  const std::string& where = feature.where;
  std::optional<double> h = number_property(feature.properties, "height", path, where);
  const bool has_height = h.has_value();
  if (!h) {
    std::optional<double> levels = number_property(feature.properties, "levels", path, where);
    if (!levels) levels = number_property(feature.properties, "building:levels", path, where);
    if (levels) h = *levels * level_height_m;
  }
  if (!h) throw_input_error(path, 0, where + ": no \"height\" or \"levels\" property");
  if (!(*h > 0.0) || !std::isfinite(*h))
    throw_input_error(path, 0, where + ": height must be positive (got " + std::to_string(*h) + " m)");
  if (*h > geometry::kMaxPrismHeight_m)
    throw_input_error(
        path, 0,
        fmt::format("{}: height {:g} m{} is beyond {:g} m (the tallest building is 828 m): a unit mistake?", where, *h,
                    has_height ? "" : fmt::format(" ({:g} levels of {:g} m)", *h / level_height_m, level_height_m),
                    geometry::kMaxPrismHeight_m));
  return *h;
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
  if (!(level_height_m > 0.0)) throw_usage_error("`level_height_m` must be positive");
  if (!(level_height_m <= 100.0)) throw_usage_error("`level_height_m` must be at most 100 m (a storey is about 3 m)");
  io::GeoJsonReadOptions options;
  options.file_kind = "footprints file";
  options.top_level_name = "feature 0";
  options.require_features = "footprints must be a GeoJSON Feature or FeatureCollection (heights are properties)";
  const io::GeoJsonDocument doc = io::read_geojson_polygons(path, options);
  std::vector<geometry::Prism> out;
  for (const io::GeoJsonFeature& f : doc.features) {
    const double height = feature_height(f, path, level_height_m);
    for (const io::GeoJsonPolygon& p : f.polygons) {
      geometry::Prism prism;
      prism.footprint = p.polygon;
      prism.height_m = height;
      prism.source = p.where;
      out.push_back(std::move(prism));
    }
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

std::vector<std::string> check_obstacles_in_area(const std::vector<geometry::Prism>& prisms, const geometry::MultiPolygon& area) {
  std::vector<std::string> problems;
  for (const auto& p : prisms) {
    const int k = containing_polygon(p, area);
    bool crosses = k < 0;
    if (!crosses) {
      const auto& poly = area.polygons[static_cast<std::size_t>(k)];
      crosses = rings_meet(p.footprint.outer, poly.outer);
      for (const auto& h : poly.holes)
        crosses = crosses || rings_meet(p.footprint.outer, h) || geometry::ring_contains(p.footprint.outer, h.front());
    }
    if (k < 0) problems.push_back(p.source + " lies outside the area");
    else if (crosses) problems.push_back(p.source + " crosses or touches the area's boundary");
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
