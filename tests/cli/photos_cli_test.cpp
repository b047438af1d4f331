// `vantage audit --photos`: photos written by the test (EXIF GPS + DJI XMP), a geo.txt and a CSV
// of the same positions, skipped files, oblique vs forced nadir, altitude modes, planned vs flown.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "support/cli.hpp"
#include "support/flight_log_writer.hpp"
#include "support/photo_writer.hpp"
#include "support/scenes.hpp"
#include "vantage/io/georeference.hpp"
#include "vantage/io/obj_writer.hpp"

using namespace vantage;
using vantage::testing::run_cli;
using vantage::testing::slurp;
using vantage::testing::TestPhoto;
using vantage::testing::write_test_photo;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr double kE = 500000.0, kN = 5200000.0;  // the mesh origin in UTM 32N

struct Shot {
  std::string name;
  Vec3 p;  // local frame
  double yaw = 0, pitch = -90;
};

struct Site {
  std::string dir, mesh, site_args;
  io::Georeference g{"EPSG:32632", Vec3(kE, kN, 0)};
};

// A 120 m plane with a 20 x 20 x 10 m block in the middle, georeferenced by --crs/--origin.
Site make_site(const std::string& name) {
  Site s;
  s.dir = vantage::testing::temp_dir(name);
  auto mesh = vantage::testing::plane_mesh(-60, -60, 120, 4);
  vantage::testing::add_box(mesh, Vec3(-10, -10, 0), Vec3(10, 10, 10));
  s.mesh = s.dir + "/block.obj";
  io::write_obj(s.mesh, mesh);
  s.site_args =
      "--mesh " + s.mesh + " --crs EPSG:32632 --origin " + std::to_string(kE) + "," + std::to_string(kN) + " --resolution 2";
  return s;
}

TestPhoto photo_at(const Site& s, const Shot& shot) {
  const Vec3 ll = s.g.wgs84_from_local(shot.p);
  TestPhoto t;
  t.lat = ll.x(), t.lon = ll.y(), t.gps_alt_m = ll.z();
  t.gimbal_yaw = shot.yaw, t.gimbal_pitch = shot.pitch, t.gimbal_roll = 0.0;
  return t;
}

void write_photos(const Site& s, const std::string& folder, const std::vector<Shot>& shots) {
  fs::create_directories(folder);
  int second = 0;
  for (const auto& shot : shots) {
    TestPhoto t = photo_at(s, shot);
    char time[32];
    std::snprintf(time, sizeof time, "2026:06:01 10:%02d:%02d", second / 60, second % 60);
    t.time = time;
    ++second;
    write_test_photo(folder + "/" + shot.name, t);
  }
}

// 4 x 3 nadir photos at 25 m over the site, 20 m apart.
std::vector<Shot> grid_shots() {
  std::vector<Shot> shots;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 4; ++i) {
      char name[16];
      std::snprintf(name, sizeof name, "DJI_%d.JPG", 100 + j * 4 + i);
      shots.push_back({name, Vec3(-30 + 20 * i, -30 + 20 * j, 25)});
    }
  return shots;
}

const std::string kCamera = " --sensor 13.2x8.8 --focal 8.8 --image 5472x3648";

json audit_json(const Site& s, const std::string& args, const std::string& out) {
  const auto r = run_cli("audit " + s.site_args + " " + args + " --out " + out, s.dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return json::parse(slurp(out + "/coverage.json"));
}

std::map<std::string, json> used_by_file(const json& j) {
  std::map<std::string, json> m;
  for (const auto& u : j["photos"]["used"]) m[fs::path(u["file"].get<std::string>()).filename().string()] = u;
  return m;
}

}  // namespace

TEST(PhotosCli, PhotosLandWhereTheirTagsSayAndBadFilesAreSkippedWithReasons) {
  const Site s = make_site("photos_cli_folder");
  auto shots = grid_shots();
  shots[5].yaw = 33.3, shots[5].pitch = -61.7;
  write_photos(s, s.dir + "/photos/sub", shots);
  write_test_photo(s.dir + "/photos/nogps.jpg", TestPhoto{});
  write_test_photo(s.dir + "/photos/cut.jpg", photo_at(s, shots[0]));
  fs::resize_file(s.dir + "/photos/cut.jpg", 40);
  std::ofstream(s.dir + "/photos/notes.jpg") << "not a photo\n";
  // The same photo copied into another folder, and one from a site 5 km away.
  fs::create_directories(s.dir + "/photos/copy");
  fs::copy_file(s.dir + "/photos/sub/DJI_101.JPG", s.dir + "/photos/copy/DJI_101.JPG");
  write_test_photo(s.dir + "/photos/far.jpg", photo_at(s, {"far.jpg", Vec3(5000, 0, 25)}));
  const std::string out = s.dir + "/out";
  const auto r = run_cli("audit " + s.site_args + " --photos " + s.dir + "/photos --out " + out, s.dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("1 photo(s) skipped (no GPS)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("2 photo(s) skipped (unreadable)"), std::string::npos) << r.err;
  const json j = json::parse(slurp(out + "/coverage.json"));
  const auto used = used_by_file(j);
  ASSERT_EQ(used.size(), shots.size());
  for (const auto& shot : shots) {
    const json& u = used.at(shot.name);
    const Vec3 p(u["x"].get<double>(), u["y"].get<double>(), u["z"].get<double>());
    EXPECT_LT((p - shot.p).norm(), 0.05) << shot.name;
    EXPECT_NEAR(u["yaw_deg"].get<double>(), shot.yaw, 0.1) << shot.name;
    EXPECT_NEAR(u["pitch_deg"].get<double>(), shot.pitch, 0.1) << shot.name;
    EXPECT_EQ(u["pitch_source"], "photo:drone-dji:GimbalPitchDegree");
    EXPECT_EQ(u["source"], "exif");
  }
  EXPECT_EQ(used.at("DJI_100.JPG")["time"], "2026-06-01T10:00:00");
  ASSERT_EQ(j["photos"]["skipped"].size(), 5u);
  EXPECT_EQ(j["photos"]["skipped_counts"]["unreadable"], 2);
  EXPECT_EQ(j["photos"]["skipped_counts"]["no GPS"], 1);
  EXPECT_EQ(j["photos"]["skipped_counts"]["outside the site"], 1);
  EXPECT_EQ(j["photos"]["skipped_counts"]["duplicate"], 1);
  EXPECT_NE(r.err.find("1 photo(s) skipped (duplicate)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("1 photo(s) skipped (outside the site)"), std::string::npos) << r.err;
  for (const auto& k : j["photos"]["skipped"]) EXPECT_FALSE(k["why"].get<std::string>().empty());
  // The camera from EXIF: 8.8 mm, 24 mm in 35 mm film and 5472 x 3648 px make a 13.2 x 8.8 mm sensor.
  EXPECT_EQ(j["camera"]["model"], "frustum");
  EXPECT_NEAR(j["camera"]["focal_mm"].get<double>(), 8.8, 1e-9);
  EXPECT_NEAR(j["camera"]["sensor_mm"][0].get<double>(), 13.2, 0.01);
  EXPECT_NEAR(j["camera"]["sensor_mm"][1].get<double>(), 8.8, 0.01);
  EXPECT_EQ(j["cameras"], shots.size());
  EXPECT_GT(j["coverage"].get<double>(), 0.3);
}

TEST(PhotosCli, GeoTxtAndCsvOfTheSamePositionsGiveTheSameCoverage) {
  const Site s = make_site("photos_cli_lists");
  auto shots = grid_shots();
  shots[2].yaw = 90, shots[2].pitch = -70;
  write_photos(s, s.dir + "/photos", shots);
  std::ofstream geo(s.dir + "/geo.txt");
  std::ofstream csv(s.dir + "/cams.csv");
  geo << "EPSG:32632\n";
  csv << "image,lat,lon,alt,yaw,pitch,roll\n";
  char line[256];
  for (const auto& shot : shots) {
    std::snprintf(line, sizeof line, "%s %.4f %.4f %.4f %.2f %.2f 0\n", shot.name.c_str(), kE + shot.p.x(), kN + shot.p.y(),
                  shot.p.z(), shot.yaw, shot.pitch);
    geo << line;
    const Vec3 ll = s.g.wgs84_from_local(shot.p);
    std::snprintf(line, sizeof line, "%s,%.10f,%.10f,%.4f,%.2f,%.2f,0\n", shot.name.c_str(), ll.x(), ll.y(), ll.z(), shot.yaw,
                  shot.pitch);
    csv << line;
  }
  geo.close();
  csv.close();
  const json a = audit_json(s, "--photos " + s.dir + "/photos" + kCamera, s.dir + "/a");
  const json b = audit_json(s, "--photos " + s.dir + "/geo.txt" + kCamera, s.dir + "/b");
  const json c = audit_json(s, "--photos " + s.dir + "/cams.csv" + kCamera, s.dir + "/c");
  EXPECT_GT(a["coverage"].get<double>(), 0.3);
  EXPECT_NEAR(a["coverage"].get<double>(), b["coverage"].get<double>(), 1e-3);
  EXPECT_NEAR(a["coverage"].get<double>(), c["coverage"].get<double>(), 1e-3);
  EXPECT_EQ(b["photos"]["used"][0]["source"], "geo.txt:2");
  EXPECT_EQ(c["photos"]["used"][0]["source"], "csv:2");
  const auto ua = used_by_file(a), ub = used_by_file(b), uc = used_by_file(c);
  for (const auto& shot : shots)
    for (const auto* u : {&ub, &uc}) {
      EXPECT_NEAR(u->at(shot.name)["x"].get<double>(), ua.at(shot.name)["x"].get<double>(), 0.01);
      EXPECT_NEAR(u->at(shot.name)["z"].get<double>(), ua.at(shot.name)["z"].get<double>(), 0.01);
      EXPECT_NEAR(u->at(shot.name)["pitch_deg"].get<double>(), shot.pitch, 0.01);
    }
}

static std::string fmt_fixed(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10f", v);
  return b;
}

TEST(PhotosCli, DataFlashULogAndMrkOfTheSamePositionsGiveTheCsvsCoverage) {
  const Site s = make_site("photos_cli_logs");
  auto shots = grid_shots();
  for (std::size_t k = 0; k < shots.size(); ++k) shots[k].yaw = 15.0 * static_cast<double>(k);
  std::ofstream csv(s.dir + "/cams.csv");
  std::vector<vantage::testing::LogShot> logged;
  char line[256];
  for (const auto& shot : shots) {
    const Vec3 ll = s.g.wgs84_from_local(shot.p);
    std::snprintf(line, sizeof line, "%s,%.10f,%.10f,%.4f,%.2f,%.2f,0\n", shot.name.c_str(), ll.x(), ll.y(), ll.z(), shot.yaw,
                  shot.pitch);
    csv << line;
    vantage::testing::LogShot l;
    l.lat = ll.x(), l.lon = ll.y(), l.alt = ll.z(), l.yaw = shot.yaw, l.pitch = shot.pitch, l.roll = 0;
    l.tow_s = 100000 + 2.0 * static_cast<double>(logged.size());
    logged.push_back(l);
  }
  csv.close();
  vantage::testing::write_bytes(s.dir + "/flight.bin", vantage::testing::dataflash_log(logged, false, 0, false));
  vantage::testing::write_bytes(s.dir + "/flight.ulg", vantage::testing::ulog_log(logged));
  std::ofstream(s.dir + "/100_0001_Timestamp.MRK") << vantage::testing::mrk_log(logged);
  const json c = audit_json(s, "--photos " + s.dir + "/cams.csv" + kCamera, s.dir + "/c");
  EXPECT_GT(c["coverage"].get<double>(), 0.3);
  // The MRK has no attitude: its cameras look along the track, as those of a CSV without angles.
  std::ofstream bare(s.dir + "/bare.csv");
  for (std::size_t k = 0; k < shots.size(); ++k)
    bare << shots[k].name << "," << fmt_fixed(logged[k].lat) << "," << fmt_fixed(logged[k].lon) << "," << logged[k].alt << "\n";
  bare.close();
  const json c0 = audit_json(s, "--photos " + s.dir + "/bare.csv" + kCamera, s.dir + "/c0");
  for (const char* log : {"flight.bin", "flight.ulg", "100_0001_Timestamp.MRK"}) {
    const json j = audit_json(s, "--photos " + s.dir + "/" + log + kCamera, s.dir + "/" + log + ".out");
    const json& ref = std::string(log).ends_with(".MRK") ? c0 : c;
    EXPECT_NEAR(j["coverage"].get<double>(), ref["coverage"].get<double>(), 2e-3) << log;
    ASSERT_EQ(j["photos"]["used"].size(), shots.size()) << log;
    for (std::size_t k = 0; k < shots.size(); ++k) {
      EXPECT_NEAR(j["photos"]["used"][k]["x"].get<double>(), shots[k].p.x(), 0.02) << log << " " << k;
      EXPECT_NEAR(j["photos"]["used"][k]["z"].get<double>(), shots[k].p.z(), 0.02) << log << " " << k;
    }
  }
  // RelAlt needs the takeoff's height: without --home it is a usage error that says so.
  const auto r = run_cli("audit " + s.site_args + " --photos " + s.dir + "/flight.bin --photo-altitude relative" + kCamera +
                             " --out " + s.dir + "/rel",
                         s.dir);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("--home"), std::string::npos) << r.err;
}

TEST(PhotosCli, AFolderOfOnlyUnusableFilesIsAnErrorNamingIt) {
  const Site s = make_site("photos_cli_none");
  const std::string folder = s.dir + "/bad";
  fs::create_directories(folder);
  write_test_photo(folder + "/nogps.jpg", TestPhoto{});
  std::ofstream(folder + "/notes.jpg") << "not a photo\n";
  const std::string out = s.dir + "/out";
  const auto r = run_cli("audit " + s.site_args + " --photos " + folder + " --out " + out, s.dir);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(folder), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no usable photo"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out + "/coverage.json"));
}

TEST(PhotosCli, ObliquePhotosSeeFacadesThatForcedNadirDoesNot) {
  const Site s = make_site("photos_cli_oblique");
  // One photo per side of the block, 40 m out at 20 m, looking at it 30° down.
  const std::vector<Shot> shots = {{"s.jpg", Vec3(0, -40, 20), 0, -30},
                                   {"e.jpg", Vec3(40, 0, 20), 270, -30},
                                   {"n.jpg", Vec3(0, 40, 20), 180, -30},
                                   {"w.jpg", Vec3(-40, 0, 20), 90, -30}};
  write_photos(s, s.dir + "/photos", shots);
  const std::string args = "--photos " + s.dir + "/photos --target surface";
  const json oblique = audit_json(s, args, s.dir + "/oblique");
  const json nadir = audit_json(s, args + " --gimbal-pitch -90", s.dir + "/nadir");
  EXPECT_GT(oblique["classes"]["facade"]["coverage"].get<double>(), 0.5);
  EXPECT_LT(nadir["classes"]["facade"]["coverage"].get<double>(), 0.02);
  EXPECT_EQ(nadir["photos"]["used"][0]["pitch_source"], "--gimbal-pitch");
}

TEST(PhotosCli, RelativeAltitudeWithHomeGivesTheGpsAltitudesZ) {
  const Site s = make_site("photos_cli_relative");
  const double home_alt = 3.5;  // the takeoff, m above sea level (= local z, the origin's U is 0)
  const Vec3 home_ll = s.g.wgs84_from_local(Vec3(-50, -50, home_alt));
  const auto shots = grid_shots();
  fs::create_directories(s.dir + "/photos");
  for (const auto& shot : shots) {
    TestPhoto t = photo_at(s, shot);
    t.relative_alt_m = shot.p.z() - home_alt;
    write_test_photo(s.dir + "/photos/" + shot.name, t);
  }
  char home[96];
  std::snprintf(home, sizeof home, "%.10f,%.10f,%.2f", home_ll.x(), home_ll.y(), home_alt);
  const json gps = audit_json(s, "--photos " + s.dir + "/photos", s.dir + "/gps");
  const json rel =
      audit_json(s, "--photos " + s.dir + "/photos --photo-altitude relative --home " + std::string(home), s.dir + "/rel");
  const auto ug = used_by_file(gps), ur = used_by_file(rel);
  ASSERT_EQ(ur.size(), shots.size());
  for (const auto& shot : shots) {
    EXPECT_NEAR(ur.at(shot.name)["z"].get<double>(), ug.at(shot.name)["z"].get<double>(), 0.01) << shot.name;
    EXPECT_NEAR(ur.at(shot.name)["z"].get<double>(), shot.p.z(), 0.01) << shot.name;
  }
  const auto r =
      run_cli("audit " + s.site_args + " --photos " + s.dir + "/photos --photo-altitude relative --out " + s.dir + "/x", s.dir);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("--home"), std::string::npos) << r.err;
  // Absolute altitude asked for, none written: every photo skipped, so an error.
  const auto a =
      run_cli("audit " + s.site_args + " --photos " + s.dir + "/photos --photo-altitude absolute --out " + s.dir + "/y", s.dir);
  EXPECT_EQ(a.exit_code, 2) << a.err;
  EXPECT_NE(a.err.find("no altitude"), std::string::npos) << a.err;
}

TEST(PhotosCli, PlannedVsFlownFindsTheMissingPhotosAndTheLostArea) {
  const Site s = make_site("photos_cli_flown");
  // The plan: 4 x 4 cameras at 25 m, 20 m apart; the flight: the first 12, each a little off.
  std::ofstream plan(s.dir + "/plan.csv");
  plan << "x,y,z,yaw\n";
  std::vector<Shot> shots;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      const Vec3 p(-30 + 20 * i, -30 + 20 * j, 25);
      plan << p.x() << "," << p.y() << "," << p.z() << ",0\n";
      char name[16];  // (GCC 12 warns falsely, -Wrestrict, on "P" + std::to_string(k) here)
      std::snprintf(name, sizeof name, "P%d.jpg", j * 4 + i);
      if (j < 3) shots.push_back({name, p + Vec3(0.3 * i, -0.2 * j, 0.5), 0, -90});
    }
  plan.close();
  write_photos(s, s.dir + "/photos", shots);
  const json j = audit_json(s, "--waypoints " + s.dir + "/plan.csv --photos " + s.dir + "/photos", s.dir + "/out");
  const json& f = j["flown"];
  EXPECT_EQ(f["planned_cameras"], 16);
  ASSERT_EQ(f["missing_photos"].size(), 4u);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(f["missing_photos"][k]["planned"], 12 + k);
  EXPECT_TRUE(f["extra_photos"].empty());
  ASSERT_EQ(f["offsets"].size(), 12u);
  for (const auto& o : f["offsets"]) {
    const int k = o["planned"].get<int>(), i = k % 4, jj = k / 4;
    EXPECT_EQ(o["file"].get<std::string>(), s.dir + "/photos/P" + std::to_string(k) + ".jpg");
    EXPECT_NEAR(o["offset_m"].get<double>(), Vec3(0.3 * i, -0.2 * jj, 0.5).norm(), 0.05);
    EXPECT_NEAR(o["vertical_m"].get<double>(), 0.5, 0.05);
  }
  const double cp = f["coverage_planned"].get<double>(), cf = f["coverage_flown"].get<double>();
  EXPECT_GT(cp, cf);
  EXPECT_NEAR(cf, j["coverage"].get<double>(), 1e-9);
  // The missing row saw about 97 x 20 m that no photo sees; the identity lost − gained = Δcoverage · area.
  EXPECT_GT(f["lost_area_m2"].get<double>(), 1000.0);
  EXPECT_NEAR(f["lost_area_m2"].get<double>() - f["gained_area_m2"].get<double>(), (cp - cf) * j["target_area_m2"].get<double>(),
              1e-3);
  // A tighter match distance than the offsets: nothing matches.
  const json t =
      audit_json(s, "--waypoints " + s.dir + "/plan.csv --photos " + s.dir + "/photos --match-distance 0.1", s.dir + "/tight");
  EXPECT_EQ(t["flown"]["missing_photos"].size(), 16u);  // every photo sits at least 0.5 m off
  EXPECT_EQ(t["flown"]["extra_photos"].size(), 12u);
}

// samples.csv's counts (i,j,x,y,z,count), in file order.
std::vector<int> sample_counts(const std::string& path) {
  std::istringstream in(slurp(path));
  std::string line;
  std::getline(in, line);
  std::vector<int> counts;
  while (std::getline(in, line)) counts.push_back(std::stoi(line.substr(line.rfind(',') + 1)));
  return counts;
}

// The plan's 4 x 4 cameras at 25 m, 20 m apart, written to plan.csv; the flight's photos of
// them (the first `taken`, each a little off; `pitch(k)` the gimbal pitch of photo k).
std::vector<Shot> refly_flight(const Site& s, int taken, const std::function<double(int)>& pitch) {
  std::ofstream plan(s.dir + "/plan.csv");
  plan << "x,y,z,yaw\n";
  std::vector<Shot> shots;
  for (int k = 0; k < 16; ++k) {
    const int i = k % 4, j = k / 4;
    const Vec3 p(-30 + 20 * i, -30 + 20 * j, 25);
    plan << p.x() << "," << p.y() << "," << p.z() << ",0\n";
    char name[16];
    std::snprintf(name, sizeof name, "P%d.jpg", k);
    if (k < taken) shots.push_back({name, p + Vec3(0.3 * i, -0.2 * j, 0.5), 0, pitch(k)});
  }
  write_photos(s, s.dir + "/photos", shots);
  return shots;
}

// Three separate audits — the plan's, the photos' (flown/, with the re-fly written) and the
// re-fly plan's — and the samples the plan sees: {by the plan, lost by the flight, seen again
// by the photos or the re-fly}.
struct ReflyCheck {
  std::size_t seen_by_plan = 0, lost_by_flight = 0, seen_again = 0;
  json refly;  // the re-fly plan's coverage.json
  std::string out;
};
ReflyCheck check_refly(const Site& s) {
  ReflyCheck c;
  const std::string cam = " --camera frustum" + kCamera + " --samples-csv";
  const auto r = run_cli("audit " + s.site_args + " --waypoints " + s.dir + "/plan.csv --photos " + s.dir + "/photos" + cam +
                             " --out-plan " + s.dir + "/refly.plan --out " + s.dir + "/flown",
                         s.dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  c.out = r.out;
  EXPECT_TRUE(fs::exists(s.dir + "/refly.plan")) << r.out;
  c.refly = audit_json(s, "--plan " + s.dir + "/refly.plan" + cam, s.dir + "/refly");
  audit_json(s, "--waypoints " + s.dir + "/plan.csv" + cam, s.dir + "/planned");
  const auto p = sample_counts(s.dir + "/planned/samples.csv"), f = sample_counts(s.dir + "/flown/samples.csv"),
             g = sample_counts(s.dir + "/refly/samples.csv");
  EXPECT_EQ(p.size(), f.size());
  EXPECT_EQ(p.size(), g.size());
  for (std::size_t k = 0; k < std::min({p.size(), f.size(), g.size()}); ++k) {
    if (p[k] == 0) continue;
    ++c.seen_by_plan;
    c.lost_by_flight += f[k] == 0 ? 1 : 0;
    c.seen_again += f[k] > 0 || g[k] > 0 ? 1 : 0;
  }
  return c;
}

// A flight that missed its last row: the re-fly flies those 4 cameras again.
TEST(PhotosCli, TheReflyPlanWithThePhotosSeesWhatThePlanSees) {
  const Site s = make_site("photos_cli_refly");
  refly_flight(s, 12, [](int) { return -90.0; });
  const ReflyCheck c = check_refly(s);
  EXPECT_NE(c.out.find("re-fly: "), std::string::npos) << c.out;
  const json& refly = c.refly;
  // The re-fly fires a photo at each of its waypoints (IMAGE_START_CAPTURE), the 4 missing among them.
  ASSERT_GE(refly["waypoints"].size(), 4u);
  EXPECT_EQ(refly["cameras"], refly["waypoints"].size());
  EXPECT_EQ(refly["mode"], "events");
  for (int i = 0; i < 4; ++i) {
    const Vec3 missing(-30 + 20 * i, 30, 25);
    double nearest = 1e9;
    for (const auto& w : refly["waypoints"])
      nearest = std::min(nearest, (Vec3(w["x"].get<double>(), w["y"].get<double>(), w["z"].get<double>()) - missing).norm());
    EXPECT_LT(nearest, 0.05) << "missing camera " << i;
  }
  const std::size_t seen_by_plan = c.seen_by_plan, seen_again = c.seen_again, lost_by_flight = c.lost_by_flight;
  ASSERT_GT(lost_by_flight, 100u);  // the missing row lost real ground
  EXPECT_GE(double(seen_again), 0.99 * double(seen_by_plan)) << seen_again << " of " << seen_by_plan;
  // Planned beside flown: both maps cross the 4 planned cameras that got no photo; the report shows both.
  for (const char* map : {"coverage.map.json", "coverage_planned.map.json"}) {
    const json m = json::parse(slurp(s.dir + "/flown/" + map));
    std::size_t crossed = 0;
    for (const auto& mk : m["markers"])
      if (mk["label"].get<std::string>().rfind("no photo at planned ", 0) == 0) {
        const int k = std::stoi(mk["label"].get<std::string>().substr(20)) - 1;
        EXPECT_GE(k, 12) << map;
        EXPECT_NEAR(mk["x"].get<double>(), -30 + 20 * (k % 4), 1e-6) << map;
        ++crossed;
      }
    EXPECT_EQ(crossed, 4u) << map;
  }
  ASSERT_EQ(run_cli("report " + s.dir + "/flown", s.dir).exit_code, 0);
  const std::string page = slurp(s.dir + "/flown/index.html");
  EXPECT_NE(page.find("coverage_planned.png"), std::string::npos);
  EXPECT_NE(page.find("planned: how many of the plan"), std::string::npos);
  EXPECT_NE(page.find("(✗ 4 planned photos not taken)"), std::string::npos);
  // --out-plan with --photos needs the plan it re-flies.
  const auto u =
      run_cli("audit " + s.site_args + " --photos " + s.dir + "/photos --out-plan x.plan --out " + s.dir + "/u", s.dir);
  EXPECT_EQ(u.exit_code, 1) << u.err;
  EXPECT_NE(u.err.find("re-fly"), std::string::npos) << u.err;
  EXPECT_FALSE(fs::exists(s.dir + "/u"));
}

// Every photo taken, but three of the last row's gimbals looked up to the horizon's side: no
// planned camera is missing, so what they lost comes back by fill-gaps' viewpoints alone.
TEST(PhotosCli, TheReflyPlanCoversWhatPhotosOffTheirPoseMissed) {
  const Site s = make_site("photos_cli_refly_pose");
  refly_flight(s, 16, [](int k) { return k >= 13 ? -20.0 : -90.0; });
  const ReflyCheck c = check_refly(s);
  EXPECT_NE(c.out.find("(0 planned photos missing, "), std::string::npos) << c.out;
  ASSERT_EQ(run_cli("report " + s.dir + "/flown", s.dir).exit_code, 0);
  EXPECT_NE(slurp(s.dir + "/flown/index.html").find("(every planned photo taken)"), std::string::npos);
  ASSERT_GT(c.lost_by_flight, 50u) << c.out;
  EXPECT_GE(c.refly["waypoints"].size(), 1u);
  EXPECT_GE(double(c.seen_again), 0.99 * double(c.seen_by_plan)) << c.seen_again << " of " << c.seen_by_plan << "\n" << c.out;
}

// The manual's audit page (docs/audit.md; docs_cli_test checks every option of every --help).
TEST(PhotosCli, TheOptionsAreInHelpAndOnTheAuditPage) {
  const std::string dir = vantage::testing::temp_dir("photos_cli_help");
  const auto r = run_cli("audit --help", dir);
  ASSERT_EQ(r.exit_code, 0);
  const std::string audit = slurp(std::string(VANTAGE_SOURCE_DIR) + "/docs/audit.md");
  ASSERT_FALSE(audit.empty());
  for (const char* opt : {"--photos", "--photos-glob", "--photo-altitude", "--match-distance", "--home"}) {
    EXPECT_NE(r.out.find(opt), std::string::npos) << opt;
    EXPECT_NE(audit.find(std::string("`") + opt + " "), std::string::npos) << opt;
  }
}
