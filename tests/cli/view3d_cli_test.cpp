// view3d.html from the commands: --no-view3d leaves it out (and the report and the "wrote" line
// say none), the planning commands list it, and a tiled audit draws its reduced cells.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "support/browser.hpp"
#include "support/cli.hpp"
#include "support/scenes.hpp"
#include "vantage/report/view3d.hpp"

namespace fs = std::filesystem;
using namespace vantage;
namespace vt = vantage::testing;
using vt::run_cli;
using vt::slurp;

namespace {

bool three_js_installed() { return fs::exists(fs::path(report::kThreeJsDir) / "three.min.js"); }

nlohmann::json page_spec(const std::string& page) { return vt::view3d_page_spec(page); }

// A 200 m × 100 m plane and two waypoints 40 m over it.
std::string plane_site(const std::string& dir) {
  std::ofstream(dir + "/plane.obj") << "v 0 0 0\nv 200 0 0\nv 200 100 0\nv 0 100 0\nf 1 2 3\nf 1 3 4\n";
  std::ofstream(dir + "/plan.csv") << "x,y,z\n30,50,40\n120,50,40\n";
  return "--mesh " + dir + "/plane.obj --waypoints " + dir + "/plan.csv --resolution 2";
}

}  // namespace

TEST(View3dCli, NoView3dWritesNoPageAndTheReportLinksNone) {
  if (!three_js_installed()) GTEST_SKIP() << "three.js absent (libjs-three): no view3d.html is written";
  const std::string dir = vt::temp_dir("view3d_cli_off");
  const std::string site = plane_site(dir);
  const auto on = run_cli("audit " + site + " --out " + dir + "/on", dir);
  ASSERT_EQ(on.exit_code, 0) << on.err;
  EXPECT_TRUE(fs::exists(dir + "/on/view3d.html"));
  EXPECT_NE(on.out.find(", view3d.html"), std::string::npos) << on.out;
  EXPECT_NE(slurp(dir + "/on/report.html").find("src=\"view3d.html\""), std::string::npos);
  const auto off = run_cli("audit " + site + " --no-view3d --out " + dir + "/off", dir);
  ASSERT_EQ(off.exit_code, 0) << off.err;
  EXPECT_FALSE(fs::exists(dir + "/off/view3d.html"));
  EXPECT_EQ(off.out.find("view3d.html"), std::string::npos) << off.out;
  const std::string report = slurp(dir + "/off/report.html");
  EXPECT_FALSE(report.empty());
  EXPECT_EQ(report.find("view3d.html"), std::string::npos) << "the report links a page that is not there";
  EXPECT_EQ(report.find("<iframe class=\"view3d-frame\""), std::string::npos);
  // The same audit over the folder of the first: the page it left is gone (one run's set).
  const auto again = run_cli("audit " + site + " --no-view3d --out " + dir + "/on", dir);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_FALSE(fs::exists(dir + "/on/view3d.html"));
  // --view3d and --no-view3d together: a usage error.
  const auto both = run_cli("audit " + site + " --view3d --no-view3d --out " + dir + "/both", dir);
  EXPECT_NE(both.exit_code, 0);
  EXPECT_FALSE(fs::exists(dir + "/both"));
}

TEST(View3dCli, PlanAndOptimizeListThePageTheyWrite) {
  if (!three_js_installed()) GTEST_SKIP() << "three.js absent (libjs-three): no view3d.html is written";
  const std::string dir = vt::temp_dir("view3d_cli_wrote");
  const std::string site = plane_site(dir);
  const auto plan = run_cli(
      "plan waypoints --mesh " + dir + "/plane.obj --resolution 4 --method lattice --altitude 40 --out " + dir + "/pw", dir);
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  EXPECT_TRUE(fs::exists(dir + "/pw/view3d.html"));
  EXPECT_NE(plan.out.find("coverage.png, view3d.html"), std::string::npos) << plan.out;
  const auto fill = run_cli("plan fill-gaps " + site + " --no-view3d --out " + dir + "/fg", dir);
  ASSERT_EQ(fill.exit_code, 0) << fill.err;
  EXPECT_FALSE(fs::exists(dir + "/fg/view3d.html"));
  EXPECT_EQ(fill.out.find("view3d.html"), std::string::npos) << fill.out;
  const auto opt = run_cli("optimize " + site + " --max-seconds 2 --out " + dir + "/opt", dir);
  ASSERT_EQ(opt.exit_code, 0) << opt.err;
  EXPECT_TRUE(fs::exists(dir + "/opt/view3d.html"));
  EXPECT_NE(opt.out.find("gsd_after.png, view3d.html"), std::string::npos) << opt.out;
}

TEST(View3dCli, ATiledAuditDrawsItsCellsAsTheUntiledOne) {
  if (!three_js_installed()) GTEST_SKIP() << "three.js absent (libjs-three): no view3d.html is written";
  const std::string dir = vt::temp_dir("view3d_cli_tiled");
  const std::string site = plane_site(dir);
  const auto whole = run_cli("audit " + site + " -q --out " + dir + "/whole", dir);
  const auto tiled = run_cli("audit " + site + " -q --tile-rows 8 --out " + dir + "/tiled", dir);
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  ASSERT_EQ(tiled.exit_code, 0) << tiled.err;
  const nlohmann::json a = page_spec(slurp(dir + "/whole/view3d.html")), b = page_spec(slurp(dir + "/tiled/view3d.html"));
  ASSERT_TRUE(a.is_object() && b.is_object());
  // 100 × 50 cells, under the heatmap's 1000 a side: not merged, the same faces and the same legend.
  EXPECT_EQ(b["faces"], 2u * 100 * 50);
  EXPECT_EQ(b["faces"], a["faces"]);
  ASSERT_EQ(b["counts"]["rows"].size(), a["counts"]["rows"].size());
  for (std::size_t k = 0; k < a["counts"]["rows"].size(); ++k) {
    const auto &ra = a["counts"]["rows"][k], &rb = b["counts"]["rows"][k];
    EXPECT_EQ(rb["label"], ra["label"]);
    EXPECT_EQ(rb["colour"], ra["colour"]);
    EXPECT_NEAR(rb["share"].get<double>(), ra["share"].get<double>(), 1e-9) << ra["label"];
  }
  EXPECT_EQ(b["cameras"].size(), 2u);
  EXPECT_EQ(b["holes"], a["holes"]);
}
