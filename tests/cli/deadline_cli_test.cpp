// --max-seconds in every long loop: work that has no result before it ends stops at the deadline
// with one line and exit 2, leaving nothing under --out; loops that hold a best-so-far result stop
// with it, and the run says so. The bounds on the run time are hang guards, not speed checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "support/cli.hpp"
#include "support/scenes.hpp"

namespace fs = std::filesystem;
using vantage::testing::run_cli;

namespace {

// A 1 km square plane and a 140 x 140 grid of cameras 40 m above it, 7.1 m apart: at 1 m cells
// each camera sees about 5000 of the 10^6 samples, 10^8 rays in all (many seconds without a budget).
struct BigAudit {
  std::string dir, mesh, waypoints;
};
BigAudit big_audit(const std::string& name) {
  BigAudit b{vantage::testing::temp_dir(name), "", ""};
  b.mesh = b.dir + "/plane.obj";
  std::ofstream(b.mesh) << "v 0 0 0\nv 1000 0 0\nv 1000 1000 0\nv 0 1000 0\nf 1 2 3\nf 1 3 4\n";
  b.waypoints = b.dir + "/many.csv";
  std::ofstream w(b.waypoints);
  w << "x,y,z\n";
  for (int j = 0; j < 140; ++j)
    for (int i = 0; i < 140; ++i) w << 5 + i * 7.1 << ',' << 5 + j * 7.1 << ",40\n";
  return b;
}

struct Timed {
  vantage::testing::CliRun run;
  double seconds = 0.0;
};
Timed timed(const std::string& args, const std::string& dir) {
  const auto t0 = std::chrono::steady_clock::now();
  Timed t{run_cli(args, dir), 0.0};
  t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%.2f s, exit %d: %s", t.seconds, t.run.exit_code, t.run.err.c_str());
  return t;
}

void expect_stopped(const Timed& t, const std::string& what, const std::string& out) {
  EXPECT_EQ(t.run.exit_code, 2) << t.run.err;
  EXPECT_NE(t.run.err.find("stopped at --max-seconds"), std::string::npos) << t.run.err;
  EXPECT_NE(t.run.err.find(what), std::string::npos) << t.run.err;
  EXPECT_EQ(std::count(t.run.err.begin(), t.run.err.end(), '\n'), 1) << t.run.err;
  EXPECT_FALSE(fs::exists(out)) << out;
  EXPECT_LT(t.seconds, 60.0);  // hang guard
}

// The 1 km square as the area of a tour.
std::string square_area(const std::string& dir) {
  const std::string area = dir + "/area.geojson";
  std::ofstream(area) << R"({"type":"Polygon","coordinates":[[[0,0],[1000,0],[1000,1000],[0,1000],[0,0]]]})";
  return area;
}

// `n` waypoints on a jittered grid of `per_row` columns, `dx` x `dy` metres apart, at `z`.
std::string tour_points(const std::string& dir, int n, int per_row, double dx, double dy, int z) {
  const std::string path = dir + "/points.csv";
  std::ofstream p(path);
  p << "x,y,z\n";
  for (int k = 0; k < n; ++k) p << (k % per_row) * dx + (k * 7 % 5) << ',' << (k / per_row) * dy + (k * 3 % 4) << ',' << z << '\n';
  return path;
}

}  // namespace

TEST(DeadlineCli, AuditKernelStopsBetweenCameras) {
  const auto b = big_audit("deadline_audit");
  const auto t = timed("audit -q --mesh " + b.mesh + " --waypoints " + b.waypoints + " --resolution 1 --max-seconds 0.5 --out " +
                           b.dir + "/out",
                       b.dir);
  // On a loaded machine the budget may already be spent while the samples are indexed, the
  // stage before the cameras (which reads the clock too): either way one line, nothing written.
  expect_stopped(t, "did not finish", b.dir + "/out");
  EXPECT_TRUE(t.run.err.find("the visibility kernel") != std::string::npos || t.run.err.find("indexing the samples") != std::string::npos ||
              t.run.err.find("sample raster") != std::string::npos || t.run.err.find("surface under the samples") != std::string::npos)
      << t.run.err;
}

// Before any camera: building a 16M-cell sample raster (its rows, the surface queries, the
// kernel's index) took 36 s on a 0.3 s budget before these stages read the clock too.
TEST(DeadlineCli, AuditStopsWhileBuildingItsSampleRaster) {
  const auto b = big_audit("deadline_raster");
  std::ofstream(b.dir + "/one.csv") << "x,y,z\n500,500,40\n";
  const auto t = timed("audit -q --mesh " + b.mesh + " --waypoints " + b.dir + "/one.csv --resolution 0.25 --max-seconds 0.3 --out " +
                           b.dir + "/out",
                       b.dir);
  expect_stopped(t, "did not finish", b.dir + "/out");
  EXPECT_EQ(t.run.err.find("the visibility kernel"), std::string::npos) << t.run.err;  // stopped before it
}

TEST(DeadlineCli, TiledAuditStopsBetweenTiles) {
  const auto b = big_audit("deadline_tiled");
  const auto t = timed("audit -q --mesh " + b.mesh + " --waypoints " + b.waypoints +
                           " --resolution 1 --tile-rows 64 --max-seconds 0.5 --out " + b.dir + "/out",
                       b.dir);
  expect_stopped(t, "did not finish", b.dir + "/out");
}

TEST(DeadlineCli, LatticeStopsBetweenRows) {
  const std::string dir = vantage::testing::temp_dir("deadline_lattice");
  const std::string area = dir + "/area.geojson";
  std::ofstream(area) << R"({"type":"Polygon","coordinates":[[[0,0],[10000,0],[10000,10000],[0,10000],[0,0]]]})";
  // A 1 m footprint over 10 km x 10 km: some 4 x 10^7 lattice nodes per trial.
  const auto t = timed("plan waypoints -q --area " + area + " --method lattice --altitude 1 --resolution 50 --max-seconds 0.5 --out " +
                           dir + "/out",
                       dir);
  expect_stopped(t, "the lattice did not finish", dir + "/out");
}

TEST(DeadlineCli, DubinsHeadingSearchStopsBetweenLevels) {
  const std::string dir = vantage::testing::temp_dir("deadline_headings");
  // 4000 points on a jittered grid: the exact sweep over 64 headings is some 10^8 Dubins words.
  const std::string area = square_area(dir), points = tour_points(dir, 4000, 63, 15.7, 15.4, 60);
  const auto t = timed("plan tour -q --area " + area + " --waypoints " + points +
                           " --method dp --headings 64 --resolution 10 --max-seconds 0.5 --out " + dir + "/out",
                       dir);
  expect_stopped(t, "did not finish", dir + "/out");
}

// A best-so-far loop (GA generations) stops at the budget; its tour is audited and written in
// the time granted after it, and the run says it stopped.
TEST(DeadlineCli, GeneticTourStopsWithItsBestSoFar) {
  const std::string dir = vantage::testing::temp_dir("deadline_ga");
  const std::string area = square_area(dir), points = tour_points(dir, 60, 8, 120.0, 120.0, 80);
  const auto t = timed("plan tour -q --area " + area + " --waypoints " + points +
                           " --method ga --ga-generations 100000000 --resolution 10 --along-track 50 --max-seconds 1 --out " + dir +
                           "/out",
                       dir);
  EXPECT_EQ(t.run.exit_code, 0) << t.run.err;
  EXPECT_NE(t.run.err.find("vantage: warning: stopped at --max-seconds 1: the results are the best found so far"), std::string::npos)
      << t.run.err;
  EXPECT_TRUE(fs::exists(dir + "/out/tour.json"));
  EXPECT_LT(t.seconds, 60.0);  // hang guard (100 million generations take hours)
}
