// `vantage audit --gcps`: how many photos see each ground control point, checked against the
// audit's own multiplicity at the same spots (samples.csv), in local and lon/lat coordinates.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "support/cli.hpp"
#include "support/scenes.hpp"
#include "vantage/io/georeference.hpp"
#include "vantage/io/obj_writer.hpp"

using namespace vantage;
using nlohmann::json;
using vantage::testing::run_cli;
using vantage::testing::slurp;
namespace fs = std::filesystem;

namespace {

constexpr double kE = 500000.0, kN = 5200000.0;  // the site's origin in UTM 32N

// A 120 m plane with a 20 x 20 x 10 m block in the middle; 3 x 3 cameras at 30 m, 25 m apart.
struct Scene {
  std::string dir, args;
};

Scene make_scene(const std::string& name) {
  Scene s;
  s.dir = vantage::testing::temp_dir(name);
  auto mesh = vantage::testing::plane_mesh(-60, -60, 120, 4);
  vantage::testing::add_box(mesh, Vec3(-10, -10, 0), Vec3(10, 10, 10));
  io::write_obj(s.dir + "/block.obj", mesh);
  std::ofstream wps(s.dir + "/wps.csv");
  wps << "x,y,z\n";
  for (int j = -1; j <= 1; ++j)
    for (int i = -1; i <= 1; ++i) wps << 25 * i << "," << 25 * j << ",30\n";
  s.args = "audit --mesh " + s.dir + "/block.obj --crs EPSG:32632 --origin " + std::to_string(kE) + "," + std::to_string(kN) +
           " --resolution 2 --waypoints " + s.dir + "/wps.csv --samples-csv";
  return s;
}

// samples.csv's count at each (x, y), keyed to the millimetre.
std::map<std::pair<long, long>, int> counts_at(const std::string& path) {
  std::map<std::pair<long, long>, int> m;
  std::istringstream in(slurp(path));
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    int i, j, c;
    double x, y, z;
    if (std::sscanf(line.c_str(), "%d,%d,%lf,%lf,%lf,%d", &i, &j, &x, &y, &z, &c) == 6)
      m[{std::lround(x * 1000), std::lround(y * 1000)}] = c;
  }
  return m;
}

// GCPs at raster cell centres (odd coordinates at 2 m cells from -60): open ground, beside the
// block, on its roof, at the edge of the cameras' reach.
const std::vector<std::pair<double, double>> kPoints = {{-25, -25}, {-13, 1}, {1, 1}, {45, 45}, {-55, 55}, {31, -3}};

}  // namespace

TEST(GcpsCli, PhotoCountsAreTheAuditsMultiplicityThere) {
  const Scene s = make_scene("gcps_cli_counts");
  std::ofstream gcps(s.dir + "/gcps.csv");
  gcps << "id,x,y\n";
  for (std::size_t k = 0; k < kPoints.size(); ++k) gcps << "G" << k + 1 << "," << kPoints[k].first << "," << kPoints[k].second << "\n";
  gcps.close();
  const auto r = run_cli(s.args + " --gcps " + s.dir + "/gcps.csv --out " + s.dir + "/out", s.dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(slurp(s.dir + "/out/coverage.json"));
  const auto counts = counts_at(s.dir + "/out/samples.csv");
  ASSERT_EQ(j["gcps"].size(), kPoints.size());
  std::size_t weak = 0, seen_varies = 0;
  for (std::size_t k = 0; k < kPoints.size(); ++k) {
    const json& g = j["gcps"][k];
    std::string id = "G";  // (not "G" + std::to_string(…): GCC 12 warns falsely, -Wrestrict)
    id += std::to_string(k + 1);
    EXPECT_EQ(g["id"], id);
    const auto at = counts.find({std::lround(kPoints[k].first * 1000), std::lround(kPoints[k].second * 1000)});
    ASSERT_NE(at, counts.end()) << "no sample at GCP " << k + 1;
    EXPECT_EQ(g["photos"].get<int>(), at->second) << "GCP " << k + 1;
    EXPECT_EQ(g["cameras"].size(), g["photos"].get<std::size_t>());
    EXPECT_EQ(g["ok"].get<bool>(), at->second >= 3);
    weak += at->second < 3 ? 1 : 0;
    seen_varies += at->second != j["gcps"][0]["photos"].get<int>() ? 1 : 0;
  }
  EXPECT_GT(weak, 0u);         // the far corner is seen by fewer than 3
  EXPECT_GT(seen_varies, 0u);  // and the counts are not all the same
  EXPECT_NEAR(j["gcps"][2]["z"].get<double>(), 10.0, 1e-6);  // on the roof
  EXPECT_NE(r.err.find("fewer than 3 photos"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("control points: "), std::string::npos) << r.out;
  // The same points in lon/lat (--gcps-crs EPSG:4326) give the same counts.
  const io::Georeference geo("EPSG:32632", Vec3(kE, kN, 0));
  std::ofstream ll(s.dir + "/gcps_ll.csv");
  ll.precision(12);
  ll << "name,lon,lat\n";
  for (std::size_t k = 0; k < kPoints.size(); ++k) {
    const Vec3 w = geo.wgs84_from_local(Vec3(kPoints[k].first, kPoints[k].second, 0));
    ll << "G" << k + 1 << "," << w.y() << "," << w.x() << "\n";
  }
  ll.close();
  const auto r2 = run_cli(s.args + " --gcps " + s.dir + "/gcps_ll.csv --gcps-crs EPSG:4326 --out " + s.dir + "/ll", s.dir);
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  const json j2 = json::parse(slurp(s.dir + "/ll/coverage.json"));
  for (std::size_t k = 0; k < kPoints.size(); ++k) {
    EXPECT_EQ(j2["gcps"][k]["photos"], j["gcps"][k]["photos"]) << k;
    EXPECT_NEAR(j2["gcps"][k]["x"].get<double>(), kPoints[k].first, 1e-4);
  }
}

TEST(GcpsCli, APointOutsideTheSiteIsOneLineNamingTheRowAndNothingIsWritten) {
  const Scene s = make_scene("gcps_cli_outside");
  std::ofstream(s.dir + "/gcps.csv") << "id,x,y\nA,0,0\nB,500,0\n";
  const auto r = run_cli(s.args + " --gcps " + s.dir + "/gcps.csv --out " + s.dir + "/out", s.dir);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("gcps.csv:3"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("outside the site"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(s.dir + "/out"));
  const auto u = run_cli(s.args + " --gcps-crs EPSG:4326 --out " + s.dir + "/u", s.dir);
  EXPECT_EQ(u.exit_code, 1) << u.err;
}
