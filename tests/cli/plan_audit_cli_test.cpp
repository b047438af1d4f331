// `vantage audit` with flight-plan files, georeferencing and leg checks.
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <ogr_spatialref.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <memory>

#include "support/cli.hpp"
#include "support/scenes.hpp"
#include "vantage/io/flight_plan.hpp"
#include "vantage/io/georeference.hpp"
#include "vantage/io/obj_writer.hpp"

using namespace vantage;
using vantage::testing::run_cli;
using vantage::testing::slurp;
using vantage::testing::temp_dir;
namespace fs = std::filesystem;

namespace {
// A 300 × 300 m block in UTM 32N (Bern area): the mesh's (0,0,0) is at E 381000, N 5200000, U 500.
constexpr double kE = 381000, kN = 5200000, kU = 500;

struct Site {
  std::string dir, mesh;
};

Site make_site(const std::string& name) {
  Site s;
  s.dir = temp_dir(name);
  auto mesh = vantage::testing::plane_mesh(0, 0, 300, 6);
  vantage::testing::add_box(mesh, Vec3(140, 50, 0), Vec3(160, 250, 60));
  s.mesh = s.dir + "/site.obj";
  io::write_obj(s.mesh, mesh);
  return s;
}

// A QGC plan over the site: home at the mesh origin on the ground, three waypoints 80 m above
// home (frame 3) and one 20 m above terrain (frame 10).
std::string write_qgc(const std::string& dir, const io::Georeference& g) {
  auto ll = [&](double x, double y) { return g.wgs84_from_local(Vec3(x, y, 0)); };
  const Vec3 h = ll(0, 0), a = ll(50, 150), b = ll(250, 150), c = ll(250, 280), d = ll(50, 280);
  char buf[4096];
  std::snprintf(buf, sizeof buf, R"({"fileType":"Plan","version":1,"groundStation":"QGroundControl",
 "geoFence":{"circles":[],"polygons":[],"version":2},"rallyPoints":{"points":[],"version":2},
 "mission":{"version":2,"firmwareType":12,"vehicleType":2,"cruiseSpeed":15,"hoverSpeed":5,
  "plannedHomePosition":[%.9f,%.9f,%.3f],
  "items":[
   {"type":"SimpleItem","command":16,"frame":3,"params":[0,0,0,null,%.9f,%.9f,80],"autoContinue":true,"doJumpId":1},
   {"type":"SimpleItem","command":16,"frame":3,"params":[0,0,0,null,%.9f,%.9f,80],"autoContinue":true,"doJumpId":2},
   {"type":"SimpleItem","command":16,"frame":3,"params":[0,0,0,null,%.9f,%.9f,80],"autoContinue":true,"doJumpId":3},
   {"type":"SimpleItem","command":16,"frame":10,"params":[0,0,0,null,%.9f,%.9f,20],"autoContinue":true,"doJumpId":4}]}})",
                h.x(), h.y(), kU, a.x(), a.y(), b.x(), b.y(), c.x(), c.y(), d.x(), d.y());
  const std::string p = dir + "/mission.plan";
  std::ofstream(p) << buf;
  return p;
}
}  // namespace

TEST(PlanAuditCli, QgcPlanResolvesHomeAndTerrainAltitudesAndFlagsTheLegThroughTheBlock) {
  const auto s = make_site("plan_audit");
  const io::Georeference g("EPSG:32632", Vec3(kE, kN, kU));
  const auto plan = write_qgc(s.dir, g);
  const auto r = run_cli("audit --mesh " + s.mesh + " --crs EPSG:32632 --origin " + std::to_string(kE) + "," + std::to_string(kN) +
                             "," + std::to_string(kU) + " --plan " + plan + " --resolution 2 --out " + s.dir + "/out --out-plan " +
                             s.dir + "/out/again.plan",
                         s.dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(s.dir + "/out/coverage.json"));
  const auto& w = j["waypoints"];
  ASSERT_EQ(w.size(), 4u);
  // 80 m above home (home altitude 500 AMSL = local z 0) → local z 80.
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(w[k]["z"].get<double>(), 80.0, 0.01) << k;
  EXPECT_NEAR(w[0]["x"].get<double>(), 50.0, 0.01);
  EXPECT_NEAR(w[0]["y"].get<double>(), 150.0, 0.01);
  // 20 m above terrain; the ground is z = 0 there.
  EXPECT_NEAR(w[3]["z"].get<double>(), 20.0, 0.01);
  EXPECT_NE(w[3]["altitude_reference"].get<std::string>().find("above the surface"), std::string::npos);
  EXPECT_NE(w[0]["altitude_reference"].get<std::string>().find("above home"), std::string::npos);
  EXPECT_EQ(j["crs"].get<std::string>(), "WGS 84 / UTM zone 32N");
  EXPECT_NEAR(j["geographic_bounds"]["lat_min"].get<double>(), 46.9, 0.1);
  // Leg 0 → 1 passes 20 m over the 60 m block: that is its clearance.
  const auto& legs = j["legs"];
  ASSERT_EQ(legs.size(), 3u);
  EXPECT_FALSE(legs[0]["intersects"].get<bool>());
  EXPECT_NEAR(legs[0]["min_clearance_m"].get<double>(), 20.0, 0.01);
  // The exported plan reads back to the same positions (to 1 cm).
  const auto back = io::read_flight_plan(s.dir + "/out/again.plan");
  ASSERT_EQ(back.items.size(), 4u);
  const Vec3 p0 = g.local_from_wgs84(back.items[0].lat_deg, back.items[0].lon_deg, 0);
  EXPECT_NEAR(p0.x(), 50.0, 0.01);
  EXPECT_NEAR(p0.y(), 150.0, 0.01);
  EXPECT_NEAR(back.items[0].altitude_m, 80.0, 0.01);
  EXPECT_EQ(back.items[3].mav_frame, 10);
  // The georeferenced outputs carry the --crs given as "EPSG:32632", with the origin added.
  GDALAllRegister();
  std::unique_ptr<GDALDataset> tif(static_cast<GDALDataset*>(GDALOpen((s.dir + "/out/coverage.tif").c_str(), GA_ReadOnly)));
  ASSERT_TRUE(tif);
  const OGRSpatialReference* srs = tif->GetSpatialRef();
  ASSERT_NE(srs, nullptr);
  ASSERT_NE(srs->GetAuthorityCode(nullptr), nullptr);
  EXPECT_STREQ(srs->GetAuthorityCode(nullptr), "32632");
  double gt[6];
  ASSERT_EQ(tif->GetGeoTransform(gt), CE_None);
  EXPECT_NEAR(gt[0], kE + j["grid"]["x0"].get<double>(), 1e-6) << "raster corner in UTM";
  const auto holes = nlohmann::json::parse(slurp(s.dir + "/out/holes.geojson"));
  EXPECT_EQ(holes["crs"]["properties"]["name"].get<std::string>(), "urn:ogc:def:crs:EPSG::32632");
}

TEST(PlanAuditCli, LegThroughABuildingIsUnsafe) {
  const auto s = make_site("plan_legs");
  std::ofstream(s.dir + "/low.csv") << "50,150,40\n250,150,40\n";  // crosses the 60 m block at 40 m
  const auto r = run_cli("audit --mesh " + s.mesh + " --waypoints " + s.dir + "/low.csv --resolution 2 --out " + s.dir + "/out", s.dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("unsafe"), std::string::npos);
  const auto j = nlohmann::json::parse(slurp(s.dir + "/out/coverage.json"));
  EXPECT_EQ(j["unsafe_legs"].get<int>(), 1);
  EXPECT_TRUE(j["legs"][0]["intersects"].get<bool>());
  EXPECT_NEAR(j["legs"][0]["at"][0].get<double>(), 140.0, 0.05);
}

TEST(PlanAuditCli, LatLonPlanWithoutCrsIsAClearError) {
  const auto s = make_site("plan_nocrs");
  const io::Georeference g("EPSG:32632", Vec3(kE, kN, kU));
  const auto plan = write_qgc(s.dir, g);
  const auto r = run_cli("audit --mesh " + s.mesh + " --plan " + plan + " --out " + s.dir + "/out", s.dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--crs"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(s.dir + "/out/coverage.json"));
}
