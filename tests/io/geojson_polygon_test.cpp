// The one GeoJSON polygon parser, which the area reader (io/area_geojson) and the footprint
// reader (io/obstacles) share.
#include "vantage/io/geojson_polygon.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "support/scenes.hpp"
#include "vantage/core/error.hpp"
#include "vantage/io/area_geojson.hpp"
#include "vantage/io/obstacles.hpp"

using namespace vantage;
using vantage::testing::temp_dir;

namespace {

template <class F>
void expect_error(F&& call, const std::string& part) {
  try {
    call();
    ADD_FAILURE() << "no exception; expected " << part;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

io::GeoJsonReadOptions features_only() {
  io::GeoJsonReadOptions o;
  o.require_features = "need Features";
  return o;
}

const char* kCollection = R"({"type": "FeatureCollection", "crs": {"type": "name", "properties": {"name": "EPSG:32632"}},
  "features": [
    {"type": "Feature", "properties": {"height": 12.5, "name": "hall", "roof": null, "flat": true, "tags": [1, 2]},
     "geometry": {"type": "Polygon", "coordinates": [[[0, 0], [10, 0], [10, 0], [10, 10], [0, 10], [0, 0]],
                                                     [[2, 2], [2, 4], [4, 4], [4, 2], [2, 2]]]}},
    {"type": "Feature", "properties": {"levels": "3"},
     "geometry": {"type": "MultiPolygon", "coordinates": [[[[20, 0], [24, 0], [24, 4], [20, 0]]],
                                                          [[[30, 0], [34, 0], [34, 4], [30, 0]]]]}}]})";

}  // namespace

TEST(GeoJsonPolygon, FeaturesKeepTheirPolygonsNamesAndTypedProperties) {
  const io::GeoJsonDocument doc = io::parse_geojson_polygons(kCollection, "c.geojson");
  ASSERT_EQ(doc.features.size(), 2u);
  const io::GeoJsonFeature& hall = doc.features[0];
  EXPECT_EQ(hall.where, "feature 0");
  ASSERT_EQ(hall.polygons.size(), 1u);
  EXPECT_EQ(hall.polygons[0].where, "feature 0");
  // The repeated corner and the closing position are dropped; the hole stays.
  EXPECT_EQ(hall.polygons[0].polygon.outer.size(), 4u);
  ASSERT_EQ(hall.polygons[0].polygon.holes.size(), 1u);
  EXPECT_EQ(hall.polygons[0].polygon.holes[0].size(), 4u);
  EXPECT_EQ(hall.properties.at("height"), io::GeoJsonValue(12.5));
  EXPECT_EQ(hall.properties.at("name"), io::GeoJsonValue(std::string("hall")));
  EXPECT_EQ(hall.properties.at("flat"), io::GeoJsonValue(io::GeoJsonOther{"true"}));
  EXPECT_EQ(hall.properties.at("tags"), io::GeoJsonValue(io::GeoJsonOther{"[1,2]"}));
  EXPECT_EQ(hall.properties.count("roof"), 0u);  // null is absent
  const io::GeoJsonFeature& pair = doc.features[1];
  ASSERT_EQ(pair.polygons.size(), 2u);
  EXPECT_EQ(pair.polygons[1].where, "feature 1 polygon 1");
  EXPECT_EQ(pair.polygons[1].polygon.outer.front(), Vec2(30, 0));
  EXPECT_EQ(doc.crs, "EPSG:32632");
  EXPECT_FALSE(doc.crs_malformed);
  EXPECT_EQ(doc.all_polygons().polygons.size(), 3u);
}

TEST(GeoJsonPolygon, AreaAndFootprintReadersSeeTheSamePolygons) {
  const std::string dir = temp_dir("geojson_same");
  const std::string path = dir + "/both.geojson";
  std::ofstream(path) << kCollection;
  const io::AreaFile area = io::read_area_file(path);
  const auto prisms = io::read_footprints_geojson(path);
  ASSERT_EQ(area.area.polygons.size(), prisms.size());
  for (std::size_t k = 0; k < prisms.size(); ++k) {
    EXPECT_EQ(area.area.polygons[k].outer, prisms[k].footprint.outer) << k;
    EXPECT_EQ(area.area.polygons[k].holes, prisms[k].footprint.holes) << k;
  }
  EXPECT_EQ(area.crs, "EPSG:32632");
  EXPECT_DOUBLE_EQ(prisms[0].height_m, 12.5);
  EXPECT_DOUBLE_EQ(prisms[2].height_m, 9.0);
  EXPECT_EQ(prisms[2].source, "feature 1 polygon 1");
}

TEST(GeoJsonPolygon, BareGeometriesUnlessFeaturesAreRequired) {
  const std::string polygon = R"({"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [0, 1], [0, 0]]]})";
  io::GeoJsonReadOptions area;
  area.top_level_name = "area";
  const auto doc = io::parse_geojson_polygons(polygon, "p.geojson", area);
  ASSERT_EQ(doc.features.size(), 1u);
  EXPECT_EQ(doc.features[0].polygons[0].where, "area");
  EXPECT_TRUE(doc.features[0].properties.empty());
  EXPECT_FALSE(doc.crs.has_value());
  expect_error([&] { io::parse_geojson_polygons(polygon, "p.geojson", features_only()); }, "p.geojson: need Features");
  const std::string mixed = R"({"type": "FeatureCollection", "features": [)" + polygon + "]}";
  EXPECT_EQ(io::parse_geojson_polygons(mixed, "m.geojson").features.size(), 1u);
  expect_error([&] { io::parse_geojson_polygons(mixed, "m.geojson", features_only()); },
               "feature 0: expected a GeoJSON Feature");
}

TEST(GeoJsonPolygon, BadGeometryNamesFileFeatureAndRing) {
  const auto parse = [](const std::string& text) {
    return [text] { io::parse_geojson_polygons(text, "bad.geojson"); };
  };
  expect_error(parse("{"), "bad.geojson: malformed JSON");
  expect_error(parse(R"({"type": "FeatureCollection"})"), "FeatureCollection without features");
  expect_error(parse(R"({"type": "FeatureCollection", "features": [
      {"type": "Feature", "geometry": {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [0, 1]]]}},
      {"type": "Feature", "geometry": {"type": "Point", "coordinates": [0, 0]}}]})"),
               "feature 1: geometry type \"Point\" is not a Polygon or MultiPolygon");
  expect_error(parse(R"({"type": "Feature", "geometry": null})"), "feature 0: feature has no geometry");
  expect_error(parse(R"({"type": 7})"), "geometry type \"\" is not a Polygon");
  expect_error(parse(R"({"type": "MultiPolygon", "coordinates": 3})"), "MultiPolygon without coordinates");
  expect_error(parse(R"({"type": "Polygon", "coordinates": []})"), "polygon has no rings");
  expect_error(parse(R"({"type": "Polygon", "coordinates": [[[0, 0], [1, "a"], [0, 1]]]})"),
               "outer ring: a position must be [x, y]");
  expect_error(parse(R"({"type": "Polygon", "coordinates": [[[0, 0], [4, 0], [4, 0], [0, 0]]]})"),
               "at least three distinct points");
  expect_error(parse(R"({"type": "Polygon", "coordinates": [[[0, 0], [4, 4], [4, 0], [0, 4], [0, 0]]]})"),
               "outer ring: ring intersects itself");
  expect_error(parse(R"({"type": "Polygon", "coordinates": [[[0, 0], [4, 0], [8, 0], [0, 0]]]})"), "ring has zero area");
  // Terms of +inf and -inf make the shoelace area NaN, which is no area either.
  expect_error(parse(R"({"type": "Polygon", "coordinates": [[[1e308, 0], [0, 1e308], [1e308, 1e308], [1e308, 0]]]})"),
               "ring has zero area");
  expect_error(parse(R"({"type": "Polygon", "coordinates": [[[0, 0], [4, 0], [4, 4]], [[1, 1], [2, 1]]]})"),
               "hole 1: a ring needs at least three distinct points");
  expect_error(parse(R"({"type": "FeatureCollection", "features": [{"type": "FeatureCollection", "features": []}]})"),
               "feature 0: geometry type \"FeatureCollection\"");
  const auto crs = io::parse_geojson_polygons(
      R"({"type": "Polygon", "crs": {"type": "name"}, "coordinates": [[[0, 0], [1, 0], [0, 1]]]})", "c.geojson");
  EXPECT_TRUE(crs.crs_malformed);
  EXPECT_FALSE(crs.crs.has_value());
  expect_error([] { io::read_geojson_polygons("/nonexistent/x.geojson", io::GeoJsonReadOptions{"area file", "area", {}}); },
               "x.geojson: cannot open area file");
}
