// --max-memory on hostile inputs: the refusal comes before the memory is taken, so the peak
// resident size of the whole run (the CLI and its import child) stays within the budget + 10 %.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>

#include "support/cli.hpp"
#include "support/scenes.hpp"

using vantage::testing::run_measured;

namespace {

}  // namespace

TEST(BudgetCli, HostileInputsStayWithinMaxMemory) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer's shadow memory is not the program's";
#endif
  const std::string d = vantage::testing::temp_dir("budget_cli");
  std::ofstream(d + "/wp.csv") << "x,y,z\n0,0,40\n100,0,40\n";
  std::ofstream(d + "/plane.obj") << "v 0 0 0\nv 100 0 0\nv 100 100 0\nv 0 100 0\nf 1 2 3\nf 1 3 4\n";
  // Without the budget each of these takes gigabytes (measured before the change: OFF > 5 GB).
  std::ofstream(d + "/run.off") << "OFF\n3 1000000000 0\n0 0 0\n1 0 0\n0 1 0\n1000000000 0 1 2\n";
  std::ofstream(d + "/cells.asc") << "ncols 100000\nnrows 100000\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n";
  const double budget_mb = 300.0;
  const std::string tail = " --waypoints " + d + "/wp.csv --out " + d + "/out --max-memory 300M";
  const std::string cases[] = {
      "audit --mesh " + d + "/run.off" + tail,
      "audit --dem " + d + "/cells.asc" + tail,
      "audit --mesh " + d + "/plane.obj --along-track 1e-7" + tail,
      // (Without --samples-csv, which needs the whole raster, this audit traces in tiles: tiled_cli_test.)
      "audit --mesh " + d + "/plane.obj --resolution 0.02 --samples-csv" + tail,
  };
  for (const auto& args : cases) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto m = run_measured(args);
    EXPECT_EQ(m.exit_code, 2) << args;
    EXPECT_LE(m.peak_mb, 1.1 * budget_mb) << args;
    std::printf("peak %.0f MB: %s\n", m.peak_mb, args.substr(0, 60).c_str());
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 60.0) << args;  // hang guard
  }
}
