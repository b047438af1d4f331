#include "vantage/report/svg_plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "vantage/core/error.hpp"

namespace vantage::report {

namespace {

// Plot area margins (pixels): room for tick labels on the left, the title above, the bar labels
// and the x-axis label below.
constexpr int kLeftPx = 62, kRightPx = 14, kTopPx = 26, kBottomPx = 46;
// Colour-blind safe series colours (Okabe–Ito), in legend order.
constexpr const char* kSeriesColours[] = {"#0072b2", "#e69f00", "#009e73", "#cc79a7", "#56b4e9", "#d55e00", "#000000"};
constexpr const char* kBarColour = "#9ecae1";
constexpr const char* kInnerColour = "#2171b5";
constexpr const char* kMarkedColour = "#d62728";

}  // namespace

const char* series_colour(std::size_t k) { return kSeriesColours[k % std::size(kSeriesColours)]; }

namespace {

std::string fmt_value(const std::string& spec, double v) { return fmt::format(fmt::runtime(spec), v); }

// A coordinate in the SVG: one decimal is far below a pixel and keeps the files small.
std::string px(double v) { return fmt::format("{:.1f}", v); }

struct Frame {
  double left, top, width, height;
  AxisRange x, y;
  double sx(double v) const { return left + (v - x.lo) / (x.hi - x.lo) * width; }
  double sy(double v) const { return top + height - (v - y.lo) / (y.hi - y.lo) * height; }
};

void open_svg(std::ostringstream& o, const SvgChart& c) {
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"plot\" width=\"" << c.width_px << "\" height=\"" << c.height_px
    << "\" viewBox=\"0 0 " << c.width_px << ' ' << c.height_px << "\" font-family=\"sans-serif\" font-size=\"11\">";
  if (!c.title.empty())
    o << "<text class=\"plot-title\" x=\"" << kLeftPx << "\" y=\"16\" font-size=\"13\" font-weight=\"bold\">"
      << xml_escape(c.title) << "</text>";
}

// Grid lines and tick labels of the y axis, the axes' labels.
void draw_y_axis(std::ostringstream& o, const Frame& f, const SvgChart& c) {
  const int ticks = int(std::lround((f.y.hi - f.y.lo) / f.y.step));
  for (int k = 0; k <= ticks; ++k) {
    const double v = f.y.lo + k * f.y.step;
    const double y = f.sy(v);
    o << "<line class=\"grid\" x1=\"" << px(f.left) << "\" x2=\"" << px(f.left + f.width) << "\" y1=\"" << px(y) << "\" y2=\""
      << px(y) << "\" stroke=\"#e4e4e4\"/>";
    o << "<text class=\"ytick\" x=\"" << px(f.left - 5) << "\" y=\"" << px(y + 4) << "\" text-anchor=\"end\">"
      << xml_escape(fmt_value(c.value_format, std::abs(v) < 1e-12 * f.y.step ? 0.0 : v)) << "</text>";
  }
  o << "<line x1=\"" << px(f.left) << "\" x2=\"" << px(f.left) << "\" y1=\"" << px(f.top) << "\" y2=\"" << px(f.top + f.height)
    << "\" stroke=\"#444\"/>";
  o << "<line x1=\"" << px(f.left) << "\" x2=\"" << px(f.left + f.width) << "\" y1=\"" << px(f.sy(std::max(f.y.lo, 0.0)))
    << "\" y2=\"" << px(f.sy(std::max(f.y.lo, 0.0))) << "\" stroke=\"#444\"/>";
  if (!c.y_label.empty())
    o << "<text class=\"ylabel\" transform=\"translate(12," << px(f.top + f.height / 2)
      << ") rotate(-90)\" text-anchor=\"middle\">" << xml_escape(c.y_label) << "</text>";
  if (!c.x_label.empty())
    o << "<text class=\"xlabel\" x=\"" << px(f.left + f.width / 2) << "\" y=\"" << c.height_px - 4 << "\" text-anchor=\"middle\">"
      << xml_escape(c.x_label) << "</text>";
}

Frame plot_frame(const SvgChart& c, AxisRange x, AxisRange y) {
  return {double(kLeftPx),
          double(kTopPx),
          double(std::max(40, c.width_px - kLeftPx - kRightPx)),
          double(std::max(40, c.height_px - kTopPx - kBottomPx)),
          x,
          y};
}

}  // namespace

AxisRange nice_axis(double lo, double hi, int max_ticks) {
  max_ticks = std::max(2, max_ticks);
  if (!std::isfinite(lo) || !std::isfinite(hi)) lo = hi = 0.0;
  if (lo > hi) std::swap(lo, hi);
  if (hi - lo <= 1e-12 * std::max(1.0, std::abs(hi))) {
    lo -= 0.5;
    hi += 0.5;
  }
  const double raw = (hi - lo) / max_ticks;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10.0 * mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    const double s = m * mag;
    // The range must fit in max_ticks steps once both ends are rounded outwards.
    if (std::ceil(hi / s - 1e-9) - std::floor(lo / s + 1e-9) <= max_ticks) {
      step = s;
      break;
    }
  }
  return {std::floor(lo / step + 1e-9) * step, std::ceil(hi / step - 1e-9) * step, step};
}

std::string xml_escape(const std::string& text) {
  std::string o;
  o.reserve(text.size());
  for (char ch : text) {
    switch (ch) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&#39;"; break;
      default: o += ch;
    }
  }
  return o;
}

std::string svg_bar_chart(const std::vector<SvgBar>& bars, const SvgChart& chart) {
  std::ostringstream o;
  open_svg(o, chart);
  double lo = 0.0, hi = 0.0;
  for (const auto& b : bars) {
    if (std::isfinite(b.value)) lo = std::min(lo, b.value), hi = std::max(hi, b.value);
    if (std::isfinite(b.inner)) hi = std::max(hi, b.inner);
  }
  const Frame f = plot_frame(chart, {0.0, double(std::max<std::size_t>(1, bars.size())), 1.0}, nice_axis(lo, hi));
  draw_y_axis(o, f, chart);
  if (bars.empty())
    o << "<text x=\"" << px(f.left + f.width / 2) << "\" y=\"" << px(f.top + f.height / 2)
      << "\" text-anchor=\"middle\" fill=\"#888\">no data</text>";
  const double slot = f.width / double(std::max<std::size_t>(1, bars.size()));
  const double gap = slot > 6.0 ? std::min(0.2 * slot, 6.0) : 0.0;
  // Label every k-th bar so that labels (about 7 px a character) do not overlap.
  std::size_t longest = 1;
  for (const auto& b : bars) longest = std::max(longest, b.label.size());
  const std::size_t stride = std::max<std::size_t>(1, std::size_t(std::ceil((7.0 * double(longest) + 4.0) / slot)));
  const double base = f.sy(std::max(f.y.lo, 0.0));
  for (std::size_t i = 0; i < bars.size(); ++i) {
    const auto& b = bars[i];
    const double x = f.left + double(i) * slot + gap / 2;
    const double v = std::isfinite(b.value) ? b.value : 0.0;
    const double top = std::min(base, f.sy(v)), h = std::abs(f.sy(v) - base);
    const std::string tip = b.tooltip.empty() ? b.label + ": " + fmt_value(chart.value_format, b.value) : b.tooltip;
    o << "<g><title>" << xml_escape(tip) << "</title><rect class=\"bar" << (b.marked ? " marked" : "") << "\" data-index=\"" << i
      << "\" data-label=\"" << xml_escape(b.label) << "\" data-value=\"" << fmt::format("{}", b.value) << "\" x=\"" << px(x)
      << "\" y=\"" << px(top) << "\" width=\"" << px(std::max(0.5, slot - gap)) << "\" height=\"" << px(h) << "\" fill=\""
      << (b.marked ? kMarkedColour : kBarColour) << "\"/>";
    if (b.inner >= 0.0 && std::isfinite(b.inner)) {
      const double it = f.sy(b.inner);
      o << "<rect class=\"bar-inner\" data-value=\"" << fmt::format("{}", b.inner) << "\" x=\"" << px(x + 0.2 * (slot - gap))
        << "\" y=\"" << px(it) << "\" width=\"" << px(std::max(0.5, 0.6 * (slot - gap))) << "\" height=\"" << px(base - it)
        << "\" fill=\"" << (b.marked ? "#7f1010" : kInnerColour) << "\"/>";
    }
    o << "</g>";
    if (i % stride == 0 || i + 1 == bars.size())
      o << "<text class=\"xtick\" x=\"" << px(x + (slot - gap) / 2) << "\" y=\"" << px(f.top + f.height + 14)
        << "\" text-anchor=\"middle\">" << xml_escape(b.label) << "</text>";
  }
  o << "</svg>";
  return o.str();
}

std::string svg_line_chart(const std::vector<SvgSeries>& series, const SvgChart& chart) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  double xlo = inf, xhi = -inf, ylo = inf, yhi = -inf;
  for (const auto& s : series) {
    if (s.x.size() != s.y.size())
      throw_usage_error("svg line chart: series '" + s.name + "' has " + std::to_string(s.x.size()) + " x and " +
                        std::to_string(s.y.size()) + " y values");
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      xlo = std::min(xlo, s.x[i]), xhi = std::max(xhi, s.x[i]);
      ylo = std::min(ylo, s.y[i]), yhi = std::max(yhi, s.y[i]);
    }
  }
  const bool any = xlo <= xhi;
  std::ostringstream o;
  open_svg(o, chart);
  const AxisRange xr = any ? nice_axis(xlo, xhi, 8) : AxisRange{};
  if (any && chart.y_from_zero) ylo = std::min(ylo, 0.0), yhi = std::max(yhi, 0.0);
  const Frame f = plot_frame(chart, xr, any ? nice_axis(ylo, yhi) : AxisRange{});
  draw_y_axis(o, f, chart);
  const int xticks = int(std::lround((f.x.hi - f.x.lo) / f.x.step));
  for (int k = 0; k <= xticks; ++k) {
    const double v = f.x.lo + k * f.x.step;
    o << "<text class=\"xtick\" x=\"" << px(f.sx(v)) << "\" y=\"" << px(f.top + f.height + 14) << "\" text-anchor=\"middle\">"
      << xml_escape(fmt_value(chart.value_format, std::abs(v) < 1e-12 * f.x.step ? 0.0 : v)) << "</text>";
  }
  if (!any)
    o << "<text x=\"" << px(f.left + f.width / 2) << "\" y=\"" << px(f.top + f.height / 2)
      << "\" text-anchor=\"middle\" fill=\"#888\">no data</text>";
  for (std::size_t si = 0; si < series.size(); ++si) {
    const auto& s = series[si];
    const char* colour = kSeriesColours[si % std::size(kSeriesColours)];
    if (s.line) {
      // A non-finite pair breaks the line: one polyline per finite run.
      std::string pts;
      auto flush = [&] {
        if (!pts.empty())
          o << "<polyline class=\"series\" data-series=\"" << xml_escape(s.name) << "\" fill=\"none\" stroke=\"" << colour
            << "\" stroke-width=\"1.6\" points=\"" << pts << "\"/>";
        pts.clear();
      };
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
          flush();
          continue;
        }
        if (!pts.empty()) pts += ' ';
        pts += px(f.sx(s.x[i]));
        pts += ',';
        pts += px(f.sy(s.y[i]));
      }
      flush();
    }
    if (s.points)
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
        const std::string tip = i < s.tooltips.size() ? s.tooltips[i]
                                                      : s.name + ": " + fmt_value(chart.value_format, s.x[i]) + ", " +
                                                            fmt_value(chart.value_format, s.y[i]);
        o << "<circle class=\"point\" data-series=\"" << xml_escape(s.name) << "\" data-x=\"" << fmt::format("{}", s.x[i])
          << "\" data-y=\"" << fmt::format("{}", s.y[i]) << "\" cx=\"" << px(f.sx(s.x[i])) << "\" cy=\"" << px(f.sy(s.y[i]))
          << "\" r=\"3.5\" fill=\"" << colour << "\"><title>" << xml_escape(tip) << "</title></circle>";
      }
  }
  if (series.size() > 1) {
    double lx = f.left + 8;
    for (std::size_t si = 0; si < series.size(); ++si) {
      const char* colour = kSeriesColours[si % std::size(kSeriesColours)];
      o << "<g class=\"legend\"><rect x=\"" << px(lx) << "\" y=\"" << px(f.top + 2) << "\" width=\"10\" height=\"10\" fill=\""
        << colour << "\"/><text x=\"" << px(lx + 14) << "\" y=\"" << px(f.top + 11) << "\">" << xml_escape(series[si].name)
        << "</text></g>";
      lx += 24 + 6.5 * double(series[si].name.size());
    }
  }
  o << "</svg>";
  return o.str();
}

}  // namespace vantage::report
