#pragma once
/// Prism obstacles (building footprints with heights) from GeoJSON, and their checks against an
/// area of interest. Each Feature's Polygon or MultiPolygon gives one prism per polygon; its
/// height comes from the properties `height` (metres; a number or a numeric string such as
/// "12 m", OpenStreetMap style) or else `levels` / `building:levels` × level_height_m.
#include <string>
#include <vector>

#include "vantage/geometry/extrude.hpp"
#include "vantage/geometry/polygon.hpp"

namespace vantage::io {

/// Storey height used for `levels` (a common figure for residential buildings).
inline constexpr double kDefaultLevelHeight_m = 3.0;

/// Reads footprints (parsed by io/geojson_polygon.hpp). Throws vantage::Error (kInput) naming
/// the file and feature: malformed JSON, no polygon, a ring with fewer than three points or that
/// intersects itself, a feature without height or levels, a height ≤ 0; kIo when the file
/// cannot be read. Each prism's `source` names its feature ("feature 2", "feature 2 polygon 1").
std::vector<geometry::Prism> read_footprints_geojson(const std::string& path, double level_height_m = kDefaultLevelHeight_m);

/// Empty when every footprint lies strictly inside one polygon of `area` (not in its holes) and
/// no two footprints overlap or touch; else one message per problem ("feature 2 lies outside the
/// area", "feature 1 and feature 4 overlap"). O(prisms² · vertices²) in the worst case, with a
/// bounding-box test first.
std::vector<std::string> check_obstacles_in_area(const std::vector<geometry::Prism>& prisms, const geometry::MultiPolygon& area);

/// Index of the area polygon that holds footprint `prism` (by its first vertex), or -1.
int containing_polygon(const geometry::Prism& prism, const geometry::MultiPolygon& area);

}  // namespace vantage::io
