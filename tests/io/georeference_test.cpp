#include "vantage/io/georeference.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "vantage/core/error.hpp"

using namespace vantage;
using namespace vantage::io;

namespace {

/// Independent check of PROJ: UTM by Krüger's series to order n⁴ (Karney 2011, eqs. 7, 9, 11,
/// 35), accurate to well under a millimetre within a zone. Returns (E, N) on WGS84.
Vec2 utm_by_kruger_series(double lat_deg, double lon_deg, int zone) {
  const double a = 6378137.0, f = 1 / 298.257223563, k0 = 0.9996;
  const double n = f / (2 - f), e = std::sqrt(f * (2 - f));
  const double big_a = a / (1 + n) * (1 + n * n / 4 + n * n * n * n / 64);
  const double alpha[4] = {n / 2 - 2 * n * n / 3 + 5 * n * n * n / 16 + 41 * n * n * n * n / 180,
                           13 * n * n / 48 - 3 * n * n * n / 5 + 557 * n * n * n * n / 1440,
                           61 * n * n * n / 240 - 103 * n * n * n * n / 140, 49561 * n * n * n * n / 161280};
  const double phi = lat_deg * M_PI / 180, lambda = (lon_deg - (-183.0 + 6.0 * zone)) * M_PI / 180;
  const double t = std::sinh(std::atanh(std::sin(phi)) - e * std::atanh(e * std::sin(phi)));
  const double xi = std::atan2(t, std::cos(lambda)), eta = std::atanh(std::sin(lambda) / std::sqrt(1 + t * t));
  double x = eta, y = xi;
  for (int j = 1; j <= 4; ++j) {
    x += alpha[j - 1] * std::cos(2 * j * xi) * std::sinh(2 * j * eta);
    y += alpha[j - 1] * std::sin(2 * j * xi) * std::cosh(2 * j * eta);
  }
  return {500000.0 + k0 * big_a * x, k0 * big_a * y};
}

std::string temp_dir(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("vantage_georef_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

}  // namespace

TEST(Georeference, MountRainierInUtm10MatchesReference) {
  // Mount Rainier summit area, lat 46.8523, lon -121.7603. Reference E/N from the Krüger series
  // above (also what `cs2cs EPSG:4326 EPSG:32610` prints): 594507.8527, 5189496.9692.
  const Georeference utm("EPSG:32610");
  const Vec3 p = utm.local_from_wgs84(46.8523, -121.7603, 4392.0);
  EXPECT_NEAR(p.x(), 594507.8527, 1e-3);
  EXPECT_NEAR(p.y(), 5189496.9692, 1e-3);
  EXPECT_DOUBLE_EQ(p.z(), 4392.0);
  const Vec2 k = utm_by_kruger_series(46.8523, -121.7603, 10);
  EXPECT_NEAR(k.x(), 594507.8527, 1e-3);
  EXPECT_NEAR(k.y(), 5189496.9692, 1e-3);
  EXPECT_EQ(utm.crs_name(), "WGS 84 / UTM zone 10N");
  EXPECT_FALSE(utm.is_geographic());
}

TEST(Georeference, AgreesWithKrugerSeriesAcrossTheZone) {
  const Georeference utm("EPSG:32610");
  for (const double lat : {0.5, 20.0, 46.85, 70.0}) {
    for (const double lon : {-125.9, -123.0, -120.1}) {
      const Vec3 p = utm.local_from_wgs84(lat, lon, 0.0);
      const Vec2 k = utm_by_kruger_series(lat, lon, 10);
      EXPECT_NEAR(p.x(), k.x(), 1e-3) << lat << ", " << lon;
      EXPECT_NEAR(p.y(), k.y(), 1e-3) << lat << ", " << lon;
    }
  }
}

TEST(Georeference, RoundTripsAndShiftsByOrigin) {
  const Vec3 origin(594000.0, 5189000.0, 100.0);
  const Georeference local("EPSG:32610", origin);
  const Vec3 p = local.local_from_wgs84(46.8523, -121.7603, 160.0);
  EXPECT_NEAR(p.x(), 507.8527, 1e-3);
  EXPECT_NEAR(p.y(), 496.9692, 1e-3);
  EXPECT_DOUBLE_EQ(p.z(), 60.0);  // heights pass through, less the origin's U
  const Vec3 g = local.wgs84_from_local(p);
  EXPECT_NEAR(g.x(), 46.8523, 1e-10);
  EXPECT_NEAR(g.y(), -121.7603, 1e-10);
  EXPECT_DOUBLE_EQ(g.z(), 160.0);
  EXPECT_TRUE((local.crs_from_local(p) - Vec3(594507.8527, 5189496.9692, 160.0)).norm() < 1e-3);
}

TEST(Georeference, GeographicBoundsOfALocalBoxSpanItsMetresInDegrees) {
  const Georeference local("EPSG:32610", Vec3(594000.0, 5189000.0, 0.0));
  const auto b = geographic_bounds(local, Vec2(0, 0), Vec2(1000, 1000));
  // A kilometre is 1/111.2 of a degree of latitude at 46.85° N and 1/(111.32 cos 46.85°) of one of
  // longitude; the UTM grid turns against the meridians there by < 1°, widening both spans by < 2 %.
  EXPECT_NEAR(b[2] - b[0], 1000.0 / 111'170.0, 0.02 * 1000.0 / 111'170.0);
  EXPECT_NEAR(b[3] - b[1], 1000.0 / (111'320.0 * std::cos(46.85 * M_PI / 180.0)), 0.02 * 0.01311);
  const Vec3 sw = local.wgs84_from_local(Vec3(0, 0, 0));
  EXPECT_LE(b[0], sw.x());
  EXPECT_LE(b[1], sw.y());
  EXPECT_GT(b[2], sw.x());
  EXPECT_GT(b[3], sw.y());
}

TEST(Georeference, AcceptsProjStringsAndCopies) {
  const Georeference a("+proj=utm +zone=10 +datum=WGS84 +units=m +no_defs");
  const Georeference b = a;
  const Vec3 p = b.local_from_wgs84(46.8523, -121.7603, 0.0);
  EXPECT_NEAR(p.x(), 594507.8527, 1e-3);
  EXPECT_NEAR(p.y(), 5189496.9692, 1e-3);
}

TEST(Georeference, DatumShiftLeavesHeightsAlone) {
  // RD New (Amersfoort, Bessel): the WGS84 -> RD operation shifts datum, but heights must come
  // through unchanged: they are NAP (~AMSL) by our assumption, never ellipsoidal.
  const Georeference rd("EPSG:28992");
  const Vec3 p = rd.local_from_wgs84(52.155, 5.387, 12.5);  // near Amersfoort, the RD origin
  EXPECT_NEAR(p.x(), 155000.0, 50.0);
  EXPECT_NEAR(p.y(), 463000.0, 50.0);
  EXPECT_DOUBLE_EQ(p.z(), 12.5);
  EXPECT_DOUBLE_EQ(rd.wgs84_from_local(p).z(), 12.5);
}

TEST(Georeference, CompoundCrsNamesItsVerticalDatum) {
  const Georeference navd("EPSG:32610+5703");
  ASSERT_TRUE(navd.vertical_crs_name().has_value());
  EXPECT_NE(navd.vertical_crs_name()->find("NAVD88"), std::string::npos);
  EXPECT_DOUBLE_EQ(navd.local_from_wgs84(46.8523, -121.7603, 4392.0).z(), 4392.0);
  EXPECT_FALSE(Georeference("EPSG:32610").vertical_crs_name().has_value());
}

TEST(Georeference, RefusesUnknownAndGeocentricCrs) {
  try {
    Georeference bad("EPSG:99999");
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.category(), ErrorCategory::kInput);
    EXPECT_NE(std::string(e.what()).find("unknown CRS 'EPSG:99999'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Georeference("not a crs at all"), Error);
  EXPECT_THROW(Georeference("EPSG:4978"), Error);  // geocentric
  EXPECT_TRUE(Georeference("EPSG:4326").is_geographic());
}

TEST(Georeference, SidecarRoundTripsAndReportsErrors) {
  const std::string dir = temp_dir("sidecar");
  const std::string mesh = dir + "/site.obj";
  EXPECT_FALSE(read_georeference_sidecar(mesh).has_value());

  write_georeference_sidecar(mesh, Georeference("EPSG:28992", Vec3(155000.0, 463000.0, 2.5)));
  EXPECT_EQ(georeference_sidecar_path(mesh), mesh + ".georef.json");
  const auto g = read_georeference_sidecar(mesh);
  ASSERT_TRUE(g.has_value());
  EXPECT_EQ(g->definition(), "EPSG:28992");
  EXPECT_EQ(g->origin(), Vec3(155000.0, 463000.0, 2.5));

  std::ofstream(mesh + ".georef.json") << "{\n  \"crs\": \"EPSG:32610\",\n  \"origin\": [1, 2,\n}\n";
  try {
    read_georeference_sidecar(mesh);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("site.obj.georef.json:4"), std::string::npos) << e.what();
  }
  std::ofstream(mesh + ".georef.json") << R"({"crs": "EPSG:99999"})";
  try {
    read_georeference_sidecar(mesh);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("site.obj.georef.json: unknown CRS"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}
