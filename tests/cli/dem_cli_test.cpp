// End-to-end runs of `vantage audit --dem` on small GeoTIFFs the test writes with GDAL.
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <ogr_spatialref.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <vector>

#include "support/cli.hpp"
#include "support/scenes.hpp"
#include "vantage/io/georeference.hpp"

using namespace vantage;
using vantage::testing::run_cli;
using vantage::testing::slurp;
using vantage::testing::temp_dir;
namespace fs = std::filesystem;

namespace {

// The synthetic DEM: 60 × 40 cells of 5 m in UTM 10N, a north–south ridge 40 m high at
// x = kE0 + 150 that hides part of each side from cameras on the other, and a 4 × 4 nodata block.
constexpr int kNx = 60, kNy = 40;
constexpr double kCell = 5.0, kE0 = 600000.0, kN0 = 5200000.0;  // south-west corner
constexpr float kNoData = -32768.0f;

double ridge_z(double x) { return 500.0 + 40.0 * std::exp(-std::pow((x - kE0 - 150.0) / 12.0, 2)); }
/// Centre of cell (i, j), j counted from the south.
Vec3 cell_centre(int i, int j) {
  const double x = kE0 + (i + 0.5) * kCell, y = kN0 + (j + 0.5) * kCell;
  return {x, y, ridge_z(x)};
}
bool in_hole(int i, int j) { return i >= 8 && i < 12 && j >= 30 && j < 34; }

std::array<double, 6> dem_geotransform() { return {kE0, kCell, 0.0, kN0 + kNy * kCell, 0.0, -kCell}; }

void write_dem(const std::string& path, bool all_nodata) {
  GDALAllRegister();
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
  std::unique_ptr<GDALDataset> ds(drv->Create(path.c_str(), kNx, kNy, 1, GDT_Float32, nullptr));
  auto gt = dem_geotransform();
  ds->SetGeoTransform(gt.data());
  OGRSpatialReference srs;
  srs.importFromEPSG(32610);
  ds->SetSpatialRef(&srs);
  std::vector<float> rows(static_cast<std::size_t>(kNx) * kNy);
  for (int r = 0; r < kNy; ++r)
    for (int i = 0; i < kNx; ++i) {
      const int j = kNy - 1 - r;  // GeoTIFF rows run north first
      rows[static_cast<std::size_t>(r) * kNx + i] =
          all_nodata || in_hole(i, j) ? kNoData : static_cast<float>(cell_centre(i, j).z());
    }
  GDALRasterBand* band = ds->GetRasterBand(1);
  band->SetNoDataValue(kNoData);
  ASSERT_EQ(band->RasterIO(GF_Write, 0, 0, kNx, kNy, rows.data(), kNx, kNy, GDT_Float32, 0, 0), CE_None);
}

/// A QGroundControl .plan with NAV_WAYPOINTs at lat/lon, each `alt` metres in MAV_FRAME `frame`.
void write_qgc_plan(const std::string& path, const std::vector<Vec3>& lat_lon_alt, int frame) {
  nlohmann::json items = nlohmann::json::array();
  for (std::size_t k = 0; k < lat_lon_alt.size(); ++k) {
    const Vec3& p = lat_lon_alt[k];
    items.push_back({{"type", "SimpleItem"}, {"command", 16}, {"frame", frame}, {"doJumpId", k + 1},
                     {"autoContinue", true}, {"params", {0, 0, 0, nullptr, p.x(), p.y(), p.z()}}});
  }
  const Vec3& h = lat_lon_alt.front();
  nlohmann::json plan = {{"fileType", "Plan"},
                         {"version", 1},
                         {"groundStation", "QGroundControl"},
                         {"mission",
                          {{"version", 2},
                           {"firmwareType", 3},
                           {"vehicleType", 2},
                           {"plannedHomePosition", {h.x(), h.y(), 500.0}},
                           {"items", items}}},
                         {"geoFence", {{"version", 2}, {"polygons", nlohmann::json::array()}}},
                         {"rallyPoints", {{"version", 2}, {"points", nlohmann::json::array()}}}};
  std::ofstream(path) << plan.dump(2);
}

nlohmann::json read_json(const std::string& path) { return nlohmann::json::parse(slurp(path)); }

/// Area of a GeoJSON polygon: outer ring minus its holes (shoelace).
double polygon_area(const nlohmann::json& rings) {
  double a = 0.0;
  for (std::size_t r = 0; r < rings.size(); ++r) {
    double s = 0.0;
    const auto& ring = rings[r];
    for (std::size_t k = 0; k + 1 < ring.size(); ++k)
      s += ring[k][0].get<double>() * ring[k + 1][1].get<double>() - ring[k + 1][0].get<double>() * ring[k][1].get<double>();
    a += (r == 0 ? 1.0 : -1.0) * std::abs(0.5 * s);
  }
  return a;
}

int line_count(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

// Opens a result GeoTIFF and checks it has the DEM's size and geotransform, so it overlays the
// DEM cell for cell; null (and a failure) when it cannot be opened or has another size.
std::unique_ptr<GDALDataset> open_on_dem_grid(const std::string& path) {
  GDALAllRegister();
  std::unique_ptr<GDALDataset> tif(static_cast<GDALDataset*>(GDALOpen(path.c_str(), GA_ReadOnly)));
  if (!tif || tif->GetRasterXSize() != kNx || tif->GetRasterYSize() != kNy) {
    ADD_FAILURE() << path << ": missing or not " << kNx << " x " << kNy;
    return nullptr;
  }
  std::array<double, 6> gt{};
  EXPECT_EQ(tif->GetGeoTransform(gt.data()), CE_None);
  const auto want = dem_geotransform();
  for (int k = 0; k < 6; ++k) EXPECT_DOUBLE_EQ(gt[k], want[k]) << k;
  return tif;
}

}  // namespace

TEST(DemCli, CoverageTifOverlaysTheDemAndHolesAddUpToTheUncoveredArea) {
  const auto dir = temp_dir("dem_cli_tif");
  const std::string dem = dir + "/t.tif", wps = dir + "/w.csv", out = dir + "/out";
  write_dem(dem, false);
  // Cameras over the flats west and east of the ridge and one over its crest (CSV x, y, z in
  // the DEM's own coordinates); the uncovered area falls apart into six regions: corners,
  // ridge flanks and the shadows behind the crest.
  std::ofstream(wps) << std::fixed << "x,y,z\n"
                     << kE0 + 60 << "," << kN0 + 100 << ",560\n"
                     << kE0 + 250 << "," << kN0 + 100 << ",560\n"
                     << kE0 + 150 << "," << kN0 + 100 << ",620\n"
                     << kE0 + 60 << "," << kN0 + 30 << ",540\n"
                     << kE0 + 60 << "," << kN0 + 170 << ",540\n";
  const auto r = run_cli("audit --dem " + dem + " --waypoints " + wps + " --out " + out + " -q", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = read_json(out + "/coverage.json");
  EXPECT_EQ(j["samples"].get<int>(), kNx * kNy - 16);  // the DEM's own cells, less the nodata block
  EXPECT_DOUBLE_EQ(j["resolution_m"].get<double>(), kCell);

  // coverage.tif: the DEM's size, geotransform and CRS, so it overlays the DEM cell for cell.
  const auto tif = open_on_dem_grid(out + "/coverage.tif");
  ASSERT_TRUE(tif);
  OGRSpatialReference utm;
  utm.importFromEPSG(32610);
  ASSERT_TRUE(tif->GetSpatialRef());
  EXPECT_TRUE(tif->GetSpatialRef()->IsSame(&utm));
  // Band 1 (seen count) agrees with coverage.json cell for cell: nodata on the DEM's nodata
  // block, seen cells × 25 m² = covered_area_m2. Row 0 is the north row, as in the DEM.
  std::vector<float> count(static_cast<std::size_t>(kNx) * kNy);
  ASSERT_EQ(tif->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, kNx, kNy, count.data(), kNx, kNy, GDT_Float32, 0, 0), CE_None);
  int seen = 0, nodata = 0;
  for (int row = 0; row < kNy; ++row)
    for (int i = 0; i < kNx; ++i) {
      const float c = count[static_cast<std::size_t>(row) * kNx + i];
      const bool hole = in_hole(i, kNy - 1 - row);
      EXPECT_EQ(c == -1.0f, hole) << i << "," << row;
      nodata += c == -1.0f;
      seen += c > 0.0f;
    }
  EXPECT_EQ(nodata, 16);
  EXPECT_NEAR(seen * kCell * kCell, j["covered_area_m2"].get<double>(), 1e-6);

  // holes.geojson: one feature per uncovered region, whose areas (stated and measured from the
  // polygon) add up to coverage.json's uncovered area.
  const double uncovered = j["uncovered_area_m2"].get<double>();
  ASSERT_GT(uncovered, 1000.0);
  const auto holes = read_json(out + "/holes.geojson");
  EXPECT_GE(j["hole_count"].get<int>(), 3);
  EXPECT_EQ(holes["features"].size(), j["hole_count"].get<std::size_t>());
  double stated = 0.0, measured = 0.0;
  for (const auto& f : holes["features"]) {
    stated += f["properties"]["area_m2"].get<double>();
    ASSERT_EQ(f["geometry"]["type"], "Polygon");
    measured += polygon_area(f["geometry"]["coordinates"]);
  }
  EXPECT_NEAR(stated, uncovered, 1e-6);
  EXPECT_NEAR(measured, uncovered, 1e-6 * uncovered);
}

TEST(DemCli, PlanWaypointAboveTerrainEndsTenMetresAboveTheDem) {
  const auto dir = temp_dir("dem_cli_terrain");
  const std::string dem = dir + "/t.tif", plan = dir + "/m.plan", out = dir + "/out";
  write_dem(dem, false);
  // Three waypoints at cell centres (the DEM's samples): on the flat, on the ridge flank and on
  // the crest; QGC frame 10 = MAV_FRAME_GLOBAL_TERRAIN_ALT, 10 m above the terrain.
  const io::Georeference utm("EPSG:32610");
  std::vector<Vec3> at_cells = {cell_centre(10, 10), cell_centre(27, 20), cell_centre(29, 25)};
  std::vector<Vec3> lla;
  for (const Vec3& p : at_cells) {
    const Vec3 g = utm.wgs84_from_local(p);
    lla.emplace_back(g.x(), g.y(), 10.0);
  }
  write_qgc_plan(plan, lla, 10);
  const auto r = run_cli("audit --dem " + dem + " --plan " + plan + " --out " + out + " -q", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = read_json(out + "/coverage.json");
  ASSERT_EQ(j["waypoints"].size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    const auto& w = j["waypoints"][k];
    // Through lat/lon and back the position moves by well under a millimetre; the flank slopes
    // at most 2.9 m/m, so 1 cm is the bar with room to spare.
    EXPECT_NEAR(w["x"].get<double>(), at_cells[k].x(), 1e-3) << k;
    EXPECT_NEAR(w["y"].get<double>(), at_cells[k].y(), 1e-3) << k;
    EXPECT_NEAR(w["z"].get<double>(), at_cells[k].z() + 10.0, 0.01) << k;
    EXPECT_NE(w["altitude_reference"].get<std::string>().find("10.00 m above the surface"), std::string::npos) << w.dump();
  }
}

TEST(DemCli, AllNodataDemExitsTwoWithOneLineAndNoOutput) {
  const auto dir = temp_dir("dem_cli_void");
  const std::string dem = dir + "/void.tif", wps = dir + "/w.csv", out = dir + "/out";
  write_dem(dem, true);
  std::ofstream(wps) << std::fixed << "x,y,z\n" << kE0 + 60 << "," << kN0 + 100 << ",560\n";
  const auto r = run_cli("audit --dem " + dem + " --waypoints " + wps + " --out " + out, dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(line_count(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(dem), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("nodata"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(DemCli, AboveTerrainWaypointOutsideTheDemIsAClearError) {
  const auto dir = temp_dir("dem_cli_outside");
  const std::string dem = dir + "/t.tif", plan = dir + "/m.plan", out = dir + "/out";
  write_dem(dem, false);
  const io::Georeference utm("EPSG:32610");
  const Vec3 inside = utm.wgs84_from_local(cell_centre(10, 10));
  const Vec3 outside = utm.wgs84_from_local(Vec3(kE0 + 1000.0, kN0 + 100.0, 0.0));  // 700 m east of the DEM
  write_qgc_plan(plan, {Vec3(inside.x(), inside.y(), 10.0), Vec3(outside.x(), outside.y(), 10.0)}, 10);
  const auto r = run_cli("audit --dem " + dem + " --plan " + plan + " --out " + out, dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(line_count(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("waypoint 2"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no surface"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(DemCli, AreaInLonLatOrAnotherCrsIsTheSameAreaAsInUtm) {
  const auto dir = temp_dir("dem_cli_area_crs");
  const std::string dem = dir + "/t.tif", wps = dir + "/w.csv";
  write_dem(dem, false);
  std::ofstream(wps) << std::fixed << "x,y,z\n" << kE0 + 60 << "," << kN0 + 100 << ",560\n";
  // A 200 x 150 m rectangle of whole cells (1200 of them) clear of the nodata block.
  const std::vector<Vec2> utm{{kE0 + 60, kN0 + 10}, {kE0 + 260, kN0 + 10}, {kE0 + 260, kN0 + 160}, {kE0 + 60, kN0 + 160}};
  const io::Georeference g("EPSG:32610");
  auto ring = [&](auto&& convert) {
    nlohmann::json r = nlohmann::json::array();
    for (int k = 0; k <= 4; ++k) r.push_back(convert(utm[k % 4]));
    return r;
  };
  auto polygon = [](const nlohmann::json& r) { return nlohmann::json{{"type", "Polygon"}, {"coordinates", {r}}}; };
  const auto lonlat = ring([&](const Vec2& p) {
    const Vec3 q = g.wgs84_from_local(Vec3(p.x(), p.y(), 0.0));
    return nlohmann::json{q.y(), q.x()};  // RFC 7946: longitude, latitude
  });
  // Web Mercator by hand (spherical, R = 6378137 m) from the same lon/lat, named in a crs member.
  nlohmann::json merc = nlohmann::json::array();
  for (const auto& q : lonlat) {
    const double lon = q[0].get<double>() * M_PI / 180.0, lat = q[1].get<double>() * M_PI / 180.0;
    merc.push_back({6378137.0 * lon, 6378137.0 * std::log(std::tan(M_PI / 4 + lat / 2))});
  }
  auto merc_file = polygon(merc);
  merc_file["crs"] = {{"type", "name"}, {"properties", {{"name", "urn:ogc:def:crs:EPSG::3857"}}}};
  std::ofstream(dir + "/utm.geojson") << polygon(ring([](const Vec2& p) { return nlohmann::json{p.x(), p.y()}; })).dump();
  std::ofstream(dir + "/lonlat.geojson") << polygon(lonlat).dump();
  std::ofstream(dir + "/merc.geojson") << merc_file.dump();

  const std::vector<std::string> runs{"--area " + dir + "/utm.geojson", "--area " + dir + "/lonlat.geojson",
                                      "--area " + dir + "/merc.geojson",
                                      "--area " + dir + "/lonlat.geojson --area-crs EPSG:4326"};
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const std::string out = dir + "/out" + std::to_string(k);
    const auto r = run_cli("audit --dem " + dem + " --waypoints " + wps + " " + runs[k] + " --out " + out + " -q", dir);
    ASSERT_EQ(r.exit_code, 0) << runs[k] << "\n" << r.err;
    const auto j = read_json(out + "/coverage.json");
    EXPECT_EQ(j["samples"].get<int>(), 1200) << runs[k];
    EXPECT_NEAR(j["target_area_m2"].get<double>(), 30000.0, 1e-6) << runs[k];
  }
  // Degrees read as metres would miss the DEM; a CRS the file names but PROJ does not know fails.
  const auto bad = run_cli("audit --dem " + dem + " --waypoints " + wps + " --area " + dir +
                               "/lonlat.geojson --area-crs EPSG:999999 --out " + dir + "/bad -q",
                           dir);
  EXPECT_EQ(bad.exit_code, 2) << bad.err;
  EXPECT_NE(bad.err.find("EPSG:999999"), std::string::npos) << bad.err;
  EXPECT_EQ(line_count(bad.err), 1) << bad.err;
  EXPECT_FALSE(fs::exists(dir + "/bad/coverage.json"));
}

TEST(DemCli, RevisitTifOverlaysTheDemAndAgreesWithFleetJson) {
  const auto dir = temp_dir("dem_cli_revisit");
  const std::string dem = dir + "/t.tif", wps = dir + "/w.csv", out = dir + "/out";
  write_dem(dem, false);
  std::ofstream(wps) << std::fixed << "x,y,z\n"
                     << kE0 + 60 << "," << kN0 + 100 << ",560\n"
                     << kE0 + 250 << "," << kN0 + 100 << ",560\n"
                     << kE0 + 150 << "," << kN0 + 170 << ",620\n";
  const auto r = run_cli("plan tour --dem " + dem + " --waypoints " + wps + " --turn-radius 20 --uavs 2 --fleet spaced --out " +
                             out + " -q",
                         dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = read_json(out + "/fleet.json");
  const auto tif = open_on_dem_grid(out + "/revisit.tif");
  ASSERT_TRUE(tif);
  std::vector<float> revisit(static_cast<std::size_t>(kNx) * kNy);
  ASSERT_EQ(tif->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, kNx, kNy, revisit.data(), kNx, kNy, GDT_Float32, 0, 0), CE_None);
  // -1 exactly on the DEM's nodata block; seen cells within the horizon; their largest value
  // is fleet.json's max, their share its seen_share.
  int seen = 0, targets = 0;
  float largest = 0.0f;
  for (int row = 0; row < kNy; ++row)
    for (int i = 0; i < kNx; ++i) {
      const float v = revisit[static_cast<std::size_t>(row) * kNx + i];
      EXPECT_EQ(v == -1.0f, in_hole(i, kNy - 1 - row)) << i << "," << row;
      if (v == -1.0f) continue;
      ++targets;
      if (v == -2.0f) continue;  // never seen
      ++seen;
      EXPECT_GT(v, 0.0f);
      EXPECT_LE(v, j["horizon_s"].get<double>() + 1e-3);
      largest = std::max(largest, v);
    }
  EXPECT_NEAR(largest, j["revisit_s"]["max"].get<double>(), 1e-3);
  EXPECT_NEAR(double(seen) / targets, j["seen_share"].get<double>(), 1e-9);
}
