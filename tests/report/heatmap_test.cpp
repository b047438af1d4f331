#include "vantage/report/heatmap.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

// The renderer's private header: it tells where the map and the legend swatches were drawn.
#include "../../src/report/heatmap_render.hpp"
#include "vantage/core/error.hpp"

using namespace vantage;
using namespace vantage::report;
namespace fs = std::filesystem;
using coverage::CellState;

namespace {

constexpr int kNx = 50, kNy = 30;

/// 50 x 30 cells of 2 m: a strip of outside cells on the west edge, a no-surface block, and
/// target cells whose count grows eastwards in bands 0 … 5, i.e. count = min(5, i / 8).
/// Cell (44, kNy-1) on the north edge is never seen, to tell north from south.
struct Scene {
  coverage::Target target;
  std::vector<std::uint32_t> count;

  Scene() {
    coverage::Target& t = target;
    t.x0 = 1000.0;
    t.y0 = 2000.0;
    t.resolution_m = 2.0;
    t.nx = kNx;
    t.ny = kNy;
    t.cell_state.assign(kNx * kNy, CellState::kTarget);
    t.cell_sample.assign(kNx * kNy, -1);
    for (int j = 0; j < kNy; ++j)
      for (int i = 0; i < kNx; ++i) {
        const int c = j * kNx + i;
        if (i < 3) {
          t.cell_state[c] = CellState::kOutside;
          continue;
        }
        if (i >= 10 && i < 15 && j >= 5 && j < 10) {
          t.cell_state[c] = CellState::kNoSurface;
          continue;
        }
        const Vec2 p = t.cell_centre(i, j);
        t.cell_sample[c] = static_cast<std::int32_t>(t.x.size());
        t.x.push_back(p.x());
        t.y.push_back(p.y());
        t.z.push_back(0.0);
        t.nx_.push_back(0.f);
        t.ny_.push_back(0.f);
        t.nz_.push_back(1.f);
        t.area_m2.push_back(4.f);
        t.cell.push_back(c);
        count.push_back(i == 44 && j == kNy - 1 ? 0u : static_cast<std::uint32_t>(std::min(5, i / 8)));
      }
  }

  std::uint32_t& count_at(int i, int j) { return count[std::size_t(target.cell_sample[j * kNx + i])]; }

  HeatmapInput input() const {
    HeatmapInput in;
    in.target = &target;
    in.count = count;
    in.title = "test scene — coverage 80.0 %";
    return in;
  }
};

/// Canvas pixel at the centre of raster cell (i, j), from the map rectangle alone (north up).
cv::Point cell_pixel(const detail::HeatmapLayout& l, int i, int j) {
  return {l.map.x + int((i + 0.5) * l.map.width / kNx), l.map.y + int((kNy - 1 - j + 0.5) * l.map.height / kNy)};
}

cv::Vec3b swatch_colour(const cv::Mat& img, const detail::LegendRow* row) {
  EXPECT_NE(row, nullptr);
  if (!row) return {};
  return img.at<cv::Vec3b>(row->swatch.y + row->swatch.height / 2, row->swatch.x + row->swatch.width / 2);
}

/// A directory of its own per test, removed at the end.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name)
      : path(fs::temp_directory_path() / ("vantage_heatmap_" + std::to_string(::getpid()) + "_" + name)) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

}  // namespace

namespace {
/// The scene written to a PNG once and read back, shared by the tests that look at the file
/// (PNG encoding is most of a test's time).
struct WrittenScene {
  Scene scene;
  TempDir dir{"file"};
  std::string file = (dir.path / "coverage.png").string();
  cv::Mat image;  ///< as read back
  detail::RenderedHeatmap rendered = detail::render_heatmap(scene.input());

  WrittenScene() {
    write_coverage_heatmap(file, scene.input());
    image = cv::imread(file, cv::IMREAD_COLOR);
  }
};

const WrittenScene& written_scene() {
  static const WrittenScene w;
  return w;
}
}  // namespace

TEST(Heatmap, WritesPngWithTheAskedLongSide) {
  const WrittenScene& w = written_scene();
  ASSERT_FALSE(w.image.empty());
  EXPECT_GE(std::max(w.image.cols, w.image.rows), 1000);
  EXPECT_EQ(w.rendered.layout.map.width, 1400);  // the default long side
  EXPECT_EQ(w.rendered.layout.map.height, 840);  // aspect of 50 x 30 cells kept
  ASSERT_EQ(w.image.size(), w.rendered.image.size());
  EXPECT_EQ(cv::norm(w.image, w.rendered.image, cv::NORM_INF), 0.0);  // the file is what was rendered

  HeatmapInput in = w.scene.input();
  in.long_side_px = 1000;
  EXPECT_EQ(detail::render_heatmap(in).layout.map.width, 1000);
  in.long_side_px = 600;  // too small to read
  EXPECT_THROW(detail::render_heatmap(in), Error);
}

TEST(Heatmap, NeverSeenCellHasTheNeverSeenColour) {
  const WrittenScene& w = written_scene();
  const detail::HeatmapLayout& l = w.rendered.layout;
  const cv::Vec3b at_cell = w.image.at<cv::Vec3b>(cell_pixel(l, 5, 15));
  EXPECT_EQ(at_cell, detail::never_seen_colour());
  EXPECT_EQ(at_cell, swatch_colour(w.image, l.find(detail::LegendSymbol::kNeverSeen)));
  EXPECT_EQ(w.image.at<cv::Vec3b>(cell_pixel(l, 1, 15)), detail::outside_colour());
  EXPECT_NE(l.find(detail::LegendSymbol::kNoSurface), nullptr);
}

TEST(Heatmap, CountCellHasItsLegendColour) {
  const WrittenScene& w = written_scene();
  const detail::HeatmapLayout& l = w.rendered.layout;
  const cv::Vec3b three = w.image.at<cv::Vec3b>(cell_pixel(l, 28, 15));  // i / 8 = 3
  EXPECT_EQ(three, swatch_colour(w.image, l.find(detail::LegendSymbol::kCount, 3)));
  EXPECT_EQ(three, detail::count_colour(3));
  EXPECT_NE(three, swatch_colour(w.image, l.find(detail::LegendSymbol::kCount, 2)));
  EXPECT_NE(three, swatch_colour(w.image, l.find(detail::LegendSymbol::kCount, 4)));
  // Bins 1 … 5 and nothing above: the bar stops at the largest count.
  EXPECT_NE(l.find(detail::LegendSymbol::kCount, 5), nullptr);
  EXPECT_EQ(l.find(detail::LegendSymbol::kCount, 6), nullptr);
  EXPECT_EQ(l.find(detail::LegendSymbol::kCount, 3)->text, "seen by 3 cameras");
  EXPECT_EQ(l.find(detail::LegendSymbol::kCount, 1)->text, "seen by 1 camera");
}

TEST(Heatmap, MapIsNorthUp) {
  const Scene s;
  HeatmapInput in = s.input();
  in.long_side_px = 1000;
  const detail::RenderedHeatmap r = detail::render_heatmap(in);
  const cv::Point north = cell_pixel(r.layout, 44, kNy - 1);
  EXPECT_LT(north.y, r.layout.map.y + r.layout.map.height / kNy);  // top row of the map
  EXPECT_EQ(r.image.at<cv::Vec3b>(north), detail::never_seen_colour());
  EXPECT_EQ(r.image.at<cv::Vec3b>(cell_pixel(r.layout, 44, 0)), detail::count_colour(5));
}

TEST(Heatmap, CountsAboveEightShareTheTopBin) {
  Scene s;
  s.count_at(30, 10) = 9;
  s.count_at(31, 10) = 40;
  const detail::RenderedHeatmap r = detail::render_heatmap(s.input());
  const cv::Vec3b a = r.image.at<cv::Vec3b>(cell_pixel(r.layout, 30, 10));
  EXPECT_EQ(a, r.image.at<cv::Vec3b>(cell_pixel(r.layout, 31, 10)));
  EXPECT_EQ(a, detail::count_colour(8));
  const detail::LegendRow* top = r.layout.find(detail::LegendSymbol::kCount, 8);
  ASSERT_NE(top, nullptr);
  EXPECT_EQ(top->text, "seen by 8+ cameras");
  EXPECT_EQ(r.layout.find(detail::LegendSymbol::kCount, 9), nullptr);
}

TEST(Heatmap, LeavesNoFileWhenTheDirectoryIsMissing) {
  const Scene s;
  const TempDir dir("missing");
  const std::string file = (dir.path / "no_such_dir" / "coverage.png").string();
  try {
    write_coverage_heatmap(file, s.input());
    FAIL() << "expected vantage::Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.category(), ErrorCategory::kIo);
    EXPECT_NE(std::string(e.what()).find("no_such_dir"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir.path / "no_such_dir"));
  EXPECT_TRUE(fs::is_empty(dir.path));
}

TEST(Heatmap, RejectsInputItCannotDraw) {
  Scene s;
  coverage::Target facade;  // free samples, no raster
  facade.add_sample(Vec3(0, 0, 0), Vec3(1, 0, 0), 1.0);
  HeatmapInput in = s.input();
  in.target = &facade;
  in.count = {1};
  EXPECT_THROW(detail::render_heatmap(in), Error);

  in = s.input();
  in.count.pop_back();
  EXPECT_THROW(detail::render_heatmap(in), Error);

  in = s.input();
  in.hillshade = std::vector<float>(10, 0.5f);
  EXPECT_THROW(detail::render_heatmap(in), Error);

  in = s.input();
  s.target.cell_state.pop_back();
  EXPECT_THROW(detail::render_heatmap(in), Error);

  const TempDir dir("jpg");
  EXPECT_THROW(write_coverage_heatmap((dir.path / "coverage.jpg").string(), s.input()), Error);
  EXPECT_TRUE(fs::is_empty(dir.path));
}

TEST(Heatmap, HundredsOfWaypointsGetThinnedLabels) {
  const Scene s;
  HeatmapInput in = s.input();
  // A lawnmower of 40 x 15 = 600 waypoints, 2.5 m apart: far too dense to number each one.
  for (int row = 0; row < 15; ++row)
    for (int k = 0; k < 40; ++k) {
      const int col = row % 2 == 0 ? k : 39 - k;
      in.waypoints.push_back(Vec3(1000.0 + 1.25 + col * 2.5, 2000.0 + 2.0 + row * 4.0, 50.0));
    }
  in.draw_path = true;
  const detail::RenderedHeatmap r = detail::render_heatmap(in);
  const detail::HeatmapLayout& l = r.layout;
  EXPECT_GT(l.label_stride, 1);
  EXPECT_GT(l.label_boxes.size(), 20u);
  for (std::size_t a = 0; a < l.label_boxes.size(); ++a)
    for (std::size_t b = a + 1; b < l.label_boxes.size(); ++b)
      EXPECT_TRUE((l.label_boxes[a] & l.label_boxes[b]).empty()) << a << " overlaps " << b;
  const detail::LegendRow* wp = l.find(detail::LegendSymbol::kWaypoint);
  ASSERT_NE(wp, nullptr);
  EXPECT_NE(wp->text.find("every " + std::to_string(l.label_stride)), std::string::npos) << wp->text;
}

TEST(Heatmap, HillshadeDarkensButKeepsHue) {
  const Scene s;
  HeatmapInput in = s.input();
  in.hillshade = std::vector<float>(kNx * kNy, 0.3f);
  const detail::RenderedHeatmap r = detail::render_heatmap(in);
  const cv::Vec3b shaded = r.image.at<cv::Vec3b>(cell_pixel(r.layout, 28, 15));
  const cv::Vec3b plain = detail::count_colour(3);
  for (int k = 0; k < 3; ++k) {
    EXPECT_LT(shaded[k], plain[k] + 1);
    EXPECT_NEAR(shaded[k], plain[k] * (0.55 + 0.45 * 0.3), 1.0);
  }
  EXPECT_NE(r.layout.find(detail::LegendSymbol::kCount, 3), nullptr);
}

TEST(Heatmap, TitleTypographyBecomesAscii) {
  EXPECT_EQ(detail::hershey_text("city_small — coverage 93.4 %"), "city_small - coverage 93.4 %");
  EXPECT_EQ(detail::hershey_text("GSD ≤ 2 cm · 30°"), "GSD <= 2 cm . 30 deg");
  EXPECT_EQ(detail::hershey_text("bad \xff byte"), "bad ? byte");
}

// A map with every overlay. VANTAGE_HEATMAP_DEMO=/path/demo.png also writes it, to look at.
TEST(Heatmap, DrawsAllOverlays) {
  Scene s;
  for (int j = 0; j < kNy; ++j)
    for (int i = 20; i < kNx; ++i)
      if (s.target.cell_sample[j * kNx + i] >= 0) s.count_at(i, j) += std::uint32_t((i * 7 + j * 3) % 5);
  HeatmapInput in = s.input();
  in.hillshade = std::vector<float>(kNx * kNy);
  for (int j = 0; j < kNy; ++j)
    for (int i = 0; i < kNx; ++i)  // a ridge running north-east: slopes lit from the north-west
      (*in.hillshade)[std::size_t(j * kNx + i)] = float(0.7 + 0.3 * std::sin(0.25 * (i + j)));
  for (int row = 0; row < 12; ++row)
    for (int k = 0; k < 20; ++k) {
      const int col = row % 2 == 0 ? k : 19 - k;
      in.waypoints.push_back(Vec3(1003.0 + col * 5.0, 2003.0 + row * 5.0, 60.0));
    }
  in.draw_path = true;
  in.warnings = {{Vec2(1030.0, 2030.0), "leg 17: clearance 3.2 m"}, {Vec2(1080.0, 2050.0), "hole 2"}};
  if (const char* demo = std::getenv("VANTAGE_HEATMAP_DEMO")) write_coverage_heatmap(demo, in);
  const detail::RenderedHeatmap r = detail::render_heatmap(in);
  const detail::HeatmapLayout& l = r.layout;
  ASSERT_NE(l.find(detail::LegendSymbol::kPath), nullptr);
  ASSERT_NE(l.find(detail::LegendSymbol::kWarning), nullptr);
  EXPECT_EQ(l.label_stride, 2);  // 240 waypoints on a 50 x 30 cell map: every other one numbered
  // Two warning labels and about 120 numbers; the first waypoint's dot is white at its centre.
  EXPECT_GE(l.label_boxes.size(), 2u + 110u);
  const cv::Point first(l.map.x + int(3.0 / 100.0 * l.map.width),
                        l.map.y + l.map.height - int(3.0 / 60.0 * l.map.height));
  EXPECT_EQ(r.image.at<cv::Vec3b>(first - cv::Point(0, 1)), cv::Vec3b(255, 255, 255));
}
