#include "vantage/io/area_geojson.hpp"

#include "vantage/core/error.hpp"
#include "vantage/io/geojson_polygon.hpp"

namespace vantage::io {

geometry::MultiPolygon read_area_geojson(const std::string& path) { return read_area_file(path).area; }

AreaFile read_area_file(const std::string& path) {
  GeoJsonReadOptions options;
  options.file_kind = "area file";
  options.top_level_name = "area";
  const GeoJsonDocument doc = read_geojson_polygons(path, options);
  AreaFile f;
  f.area = doc.all_polygons();
  if (f.area.empty()) throw_input_error(path, 0, "no polygon in area file");
  if (doc.crs_malformed) {
    throw_input_error(path, 0, "crs member must be {\"type\": \"name\", \"properties\": {\"name\": \"EPSG:…\"}}");
  }
  f.crs = doc.crs.value_or("");
  return f;
}

geometry::MultiPolygon area_in_local_frame(const AreaFile& file, const std::string& path, const std::string& crs_override,
                                           const Georeference* georef, const Aabb3& scene_xy, std::string* note) {
  std::string crs = !crs_override.empty() ? crs_override : file.crs;
  const auto [lo, hi] = file.area.bounds();
  if (crs.empty() && georef) {
    const bool lonlat = lo.x() >= -180.0 && hi.x() <= 180.0 && lo.y() >= -90.0 && hi.y() <= 90.0;
    const bool on_scene =
        lo.x() <= scene_xy.max.x() && hi.x() >= scene_xy.min.x() && lo.y() <= scene_xy.max.y() && hi.y() >= scene_xy.min.y();
    if (lonlat && !on_scene) crs = "OGC:CRS84";
  }
  if (crs.empty() || crs == "local") {
    if (note) *note = "in the input coordinates";
    return file.area;
  }
  if (!georef)
    throw_input_error(
        path, 0,
        "area is in " + crs + " but the inputs have no CRS; give `crs`/`origin` (or a georef sidecar), or `area_crs` local");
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
  if (note)
    *note = (crs == "OGC:CRS84" && crs_override.empty() && file.crs.empty() ? "in WGS84 longitude/latitude (RFC 7946)"
                                                                            : "in " + crs) +
            std::string(", converted to ") + georef->crs_name();
  return out;
}

}  // namespace vantage::io
