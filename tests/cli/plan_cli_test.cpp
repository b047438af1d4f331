// End-to-end runs of `vantage plan waypoints|fill-gaps` and `vantage mesh extrude`.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

#include "support/cli.hpp"
#include "support/scenes.hpp"

using vantage::testing::run_cli;
using vantage::testing::slurp;
using vantage::testing::temp_dir;
namespace fs = std::filesystem;

namespace {

nlohmann::json read_json(const std::string& path) { return nlohmann::json::parse(slurp(path)); }

std::string write(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

std::string rectangle_geojson(double x0, double y0, double x1, double y1) {
  return R"({"type":"Polygon","coordinates":[[[)" + std::to_string(x0) + "," + std::to_string(y0) + "],[" + std::to_string(x1) +
         "," + std::to_string(y0) + "],[" + std::to_string(x1) + "," + std::to_string(y1) + "],[" + std::to_string(x0) + "," +
         std::to_string(y1) + "],[" + std::to_string(x0) + "," + std::to_string(y0) + "]]]}";
}

// The paper's Section 3.3 scene: three obstacles of 3, 4 and 4 vertices in 20 m × 20 m.
const char* kPaperObstacles = R"({"type":"FeatureCollection","features":[
 {"type":"Feature","properties":{"height":4},"geometry":{"type":"Polygon","coordinates":[[[3,3],[8,4],[5,8],[3,3]]]}},
 {"type":"Feature","properties":{"height":"6 m"},"geometry":{"type":"Polygon","coordinates":[[[12,3],[17,4],[16,9],[11,8],[12,3]]]}},
 {"type":"Feature","properties":{"levels":1},"geometry":{"type":"Polygon","coordinates":[[[4,12],[9,11],[10,16],[5,17],[4,12]]]}}]})";

}  // namespace

TEST(PlanCli, LatticeOnThePlaneWritesTheDocumentedFiles) {
  const auto dir = temp_dir("plan_lattice");
  const auto area = write(dir + "/area.geojson", rectangle_geojson(0, 0, 700, 900));
  const auto r = run_cli("plan waypoints --area " + area +
                             " --method lattice --altitude 120 --resolution 5 --lattice-trials 64 --out " + dir + "/out",
                         dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("Kershner lower bound 17"), std::string::npos) << r.out;
  const auto j = read_json(dir + "/out/waypoints.json");
  for (const char* key : {"count", "method", "bound", "coverage", "seconds", "status", "waypoints", "details"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["method"], "lattice");
  EXPECT_EQ(j["bound"].get<double>(), 17.0);
  EXPECT_DOUBLE_EQ(j["coverage"].get<double>(), 1.0);
  EXPECT_GE(j["count"].get<int>(), 17);
  EXPECT_TRUE(fs::exists(dir + "/out/coverage.png"));
  EXPECT_NE(slurp(dir + "/out/waypoints.csv").find("x,y,z"), std::string::npos);
}

TEST(PlanCli, ArtGalleryOnThePapersObstacles) {
  const auto dir = temp_dir("plan_art");
  const auto area = write(dir + "/area.geojson", rectangle_geojson(0, 0, 20, 20));
  const auto obs = write(dir + "/obstacles.geojson", kPaperObstacles);
  const auto r = run_cli("plan waypoints --area " + area + " --obstacles " + obs +
                             " --method art-gallery --resolution 0.25 --out " + dir + "/out --out-plan " + dir + "/out/plan.csv",
                         dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = read_json(dir + "/out/waypoints.json");
  EXPECT_EQ(j["bound"].get<double>(), 10.0);
  EXPECT_LE(j["count"].get<int>(), 10);
  EXPECT_DOUBLE_EQ(j["coverage"].get<double>(), 1.0);
  EXPECT_EQ(j["bound_kind"], "algorithm1_upper");
  EXPECT_TRUE(fs::exists(dir + "/out/plan.csv"));
}

TEST(PlanCli, GreedyReachesTheTargetAndFillGapsExtendsAPlan) {
  const auto dir = temp_dir("plan_greedy");
  const auto area = write(dir + "/area.geojson", rectangle_geojson(0, 0, 20, 20));
  const auto obs = write(dir + "/obstacles.geojson", kPaperObstacles);
  auto r = run_cli("plan waypoints --area " + area + " --obstacles " + obs +
                       " --method greedy --zmax 24 --resolution 0.5 --optimize-altitudes --out " + dir + "/out",
                   dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = read_json(dir + "/out/waypoints.json");
  EXPECT_GE(j["coverage"].get<double>(), 0.99);
  EXPECT_TRUE(j["bound"].is_null());
  EXPECT_EQ(j["status"], "complete");
  // The optimizer keeps the coverage the greedy reached and never raises the mean height.
  const auto& opt = j["altitude_optimizer"];
  ASSERT_TRUE(opt.is_object());
  EXPECT_LE(opt["mean_height_after_m"].get<double>(), opt["mean_height_before_m"].get<double>() + 1e-9);

  // A one-waypoint plan in the local CSV plan format, extended in that format.
  write(dir + "/partial.csv", "x,y,z\n10,10,12\n");
  r = run_cli("plan fill-gaps --area " + area + " --obstacles " + obs + " --plan " + dir +
                  "/partial.csv --zmax 24 --resolution 0.5 --target-coverage 0.98 --out " + dir + "/filled",
              dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto f = read_json(dir + "/filled/fill_gaps.json");
  EXPECT_LT(f["coverage_before"].get<double>(), 0.98);
  EXPECT_GE(f["coverage"].get<double>(), 0.98);
  EXPECT_GT(f["added"].get<int>(), 0);
  EXPECT_TRUE(fs::exists(dir + "/filled/partial.csv"));
  EXPECT_TRUE(fs::exists(dir + "/filled/coverage.png"));
}

TEST(PlanCli, FillGapsForReconstructabilityRaisesTheShareAtTarget) {
  const auto dir = temp_dir("plan_recon_fill");
  const auto area = write(dir + "/area.geojson", rectangle_geojson(0, 0, 20, 20));
  const auto obs = write(dir + "/obstacles.geojson", kPaperObstacles);
  write(dir + "/partial.csv", "x,y,z\n10,10,16\n");
  const auto r = run_cli("plan fill-gaps --area " + area + " --obstacles " + obs + " --waypoints " + dir +
                             "/partial.csv --objective reconstructability --camera frustum --pitch-candidates 0,30 --zmax 24 "
                             "--levels 2 --resolution 0.5 --target-coverage 0.8 --out " +
                             dir + "/filled",
                         dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto f = read_json(dir + "/filled/fill_gaps.json");
  EXPECT_EQ(f["objective"], "reconstructability");
  EXPECT_EQ(f["recon_status"], "reached");
  EXPECT_EQ(f["recon_share_before"].get<double>(), 0.0);  // one photo: no pair anywhere
  EXPECT_GE(f["recon_share"].get<double>(), 0.79);        // the audit's count, within its table's error of the greedy's
  EXPECT_GT(f["added"].get<int>(), 1);
  // The added cameras' attitudes go into the plan: nadir (-90) or 30 degrees off it (-60).
  const std::string csv = slurp(dir + "/filled/waypoints.csv");
  EXPECT_NE(csv.find("x,y,z,yaw,pitch,roll"), std::string::npos) << csv;
  EXPECT_TRUE(csv.find(",-90.00,") != std::string::npos || csv.find(",-60.00,") != std::string::npos) << csv;
}

TEST(PlanCli, MeshExtrudeWritesPrismsOnAGround) {
  const auto dir = temp_dir("plan_extrude");
  const auto obs = write(dir + "/obstacles.geojson", kPaperObstacles);
  auto r = run_cli("mesh extrude " + obs + " --out " + dir + "/city.obj", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("3 prisms"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir + "/city.obj"));
  // The extruded scene then serves as a mesh.
  const auto area = write(dir + "/area.geojson", rectangle_geojson(0, 0, 20, 20));
  r = run_cli("plan waypoints --mesh " + dir + "/city.obj --area " + area +
                  " --method lattice --altitude 10 --resolution 0.5 --lattice-trials 8 --out " + dir + "/out",
              dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
}

TEST(PlanCli, BadInputGetsOneLineAndAnExitCode) {
  const auto dir = temp_dir("plan_bad");
  const auto area = write(dir + "/area.geojson", rectangle_geojson(0, 0, 20, 20));
  const auto bowtie = write(dir + "/bowtie.geojson", R"({"type":"Polygon","coordinates":[[[0,0],[10,10],[10,0],[0,10],[0,0]]]})");
  const auto empty = write(dir + "/empty.geojson", R"({"type":"FeatureCollection","features":[]})");
  const auto outside = write(
      dir + "/outside.geojson",
      R"({"type":"Feature","properties":{"height":5},"geometry":{"type":"Polygon","coordinates":[[[30,3],[35,3],[33,6],[30,3]]]}})");
  const auto flat = write(
      dir + "/flat.geojson",
      R"({"type":"Feature","properties":{"height":0},"geometry":{"type":"Polygon","coordinates":[[[3,3],[5,3],[4,6],[3,3]]]}})");
  struct Case {
    std::string args, message;
    int code;
  };
  const std::vector<Case> cases{
      {"plan waypoints --area " + bowtie + " --method lattice", "intersects itself", 2},
      {"plan waypoints --area " + empty + " --method lattice", "no polygon", 2},
      {"plan waypoints --area " + area + " --obstacles " + outside + " --method art-gallery", "outside the area", 2},
      {"plan waypoints --area " + area + " --obstacles " + flat + " --method greedy", "height must be positive", 2},
      {"plan waypoints --area " + area + " --method spiral", "method", 1},
      {"plan waypoints --area " + area + " --method greedy --target-coverage 1.5", "target-coverage", 1},
      {"plan waypoints --method lattice", "--area is required", 1},
      {"plan fill-gaps --area " + area + " --waypoints a.csv --plan b.plan", "exactly one", 1},
      {"plan fill-gaps --area " + area +
           " --waypoints a.csv --objective reconstructability --camera frustum --pitch-candidates 0,90",
       "--pitch-candidates", 1},
      {"plan fill-gaps --area " + area + " --waypoints a.csv --objective reconstructability --pitch-candidates 30", "frustum", 1},
      {"plan fill-gaps --area " + area + " --waypoints a.csv --recon-target 2", "need --objective reconstructability", 1},
  };
  for (const auto& c : cases) {
    const auto r = run_cli(c.args + " --resolution 1 --out " + dir + "/out", dir);
    EXPECT_EQ(r.exit_code, c.code) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

TEST(PlanCli, UnreachableTargetIsReportedWithWhatWasReached) {
  const auto dir = temp_dir("plan_unreachable");
  const auto area = write(dir + "/area.geojson", rectangle_geojson(0, 0, 50, 50));
  // A 30 m building around a 4 m courtyard whose floor no candidate sees within 35 m.
  const auto obs =
      write(dir + "/court.geojson", R"({"type":"Feature","properties":{"height":30},"geometry":{"type":"Polygon","coordinates":[)"
                                    R"([[10,10],[40,10],[40,40],[10,40],[10,10]],[[23,23],[27,23],[27,27],[23,27],[23,23]]]}})");
  const auto r =
      run_cli("plan waypoints --area " + area + " --obstacles " + obs +
                  " --method greedy --camera-fov 40 --heights 10 --clearance 2.5 --max-range 35 --target-coverage 0.999"
                  " --resolution 1 --out " +
                  dir + "/out",
              dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("not reached"), std::string::npos) << r.err;
  const auto j = read_json(dir + "/out/waypoints.json");
  // issue 26: one status vocabulary for every result file; the reason says which goal failed.
  EXPECT_EQ(j["status"], "infeasible");
  EXPECT_NE(j["status_message"].get<std::string>().find("target"), std::string::npos) << j["status_message"];
  EXPECT_LT(j["coverage"].get<double>(), 0.999);
  EXPECT_GT(j["coverage"].get<double>(), 0.9);
}

TEST(PlanCli, SampleMeshesReachTheTargetAndFillGapsCompletesTheSamplePlan) {
  const auto dir = temp_dir("plan_samples");
  const std::string meshes = std::string(VANTAGE_SOURCE_DIR) + "/meshes/";
  struct Case {
    std::string name, options;
  };
  for (const Case& c : {Case{"city_small", "--resolution 2 --zmax 180"}, Case{"mountains_small", "--resolution 10 --zmax 700"}}) {
    const std::string out = dir + "/" + c.name;
    auto r = run_cli("plan waypoints --mesh " + meshes + c.name + ".obj --method greedy --target-coverage 0.99 " + c.options +
                         " --out " + out + " -q",
                     dir);
    ASSERT_EQ(r.exit_code, 0) << c.name << "\n" << r.err;
    const auto j = read_json(out + "/waypoints.json");
    EXPECT_EQ(j["status"], "complete") << c.name;
    EXPECT_GE(j["coverage"].get<double>(), 0.99) << c.name;  // audited, not the set cover's own count

    r = run_cli("plan fill-gaps --mesh " + meshes + c.name + ".obj --waypoints " + meshes + c.name +
                    ".waypoints.csv --target-coverage 0.9999 " + c.options + " --out " + out + "-filled -q",
                dir);
    ASSERT_EQ(r.exit_code, 0) << c.name << "\n" << r.err;
    const auto f = read_json(out + "-filled/fill_gaps.json");
    EXPECT_LT(f["coverage_before"].get<double>(), 0.9999) << c.name;
    EXPECT_GE(f["coverage"].get<double>(), 0.9999 - 1e-12) << c.name;
    EXPECT_GT(f["added"].get<int>(), 0) << c.name;
    EXPECT_EQ(f["count"].get<int>(), f["count_before"].get<int>() + f["added"].get<int>());
  }
}
