// view3d.html end to end: audits written by the CLI, the page opened in headless Chromium with
// WebGL on SwiftShader (skipped when Chromium or three.js is absent), its screenshot read back
// against the heatmap's colours, and the page size within budget on the sample city and a real
// Den Haag tile.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "../../src/report/heatmap_render.hpp"
#include "support/browser.hpp"
#include "support/cli.hpp"
#include "support/scenes.hpp"
#include "vantage/report/view3d.hpp"

namespace fs = std::filesystem;
using namespace vantage;
namespace vt = vantage::testing;
using vantage::testing::run_cli;
using vantage::testing::slurp;

namespace {

bool three_js_installed() { return fs::exists(fs::path(report::kThreeJsDir) / "three.min.js"); }

// The JSON spec inside a view3d.html.
nlohmann::json page_spec(const std::string& page) {
  const std::string open = "<script type=\"application/json\" id=\"v3d-spec\">";
  const auto a = page.find(open), b = page.find("</script>", a);
  if (a == std::string::npos || b == std::string::npos) return {};
  return nlohmann::json::parse(page.substr(a + open.size(), b - a - open.size()));
}

// The spec of the page at `path`, its size and triangles checked against the budget (null when unreadable).
nlohmann::json spec_within_budget(const std::string& path) {
  const std::string page = slurp(path);
  EXPECT_LE(page.size(), report::kView3dMaxPageBytes) << path;
  const nlohmann::json spec = page_spec(page);
  if (spec.is_object()) {
    EXPECT_LE(spec["faces"].get<std::size_t>(), report::kView3dMaxTriangles) << path;
  }
  return spec;
}

// A 200 m × 100 m plane (OBJ) and one camera 40 m over its west end: with the 90° cone its
// footprint reaches x = 70 m, so the plane's east half is never seen.
std::string plane_audit(const std::string& dir) {
  std::ofstream obj(dir + "/plane.obj");
  obj << "v 0 0 0\nv 200 0 0\nv 200 100 0\nv 0 100 0\nf 1 2 3\nf 1 3 4\n";
  obj.close();
  std::ofstream(dir + "/plan.csv") << "x,y,z\n30,50,40\n";
  const auto run =
      run_cli("audit --mesh " + dir + "/plane.obj --waypoints " + dir + "/plan.csv --resolution 2 --out " + dir + "/out", dir);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return dir + "/out/view3d.html";
}

std::array<int, 3> rgb_of(const cv::Vec3b& bgr) { return {bgr[2], bgr[1], bgr[0]}; }

bool near_colour(const cv::Vec3b& bgr, const std::array<int, 3>& rgb, int tol) {
  const auto p = rgb_of(bgr);
  for (int k = 0; k < 3; ++k)
    if (std::abs(p[k] - rgb[k]) > tol) return false;
  return true;
}

}  // namespace

TEST(View3dBrowser, RendersTheNeverSeenHalfInTheLegendsColourWithoutErrorsOrRequests) {
  const std::string browser = vt::chromium();
  if (browser.empty()) GTEST_SKIP() << "chromium absent (scripts/install-deps.sh installs it)";
  if (!three_js_installed()) GTEST_SKIP() << "three.js absent (libjs-three): no view3d.html is written";
  const std::string dir = vt::temp_dir("view3d_browser");
  const std::string page = plane_audit(dir);
  ASSERT_TRUE(fs::exists(page));
  const nlohmann::json spec = page_spec(slurp(page));
  ASSERT_TRUE(spec.is_object());
  EXPECT_EQ(spec["faces"].get<std::size_t>(), 2u * 100 * 50);  // two triangles per 2 m cell
  // The page's legend names the heatmap's never-seen colour.
  const auto never_bgr = report::detail::never_seen_colour();
  EXPECT_EQ(spec["counts"]["never_seen"], fmt::format("#{:02x}{:02x}{:02x}", never_bgr[2], never_bgr[1], never_bgr[0]));
  // Top view, flat colours; where the never-seen point (175, 50) and the seen one (30, 50) land.
  const std::string shot = dir + "/shot.png";
  const auto r =
      vt::open_with_webgl(browser, "file://" + page + "#view=top&shade=off&probe=175,50,0;30,50,0", 1400, 900, dir, shot);
  ASSERT_EQ(r.exit_code, 0) << r.log;
  EXPECT_NE(r.dom.find("data-ready=\"1\""), std::string::npos) << "the viewer did not finish:\n" << r.log;
  EXPECT_NE(r.dom.find("data-js-errors=\"0\""), std::string::npos);
  // No script error, no console message, nothing that failed to load or was refused (the page's
  // policy forbids any fetch, and no host name resolves).
  EXPECT_EQ(r.log.find("Uncaught"), std::string::npos) << r.log;
  EXPECT_EQ(r.log.find("CONSOLE"), std::string::npos) << r.log;
  EXPECT_EQ(r.log.find("Failed to load resource"), std::string::npos) << r.log;
  EXPECT_EQ(r.log.find("Refused to"), std::string::npos) << r.log;
  // The probes as fractions of the view: headless Chromium lays the page out at a smaller height
  // than the screenshot it takes, which stretches the canvas (the whole window) to fit.
  const auto at = r.dom.find("data-probe=\"");
  ASSERT_NE(at, std::string::npos);
  double fux = 0, fuy = 0, fsx = 0, fsy = 0;
  ASSERT_EQ(std::sscanf(r.dom.c_str() + at + 12, "%lf,%lf;%lf,%lf", &fux, &fuy, &fsx, &fsy), 4);
  const cv::Mat img = cv::imread(shot);
  ASSERT_FALSE(img.empty()) << "no screenshot";
  ASSERT_EQ(img.cols, 1400);
  const int ux = static_cast<int>(fux * img.cols), uy = static_cast<int>(fuy * img.rows), sx = static_cast<int>(fsx * img.cols),
            sy = static_cast<int>(fsy * img.rows);
  ASSERT_TRUE(ux > 0 && uy > 0 && ux < img.cols && uy < img.rows) << ux << "," << uy;
  ASSERT_TRUE(sx > 0 && sy > 0 && sx < img.cols && sy < img.rows) << sx << "," << sy;
  // Top view, north up: the never-seen point lies east (right) of the seen one.
  EXPECT_GT(ux, sx + 400);
  const auto never = rgb_of(report::detail::never_seen_colour()), one = rgb_of(report::detail::count_colour(1));
  EXPECT_TRUE(near_colour(img.at<cv::Vec3b>(uy, ux), never, 2)) << img.at<cv::Vec3b>(uy, ux);
  EXPECT_TRUE(near_colour(img.at<cv::Vec3b>(sy, sx), one, 2)) << img.at<cv::Vec3b>(sy, sx);
  // Not blank: most of the window is the plane in the legend's two colours (never seen, 1 camera).
  std::size_t legend = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x)
      legend += near_colour(img.at<cv::Vec3b>(y, x), never, 2) || near_colour(img.at<cv::Vec3b>(y, x), one, 2);
  EXPECT_GT(double(legend) / double(img.total()), 0.35) << legend;
}

TEST(View3dBrowser, TheSingleFileReportEmbedsAWorkingView) {
  const std::string browser = vt::chromium();
  if (browser.empty()) GTEST_SKIP() << "chromium absent (scripts/install-deps.sh installs it)";
  if (!three_js_installed()) GTEST_SKIP() << "three.js absent (libjs-three): no view3d.html is written";
  const std::string dir = vt::temp_dir("view3d_single");
  plane_audit(dir);
  fs::create_directories(dir + "/alone");
  const auto run = run_cli("report " + dir + "/out --single-file --out " + dir + "/alone/one.html", dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string one = slurp(dir + "/alone/one.html");
  EXPECT_NE(one.find("<iframe class=\"view3d-frame\" title=\"3D view\" loading=\"lazy\" srcdoc=\""), std::string::npos);
  EXPECT_EQ(one.find("src=\"view3d.html\""), std::string::npos);
  // Alone in its folder, the embedded view runs to its end (it marks its iframe in the report).
  const auto r = vt::open_with_webgl(browser, "file://" + dir + "/alone/one.html", 1400, 900, dir, dir + "/one.png");
  ASSERT_EQ(r.exit_code, 0) << r.log;
  const auto frame = r.dom.find("<iframe class=\"view3d-frame\"");
  ASSERT_NE(frame, std::string::npos);
  EXPECT_NE(r.dom.substr(frame, r.dom.find('>', frame) - frame).find("data-view3d-ready=\"1\""), std::string::npos)
      << "the embedded 3D view did not finish";
  EXPECT_EQ(r.log.find("Uncaught"), std::string::npos) << r.log;
  EXPECT_EQ(r.log.find("CONSOLE"), std::string::npos) << r.log;
  EXPECT_EQ(r.log.find("Refused to"), std::string::npos) << r.log;
}

TEST(View3dBrowser, SampleCityPageWithinBudget) {
  if (!three_js_installed()) GTEST_SKIP() << "three.js absent (libjs-three): no view3d.html is written";
  const std::string dir = vt::temp_dir("view3d_city");
  const auto run =
      run_cli("audit --mesh " + vt::kSampleCity + " --waypoints " + vt::kSampleCityPlan + " --out " + dir + "/out", dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json spec = spec_within_budget(dir + "/out/view3d.html");
  ASSERT_TRUE(spec.is_object());
  EXPECT_EQ(spec["cameras"].size(), 16u);
  EXPECT_EQ(spec["waypoints"].size(), 16u);
  // report.html shows it below the verdict.
  const std::string report = slurp(dir + "/out/report.html");
  EXPECT_NE(report.find("<iframe class=\"view3d-frame\" title=\"3D view\" loading=\"lazy\" src=\"view3d.html\""), std::string::npos);
  EXPECT_LT(report.find("<p class=\"verdict"), report.find("<iframe class=\"view3d-frame\""));
}

TEST(View3dBrowser, DenHaagTilePageWithinBudget) {
  const std::string mesh = "/work/shared/data/urban/denhaag_tile01/DenHaag_01.obj";
  if (!fs::exists(mesh)) GTEST_SKIP() << "shared data absent";
  if (!three_js_installed()) GTEST_SKIP() << "three.js absent (libjs-three): no view3d.html is written";
  const std::string dir = vt::temp_dir("view3d_denhaag");
  // A 4 × 4 grid of cameras 150 m over the 787 m × 672 m tile (its local frame starts at 0, 0).
  std::ofstream plan(dir + "/plan.csv");
  plan << "x,y,z\n";
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) plan << 100 + 195 * i << "," << 85 + 167 * j << ",150\n";
  plan.close();
  const auto run =
      run_cli("audit --mesh " + mesh + " --waypoints " + dir + "/plan.csv --resolution 2 --out " + dir + "/out", dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json spec = spec_within_budget(dir + "/out/view3d.html");
  ASSERT_TRUE(spec.is_object());
  EXPECT_GT(spec["faces"].get<std::size_t>(), 100000u);  // the tile's cells and its walls
}
