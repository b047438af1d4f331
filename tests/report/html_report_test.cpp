// `vantage report` end to end: a fast audit and fill-gaps of the sample city, the page written
// over them, its numbers parsed back against the JSON files, and the page rendered in headless
// Chromium (skipped when Chromium is absent).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "support/browser.hpp"
#include "support/cli.hpp"
#include "support/html.hpp"
#include "support/scenes.hpp"

using vantage::testing::all_matches;
using vantage::testing::chromium;
using vantage::testing::count_of;
using vantage::testing::html_plot;
using vantage::testing::html_section;
using vantage::testing::html_tile;
using vantage::testing::run_cli;
using vantage::testing::slurp;
using vantage::testing::temp_dir;
namespace fs = std::filesystem;

namespace {

const std::string& kCity = vantage::testing::kSampleCity;
const std::string& kPlan = vantage::testing::kSampleCityPlan;

struct Built {
  std::string dir, runs, page;
  nlohmann::json coverage, fill;
  std::string html;
};

// One audit (the clearance set so that some legs are unsafe) and one fill-gaps beside it, then
// the report; made once per build of the CLI (support/cli.hpp).
std::string build_runs() {
  return vantage::testing::shared_runs("html_report", [](const std::string& mine) {
    const std::string runs = mine + "/runs";
    auto ok = [&](const std::string& args) {
      const auto run = run_cli(args, mine);
      EXPECT_EQ(run.exit_code, 0) << args << "\n" << run.err;
    };
    ok("audit --mesh " + kCity + " --waypoints " + kPlan + " --clearance 150 --out " + runs + "/1-audit");
    ok("plan fill-gaps --mesh " + kCity + " --waypoints " + kPlan + " --zmax 180 --target-coverage 0.99 --out " + runs +
       "/2-fill-gaps");
    ok("report " + runs + " --title 'city <test>'");
  });
}

const Built& built() {
  static const Built b = [] {
    Built r;
    r.dir = build_runs();
    r.runs = r.dir + "/runs";
    r.page = r.runs + "/index.html";
    r.html = slurp(r.page);
    r.coverage = nlohmann::json::parse(slurp(r.runs + "/1-audit/coverage.json"));
    r.fill = nlohmann::json::parse(slurp(r.runs + "/2-fill-gaps/fill_gaps.json"));
    return r;
  }();
  return b;
}

std::string shell(const std::string& cmd) {
  std::string out;
  if (FILE* p = popen(cmd.c_str(), "r")) {
    std::array<char, 4096> buf{};
    while (std::size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
    pclose(p);
  }
  return out;
}

}  // namespace

TEST(HtmlReport, NumbersEqualTheJsonFiles) {
  const Built& b = built();
  const std::string audit = html_section(b.html, "1-audit/coverage.json");
  ASSERT_FALSE(audit.empty());
  const auto& c = b.coverage;
  EXPECT_EQ(html_tile(audit, "coverage"), c["coverage"].get<double>());
  EXPECT_EQ(html_tile(audit, "covered_area_m2"), c["covered_area_m2"].get<double>());
  EXPECT_EQ(html_tile(audit, "gsd_cm\\.p95"), c["gsd_cm"]["p95"].get<double>());
  EXPECT_EQ(html_tile(audit, "hole_count"), c["hole_count"].get<double>());
  EXPECT_EQ(html_tile(audit, "unsafe_legs"), c["unsafe_legs"].get<double>());
  EXPECT_GT(c["unsafe_legs"].get<int>(), 0);  // the clearance was chosen so
  const std::string fill = html_section(b.html, "2-fill-gaps/fill_gaps.json");
  EXPECT_EQ(html_tile(fill, "coverage"), b.fill["coverage"].get<double>());
  EXPECT_EQ(html_tile(fill, "added"), b.fill["added"].get<double>());
  // The summary's worst figures are the worst over both results.
  EXPECT_EQ(html_tile(b.html, "summary\\.lowest_coverage"),
            std::min(c["coverage"].get<double>(), b.fill["coverage"].get<double>()));
  EXPECT_EQ(html_tile(b.html, "summary\\.unsafe_legs"), c["unsafe_legs"].get<double>());
  EXPECT_NE(b.html.find("<title>city &lt;test&gt;</title>"), std::string::npos);
  // The audit has unsafe legs: its verdict asks for a check.
  EXPECT_NE(audit.find("<p class=\"verdict bad\"><b>CHECK</b>"), std::string::npos);
}

TEST(HtmlReport, PlotsHaveOneBarPerWaypointAndPerBin) {
  const Built& b = built();
  const std::string audit = html_section(b.html, "1-audit/coverage.json");
  const auto& wps = b.coverage["waypoints"];
  const std::string unique = html_plot(audit, "waypoints-unique");
  EXPECT_EQ(count_of(unique, "class=\"bar"), wps.size());
  EXPECT_EQ(count_of(unique, "class=\"bar marked\""), 2u);  // 1/8 of 16 waypoints
  // Sorted by unique area, largest first; the values are the JSON's.
  const auto labels = all_matches(unique, "data-label=\"([0-9]+)\"");
  const auto values = all_matches(unique, "data-label=\"[0-9]+\" data-value=\"([^\"]+)\"");
  ASSERT_EQ(values.size(), wps.size());
  for (std::size_t k = 0; k < values.size(); ++k) {
    EXPECT_EQ(std::stod(values[k]), wps[std::stoul(labels[k]) - 1]["unique_area_m2"].get<double>());
    if (k > 0) {
      EXPECT_LE(std::stod(values[k]), std::stod(values[k - 1]));
    }
  }
  EXPECT_EQ(count_of(html_plot(audit, "waypoints-seen"), "class=\"bar"), wps.size());
  // Multiplicity: one bar per count 0 … k, the JSON's areas.
  const auto mult = all_matches(html_plot(audit, "multiplicity"), "data-value=\"([^\"]+)\"");
  ASSERT_EQ(mult.size(), b.coverage["multiplicity_histogram"].size());
  for (std::size_t k = 0; k < mult.size(); ++k) EXPECT_EQ(std::stod(mult[k]), b.coverage["multiplicity_histogram"][k].get<double>());
  // Best GSD: every seen cell is in one bin, so the bins add up to the covered area.
  double gsd_area = 0.0;
  for (const auto& v : all_matches(html_plot(audit, "gsd"), "data-value=\"([^\"]+)\"")) gsd_area += std::stod(v);
  EXPECT_NEAR(gsd_area, b.coverage["covered_area_m2"].get<double>(), 1e-6);
}

TEST(HtmlReport, TablesListHolesLargestFirstWithFillGapsSuggestionsAndUnsafeLegs) {
  const Built& b = built();
  const std::string audit = html_section(b.html, "1-audit/coverage.json");
  const auto tstart = audit.find("<table class=\"sortable holes\"");
  ASSERT_NE(tstart, std::string::npos);
  const std::string holes = audit.substr(tstart, audit.find("</table>", tstart) - tstart);
  const auto areas = all_matches(holes, "<tr><td class=\"num\" data-v=\"[0-9]+\">[0-9]+</td><td class=\"num\" data-v=\"([^\"]+)\"");
  ASSERT_EQ(areas.size(), b.coverage["holes"].size());
  for (std::size_t k = 0; k < areas.size(); ++k) EXPECT_EQ(std::stod(areas[k]), b.coverage["holes"][k]["area_m2"].get<double>());
  // "add a waypoint at": waypoints fill-gaps added (rows of its waypoints.csv at inserted_at),
  // where one is nearer the hole than any waypoint of the plan.
  const std::string csv = slurp(b.runs + "/2-fill-gaps/waypoints.csv");
  std::vector<std::string> rows;
  for (std::size_t p = csv.find('\n') + 1, q; (q = csv.find('\n', p)) != std::string::npos; p = q + 1) rows.push_back(csv.substr(p, q - p));
  std::vector<std::array<double, 2>> added;
  for (const auto& k : b.fill["inserted_at"]) {
    const std::string& row = rows.at(k.get<std::size_t>());
    added.push_back({std::stod(row), std::stod(row.substr(row.find(',') + 1))});
  }
  const auto suggested = all_matches(holes, "<td>\\(([^)]+)\\), [0-9]+ m away</td>");
  EXPECT_GE(suggested.size(), 1u);
  EXPECT_EQ(suggested.size() + count_of(holes, "none nearer than waypoint"), areas.size());
  for (const auto& sgt : suggested) {
    const double x = std::stod(sgt), y = std::stod(sgt.substr(sgt.find(',') + 1));
    EXPECT_TRUE(std::any_of(added.begin(), added.end(),
                            [&](const auto& a) { return std::abs(a[0] - x) < 0.06 && std::abs(a[1] - y) < 0.06; }))
        << sgt;
  }
  const std::size_t unsafe = b.coverage["unsafe_legs"].get<std::size_t>();
  const auto lstart = audit.find("<table class=\"sortable legs\"");
  ASSERT_NE(lstart, std::string::npos);
  EXPECT_EQ(count_of(audit.substr(lstart, audit.find("</table>", lstart) - lstart), "<tr><td"), unsafe);
  // One clickable marker per waypoint, hole and unsafe leg on the map.
  const std::size_t marks = count_of(audit, "\"kind\":\"waypoint\""), hole_marks = count_of(audit, "\"kind\":\"hole\"");
  EXPECT_EQ(marks, b.coverage["waypoints"].size());
  EXPECT_EQ(hole_marks, b.coverage["holes"].size());
  EXPECT_EQ(count_of(audit, "\"kind\":\"unsafe\""), unsafe);
}

TEST(HtmlReport, InputsCarryTheirSha256) {
  const Built& b = built();
  const std::string expected = shell("sha256sum " + kCity).substr(0, 64);
  ASSERT_EQ(expected.size(), 64u) << "sha256sum missing";
  EXPECT_NE(html_section(b.html, "1-audit/coverage.json").find("<code>" + expected + "</code>"), std::string::npos);
}

TEST(HtmlReport, LinksAreRelativeAndSingleFileEmbedsEverything) {
  const Built& b = built();
  EXPECT_EQ(b.html.find("src=\"/"), std::string::npos);
  EXPECT_NE(b.html.find("src=\"1-audit/coverage.png\""), std::string::npos);
  EXPECT_EQ(b.html.find("http://"), b.html.find("http://www.w3.org/2000/svg"));  // no network but the SVG namespace
  const std::string scratch = temp_dir("html_report_single");
  const std::string alone = scratch + "/alone";
  const auto run = run_cli("report " + b.runs + " --single-file --out " + alone + "/mail.html", scratch);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string one = slurp(alone + "/mail.html");
  const auto srcs = all_matches(one, "src=\"([^\"]{0,30})");
  ASSERT_FALSE(srcs.empty());
  for (const auto& s : srcs) EXPECT_EQ(s.rfind("data:image/png;base64,", 0), 0u) << s;
  EXPECT_EQ(all_matches(one, "href=\"([^#][^\"]*)\"").size(), 0u);  // no links to files left behind
  EXPECT_EQ(std::distance(fs::directory_iterator(alone), fs::directory_iterator()), 1);
}

TEST(HtmlReport, BadInputIsOneLineAndWritesNothing) {
  const Built& b = built();
  const std::string empty = temp_dir("html_report_empty");
  auto r = run_cli("report " + empty, empty);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(empty + "/index.html"));
  r = run_cli("report " + empty + "/missing", empty);
  EXPECT_EQ(r.exit_code, 2);
  r = run_cli("report " + b.runs + " --target-coverage 1.5 --out " + empty + "/x.html", empty);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--target-coverage"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(empty + "/x.html"));
}

namespace {

struct Rendered {
  std::string log;
  std::vector<std::string> doms;  ///< per page, its DOM after load (scripts run)
};

// Headless Chromium on file:// pages, all in one start of the browser (a start costs seconds):
// a wrapper page holds each page in a 1400 × 1800 px iframe, the first one filling the window
// (the screenshot shows it), and on load copies each page's DOM into a text block of its own,
// which --dump-dom prints. --allow-file-access-from-files lets the wrapper read the frames.
Rendered render(const std::string& browser, const std::vector<std::string>& pages, const std::string& scratch,
                const std::string& screenshot) {
  std::ofstream wrapper(scratch + "/pages.html");
  wrapper << "<!doctype html><html><body style=\"margin:0\">";
  for (std::size_t k = 0; k < pages.size(); ++k)
    wrapper << "<iframe id=\"p" << k << "\" src=\"file://" << pages[k]
            << "\" style=\"border:0;display:block;width:1400px;height:1800px\"></iframe>";
  wrapper << "<script type=\"text/plain\" id=\"dump\"></script><script>window.addEventListener('load', function () {"
             "var t = ''; for (var k = 0; k < " << pages.size() << "; ++k) {"
             "var d = document.getElementById('p' + k).contentDocument;"
             "t += '<<<page ' + k + '>>>' + (d ? d.documentElement.outerHTML : 'no access'); }"
             "document.getElementById('dump').textContent = t + '<<<end>>>'; });</script></body></html>\n";
  wrapper.close();
  // WebGL on SwiftShader (the pages' 3D views): without it Chromium falls back to software WebGL
  // with a console warning.
  const std::string cmd = browser + " --headless --no-sandbox --use-gl=angle --use-angle=swiftshader --enable-unsafe-swiftshader" +
                          " --no-first-run --hide-scrollbars" +
                          " --allow-file-access-from-files --user-data-dir=" + scratch + "/chromium-profile" +
                          " --window-size=1400,1800 --virtual-time-budget=4000 --enable-logging=stderr --v=0" +
                          " --screenshot=" + screenshot + " --dump-dom file://" + scratch + "/pages.html >" + scratch +
                          "/dom.html 2>" + scratch + "/chromium.log";
  // Into files, not a pipe: Chromium's crash handler outlives the browser and would hold a pipe open.
  Rendered r;
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const std::string dom = slurp(scratch + "/dom.html");
  r.log = slurp(scratch + "/chromium.log");
  for (std::size_t k = 0; k < pages.size(); ++k) {
    const std::string mark = "<<<page " + std::to_string(k) + ">>>";
    const std::string next = k + 1 < pages.size() ? "<<<page " + std::to_string(k + 1) + ">>>" : "<<<end>>>";
    const auto a = dom.find(mark), b = dom.find(next);
    EXPECT_TRUE(a != std::string::npos && b != std::string::npos && b > a) << "page " << k << " not dumped";
    r.doms.push_back(a != std::string::npos && b != std::string::npos && b > a ? dom.substr(a + mark.size(), b - a - mark.size())
                                                                                : std::string());
  }
  return r;
}

// What the page itself reports (the viewer script's data attributes) and that both map viewers set up.
void expect_clean(const std::string& dom, const std::string& what) {
  EXPECT_NE(dom.find("data-viewer-ready=\"1\""), std::string::npos) << what << ": the viewer script did not run";
  EXPECT_NE(dom.find("data-broken-images=\"0\""), std::string::npos) << what;
  EXPECT_NE(dom.find("data-js-errors=\"0\""), std::string::npos) << what;
  // Every map viewer set itself up.
  EXPECT_EQ(count_of(dom, "<div class=\"map-viewer\" id="), 2u) << what;  // the audit's and the fill-gaps' heatmaps
  EXPECT_EQ(count_of(dom, "data-ready=\"1\""), 2u) << what;
}

}  // namespace

TEST(HtmlReportBrowser, RendersWithoutErrorsAndTheSingleFileStandsAlone) {
  const std::string browser = chromium();
  if (browser.empty()) GTEST_SKIP() << "chromium absent (scripts/install-deps.sh installs it): the browser check is skipped";
  const Built& b = built();
  const std::string scratch = temp_dir("html_report_browser");
  const std::string shot = scratch + "/shot.png";
  // The single file, alone in its folder, is rendered in the same start of the browser.
  const std::string alone = scratch + "/alone";
  fs::create_directories(alone);
  const auto run = run_cli("report " + b.runs + " --single-file --out " + alone + "/one.html", scratch);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const Rendered r = render(browser, {fs::absolute(b.page).string(), alone + "/one.html"}, scratch, shot);
  ASSERT_EQ(r.doms.size(), 2u);
  const std::string& folder = r.doms[0];
  expect_clean(folder, "folder report");
  expect_clean(r.doms[1], "single file");
  EXPECT_EQ(std::distance(fs::directory_iterator(alone), fs::directory_iterator()), 1);
  // Chromium's log of both pages: no script error, no file that did not load, no console message.
  EXPECT_EQ(r.log.find("Uncaught"), std::string::npos) << r.log;
  EXPECT_EQ(r.log.find("Failed to load resource"), std::string::npos) << r.log;
  // "CONSOLE": Chromium writes ":CONSOLE(line)" or ":CONSOLE:line" depending on its version.
  EXPECT_EQ(r.log.find("CONSOLE"), std::string::npos) << r.log;
  const auto images = all_matches(folder, "data-images=\"([0-9]+)\"");
  ASSERT_EQ(images.size(), 1u);
  EXPECT_EQ(std::stoul(images[0]), 2u);  // the two heatmaps
  // The script made the overlays: a clickable marker per waypoint and hole of the audit, per
  // waypoint of the fill-gaps plan and per hole its map's sidecar lists, and the legend
  // swatches cut out of the heatmaps.
  const auto fill_map = nlohmann::json::parse(slurp(b.runs + "/2-fill-gaps/coverage.map.json"));
  EXPECT_EQ(count_of(folder, "class=\"mv-marker mv-hole\""), b.coverage["holes"].size() + fill_map["holes"].size());
  EXPECT_EQ(count_of(folder, "class=\"mv-marker mv-unsafe\""), b.coverage["unsafe_legs"].get<std::size_t>());
  EXPECT_EQ(count_of(folder, "class=\"mv-marker mv-added\""), b.fill["added"].get<std::size_t>());
  EXPECT_EQ(count_of(folder, "<canvas"), count_of(folder, "class=\"swatch\""));
  EXPECT_GT(count_of(folder, "<canvas"), 10u);
  // The rendered DOM keeps the plots: one bar per waypoint.
  EXPECT_EQ(count_of(html_plot(folder, "waypoints-unique"), "class=\"bar"), b.coverage["waypoints"].size());
  // The 1400 px screenshot (the folder report) is not blank: a good share of it differs from the
  // white page, and part of that is the heatmap's colours (saturated pixels), not only text.
  const cv::Mat img = cv::imread(shot);
  ASSERT_FALSE(img.empty()) << "no screenshot";
  EXPECT_EQ(img.cols, 1400);
  std::size_t ink = 0, colour = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      const int lo = std::min({p[0], p[1], p[2]}), hi = std::max({p[0], p[1], p[2]});
      ink += lo < 235;
      colour += hi - lo > 60;
    }
  const double pixels = double(img.total());
  EXPECT_GT(double(ink) / pixels, 0.15) << ink;
  EXPECT_GT(double(colour) / pixels, 0.05) << colour;
}
