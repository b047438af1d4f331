#pragma once
/// GeoJSON polygons: the one parser of Polygon and MultiPolygon geometry (rings with holes) and
/// of the Feature / FeatureCollection around them, shared by the area reader (area_geojson.hpp)
/// and the obstacle footprint reader (io/obstacles.hpp). Coordinates are returned as written;
/// the caller knows their CRS.
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "vantage/geometry/polygon.hpp"

namespace vantage::io {

/// A property value that is neither a number nor a string (true, [1, 2], {"a": 1}), as its JSON
/// text, so that a caller can name what it found instead of what it expected.
struct GeoJsonOther {
  std::string json;
  bool operator==(const GeoJsonOther&) const = default;
};

/// One Feature property: a JSON number (as double), a JSON string, or any other value.
using GeoJsonValue = std::variant<double, std::string, GeoJsonOther>;

/// A Feature's properties by name. Properties whose value is null are left out, as if absent.
using GeoJsonProperties = std::map<std::string, GeoJsonValue, std::less<>>;

/// One polygon and its name in messages: "feature 2", "feature 2 polygon 1" (member 1 of a
/// MultiPolygon), "area".
struct GeoJsonPolygon {
  geometry::Polygon polygon;
  std::string where;
};

/// One Feature of the file, or a bare Polygon / MultiPolygon where a Feature may stand.
struct GeoJsonFeature {
  /// "feature k" (0-based index in its FeatureCollection), else GeoJsonReadOptions::top_level_name.
  std::string where;
  std::vector<GeoJsonPolygon> polygons;  ///< in file order; one per MultiPolygon member
  GeoJsonProperties properties;          ///< empty for a bare geometry or a Feature without any
};

/// What a GeoJSON file holds in polygons, feature by feature.
struct GeoJsonDocument {
  std::vector<GeoJsonFeature> features;  ///< in file order
  /// The name in a top-level (2008-style) `crs` member, written as a string or as
  /// {"type": "name", "properties": {"name": "EPSG:…"}}; nullopt without a `crs` member.
  std::optional<std::string> crs;
  /// A `crs` member of neither form (crs is then nullopt); the caller decides if that is an error.
  bool crs_malformed = false;

  /// Every polygon of every feature, in file order. O(polygons).
  geometry::MultiPolygon all_polygons() const;
};

struct GeoJsonReadOptions {
  /// Names the file in "cannot open <file_kind>" (read_geojson_polygons).
  std::string file_kind = "GeoJSON file";
  /// `where` of a lone top-level Feature or geometry.
  std::string top_level_name = "feature 0";
  /// Set by readers whose data are Feature properties: then only a FeatureCollection of
  /// Features or one Feature is accepted, this is the message for a file of anything else, and a
  /// collection entry that is no Feature is refused as "feature k: expected a GeoJSON Feature".
  /// Unset, bare Polygon / MultiPolygon objects stand for features without properties, at the
  /// top level or in a FeatureCollection.
  std::optional<std::string> require_features;
};

/// Parses GeoJSON `text`; `path` names it in messages. Throws vantage::Error (kInput) naming
/// `path` and the feature, polygon and ring: malformed JSON, a FeatureCollection without
/// features, a Feature without geometry, a geometry other than Polygon / MultiPolygon, a
/// polygon without rings, a position that is not [x, y] or not finite, a ring with fewer than
/// three distinct points (consecutive repeats and the closing position do not count), a ring
/// that intersects itself or has no area. A document without any polygon is not an error here.
GeoJsonDocument parse_geojson_polygons(std::string_view text, const std::string& path, const GeoJsonReadOptions& options = {});

/// parse_geojson_polygons on the contents of `path`; kIo "cannot open <file_kind>" when the
/// file cannot be read.
GeoJsonDocument read_geojson_polygons(const std::string& path, const GeoJsonReadOptions& options = {});

}  // namespace vantage::io
