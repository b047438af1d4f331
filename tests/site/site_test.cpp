// load_site: one way to the surface, its area and its georeference for every command.
#include "vantage/site/site.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "support/scenes.hpp"
#include "vantage/core/error.hpp"
#include "vantage/io/obj_writer.hpp"
#include "vantage/site/plan_source.hpp"

using namespace vantage;

namespace {

std::string write(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

// Two box footprints, 10 m and 20 m high.
std::string write_two_buildings(const std::string& dir) {
  return write(dir + "/b.geojson", R"({"type":"FeatureCollection","features":[
    {"type":"Feature","properties":{"height":10},"geometry":{"type":"Polygon","coordinates":[[[0,0],[10,0],[10,10],[0,10],[0,0]]]}},
    {"type":"Feature","properties":{"levels":"4"},"geometry":{"type":"Polygon","coordinates":[[[30,0],[40,0],[40,20],[30,20],[30,0]]]}}]})");
}

ErrorCategory category_of(const site::SiteInputs& in) {
  try {
    site::load_site(in);
  } catch (const Error& e) {
    return e.category();
  }
  ADD_FAILURE() << "no error";
  return ErrorCategory::kInternal;
}

}  // namespace

TEST(Site, ObstaclesAloneStandOnFlatGroundAroundTheirFootprints) {
  const auto dir = vantage::testing::temp_dir("site_flat");
  site::SiteInputs in;
  in.obstacles = write_two_buildings(dir);
  in.ground_margin_m = 5.0;
  in.level_height_m = 5.0;
  const site::Site s = site::load_site(in);
  EXPECT_TRUE(s.flat_ground);
  EXPECT_TRUE(s.terrain);
  ASSERT_EQ(s.obstacles.size(), 2u);
  EXPECT_DOUBLE_EQ(s.obstacles[1].height_m, 20.0);  // 4 levels of 5 m
  // The area: the footprints' bounds (0..40 × 0..20) grown by the margin.
  EXPECT_DOUBLE_EQ(s.area.area(), 50.0 * 30.0);
  const auto z = s.surface_query();
  EXPECT_NEAR(*z(5, 5), 10.0, 1e-4);
  EXPECT_NEAR(*z(35, 10), 20.0, 1e-4);
  EXPECT_NEAR(*z(20, 10), 0.0, 1e-4);
  EXPECT_FALSE(z(100, 100));
  EXPECT_EQ(s.label, "b.geojson");
  EXPECT_TRUE(s.warnings.empty());
}

TEST(Site, ObstaclesOnADemStandOnTheLowestGroundUnderThem) {
  const auto dir = vantage::testing::temp_dir("site_dem_obstacles");
  // 20 × 20 cells of 5 m, ground rising 1 m per 10 m east: z = 100 + (x − 1000) / 10.
  std::ofstream dem(dir + "/slope.asc");
  dem << "ncols 20\nnrows 20\nxllcorner 1000\nyllcorner 0\ncellsize 5\n";
  for (int r = 0; r < 20; ++r)
    for (int i = 0; i < 20; ++i) dem << 100.0 + (i + 0.5) * 0.5 << (i + 1 < 20 ? " " : "\n");
  dem.close();
  write(dir + "/box.geojson", R"({"type":"Feature","properties":{"height":8},"geometry":{"type":"Polygon","coordinates":[[[1030,30],[1050,30],[1050,50],[1030,50],[1030,30]]]}})");
  site::SiteInputs in;
  in.dem = dir + "/slope.asc";
  in.obstacles = dir + "/box.geojson";
  const site::Site s = site::load_site(in);
  ASSERT_EQ(s.obstacles.size(), 1u);
  // At or below the ground under the west wall (x = 1030, z = 103), from a DEM sample at most
  // two cells west of it (geometry::lowest_ground_under looks one cell beyond the footprint).
  EXPECT_LE(s.obstacles[0].base_z_m, 103.0);
  EXPECT_GE(s.obstacles[0].base_z_m, 102.0);
  EXPECT_NEAR(*s.surface_query()(1040, 40), s.obstacles[0].base_z_m + 8.0, 1e-3);
  // The DEM's cells are the coverage raster when no --resolution is given.
  ASSERT_TRUE(s.grid);
  EXPECT_DOUBLE_EQ(s.grid->x0, 1000.0);
  EXPECT_DOUBLE_EQ(s.grid->cell_m, 5.0);
  EXPECT_EQ(s.grid->nx, 20);
  in.resolution_m = 2.0;
  EXPECT_FALSE(site::load_site(in).grid);
}

TEST(Site, CrsOptionWinsOverTheMeshSidecar) {
  const auto dir = vantage::testing::temp_dir("site_crs");
  const std::string mesh = dir + "/plane.obj";
  io::write_obj(mesh, vantage::testing::plane_mesh(0, 0, 100));
  write(mesh + ".georef.json", R"({"crs": "EPSG:28992", "origin": [84616, 447423, 0]})");
  site::SiteInputs in;
  in.meshes = {mesh};
  EXPECT_NE(site::load_site(in).georef->crs_name().find("Amersfoort"), std::string::npos);
  in.crs = "EPSG:32631";
  in.origin = {500000, 5800000};
  const site::Site s = site::load_site(in);
  ASSERT_TRUE(s.georef);
  EXPECT_NE(s.georef->crs_name().find("UTM zone 31N"), std::string::npos);
  EXPECT_DOUBLE_EQ(s.georef->origin().y(), 5800000.0);
  EXPECT_DOUBLE_EQ(s.area.area(), 100.0 * 100.0);  // no --area: the mesh's XY bounds
}

TEST(Site, BadOptionsAreUsageErrors) {
  site::SiteInputs none;
  EXPECT_EQ(category_of(none), ErrorCategory::kUsage);  // no surface and no area
  site::SiteInputs origin;
  origin.area = "a.geojson";
  origin.origin = {1, 2};
  EXPECT_EQ(category_of(origin), ErrorCategory::kUsage);  // --origin without --crs
  site::SiteInputs area_crs;
  area_crs.meshes = {"m.obj"};
  area_crs.area_crs = "EPSG:4326";
  EXPECT_EQ(category_of(area_crs), ErrorCategory::kUsage);  // --area-crs without --area
  site::SiteInputs resolution;
  resolution.meshes = {"m.obj"};
  resolution.resolution_m = -1;
  EXPECT_EQ(category_of(resolution), ErrorCategory::kUsage);
  site::SiteInputs missing;
  missing.meshes = {"/nonexistent/m.obj"};
  EXPECT_EQ(category_of(missing), ErrorCategory::kIo);
}

TEST(Site, AnAreaMissingAYUpMeshSaysTryUpY) {
  const auto dir = vantage::testing::temp_dir("site_up_axis");
  // A Y-up mesh in projected coordinates (north = -z, as glTF exporters write it): ground over
  // x 500000..500100, z -5800100..-5800000 at y = 0, and a 20 m block standing along y.
  geometry::TriangleMesh m;
  const double x0 = 500000, z0 = -5800100;
  m.add_quad({x0, 0, z0 + 100}, {x0 + 100, 0, z0 + 100}, {x0 + 100, 0, z0}, {x0, 0, z0});
  m.add_quad({x0 + 40, 0, z0 + 60}, {x0 + 60, 0, z0 + 60}, {x0 + 60, 20, z0 + 60}, {x0 + 40, 20, z0 + 60});
  io::write_obj(dir + "/yup.obj", m);
  const std::string area = write(dir + "/area.geojson", R"({"type":"Polygon","coordinates":[[[500010,5800010],[500090,5800010],
    [500090,5800090],[500010,5800090],[500010,5800010]]]})");
  site::SiteInputs in;
  in.meshes = {dir + "/yup.obj"};
  in.area = area;
  std::string message = "no error";
  try {
    site::load_site(in);
  } catch (const Error& e) {
    message = e.what();
  }
  EXPECT_NE(message.find("the area of interest misses the surface: the area spans x 500010.0..500090.0 y 5800010.0..5800090.0"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("the mesh is Y-up? (its y spans 20.0 m, its z 100.0 m) try --up y"), std::string::npos) << message;
  // Read as Y-up, the same area lies on it, and no hint is left.
  in.up = "y";
  const site::Site s = site::load_site(in);
  EXPECT_NEAR(s.area.area(), 80.0 * 80.0, 1e-6);
  EXPECT_TRUE(s.warnings.empty());
  // Without an area the mesh on its side is audited over its own bounds: a warning says so.
  in.up = "z";
  in.area.clear();
  const site::Site side = site::load_site(in);
  ASSERT_EQ(side.warnings.size(), 1u);
  EXPECT_NE(side.warnings[0].find("try --up y"), std::string::npos) << side.warnings[0];
  // A Z-up area that misses a Z-up mesh gets no hint, only the bounds.
  io::write_obj(dir + "/zup.obj", vantage::testing::plane_mesh(0, 0, 50));
  site::SiteInputs z;
  z.meshes = {dir + "/zup.obj"};
  z.area = area;
  try {
    site::load_site(z);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).find("--up"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("misses the surface"), std::string::npos) << e.what();
  }
}

TEST(Site, ReleasedPlanItemsLeaveTheWaypointsAndTheirReport) {
  // audit frees a long plan's items once its cameras are placed (issue 33): what it still uses
  // (waypoints, their altitude records, the notes and the source) stays as load_plan made it.
  const auto dir = vantage::testing::temp_dir("site_release_items");
  const std::string mesh = dir + "/plane.obj";
  io::write_obj(mesh, vantage::testing::plane_mesh(0, 0, 100));
  site::SiteInputs in;
  in.meshes = {mesh};
  in.crs = "EPSG:32632";
  in.origin = {500000, 5149547.8};
  const site::Site s = site::load_site(in);
  site::PlanInputs p;
  p.plan = write(dir + "/line.kml",
                 "<kml xmlns=\"http://www.opengis.net/kml/2.2\"><Document><Placemark><LineString><altitudeMode>absolute"
                 "</altitudeMode><coordinates>9.0001,46.5001,60 9.0002,46.5002,61 9.0003,46.5003,62</coordinates>"
                 "</LineString></Placemark></Document></kml>\n");
  site::LoadedPlan plan = site::load_plan(p, s);
  ASSERT_TRUE(plan.plan);
  ASSERT_EQ(plan.plan->items.size(), 3u);
  const std::vector<Vec3> before = plan.positions();
  const std::vector<std::string> notes = plan.report.notes;
  const std::string third = plan.report.waypoints.at(2).description;
  plan.release_plan_items();
  EXPECT_TRUE(plan.plan->items.empty());
  EXPECT_EQ(plan.plan->items.capacity(), 0u);  // freed, not only cleared
  EXPECT_EQ(plan.positions(), before);
  EXPECT_EQ(plan.positions()[2].z(), 62.0);
  ASSERT_EQ(plan.report.waypoints.size(), 3u);
  EXPECT_EQ(plan.report.waypoints[2].description, third);
  EXPECT_EQ(plan.report.notes, notes);
  EXPECT_EQ(plan.source, p.plan);
  EXPECT_EQ(plan.format(), io::PlanFormat::kKml);
}
