#pragma once
/// Areas of interest from GeoJSON: a Polygon or MultiPolygon (with holes), a Feature or a
/// FeatureCollection of them, in the coordinates of the input files.
#include <string>

#include "vantage/core/types.hpp"
#include "vantage/geometry/polygon.hpp"
#include "vantage/io/georeference.hpp"

namespace vantage::io {

/// Throws vantage::Error naming the file: malformed JSON, no polygon, rings with fewer than
/// three distinct points, self-intersecting rings, non-finite coordinates (the checks of
/// geojson_polygon.hpp, which parses the file).
geometry::MultiPolygon read_area_geojson(const std::string& path);

/// The same, with the CRS the file names in a (2008-style) `crs` member, e.g.
/// {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::32610"}}; empty when none.
struct AreaFile {
  geometry::MultiPolygon area;
  std::string crs;
};
AreaFile read_area_file(const std::string& path);

/// The area in the local frame (the input files' coordinates). Its CRS is `crs_override`
/// (--area-crs) if given, else the file's `crs` member, else: the input coordinates — unless
/// there is a georeference, every position is a valid longitude/latitude, and the positions do
/// not fall on `scene_xy` as they are: then they are RFC 7946 WGS84 longitude/latitude. "local"
/// names the input coordinates explicitly. `note` says which was taken. Throws kInput (naming
/// `path`) when a CRS is named but the inputs have none, or PROJ cannot transform.
geometry::MultiPolygon area_in_local_frame(const AreaFile& file, const std::string& path, const std::string& crs_override,
                                           const Georeference* georef, const Aabb3& scene_xy, std::string* note);

}  // namespace vantage::io
