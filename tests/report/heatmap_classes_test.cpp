// The surface under the map (hillshade of a box on a plane) and the switch away from a legend
// class that holds everything.
#include <opencv2/core.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "../../src/report/heatmap_classes.hpp"
#include "../../src/report/heatmap_render.hpp"
#include "support/scenes.hpp"
#include "vantage/coverage/sampling.hpp"
#include "vantage/report/georaster.hpp"
#include "vantage/scene/scene.hpp"

using namespace vantage;
using namespace vantage::report;
using coverage::CellState;

namespace {

/// nx × ny target cells of 1 m on z = 0, every one a sample, counts from `count_of(i, j)`.
struct Grid {
  coverage::Target target;
  std::vector<std::uint32_t> count;

  template <class CountOf>
  Grid(int nx, int ny, CountOf count_of) {
    coverage::Target& t = target;
    t.resolution_m = 1.0;
    t.nx = nx, t.ny = ny;
    t.cell_state.assign(std::size_t(nx * ny), CellState::kTarget);
    t.cell_sample.assign(std::size_t(nx * ny), -1);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const Vec2 p = t.cell_centre(i, j);
        t.cell_sample[std::size_t(j * nx + i)] = std::int32_t(t.size());
        t.add_sample({p.x(), p.y(), 0.0}, Vec3::UnitZ(), 1.0);
        t.cell.back() = j * nx + i;
        count.push_back(count_of(i, j));
      }
  }

  HeatmapInput input() const {
    HeatmapInput in;
    in.target = &target;
    in.count = count;
    return in;
  }
};

cv::Point cell_pixel(const detail::HeatmapLayout& l, const coverage::Target& t, int i, int j) {
  return {l.map.x + int((i + 0.5) * l.map.width / t.nx), l.map.y + int((t.ny - 1 - j + 0.5) * l.map.height / t.ny)};
}

// The legend's share column ("12.3 %") as a number; "<0.1 %" counts as 0.05.
double share_of(const detail::LegendRow& r) {
  if (r.value.rfind("<", 0) == 0) return 0.05;
  return std::atof(r.value.c_str());
}

double seen_shares_sum(const detail::HeatmapLayout& l) {
  double sum = 0.0;
  for (const auto& r : l.legend)
    if (r.symbol == detail::LegendSymbol::kCount) sum += share_of(r);
  return sum;
}

}  // namespace

// A 10 m box on a plane, sampled on 1 m cells: Horn's hillshade (sun from 315°, 45° up) gives
// flat cells cos 45°, the cells on the box's west and north edges (gradient 5 towards the sun's
// side) (2.5 + cos 45°) / √26, and those on its east and south edges none; the map multiplies the
// cell colours by 0.55 + 0.45 · shade.
TEST(HeatmapSurface, HillshadeOfABoxOnAPlaneShadesItsSidesAsTheFormulaSays) {
  geometry::TriangleMesh m = vantage::testing::plane_mesh(0.0, 0.0, 60.0);
  vantage::testing::add_box(m, {20.0, 20.0, 0.0}, {40.0, 40.0, 10.0});
  scene::Scene sc;
  sc.add_mesh(std::move(m));
  sc.commit();
  coverage::SamplingOptions so;
  so.resolution_m = 1.0;
  const coverage::Target t = coverage::build_raster_target(sc, so);
  ASSERT_EQ(t.nx, 60);
  ASSERT_EQ(t.ny, 60);
  const std::vector<float> shade = hillshade(t);
  const double flat = std::sqrt(0.5), lit = (2.5 + std::sqrt(0.5)) / std::sqrt(26.0);
  auto at = [&](int i, int j) { return double(shade[std::size_t(j * t.nx + i)]); };
  EXPECT_NEAR(at(5, 5), flat, 1e-6);    // ground
  EXPECT_NEAR(at(30, 30), flat, 1e-6);  // roof
  EXPECT_NEAR(at(20, 30), lit, 1e-6);   // west edge of the roof, facing the sun's side
  EXPECT_NEAR(at(30, 39), lit, 1e-6);   // north edge
  EXPECT_NEAR(at(39, 30), 0.0, 1e-6);   // east edge: away from the sun
  EXPECT_NEAR(at(30, 20), 0.0, 1e-6);   // south edge
  EXPECT_NEAR(at(19, 30), lit, 1e-6);   // the ground cell at the wall's foot sees the same step

  HeatmapInput in;
  in.target = &t;
  in.count.assign(t.size(), 3);
  in.hillshade = shade;
  const detail::RenderedHeatmap r = detail::render_heatmap(in);
  const cv::Vec3b base = detail::count_colour(3);
  auto expected = [&](double s) {
    cv::Vec3b v;
    for (int k = 0; k < 3; ++k) v[k] = cv::saturate_cast<std::uint8_t>(base[k] * (0.55 + 0.45 * s));
    return v;
  };
  EXPECT_EQ(r.image.at<cv::Vec3b>(cell_pixel(r.layout, t, 5, 5)), expected(flat));
  EXPECT_EQ(r.image.at<cv::Vec3b>(cell_pixel(r.layout, t, 20, 30)), expected(lit));
  EXPECT_EQ(r.image.at<cv::Vec3b>(cell_pixel(r.layout, t, 39, 30)), expected(0.0));
  // The sun side and the shadow side differ by the formula's 0.45 · lit of the colour.
  const cv::Vec3b sun = r.image.at<cv::Vec3b>(cell_pixel(r.layout, t, 30, 39));
  const cv::Vec3b dark = r.image.at<cv::Vec3b>(cell_pixel(r.layout, t, 30, 20));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(double(sun[k]) - double(dark[k]), base[k] * 0.45 * lit, 1.0);
  EXPECT_NE(r.layout.find(detail::LegendSymbol::kCount, 3), nullptr);  // one class but nothing splits it: kept
}

// Everything seen 8 to 40 times (and a twentieth never): "8+" would hold 95 % — the counts go
// into doubling bins, which split them, and the legend says so; the seen shares still add up to
// the coverage.
TEST(HeatmapClasses, EverywhereSeenEightTimesOrMoreSwitchesToDoublingBins) {
  const Grid g(40, 20, [](int i, int j) { return j == 0 ? 0u : std::uint32_t(8 + i); });  // 8 … 47
  const HeatmapInput in = g.input();
  const auto classes = detail::split_dominant_class(in);
  ASSERT_TRUE(classes.has_value());
  EXPECT_EQ(classes->quantity, detail::MapQuantity::kCountDoubling);
  const detail::RenderedHeatmap r = detail::render_heatmap(in);
  const detail::HeatmapLayout& l = r.layout;
  EXPECT_EQ(l.legend.front().text, "Coverage (doubling bins)");
  EXPECT_EQ(l.legend[1].text, "'seen by 8+ cameras' held 95.0 % of the target:");
  ASSERT_NE(l.find(detail::LegendSymbol::kCount, 4), nullptr);
  EXPECT_EQ(l.find(detail::LegendSymbol::kCount, 4)->text, "seen by 8-15 cameras");
  EXPECT_EQ(l.find(detail::LegendSymbol::kCount, 5)->text, "seen by 16-31 cameras");
  EXPECT_EQ(l.find(detail::LegendSymbol::kCount, 6)->text, "seen by 32-63 cameras");
  EXPECT_EQ(l.find(detail::LegendSymbol::kCount, 7), nullptr);
  // 8 … 15: i = 0 … 7, 16 … 31: i = 8 … 23, 32 … 47: i = 24 … 39; 19 of 20 rows seen.
  EXPECT_EQ(l.find(detail::LegendSymbol::kCount, 4)->value, "19.0 %");
  EXPECT_EQ(l.find(detail::LegendSymbol::kCount, 5)->value, "38.0 %");
  EXPECT_EQ(l.find(detail::LegendSymbol::kCount, 6)->value, "38.0 %");
  EXPECT_EQ(l.find(detail::LegendSymbol::kNeverSeen)->value, "5.0 %");
  EXPECT_NEAR(seen_shares_sum(l), 95.0, 1e-9);
  // Cells are painted in their bin's colour.
  EXPECT_EQ(r.image.at<cv::Vec3b>(cell_pixel(l, g.target, 3, 10)), detail::count_colour(4));
  EXPECT_EQ(r.image.at<cv::Vec3b>(cell_pixel(l, g.target, 30, 10)), detail::count_colour(6));
  EXPECT_EQ(r.image.at<cv::Vec3b>(cell_pixel(l, g.target, 30, 0)), detail::never_seen_colour());
}

// Counts 0 … 5 in equal bands: no class near 90 %, the standard legend stays.
TEST(HeatmapClasses, MixedCountsKeepTheStandardLegend) {
  const Grid g(60, 10, [](int i, int) { return std::uint32_t(i / 10); });
  EXPECT_FALSE(detail::split_dominant_class(g.input()).has_value());
  const detail::RenderedHeatmap r = detail::render_heatmap(g.input());
  EXPECT_EQ(r.layout.legend.front().text, "Coverage");
  EXPECT_EQ(r.layout.find(detail::LegendSymbol::kCount, 3)->text, "seen by 3 cameras");
  EXPECT_NEAR(seen_shares_sum(r.layout), 100.0 * 50 / 60, 5 * 0.05);  // five shares, each rounded to 0.1 %
}

// Everything seen by exactly 3 cameras: nothing in the counts varies. With a GSD per sample the
// map shows it in quantile bins; without, the legend stays as it is.
TEST(HeatmapClasses, OneCountEverywhereSwitchesToGsdWhenGiven) {
  const Grid g(50, 10, [](int, int) { return 3u; });
  HeatmapInput in = g.input();
  EXPECT_FALSE(detail::split_dominant_class(in).has_value());
  for (std::size_t s = 0; s < g.target.size(); ++s) in.gsd_cm.push_back(float(1.0 + 0.02 * double(s % 50)));  // 1.00 … 1.98
  const auto classes = detail::split_dominant_class(in);
  ASSERT_TRUE(classes.has_value());
  EXPECT_EQ(classes->quantity, detail::MapQuantity::kGsd);
  const detail::RenderedHeatmap r = detail::render_heatmap(in);
  const detail::HeatmapLayout& l = r.layout;
  EXPECT_EQ(l.legend.front().text, "Best GSD (cm/px)");
  EXPECT_EQ(l.legend[2].text, "colours show the best GSD instead");
  // Sextiles of 1.00 … 1.98 by 0.02: 1.16, 1.32, 1.50, 1.66, 1.82 (sample 8, 16, 25, 33, 41 of 50).
  EXPECT_EQ(l.find(detail::LegendSymbol::kCount, 1)->text, "best GSD <= 1.2 cm");
  EXPECT_EQ(l.find(detail::LegendSymbol::kCount, 6)->text, "best GSD > 1.8 cm");
  EXPECT_NEAR(seen_shares_sum(l), 100.0, 1e-9);
  EXPECT_EQ(r.image.at<cv::Vec3b>(cell_pixel(l, g.target, 0, 5)), detail::count_colour(1));   // 1.00 cm
  EXPECT_EQ(r.image.at<cv::Vec3b>(cell_pixel(l, g.target, 49, 5)), detail::count_colour(6));  // 1.98 cm
}

// A tiled audit's reduced map: the legend's shares come from the full raster's histogram, which
// the doubling bins re-bin.
TEST(HeatmapClasses, ReducedMapRebinsTheFullHistogram) {
  const Grid g(10, 10, [](int i, int) { return std::uint32_t(9 + i); });
  HeatmapInput in = g.input();
  in.full_count_histogram.assign(41, 0);
  in.full_count_histogram[0] = 100;   // never seen
  in.full_count_histogram[9] = 300;   // 8-15
  in.full_count_histogram[20] = 400;  // 16-31
  in.full_count_histogram[40] = 200;  // 32-63, above anything the reduced map shows
  in.full_resolution_m = 0.5, in.full_nx = 20, in.full_ny = 50;
  const detail::RenderedHeatmap r = detail::render_heatmap(in);
  const detail::HeatmapLayout& l = r.layout;
  EXPECT_EQ(l.find(detail::LegendSymbol::kCount, 4)->value, "30.0 %");
  EXPECT_EQ(l.find(detail::LegendSymbol::kCount, 5)->value, "40.0 %");
  EXPECT_EQ(l.find(detail::LegendSymbol::kCount, 6)->value, "20.0 %");
  EXPECT_EQ(l.find(detail::LegendSymbol::kNeverSeen)->value, "10.0 %");
  EXPECT_NEAR(seen_shares_sum(l), 90.0, 1e-9);
}

TEST(HeatmapClasses, DoublingBins) {
  EXPECT_EQ(detail::doubling_bin(0), 0u);
  EXPECT_EQ(detail::doubling_bin(1), 1u);
  EXPECT_EQ(detail::doubling_bin(2), 2u);
  EXPECT_EQ(detail::doubling_bin(3), 2u);
  EXPECT_EQ(detail::doubling_bin(4), 3u);
  EXPECT_EQ(detail::doubling_bin(15), 4u);
  EXPECT_EQ(detail::doubling_bin(16), 5u);
  EXPECT_EQ(detail::doubling_bin(127), 7u);
  EXPECT_EQ(detail::doubling_bin(128), 8u);
  EXPECT_EQ(detail::doubling_bin(100000), 8u);
}
