#pragma once
/// Areas of interest from GeoJSON: a Polygon or MultiPolygon (with holes), a Feature or a
/// FeatureCollection of them, in the coordinates of the input files.
#include <string>

#include "vantage/geometry/polygon.hpp"

namespace vantage::io {

/// Throws vantage::Error naming the file: malformed JSON, no polygon, rings with fewer than
/// three distinct points, self-intersecting rings, non-finite coordinates.
geometry::MultiPolygon read_area_geojson(const std::string& path);

}  // namespace vantage::io
