// view3d.html end to end: audits written by the CLI, the page opened in headless Chromium with
// WebGL on SwiftShader (skipped when Chromium or three.js is absent), its screenshot read back
// against the heatmap's colours, and the page size within budget on the sample city and a real
// Den Haag tile.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "../../src/report/heatmap_render.hpp"
#include "support/browser.hpp"
#include "support/cli.hpp"
#include "support/scenes.hpp"
#include "vantage/report/fleet_files.hpp"
#include "vantage/report/view3d.hpp"

namespace fs = std::filesystem;
using namespace vantage;
namespace vt = vantage::testing;
using vantage::testing::run_cli;
using vantage::testing::slurp;

namespace {

bool three_js_installed() { return fs::exists(fs::path(report::kThreeJsDir) / "three.min.js"); }

// The JSON spec inside a view3d.html.
nlohmann::json page_spec(const std::string& page) { return vt::view3d_page_spec(page); }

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
  EXPECT_NE(report.find("<iframe class=\"view3d-frame\" title=\"3D view\" loading=\"lazy\" src=\"view3d.html\""),
            std::string::npos);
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

namespace {

// A 200 m × 100 m raster of 2 m cells at z = 0, every cell a target sample.
coverage::Target plane_raster() {
  coverage::Target t;
  t.nx = 100, t.ny = 50, t.resolution_m = 2.0, t.x0 = 0.0, t.y0 = 0.0;
  t.cell_state.assign(static_cast<std::size_t>(t.nx) * t.ny, coverage::CellState::kTarget);
  t.cell_sample.assign(t.cell_state.size(), -1);
  for (int j = 0; j < t.ny; ++j)
    for (int i = 0; i < t.nx; ++i) {
      const Vec2 c = t.cell_centre(i, j);
      t.cell_sample[static_cast<std::size_t>(j) * t.nx + i] = static_cast<std::int32_t>(t.size());
      t.add_sample(Vec3(c.x(), c.y(), 0.0), Vec3::UnitZ(), 4.0);
      t.cell.back() = j * t.nx + i;
    }
  return t;
}

// The pixel at the page's probe k (body[data-probe], fractions of the view) of `img`.
cv::Point probe_pixel(const std::string& dom, const cv::Mat& img, int k) {
  const auto at = dom.find("data-probe=\"");
  if (at == std::string::npos) return {-1, -1};
  const std::string list = dom.substr(at + 12, dom.find('"', at + 12) - at - 12);
  std::size_t from = 0;
  for (int n = 0; n < k; ++n) from = list.find(';', from) + 1;
  double fx = 0, fy = 0;
  if (std::sscanf(list.c_str() + from, "%lf,%lf", &fx, &fy) != 2) return {-1, -1};
  return {static_cast<int>(fx * img.cols), static_cast<int>(fy * img.rows)};
}

// The least per-channel distance from `rgb` of a pixel within `r` pixels of `p`.
int nearest_colour_distance(const cv::Mat& img, cv::Point p, const std::array<int, 3>& rgb, int r) {
  int best = 1000;
  for (int y = std::max(0, p.y - r); y <= std::min(img.rows - 1, p.y + r); ++y)
    for (int x = std::max(0, p.x - r); x <= std::min(img.cols - 1, p.x + r); ++x) {
      const auto q = rgb_of(img.at<cv::Vec3b>(y, x));
      best = std::min(best, std::max({std::abs(q[0] - rgb[0]), std::abs(q[1] - rgb[1]), std::abs(q[2] - rgb[2])}));
    }
  return best;
}

std::array<int, 3> rgb_of_hex(const std::string& h) {
  return {std::stoi(h.substr(1, 2), nullptr, 16), std::stoi(h.substr(3, 2), nullptr, 16), std::stoi(h.substr(5, 2), nullptr, 16)};
}

}  // namespace

// The colour switch's revisit and reconstructability modes and a fleet's paths: a page written
// from values the test sets (west half revisit 40 s and q 0.5, east half 170 s and q 2.0), each
// half's colour in the screenshot that of its value's bin on the 2D maps' scales.
TEST(View3dBrowser, RevisitAndReconstructabilityModesAndAFleetsPathsInTheirColours) {
  const std::string browser = vt::chromium();
  if (browser.empty()) GTEST_SKIP() << "chromium absent (scripts/install-deps.sh installs it)";
  if (!three_js_installed()) GTEST_SKIP() << "three.js absent (libjs-three): no view3d.html is written";
  const std::string dir = vt::temp_dir("view3d_modes");
  site::Site site;
  const coverage::Target t = plane_raster();
  coverage::CoverageResult r;
  r.count.assign(t.size(), 2);
  r.best_gsd_cm.assign(t.size(), 2.0f);
  coverage::RevisitResult rv;
  coverage::SampleReconstruction rs;
  coverage::Reconstruction rec;
  rec.options.target = 1.0;
  for (std::size_t s = 0; s < t.size(); ++s) {
    const bool west = t.x[s] < 100.0;
    rv.revisit_s.push_back(west ? 40.0f : 170.0f);
    rv.mean_gap_s.push_back(west ? 40.0f : 170.0f);
    rv.observations.push_back(3);
    rs.recon.push_back(west ? 0.5f : 2.0f);
    rs.views.push_back(3);
  }
  rv.horizon_s = 200.0;
  report::View3dInput in;
  in.site = &site, in.target = &t, in.result = &r, in.revisit = &rv, in.recon_samples = &rs, in.reconstruction = &rec;
  in.paths = {{Vec3(10, 30, 5), Vec3(190, 30, 5)}, {Vec3(10, 70, 5), Vec3(190, 70, 5)}};
  in.path_aircraft = {1, 2};
  in.title = "modes";
  const std::string page = dir + "/view3d.html";
  ASSERT_EQ(report::write_view3d_html(page, in), "");
  const nlohmann::json spec = page_spec(slurp(page));
  ASSERT_TRUE(spec["revisit"].is_object() && spec["recon"].is_object());
  ASSERT_EQ(spec["aircraft"].size(), 2u);
  const std::string c1 = spec["aircraft"][0]["colour"], c2 = spec["aircraft"][1]["colour"];
  EXPECT_NE(c1, c2);
  // The bins of revisit.png (fleet_files.hpp) for 40 s and 170 s, and their legend colours.
  const std::vector<double> edges = report::revisit_bin_edges(170.0);
  const std::uint32_t west_bin = report::revisit_bin(40.0f, edges), east_bin = report::revisit_bin(170.0f, edges);
  ASSERT_NE(west_bin, east_bin);
  // reconstructability.png's ramp: 0 … max(2 × target, p99 of q) = 2, OpenCV's viridis in 256 steps.
  cv::Mat ramp(1, 256, CV_8UC1), viridis;
  for (int k = 0; k < 256; ++k) ramp.at<std::uint8_t>(0, k) = static_cast<std::uint8_t>(k);
  cv::applyColorMap(ramp, viridis, cv::COLORMAP_VIRIDIS);
  const std::array<int, 3> q_west = rgb_of(viridis.at<cv::Vec3b>(0, 64)), q_east = rgb_of(viridis.at<cv::Vec3b>(0, 255));
  struct Mode {
    const char* name;
    std::array<int, 3> west, east;
  };
  for (const Mode& m : {Mode{"revisit", rgb_of(report::detail::count_colour(static_cast<int>(west_bin))),
                             rgb_of(report::detail::count_colour(static_cast<int>(east_bin)))},
                        Mode{"recon", q_west, q_east}}) {
    const std::string shot = dir + "/" + m.name + ".png";
    const auto run = vt::open_with_webgl(
        browser, "file://" + page + "#view=top&shade=off&colour=" + m.name + "&probe=50,50,0;150,50,0;60,30,5;60,70,5", 1400, 900,
        dir, shot);
    ASSERT_EQ(run.exit_code, 0) << run.log;
    EXPECT_NE(run.dom.find("data-ready=\"1\""), std::string::npos) << run.log;
    EXPECT_NE(run.dom.find(std::string("data-colour=\"") + m.name + "\""), std::string::npos) << "the #colour= option";
    EXPECT_EQ(run.log.find("Uncaught"), std::string::npos) << run.log;
    const cv::Mat img = cv::imread(shot);
    ASSERT_FALSE(img.empty());
    const cv::Point w = probe_pixel(run.dom, img, 0), e = probe_pixel(run.dom, img, 1);
    ASSERT_TRUE(w.inside(cv::Rect(0, 0, img.cols, img.rows)) && e.inside(cv::Rect(0, 0, img.cols, img.rows)));
    EXPECT_TRUE(near_colour(img.at<cv::Vec3b>(w), m.west, 2)) << m.name << " west " << img.at<cv::Vec3b>(w);
    EXPECT_TRUE(near_colour(img.at<cv::Vec3b>(e), m.east, 2)) << m.name << " east " << img.at<cv::Vec3b>(e);
    if (std::string(m.name) == "revisit") {
      // Each aircraft's path in its own colour: near its probe, not near the other's.
      const cv::Point p1 = probe_pixel(run.dom, img, 2), p2 = probe_pixel(run.dom, img, 3);
      EXPECT_LE(nearest_colour_distance(img, p1, rgb_of_hex(c1), 2), 24);
      EXPECT_LE(nearest_colour_distance(img, p2, rgb_of_hex(c2), 2), 24);
      EXPECT_GT(nearest_colour_distance(img, p1, rgb_of_hex(c2), 2), 60);
      EXPECT_GT(nearest_colour_distance(img, p2, rgb_of_hex(c1), 2), 60);
      // The legend lists the aircraft.
      EXPECT_NE(run.dom.find("data-aircraft=\"2\""), std::string::npos);
    }
  }
}
