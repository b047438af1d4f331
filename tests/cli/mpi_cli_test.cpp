// `mpirun -n K vantage audit`: the ranks share the tiles and rank 0 writes the files of a
// one-process run; a rank that fails makes every rank fail, with one line and nothing written.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "support/cli.hpp"
#include "support/scenes.hpp"

using vantage::testing::run_cli;
using vantage::testing::run_shell;
using vantage::testing::slurp;

namespace {

const std::string kCity = std::string(VANTAGE_SOURCE_DIR) + "/meshes/city_small.obj";
const std::string kCityPlan = std::string(VANTAGE_SOURCE_DIR) + "/meshes/city_small.waypoints.csv";

// mpirun with what a test machine needs: root allowed (CI runs as root), as many ranks as asked
// on any number of cores, no banner of its own (-q). In the sanitizer build, LeakSanitizer is off
// for these runs only: OpenMPI dlcloses its plugins and never frees what they allocated, and
// those frames (of unloaded modules) cannot be suppressed by name; every other check of ASan and
// UBSan stays on, and vantage's own leaks are checked by every other CLI test.
std::string mpirun(int ranks, const std::string&) {
  return "env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 ASAN_OPTIONS=detect_leaks=0 " + std::string(VANTAGE_MPIEXEC) +
         " -q --oversubscribe -n " + std::to_string(ranks) + " ";
}

bool have_mpi() { return std::string(VANTAGE_MPIEXEC).size() > 0; }

// coverage.json without what depends on the run rather than the result: its times and the
// threads it had (mpirun binds each rank to a core).
nlohmann::json result_keys(const std::string& path) {
  auto j = nlohmann::json::parse(std::ifstream(path));
  for (const char* k : {"seconds", "trace_seconds", "threads"}) j.erase(k);
  return j;
}

void expect_same_outputs(const std::string& a, const std::string& b) {
  ASSERT_TRUE(std::filesystem::exists(b + "/coverage.json"));
  EXPECT_EQ(result_keys(a + "/coverage.json").dump(), result_keys(b + "/coverage.json").dump());
  // GeoTIFF bytes: the same cells, blocks and tags.
  const std::string ta = slurp(a + "/coverage.tif"), tb = slurp(b + "/coverage.tif");
  EXPECT_GT(ta.size(), 10'000u);
  EXPECT_TRUE(ta == tb) << "coverage.tif differs";
  EXPECT_TRUE(slurp(a + "/coverage.png") == slurp(b + "/coverage.png")) << "coverage.png differs";
}

}  // namespace

TEST(MpiCli, TwoRanksWriteTheOneProcessFiles) {
  if (!have_mpi()) GTEST_SKIP() << "vantage was built without MPI (install libopenmpi-dev and openmpi-bin)";
  const std::string d = vantage::testing::temp_dir("mpi_cli_two");
  const std::string audit = "audit --mesh " + kCity + " --waypoints " + kCityPlan + " -q --tile-rows 24 --out ";
  ASSERT_EQ(run_cli(audit + d + "/one", d).exit_code, 0);
  const auto r = run_shell(mpirun(2, d) + VANTAGE_CLI_PATH + " " + audit + d + "/two", d);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(result_keys(d + "/one/coverage.json")["hole_count"].get<int>() > 10, true);
  expect_same_outputs(d + "/one", d + "/two");
  EXPECT_NE(r.out.find("wrote "), std::string::npos);
  EXPECT_EQ(r.out.find("wrote ", r.out.find("wrote ") + 1), std::string::npos) << "one rank prints: " << r.out;
}

TEST(MpiCli, ThreeRanksWithFrustumVideoWriteTheOneProcessFiles) {
  if (!have_mpi()) GTEST_SKIP() << "vantage was built without MPI (install libopenmpi-dev and openmpi-bin)";
  const std::string d = vantage::testing::temp_dir("mpi_cli_three");
  // Video frames with a frustum camera; without --tile-rows the ranks size their tiles from --max-memory.
  const std::string audit = "audit --mesh " + kCity + " --waypoints " + kCityPlan +
                            " -q --camera frustum --cameras along-track 25 --tile-rows 40 --out ";
  ASSERT_EQ(run_cli(audit + d + "/one", d).exit_code, 0);
  const auto r = run_shell(mpirun(3, d) + VANTAGE_CLI_PATH + " " + audit + d + "/three", d);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_same_outputs(d + "/one", d + "/three");
}

TEST(MpiCli, AFailingRankFailsEveryRankWithOneLineAndNothingWritten) {
  if (!have_mpi()) GTEST_SKIP() << "vantage was built without MPI (install libopenmpi-dev and openmpi-bin)";
  const std::string d = vantage::testing::temp_dir("mpi_cli_fail");
  std::ofstream(d + "/bad.obj") << "v 1 2\nf 1 2 3\n";
  // MPMD: rank 1 is given a broken mesh that rank 0 never sees.
  const std::string audit = std::string(VANTAGE_CLI_PATH) + " audit --waypoints " + kCityPlan + " -q --tile-rows 24 --out " + d + "/o";
  const std::string launch = mpirun(1, d);
  const auto r = run_shell(launch + audit + " --mesh " + kCity + " : -n 1 " + audit + " --mesh " + d + "/bad.obj", d);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "vantage: error: rank 1: " + d + "/bad.obj:1: vertex needs three numbers\n");
  EXPECT_FALSE(std::filesystem::exists(d + "/o"));
  for (const auto& e : std::filesystem::directory_iterator(d))
    EXPECT_EQ(e.path().filename().string().find(".o."), std::string::npos) << "left behind: " << e.path();
  // Valid files, but not the same target: rank 0 refuses to mix the rasters.
  const auto m = run_shell(launch + audit + " --mesh " + kCity + " : -n 1 " + audit + " --mesh " + kCity + " --resolution 2", d);
  EXPECT_EQ(m.exit_code, 2);
  EXPECT_EQ(m.err, "vantage: error: rank 1 traced another target or other cameras for tile 2: every rank must run the same "
                   "command on the same files\n");
  EXPECT_FALSE(std::filesystem::exists(d + "/o"));
}

TEST(MpiCli, OtherCommandsRefuseSeveralRanks) {
  if (!have_mpi()) GTEST_SKIP() << "vantage was built without MPI (install libopenmpi-dev and openmpi-bin)";
  const std::string d = vantage::testing::temp_dir("mpi_cli_refuse");
  const auto r = run_shell(mpirun(2, d) + VANTAGE_CLI_PATH + " mesh plane --size 100 --out " + d + "/p.obj", d);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "vantage: error: only `vantage audit` runs on several MPI ranks; run `vantage mesh` as one process\n");
  EXPECT_FALSE(std::filesystem::exists(d + "/p.obj"));
}
