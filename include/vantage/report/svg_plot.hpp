#pragma once
/// Small inline-SVG charts for the HTML report: bar charts (histograms, per-waypoint areas) and
/// line/point charts (profiles over distance, coverage over altitude). Pure text output: no
/// fonts, scripts or files; every element carries a class and its numbers as data attributes so
/// that a test (or a script) can read them back. Thread-safe (no state).
#include <string>
#include <vector>

namespace vantage::report {

/// An axis from `lo` to `hi` with ticks every `step` (1, 2 or 5 × 10^k).
struct AxisRange {
  double lo = 0.0, hi = 1.0, step = 0.2;
};

/// The smallest "nice" range holding [lo, hi] with at most `max_ticks` intervals (≥ 2).
/// lo == hi (or a non-finite bound) widens to a unit range around the value. O(1).
AxisRange nice_axis(double lo, double hi, int max_ticks = 6);

/// The colour of series `k` (colour-blind safe, Okabe–Ito; repeats after 7), "#rrggbb": the charts'
/// lines, and a fleet's aircraft in the 3D view.
const char* series_colour(std::size_t k);

/// Text safe inside SVG/HTML elements and double-quoted attributes (& < > " ' escaped).
std::string xml_escape(const std::string& text);

/// One bar. `inner` (when ≥ 0) is drawn as a darker bar inside this one from the baseline
/// (e.g. a waypoint's unique area inside its seen area).
struct SvgBar {
  std::string label;  ///< under the bar (thinned out when crowded), and in the tooltip
  double value = 0.0;
  double inner = -1.0;  ///< < 0: none
  bool marked = false;  ///< drawn in the warning colour (e.g. the waypoints that add least)
  std::string tooltip;  ///< <title> of the bar; default "label: value"
};

/// Size and labels of a chart, pixels.
struct SvgChart {
  std::string title;
  std::string x_label, y_label;
  int width_px = 640, height_px = 260;
  std::string value_format = "{:.4g}";  ///< fmt spec for tick labels and tooltips
  bool y_from_zero = false;             ///< line charts: the y axis starts at 0 (speeds, areas)
};

/// A bar chart in the given order: one <rect class="bar" data-value=…> per bar (plus
/// <rect class="bar-inner"> for bars with `inner`), y from 0 (or the lowest negative value) to a
/// nice maximum. An empty list gives a chart with the note "no data". O(bars).
std::string svg_bar_chart(const std::vector<SvgBar>& bars, const SvgChart& chart);

/// One series of a line chart; x and y have the same length (pairs with a non-finite value are
/// gaps in the line, and are not drawn as points).
struct SvgSeries {
  std::string name;  ///< in the legend
  std::vector<double> x, y;
  bool points = false;                ///< a <circle class="point"> per finite pair (else a line only)
  bool line = true;                   ///< a <polyline class="series"> through the pairs
  std::vector<std::string> tooltips;  ///< optional, one per pair, for the points
};

/// A line/point chart: axes over the union of the series' finite values (nice ranges), one
/// <polyline class="series" data-series=…> per drawn line, one <circle class="point"> per point,
/// a legend when there is more than one series. Throws vantage::Error (kUsage) when a series'
/// x and y differ in length. O(pairs).
std::string svg_line_chart(const std::vector<SvgSeries>& series, const SvgChart& chart);

}  // namespace vantage::report
