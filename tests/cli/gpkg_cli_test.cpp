// coverage.gpkg and the Cloud-Optimized coverage.tif of georeferenced runs, read back with OGR
// and GDAL: layer feature counts against the run's own files (plan size, legs, holes.geojson,
// cameras), the site's CRS, coordinates shifted by the origin, a footprint's area against the
// cone's circle, and the COG layout of the raster.
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <ogrsf_frmts.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "support/cli.hpp"
#include "support/scenes.hpp"
#include "vantage/io/obj_writer.hpp"

using namespace vantage;
using nlohmann::json;
using vantage::testing::run_cli;
using vantage::testing::slurp;
namespace fs = std::filesystem;

namespace {

constexpr double kE = 500000.0, kN = 5200000.0;  // the site's origin in UTM 32N

// A 120 m plane with a 20 × 20 × 10 m block in the middle; 2 × 3 cameras at 30 m over its
// south-west part (so that the north-east is a hole), 25 m apart.
struct Site {
  std::string dir, site, wps;
};

Site make_site(const std::string& name) {
  Site s;
  s.dir = vantage::testing::temp_dir(name);
  auto mesh = vantage::testing::plane_mesh(-60, -60, 120, 4);
  vantage::testing::add_box(mesh, Vec3(-10, -10, 0), Vec3(10, 10, 10));
  io::write_obj(s.dir + "/block.obj", mesh);
  s.wps = s.dir + "/wps.csv";
  std::ofstream wps(s.wps);
  wps << "x,y,z\n";
  for (int j = -1; j <= 0; ++j)
    for (int i = -1; i <= 1; ++i) wps << 25 * i << "," << 25 * j << ",30\n";
  s.site = "--mesh " + s.dir + "/block.obj --crs EPSG:32632 --origin " + std::to_string(kE) + "," + std::to_string(kN) +
           " --resolution 2";
  return s;
}

std::unique_ptr<GDALDataset> open_vector(const std::string& path) {
  GDALAllRegister();
  return std::unique_ptr<GDALDataset>(GDALDataset::Open(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY));
}

GIntBig features(GDALDataset& ds, const char* layer) {
  OGRLayer* l = ds.GetLayerByName(layer);
  return l ? l->GetFeatureCount() : -1;
}

std::size_t csv_rows(const std::string& path) {
  std::istringstream in(slurp(path));
  std::string line;
  std::size_t n = 0;
  std::getline(in, line);  // header
  while (std::getline(in, line))
    if (!line.empty()) ++n;
  return n;
}

// Every layer of the package in UTM 32N.
void expect_site_crs(GDALDataset& ds) {
  OGRSpatialReference utm;
  utm.importFromEPSG(32632);
  for (int k = 0; k < ds.GetLayerCount(); ++k) {
    OGRLayer* l = ds.GetLayer(k);
    if (std::string(l->GetName()) == "layer_styles") continue;
    ASSERT_NE(l->GetSpatialRef(), nullptr) << l->GetName();
    EXPECT_TRUE(l->GetSpatialRef()->IsSame(&utm)) << l->GetName();
  }
}

}  // namespace

TEST(GpkgCli, AuditLayersMatchThePlanTheHolesAndTheCameras) {
  const Site s = make_site("gpkg_cli_audit");
  const std::string out = s.dir + "/audit";
  const auto r = run_cli("audit " + s.site + " --waypoints " + s.wps + " --out " + out + " -q", s.dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto ds = open_vector(out + "/coverage.gpkg");
  ASSERT_TRUE(ds);
  expect_site_crs(*ds);
  const auto holes = open_vector(out + "/holes.geojson");
  ASSERT_TRUE(holes);
  const json cov = json::parse(slurp(out + "/coverage.json"));
  EXPECT_EQ(features(*ds, "waypoints"), 6);
  EXPECT_EQ(features(*ds, "legs"), 5);
  EXPECT_EQ(features(*ds, "holes"), holes->GetLayer(0)->GetFeatureCount());
  EXPECT_GT(features(*ds, "holes"), 0);
  EXPECT_EQ(features(*ds, "footprints"), cov["cameras"].get<GIntBig>());
  EXPECT_EQ(features(*ds, "layer_styles"), 4);  // waypoints, legs, holes, footprints
  EXPECT_EQ(ds->GetLayerByName("path"), nullptr);
  // The first waypoint (-25, -25, 30) at the origin's offset.
  OGRLayer* wl = ds->GetLayerByName("waypoints");
  std::unique_ptr<OGRFeature> w(wl->GetNextFeature());
  const auto* p = w->GetGeometryRef()->toPoint();
  EXPECT_NEAR(p->getX(), kE - 25, 1e-6);
  EXPECT_NEAR(p->getY(), kN - 25, 1e-6);
  EXPECT_NEAR(p->getZ(), 30, 1e-6);
  EXPECT_EQ(w->GetFieldAsInteger("index"), 1);
  EXPECT_NEAR(w->GetFieldAsDouble("height_agl_m"), 30, 1e-6);
  // The cone's 64-gon of radius 30·tan(α/2) on the ground, well inside the area.
  const double fov = cov["camera"]["fov_deg"].get<double>();
  const double radius = 30 * std::tan(0.5 * fov * M_PI / 180);
  ASSERT_LT(25 + radius, 60);
  OGRLayer* fl = ds->GetLayerByName("footprints");
  std::unique_ptr<OGRFeature> f(fl->GetNextFeature());
  const double area = f->GetGeometryRef()->toMultiPolygon()->get_Area();
  EXPECT_NEAR(area, 32 * radius * radius * std::sin(2 * M_PI / 64), 1e-6 * area);
  // The camera's seen area is coverage.json's per-waypoint figure (photo mode: cameras are the waypoints).
  EXPECT_NEAR(f->GetFieldAsDouble("seen_m2"), w->GetFieldAsDouble("seen_m2"), 1e-9);
  EXPECT_NEAR(w->GetFieldAsDouble("seen_m2"), cov["waypoints"][0]["seen_area_m2"].get<double>(), 1e-6);
  // The legs are 25 m apart, over the plane at 30 m (the block's top is 20 m below).
  OGRLayer* ll = ds->GetLayerByName("legs");
  std::unique_ptr<OGRFeature> leg(ll->GetNextFeature());
  EXPECT_EQ(leg->GetFieldAsInteger("from"), 1);
  EXPECT_EQ(leg->GetFieldAsInteger("to"), 2);
  EXPECT_NEAR(leg->GetFieldAsDouble("length_m"), 25, 1e-9);
  EXPECT_EQ(leg->GetFieldAsInteger("unsafe"), 0);
  // The holes' total area is the uncovered area; the largest hole is in the uncovered north.
  double hole_area = 0;
  OGRLayer* hl = ds->GetLayerByName("holes");
  for (auto& h : *hl) hole_area += h->GetFieldAsDouble("area_m2");
  EXPECT_NEAR(hole_area, cov["uncovered_area_m2"].get<double>(), 1e-6 * hole_area);
}

TEST(GpkgCli, CoverageTifIsACloudOptimizedGeoTiff) {
  const Site s = make_site("gpkg_cli_cog");
  const std::string out = s.dir + "/audit";
  ASSERT_EQ(run_cli("audit " + s.site + " --waypoints " + s.wps + " --out " + out + " -q", s.dir).exit_code, 0);
  GDALAllRegister();
  std::unique_ptr<GDALDataset> tif(GDALDataset::Open((out + "/coverage.tif").c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  ASSERT_TRUE(tif);
  const char* layout = tif->GetMetadataItem("LAYOUT", "IMAGE_STRUCTURE");
  ASSERT_NE(layout, nullptr);
  EXPECT_STREQ(layout, "COG");
  EXPECT_STREQ(tif->GetMetadataItem("COMPRESSION", "IMAGE_STRUCTURE"), "DEFLATE");
  ASSERT_EQ(tif->GetRasterCount(), 2);
  EXPECT_STREQ(tif->GetRasterBand(1)->GetDescription(), "seen count");
  EXPECT_STREQ(tif->GetRasterBand(2)->GetDescription(), "best GSD (cm)");
  for (int b = 1; b <= 2; ++b) {
    int has = 0;
    EXPECT_EQ(tif->GetRasterBand(b)->GetNoDataValue(&has), -1.0);
    EXPECT_TRUE(has);
  }
  // The 60 × 60 cells: one tile; the counts are those of samples.csv's raster (seen count ≥ 0 on the plane).
  EXPECT_EQ(tif->GetRasterXSize(), 60);
  int bx = 0, by = 0;
  tif->GetRasterBand(1)->GetBlockSize(&bx, &by);
  EXPECT_EQ(bx, 512);
  double gt[6];
  ASSERT_EQ(tif->GetGeoTransform(gt), CE_None);
  EXPECT_NEAR(gt[0], kE - 60, 1e-6);
  EXPECT_NEAR(gt[3], kN + 60, 1e-6);
}

TEST(GpkgCli, PlannersWriteTheirRouteLayers) {
  const Site s = make_site("gpkg_cli_plans");
  // plan waypoints: its waypoints.csv, one leg fewer.
  auto r = run_cli("plan waypoints " + s.site + " --method lattice --altitude 30 --out " + s.dir + "/pw -q", s.dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto ds = open_vector(s.dir + "/pw/coverage.gpkg");
  ASSERT_TRUE(ds);
  expect_site_crs(*ds);
  const auto planned = static_cast<GIntBig>(csv_rows(s.dir + "/pw/waypoints.csv"));
  ASSERT_GT(planned, 1);
  EXPECT_EQ(features(*ds, "waypoints"), planned);
  EXPECT_EQ(features(*ds, "legs"), planned - 1);
  EXPECT_EQ(features(*ds, "footprints"), planned);
  EXPECT_GE(features(*ds, "holes"), 0);
  // optimize: the optimized plan.
  r = run_cli("optimize " + s.site + " --waypoints " + s.wps + " --out " + s.dir + "/opt -q", s.dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ds = open_vector(s.dir + "/opt/coverage.gpkg");
  ASSERT_TRUE(ds);
  EXPECT_EQ(features(*ds, "waypoints"), 6);
  EXPECT_EQ(features(*ds, "legs"), 5);
  EXPECT_EQ(features(*ds, "footprints"), 6);
  // fill-gaps: the extended route of its waypoints.csv.
  r = run_cli("plan fill-gaps " + s.site + " --plan " + s.wps + " --out " + s.dir + "/fg -q", s.dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ds = open_vector(s.dir + "/fg/coverage.gpkg");
  ASSERT_TRUE(ds);
  const auto route = static_cast<GIntBig>(csv_rows(s.dir + "/fg/waypoints.csv"));
  EXPECT_GT(route, 6);
  EXPECT_EQ(features(*ds, "waypoints"), route);
  EXPECT_EQ(features(*ds, "legs"), route - 1);
  // plan tour: one path per aircraft, its M the time at --speed.
  r = run_cli("plan tour " + s.site + " --waypoints " + s.wps + " --turn-radius 5 --out " + s.dir + "/tour -q", s.dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ds = open_vector(s.dir + "/tour/coverage.gpkg");
  ASSERT_TRUE(ds);
  expect_site_crs(*ds);
  EXPECT_EQ(features(*ds, "waypoints"), 6);
  ASSERT_EQ(features(*ds, "path"), 1);
  std::unique_ptr<OGRFeature> path(ds->GetLayerByName("path")->GetNextFeature());
  const auto* line = path->GetGeometryRef()->toLineString();
  ASSERT_GT(line->getNumPoints(), 2);
  EXPECT_TRUE(line->IsMeasured());
  EXPECT_NEAR(line->getM(line->getNumPoints() - 1), path->GetFieldAsDouble("duration_s"), 1e-9);
  for (int k = 1; k < line->getNumPoints(); ++k) EXPECT_GE(line->getM(k), line->getM(k - 1));
  // plan trajectory: the path's M is the speed profile's time.
  r = run_cli("plan trajectory " + s.site + " --waypoints " + s.wps + " --out " + s.dir + "/traj -q", s.dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ds = open_vector(s.dir + "/traj/coverage.gpkg");
  ASSERT_TRUE(ds);
  ASSERT_EQ(features(*ds, "path"), 1);
  const json tj = json::parse(slurp(s.dir + "/traj/trajectory.json"));
  std::unique_ptr<OGRFeature> tp(ds->GetLayerByName("path")->GetNextFeature());
  EXPECT_NEAR(tp->GetFieldAsDouble("duration_s"), tj["time_s"].get<double>(), 1e-6);
  EXPECT_NEAR(tp->GetFieldAsDouble("max_speed_mps"), tj["max_speed_mps"].get<double>(), 1e-9);
  EXPECT_NEAR(tp->GetFieldAsDouble("length_m"), tj["length_m"].get<double>(), 1e-6);
  EXPECT_EQ(features(*ds, "footprints"), tj["cameras"].get<GIntBig>());
}

// With --pilot: the tour's legs as flown with their line of sight (the values of tour.json's
// sight_legs) and the pilot as a point, shifted by the origin.
TEST(GpkgCli, TourWithAPilotWritesSightLegsAndTheObserver) {
  const Site s = make_site("gpkg_cli_sight");
  const auto r = run_cli(
      "plan tour " + s.site + " --waypoints " + s.wps + " --turn-radius 5 --pilot 40,40 --out " + s.dir + "/tour -q", s.dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json tj = json::parse(slurp(s.dir + "/tour/tour.json"));
  const auto ds = open_vector(s.dir + "/tour/coverage.gpkg");
  ASSERT_TRUE(ds);
  ASSERT_EQ(features(*ds, "sight_legs"), GIntBig(tj["sight_legs"].size()));
  EXPECT_EQ(features(*ds, "sight_legs"), 6);  // a closed loop through 6 waypoints
  OGRLayer* legs = ds->GetLayerByName("sight_legs");
  legs->ResetReading();
  for (const auto& leg : tj["sight_legs"]) {
    std::unique_ptr<OGRFeature> f(legs->GetNextFeature());
    ASSERT_TRUE(f);
    EXPECT_EQ(f->GetFieldAsInteger("from"), leg["from"].get<int>() + 1);
    EXPECT_NEAR(f->GetFieldAsDouble("los_share"), leg["los_share"].get<double>(), 1e-12);
    EXPECT_NEAR(f->GetFieldAsDouble("los_lost_m"), leg["los_lost_m"].get<double>(), 1e-9);
    EXPECT_GE(f->GetGeometryRef()->toLineString()->getNumPoints(), 2);
  }
  ASSERT_EQ(features(*ds, "observers"), 2);  // the pilot, and again as the antenna (no --gcs)
  std::unique_ptr<OGRFeature> pilot(ds->GetLayerByName("observers")->GetNextFeature());
  EXPECT_STREQ(pilot->GetFieldAsString("role"), "pilot");
  const auto* p = pilot->GetGeometryRef()->toPoint();
  EXPECT_NEAR(p->getX(), kE + 40, 1e-6);
  EXPECT_NEAR(p->getY(), kN + 40, 1e-6);
  EXPECT_NEAR(p->getZ(), 1.8, 1e-6);
}

TEST(GpkgCli, WithoutAGeoreferenceNoPackage) {
  const Site s = make_site("gpkg_cli_local");
  const auto r =
      run_cli("audit --mesh " + s.dir + "/block.obj --resolution 2 --waypoints " + s.wps + " --out " + s.dir + "/a -q", s.dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(s.dir + "/a/coverage.tif"));
  EXPECT_FALSE(fs::exists(s.dir + "/a/coverage.gpkg"));
}
