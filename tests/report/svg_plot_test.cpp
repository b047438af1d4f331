// The report's SVG charts and the small helpers behind the HTML report (base64, area
// histograms), against closed-form answers and published test vectors.
#include "vantage/report/svg_plot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <string>
#include <vector>

#include "../../src/report/area_histogram.hpp"
#include "../../src/report/html_page.hpp"
#include "vantage/core/error.hpp"

using namespace vantage::report;

namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = 0; (p = text.find(what, p)) != std::string::npos; p += what.size()) ++n;
  return n;
}

// Every value of attribute `name` in order.
std::vector<double> attributes(const std::string& svg, const std::string& element_class, const std::string& name) {
  std::vector<double> out;
  const std::regex re("class=\"" + element_class + "[^\"]*\"[^>]*? " + name + "=\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), re); it != std::sregex_iterator(); ++it)
    out.push_back(std::stod((*it)[1]));
  return out;
}

}  // namespace

TEST(SvgPlot, NiceAxisHoldsTheRangeInRoundSteps) {
  const AxisRange a = nice_axis(0.0, 97.0, 6);
  EXPECT_DOUBLE_EQ(a.lo, 0.0);
  EXPECT_DOUBLE_EQ(a.hi, 100.0);
  EXPECT_DOUBLE_EQ(a.step, 20.0);
  const AxisRange b = nice_axis(145.3, 174.0, 6);  // the optimize plot's heights
  EXPECT_DOUBLE_EQ(b.lo, 145.0);
  EXPECT_DOUBLE_EQ(b.hi, 175.0);
  EXPECT_DOUBLE_EQ(b.step, 5.0);
  const AxisRange c = nice_axis(-0.013, 0.0071, 4);
  EXPECT_LE(c.lo, -0.013);
  EXPECT_GE(c.hi, 0.0071);
  EXPECT_LE(std::lround((c.hi - c.lo) / c.step), 4);
  // A single value widens to a unit range around it; non-finite bounds to one around 0.
  const AxisRange d = nice_axis(3.0, 3.0);
  EXPECT_LT(d.lo, 3.0);
  EXPECT_GT(d.hi, 3.0);
  const AxisRange e = nice_axis(NAN, 1.0);
  EXPECT_LE(e.lo, 0.0);
  EXPECT_GE(e.hi, 0.0);
}

TEST(SvgPlot, BarChartDrawsOneBarPerValueWithHeightsInProportion) {
  std::vector<SvgBar> bars;
  for (int k = 0; k < 7; ++k) bars.push_back({std::to_string(k), 10.0 * (k + 1), -1.0, k == 6, ""});
  bars[2].inner = 5.0;
  SvgChart c;
  c.width_px = 600;
  c.height_px = 300;
  const std::string svg = svg_bar_chart(bars, c);
  EXPECT_EQ(count(svg, "class=\"bar"), 8u);  // 7 bars + 1 inner bar
  EXPECT_EQ(count(svg, "class=\"bar marked\""), 1u);
  EXPECT_EQ(count(svg, "class=\"bar-inner\""), 1u);
  const auto values = attributes(svg, "bar", "data-value");
  ASSERT_EQ(values.size(), 8u);  // the inner bar's data-value comes right after its bar
  EXPECT_DOUBLE_EQ(values[0], 10.0);
  EXPECT_DOUBLE_EQ(values[8 - 1], 70.0);
  // Axis 0 … 80 (nice_axis of 0 … 70): a bar's height is value / 80 of the plot height.
  const auto heights = attributes(svg, "bar", "height");
  ASSERT_GE(heights.size(), 2u);
  EXPECT_NEAR(heights[1] / heights[0], 2.0, 0.02);
  const double plot_h = 300 - 26 - 46;
  EXPECT_NEAR(heights[0], 10.0 / 80.0 * plot_h, 0.1);
  EXPECT_NE(svg.find(">80</text>"), std::string::npos);  // top tick label
  EXPECT_EQ(svg.find(">90</text>"), std::string::npos);
}

TEST(SvgPlot, TextIsEscaped) {
  SvgChart c;
  c.title = "a <script>alert('x')</script> & \"b\"";
  const std::string svg = svg_bar_chart({{"<w>", 1.0, -1.0, false, ""}}, c);
  EXPECT_EQ(svg.find("<script"), std::string::npos);
  EXPECT_NE(svg.find("a &lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt; &amp; &quot;b&quot;"), std::string::npos);
  EXPECT_NE(svg.find("data-label=\"&lt;w&gt;\""), std::string::npos);
  EXPECT_EQ(xml_escape("x<y&z>\"'"), "x&lt;y&amp;z&gt;&quot;&#39;");
}

TEST(SvgPlot, EmptyBarChartSaysSo) {
  const std::string svg = svg_bar_chart({}, SvgChart{});
  EXPECT_EQ(count(svg, "class=\"bar"), 0u);
  EXPECT_NE(svg.find("no data"), std::string::npos);
}

TEST(SvgPlot, LineChartPointsAndGaps) {
  SvgSeries s{"z", {0, 1, 2, 3, 4}, {10, 20, NAN, 40, 50}, true, true, {}};
  SvgSeries t{"v", {0, 4}, {5, 5}, false, true, {}};
  SvgChart c;
  const std::string svg = svg_line_chart({s, t}, c);
  // The NaN splits series z into two polylines; series v is one.
  EXPECT_EQ(count(svg, "class=\"series\" data-series=\"z\""), 2u);
  EXPECT_EQ(count(svg, "class=\"series\" data-series=\"v\""), 1u);
  EXPECT_EQ(count(svg, "class=\"point\""), 4u);
  const auto ys = attributes(svg, "point", "data-y");
  EXPECT_EQ(ys, (std::vector<double>{10, 20, 40, 50}));
  // Axes hold all finite values: y 0 … 50, x 0 … 4; the point (4, 50) sits at the top right corner.
  const auto cx = attributes(svg, "point", "cx"), cy = attributes(svg, "point", "cy");
  EXPECT_NEAR(cx.back(), 640 - 14, 0.1);
  EXPECT_NEAR(cy.back(), 26, 0.1);
  EXPECT_EQ(count(svg, "class=\"legend\""), 2u);
  EXPECT_THROW(svg_line_chart({SvgSeries{"bad", {1, 2}, {1}, true, true, {}}}, c), vantage::Error);
  // A constant speed of 18 m/s: its own range would be 17.5 … 18.5; from zero it is 0 … 20.
  SvgChart z;
  z.y_from_zero = true;
  const std::string speed = svg_line_chart({SvgSeries{"v", {0, 100}, {18, 18}, true, true, {}}}, z);
  EXPECT_NE(speed.find(">0</text>"), std::string::npos);
  const auto zy = attributes(speed, "point", "cy");
  ASSERT_EQ(zy.size(), 2u);
  EXPECT_NEAR(zy[0], 26 + (1.0 - 18.0 / 20.0) * (260 - 26 - 46), 0.1);
}

TEST(ReportHelpers, Base64MatchesRfc4648) {
  using vantage::report::detail::base64;
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foo"), "Zm9v");
  EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(base64(std::string("\xff\x00\x10", 3)), "/wAQ");
}

TEST(ReportHelpers, AreaHistogramSumsAreasPerRoundBin) {
  // Values 1.0 … 4.9 with areas 1 … : bins of 1 from 1 to 5.
  const std::vector<float> v = {1.0f, 1.5f, 2.0f, 3.9f, 4.9f, INFINITY};
  const std::vector<float> a = {1, 2, 4, 8, 16, 32};
  const auto h = vantage::report::detail::area_histogram(v, a, 6);
  ASSERT_EQ(h["edges"].size(), 5u);
  EXPECT_DOUBLE_EQ(h["edges"][0].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(h["edges"][4].get<double>(), 5.0);
  const std::vector<double> area = h["area_m2"].get<std::vector<double>>();
  EXPECT_EQ(area, (std::vector<double>{3, 4, 8, 16}));  // the unseen (inf) sample is left out
  EXPECT_TRUE(vantage::report::detail::area_histogram({INFINITY}, {1}, 6)["edges"].empty());
}
