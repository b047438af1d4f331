// Draws the coverage heatmap: cell colours, overlays, legend, scale bar, title.
#include "report/heatmap_render.hpp"

#include "report/heatmap_classes.hpp"

#include <fmt/format.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "vantage/core/error.hpp"

namespace vantage::report::detail {

namespace {

// ---- Look. Sizes in canvas pixels; tuned by eye on 1000-2000 px wide images.
constexpr int kMarginPx = 24;
constexpr int kLegendGapPx = 36;  // map edge to legend
constexpr int kSwatchWidthPx = 34;
constexpr int kBarRowPx = 26;  // colour-bar steps touch, forming one bar
constexpr int kRowPx = 28;     // other legend rows
constexpr int kSwatchTextGapPx = 10;
constexpr int kValueGapPx = 18;    // label column to share column
constexpr int kHatchPeriodPx = 7;  // no-surface hatch: one dark diagonal line every 7 px …
constexpr int kHatchWidthPx = 2;   // … 2 px wide
constexpr double kHatchDarken = 0.7;
// Hillshade multiplies the colours by floor + (1 - floor)·shade: the floor keeps the darkest slopes
// from turning every colour black (and the legend recognisable).
constexpr double kShadeFloor = 0.55;
constexpr double kScaleBarShare = 0.25;  // longest scale bar, share of the map width
constexpr int kScaleBarHeightPx = 8;
constexpr double kMinScaleBarPx = 80.0;  // room for "0" and "200 m" under its ends
constexpr int kCrossHalfPx = 7;
constexpr double kPlateOpacity = 0.8;
// Typical waypoint spacing (map pixels) below which the path gets thinner, and below which dots
// and path shrink to a light texture: at that density single dots carry no information and a full
// symbol per waypoint would bury the colours.
constexpr double kDenseSpacingPx = 40.0;
constexpr double kCrowdedSpacingPx = 12.0;

constexpr TextStyle kTitleStyle{0.95, 2};
constexpr TextStyle kHeadingStyle{0.6, 2};
constexpr TextStyle kLegendStyle{0.5, 1};
constexpr TextStyle kSmallStyle{0.45, 1};
constexpr TextStyle kLabelStyle{0.42, 1};
constexpr double kMinTitleScale = 0.5;

const cv::Scalar kInk(35, 35, 35);
const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kFrame(90, 90, 90);
const cv::Scalar kWarningRed(20, 20, 215);
const cv::Scalar kWarningText(0, 0, 160);
// Waypoints a planner added to a plan (fill-gaps): orange, apart from every palette colour.
const cv::Scalar kAddedOrange(0, 140, 255);
// Camera (trigger) positions of an events audit: small dark-blue dots, below the waypoints.
const cv::Scalar kCameraBlue(120, 40, 10);
constexpr double kCameraRadiusPx = 1.8;
// Drawing with sub-pixel coordinates: cv uses fixed point with this many fraction bits.
constexpr int kShift = 4;
constexpr double kShiftScale = 1 << kShift;

cv::Point fixed(const cv::Point2d& p) { return {cvRound(p.x * kShiftScale), cvRound(p.y * kShiftScale)}; }

cv::Size text_size(const std::string& text, TextStyle style) {
  return cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, style.scale, style.thickness, nullptr);
}

void draw_text(cv::Mat& img, const std::string& text, cv::Point origin, TextStyle style, const cv::Scalar& colour) {
  cv::putText(img, text, origin, cv::FONT_HERSHEY_SIMPLEX, style.scale, colour, style.thickness, cv::LINE_AA);
}

cv::Scalar scalar(const cv::Vec3b& c) { return {double(c[0]), double(c[1]), double(c[2])}; }

cv::Vec3b viridis(double t) {
  static const cv::Mat lut = [] {
    cv::Mat1b ramp(1, 256);
    for (int i = 0; i < 256; ++i) ramp(0, i) = static_cast<std::uint8_t>(i);
    cv::Mat out;
    cv::applyColorMap(ramp, out, cv::COLORMAP_VIRIDIS);
    return out;
  }();
  const int k = std::clamp(static_cast<int>(std::lround(t * 255.0)), 0, 255);
  return lut.at<cv::Vec3b>(0, k);
}

std::string format_length(double m) { return m >= 1000.0 ? fmt::format("{:g} km", m / 1000.0) : fmt::format("{:g} m", m); }

std::string format_share(std::size_t part, std::size_t whole) {
  if (whole == 0) return "-";
  const double pct = 100.0 * static_cast<double>(part) / static_cast<double>(whole);
  if (part > 0 && pct < 0.05) return "<0.1 %";
  return fmt::format("{:.1f} %", pct);
}

std::string ordinal(int n) {
  const int tens = n % 100, ones = n % 10;
  const char* suffix = (tens >= 11 && tens <= 13) ? "th" : ones == 1 ? "st" : ones == 2 ? "nd" : ones == 3 ? "rd" : "th";
  return std::to_string(n) + suffix;
}

/// Largest 1, 2 or 5 ·10^k not above `max_m`.
double round_length(double max_m) {
  const double p = std::pow(10.0, std::floor(std::log10(max_m)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * p <= max_m * (1.0 + 1e-9)) return m * p;
  return p;
}

[[noreturn]] void internal(const std::string& message) { throw Error(ErrorCategory::kInternal, "coverage heatmap: " + message); }

void validate(const HeatmapInput& in) {
  if (!in.target) throw_usage_error("coverage heatmap: no target given");
  const coverage::Target& t = *in.target;
  if (!t.is_raster())
    throw_usage_error("coverage heatmap needs a raster target, this one has " + std::to_string(t.size()) +
                      " free samples (facade or surface targets have no map to draw)");
  if (!(t.resolution_m > 0.0) || !std::isfinite(t.resolution_m))
    internal("raster cell size " + std::to_string(t.resolution_m) + " m is not positive");
  const std::size_t cells = std::size_t(t.nx) * std::size_t(t.ny);
  const std::string raster = std::to_string(t.nx) + " x " + std::to_string(t.ny) + " = " + std::to_string(cells);
  if (t.cell_state.size() != cells || t.cell_sample.size() != cells)
    internal("raster has " + raster + " cells but cell_state has " + std::to_string(t.cell_state.size()) + " and cell_sample " +
             std::to_string(t.cell_sample.size()) + " entries");
  if (in.count.size() != t.size())
    internal("count has " + std::to_string(in.count.size()) + " values for " + std::to_string(t.size()) + " target samples");
  if (!in.gsd_cm.empty() && in.gsd_cm.size() != t.size())
    internal("gsd_cm has " + std::to_string(in.gsd_cm.size()) + " values for " + std::to_string(t.size()) + " target samples");
  if (in.hillshade && in.hillshade->size() != cells)
    internal("hillshade has " + std::to_string(in.hillshade->size()) + " values for " + raster + " cells");
  if (in.long_side_px < 1000 || in.long_side_px > 16384)
    throw_usage_error("coverage heatmap: long side " + std::to_string(in.long_side_px) + " px is outside 1000 … 16384");
  for (std::size_t c = 0; c < cells; ++c) {
    if (t.cell_state[c] != coverage::CellState::kTarget) continue;
    const std::int32_t s = t.cell_sample[c];
    if (s < 0 || std::size_t(s) >= t.size())
      internal("cell (" + std::to_string(c % std::size_t(t.nx)) + ", " + std::to_string(c / std::size_t(t.nx)) +
               ") is a target cell but has sample index " + std::to_string(s));
  }
}

/// Map pixel (continuous; pixel k spans [k, k+1)) of a point in the target's coordinates.
struct MapTransform {
  double x0, y0, px_per_m_x, px_per_m_y, height_px;
  cv::Point2d operator()(double x, double y) const { return {(x - x0) * px_per_m_x, height_px - (y - y0) * px_per_m_y}; }
};

/// Pixel-centre coordinates for cv drawing functions, which put integer coordinates at centres.
cv::Point2d centre_coords(const cv::Point2d& p) { return {p.x - 0.5, p.y - 0.5}; }

cv::Mat3b draw_cells(const HeatmapInput& in, const cv::Size& map_size, const CountBins& bins) {
  const coverage::Target& t = *in.target;
  const int nx = t.nx, ny = t.ny;
  // One colour per cell first, north up, then blown up without interpolation so cells stay crisp.
  cv::Mat3b cells(ny, nx);
  cv::Mat1b hatched(ny, nx, std::uint8_t(0));
  for (int j = 0; j < ny; ++j) {
    const int row = ny - 1 - j;
    for (int i = 0; i < nx; ++i) {
      const std::size_t c = std::size_t(j) * std::size_t(nx) + std::size_t(i);
      cv::Vec3b colour;
      switch (t.cell_state[c]) {
        case coverage::CellState::kOutside: colour = outside_colour(); break;
        case coverage::CellState::kNoSurface:
          colour = no_surface_colour();
          hatched(row, i) = 1;
          break;
        case coverage::CellState::kTarget: {
          const int b = bins.bin_of(in.count[std::size_t(t.cell_sample[c])]);
          colour = b == 0 ? never_seen_colour() : count_colour(b);
          break;
        }
      }
      if (in.hillshade) colour = shaded(colour, (*in.hillshade)[c]);
      cells(row, i) = colour;
    }
  }
  std::vector<int> src_col(std::size_t(map_size.width)), src_row(std::size_t(map_size.height));
  for (int x = 0; x < map_size.width; ++x) src_col[std::size_t(x)] = std::min(nx - 1, int((x + 0.5) * nx / map_size.width));
  for (int y = 0; y < map_size.height; ++y) src_row[std::size_t(y)] = std::min(ny - 1, int((y + 0.5) * ny / map_size.height));
  cv::Mat3b map(map_size);
  for (int y = 0; y < map_size.height; ++y) {
    const int r = src_row[std::size_t(y)];
    cv::Vec3b* out = map.ptr<cv::Vec3b>(y);
    for (int x = 0; x < map_size.width; ++x) {
      const int c = src_col[std::size_t(x)];
      cv::Vec3b v = cells(r, c);
      // Hatching in canvas pixels, not per cell, so it reads as one texture across a gap.
      if (hatched(r, c) && (x + y) % kHatchPeriodPx < kHatchWidthPx)
        for (int k = 0; k < 3; ++k) v[k] = cv::saturate_cast<std::uint8_t>(v[k] * kHatchDarken);
      out[x] = v;
    }
  }
  return map;
}

/// Text on a translucent white plate: legible over any colour of the palette, and the plate hides
/// less of the cells than a solid one would.
void draw_label(cv::Mat& img, const PlacedLabel& label, const std::string& text, const cv::Scalar& colour) {
  cv::Mat roi = img(label.box & cv::Rect(0, 0, img.cols, img.rows));
  cv::addWeighted(roi, 1.0 - kPlateOpacity, cv::Mat(roi.size(), roi.type(), kWhite), kPlateOpacity, 0.0, roi);
  draw_text(img, text, label.origin, kLabelStyle, colour);
}

void draw_cross(cv::Mat& img, const cv::Point2d& p, int half) {
  const cv::Point2d c = centre_coords(p);
  for (int pass = 0; pass < 2; ++pass) {
    const cv::Scalar& colour = pass == 0 ? kWhite : kWarningRed;
    const int thick = pass == 0 ? 6 : 3;
    cv::line(img, fixed(c + cv::Point2d(-half, -half)), fixed(c + cv::Point2d(half, half)), colour, thick, cv::LINE_AA, kShift);
    cv::line(img, fixed(c + cv::Point2d(-half, half)), fixed(c + cv::Point2d(half, -half)), colour, thick, cv::LINE_AA, kShift);
  }
}

/// A camera position: a small dark-blue dot with a thin white rim so it shows on dark cells.
void draw_camera(cv::Mat& img, const cv::Point2d& p) {
  const cv::Point c = fixed(centre_coords(p));
  cv::circle(img, c, cvRound((kCameraRadiusPx + 0.8) * kShiftScale), kWhite, cv::FILLED, cv::LINE_AA, kShift);
  cv::circle(img, c, cvRound(kCameraRadiusPx * kShiftScale), kCameraBlue, cv::FILLED, cv::LINE_AA, kShift);
}

/// A waypoint: white with a dark outline, or a plain dark speck when the plan is crowded.
void draw_dot(cv::Mat& img, const cv::Point2d& p, int radius, bool crowded, bool added = false) {
  const cv::Point c = fixed(centre_coords(p));
  const int r = (added ? radius + 1 : radius) << kShift;
  cv::circle(img, c, r, added ? kAddedOrange : crowded ? kInk : kWhite, cv::FILLED, cv::LINE_AA, kShift);
  if (!crowded || added) cv::circle(img, c, r, kInk, 1, cv::LINE_AA, kShift);
}

void draw_hatch(cv::Mat& img, const cv::Rect& r) {
  img(r).setTo(scalar(no_surface_colour()));
  for (int y = r.y; y < r.y + r.height; ++y)
    for (int x = r.x; x < r.x + r.width; ++x)
      if ((x + y) % kHatchPeriodPx < kHatchWidthPx) {
        cv::Vec3b& v = img.at<cv::Vec3b>(y, x);
        for (int k = 0; k < 3; ++k) v[k] = cv::saturate_cast<std::uint8_t>(v[k] * kHatchDarken);
      }
}

std::string fit_title(const std::string& title, TextStyle& style, int width) {
  const int w = text_size(title, style).width;
  if (w <= width) return title;
  style.scale = std::max(kMinTitleScale, style.scale * width / w);
  if (text_size(title, style).width <= width) return title;
  std::string s = title;
  while (!s.empty() && text_size(s + "...", style).width > width) s.pop_back();
  return s + "...";
}

}  // namespace

int CountBins::bin_of(std::uint32_t count) const {
  if (count == 0) return 0;
  return static_cast<int>(std::min<std::uint32_t>(count, static_cast<std::uint32_t>(bins)));
}

std::string CountBins::label(int bin) const {
  if (bin == bins && open_top) return "seen by " + std::to_string(bin) + "+ cameras";
  return "seen by " + std::to_string(bin) + (bin == 1 ? " camera" : " cameras");
}

CountBins make_count_bins(std::uint32_t max_count) {
  if (max_count <= std::uint32_t(kMaxCountBins)) return {static_cast<int>(max_count), false};
  return {kMaxCountBins, true};
}

cv::Vec3b count_colour(int bin) {
  // Viridis: perceptually uniform and readable with colour-blindness. Its darkest purple is left
  // out so that count 1 stays apart from the never-seen magenta and the dark hatch.
  constexpr double kLow = 0.12;
  const int b = std::clamp(bin, 1, kMaxCountBins);
  return viridis(kLow + (1.0 - kLow) * (b - 1) / (kMaxCountBins - 1));
}

cv::Vec3b shaded(cv::Vec3b colour, float shade) {
  const float h = std::isfinite(shade) ? std::clamp(shade, 0.0f, 1.0f) : 1.0f;
  const double f = kShadeFloor + (1.0 - kShadeFloor) * double(h);
  for (int k = 0; k < 3; ++k) colour[k] = cv::saturate_cast<std::uint8_t>(colour[k] * f);
  return colour;
}

cv::Vec3b never_seen_colour() { return {150, 0, 255}; }  // BGR: saturated magenta-red
cv::Vec3b no_surface_colour() { return {128, 128, 128}; }
cv::Vec3b outside_colour() { return {236, 236, 236}; }

namespace {
struct AsciiFor {
  std::uint32_t code_point;
  const char* ascii;
};
// Typography that titles and labels are likely to carry (units, dashes, quotes, comparisons).
constexpr AsciiFor kAsciiFor[] = {
    {0x2013, "-"},    {0x2014, "-"}, {0x2212, "-"},  {0x00b7, "."},  {0x22c5, "."},   {0x00d7, "x"},
    {0x00b0, " deg"}, {0x00b2, "2"}, {0x00b3, "3"},  {0x00b5, "u"},  {0x03bc, "u"},   {0x00a0, " "},
    {0x202f, " "},    {0x2009, " "}, {0x2018, "'"},  {0x2019, "'"},  {0x201c, "\""},  {0x201d, "\""},
    {0x2026, "..."},  {0x2248, "~"}, {0x2264, "<="}, {0x2265, ">="}, {0x00b1, "+/-"}, {0x2192, "->"},
};
}  // namespace

std::string hershey_text(const std::string& utf8) {
  std::string out;
  for (std::size_t i = 0; i < utf8.size();) {
    const unsigned char c = static_cast<unsigned char>(utf8[i]);
    if (c < 0x80) {
      out += (c >= 0x20 && c < 0x7f) ? char(c) : ' ';
      ++i;
      continue;
    }
    const std::size_t len = c >= 0xf0 ? 4 : c >= 0xe0 ? 3 : c >= 0xc0 ? 2 : 1;
    std::uint32_t cp = len == 4 ? c & 0x07u : len == 3 ? c & 0x0fu : c & 0x1fu;
    bool valid = len > 1 && i + len <= utf8.size();
    for (std::size_t k = 1; valid && k < len; ++k) {
      const unsigned char cc = static_cast<unsigned char>(utf8[i + k]);
      valid = (cc & 0xc0) == 0x80;
      cp = (cp << 6) | (cc & 0x3fu);
    }
    // A broken sequence costs one '?' and resynchronises on the next byte.
    if (!valid) cp = 0xfffd;
    i += valid ? len : 1;
    const auto sub =
        std::find_if(std::begin(kAsciiFor), std::end(kAsciiFor), [&](const AsciiFor& a) { return a.code_point == cp; });
    out += sub != std::end(kAsciiFor) ? sub->ascii : "?";
  }
  return out;
}

const LegendRow* HeatmapLayout::find(LegendSymbol symbol, int bin) const {
  for (const LegendRow& r : legend)
    if (r.symbol == symbol && (symbol != LegendSymbol::kCount || r.bin == bin)) return &r;
  return nullptr;
}

namespace {

// ---- The steps of render_heatmap, in order.

/// The map's pixel size (the long side as asked, the other one by the raster's aspect) and the
/// transform into it.
struct MapFrame {
  cv::Size size;
  MapTransform to_map;
};

MapFrame map_frame(const HeatmapInput& in) {
  const coverage::Target& t = *in.target;
  const int nx = t.nx, ny = t.ny;
  cv::Size map_size;
  if (nx >= ny) map_size = {in.long_side_px, std::max(1, int(std::lround(double(in.long_side_px) * ny / nx)))};
  else map_size = {std::max(1, int(std::lround(double(in.long_side_px) * nx / ny))), in.long_side_px};
  const MapTransform to_map{t.x0, t.y0, map_size.width / (nx * t.resolution_m), map_size.height / (ny * t.resolution_m),
                            double(map_size.height)};
  return {map_size, to_map};
}

/// Statistics over target cells (equal area on a raster): the colour bins and their shares.
struct CellStats {
  CountBins bins;
  std::vector<std::size_t> cells_in_bin;  // index 0: never seen
  std::size_t target_cells = 0;
};

CellStats cell_stats(const HeatmapInput& in) {
  if (!in.full_count_histogram.empty()) {  // a reduced map: the full raster's shares
    const auto& h = in.full_count_histogram;
    std::size_t max_count = 0;
    for (std::size_t k = 0; k < h.size(); ++k)
      if (h[k] > 0) max_count = k;
    CellStats st;
    st.bins = make_count_bins(static_cast<std::uint32_t>(max_count));
    st.cells_in_bin.assign(std::size_t(st.bins.bins) + 1, 0);
    for (std::size_t k = 0; k < h.size(); ++k) {
      st.target_cells += h[k];
      st.cells_in_bin[std::size_t(st.bins.bin_of(static_cast<std::uint32_t>(k)))] += h[k];
    }
    return st;
  }
  const coverage::Target& t = *in.target;
  std::uint32_t max_count = 0;
  for (std::size_t c = 0; c < t.cell_state.size(); ++c)
    if (t.cell_state[c] == coverage::CellState::kTarget) max_count = std::max(max_count, in.count[std::size_t(t.cell_sample[c])]);
  CellStats st;
  st.bins = make_count_bins(max_count);
  st.cells_in_bin.assign(std::size_t(st.bins.bins) + 1, 0);
  for (std::size_t c = 0; c < t.cell_state.size(); ++c) {
    if (t.cell_state[c] != coverage::CellState::kTarget) continue;
    ++st.target_cells;
    ++st.cells_in_bin[std::size_t(st.bins.bin_of(in.count[std::size_t(t.cell_sample[c])]))];
  }
  return st;
}

/// What the overlays leave for the legend.
struct OverlaySummary {
  std::size_t waypoints = 0, added = 0, warnings = 0, cameras = 0;
  bool crowded = false;
  bool numbered = false;  // any waypoint label placed
};

/// The path under the waypoints. A white casing keeps the dark line visible over the dark end of
/// the palette; blending lets the cells show through. Denser plans get a thinner line so the path
/// does not hide the map.
void draw_path(cv::Mat3b& map, const std::vector<cv::Point2d>& wp_px, double wp_spacing_px, bool crowded) {
  std::vector<cv::Point> line;
  for (const cv::Point2d& p : wp_px) line.push_back(fixed(centre_coords(p)));
  const bool dense = wp_spacing_px < kDenseSpacingPx;
  cv::Mat3b overlay = map.clone();
  if (!crowded) cv::polylines(overlay, line, false, kWhite, dense ? 3 : 4, cv::LINE_AA, kShift);
  cv::polylines(overlay, line, false, kInk, dense ? 1 : 2, cv::LINE_AA, kShift);
  const double alpha = crowded ? 0.45 : dense ? 0.65 : 0.8;
  cv::addWeighted(overlay, alpha, map, 1.0 - alpha, 0.0, map);
}

/// Colours of the flown path: straight flight light, turns at the minimum radius orange (the
/// paper's figures use yellow and red; red is taken here by the warnings and never-seen cells).
const cv::Scalar kTrackStraight(250, 250, 250);
const cv::Scalar kTrackArc(0, 140, 255);

/// One piece of the track, casing first so it stays visible over every colour of the palette.
void draw_track_piece(cv::Mat& map, const std::vector<cv::Point>& line, const cv::Scalar& colour, int width) {
  cv::polylines(map, line, false, kInk, width + 2, cv::LINE_AA, kShift);
  cv::polylines(map, line, false, colour, width, cv::LINE_AA, kShift);
}

/// A filled arrowhead at `tip` pointing along `dir` (unit, map pixels).
void draw_arrowhead(cv::Mat3b& map, const cv::Point2d& tip, const cv::Point2d& dir, double size) {
  const cv::Point2d side(-dir.y, dir.x);
  const std::vector<cv::Point> head = {fixed(centre_coords(tip)), fixed(centre_coords(tip - dir * size + side * size * 0.55)),
                                       fixed(centre_coords(tip - dir * size - side * size * 0.55))};
  cv::fillConvexPoly(map, head, kInk, cv::LINE_AA, kShift);
}

/// The start: a ring with a dot, drawn over everything else of the track.
void draw_start(cv::Mat& img, const cv::Point2d& p, int radius) {
  const cv::Point c = fixed(centre_coords(p));
  cv::circle(img, c, (radius + 2) << kShift, kWhite, cv::FILLED, cv::LINE_AA, kShift);
  cv::circle(img, c, (radius + 2) << kShift, kInk, 2, cv::LINE_AA, kShift);
  cv::circle(img, c, (radius / 2) << kShift, kInk, cv::FILLED, cv::LINE_AA, kShift);
}

/// Colours of the value bins of a track (a speed, an altitude): light yellow-orange to dark red,
/// apart from the viridis of the coverage and the magenta of the never-seen cells.
cv::Scalar track_value_colour(int bin, int bins) {
  static const cv::Scalar ramp[] = {{150, 230, 255}, {80, 190, 253}, {60, 141, 252}, {44, 78, 240}, {38, 24, 200}, {38, 0, 128}};
  const int k = bins <= 1 ? 5 : std::clamp(int(std::lround(5.0 * bin / (bins - 1))), 0, 5);
  return ramp[k];
}

/// The bin of `v` among upper edges `bins` (the last bin takes everything above).
int value_bin(double v, const std::vector<double>& bins) {
  for (std::size_t k = 0; k < bins.size(); ++k)
    if (v <= bins[k]) return int(k);
  return int(bins.size()) - 1;
}

constexpr int kStartRadiusPx = 6;
// An arrow every this many map pixels of straight flight, at least one per long straight piece.
constexpr double kArrowSpacingPx = 160.0;
constexpr double kArrowMinPiecePx = 40.0;

/// The flown path: pieces, arrows along the straight ones, the start.
void draw_track(cv::Mat3b& map, const HeatmapInput& in, const MapFrame& frame) {
  for (const MapTrackPiece& piece : in.track) {
    std::vector<cv::Point> line;
    for (const Vec2& q : piece.points) line.push_back(fixed(centre_coords(frame.to_map(q.x(), q.y()))));
    const cv::Scalar colour = std::isfinite(piece.value) && !in.track_bins.empty()
                                  ? track_value_colour(value_bin(piece.value, in.track_bins), int(in.track_bins.size()))
                              : piece.arc ? kTrackArc
                                          : kTrackStraight;
    draw_track_piece(map, line, colour, std::isfinite(piece.value) ? 3 : 2);
  }
  for (const MapTrackPiece& piece : in.track) {
    if (piece.arc || piece.points.size() < 2) continue;
    const cv::Point2d a = frame.to_map(piece.points.front().x(), piece.points.front().y());
    const cv::Point2d b = frame.to_map(piece.points.back().x(), piece.points.back().y());
    const double len = cv::norm(b - a);
    if (len < kArrowMinPiecePx) continue;
    const cv::Point2d dir = (b - a) / len;
    const int arrows = std::max(1, int(len / kArrowSpacingPx));
    for (int k = 0; k < arrows; ++k) draw_arrowhead(map, a + (b - a) * ((k + 0.5) / arrows) + dir * 5.0, dir, 9.0);
  }
  for (const MapTrackPiece& piece : in.track)
    if (piece.start && !piece.points.empty())
      draw_start(map, frame.to_map(piece.points.front().x(), piece.points.front().y()), kStartRadiusPx);
}

/// Line of sight: cyan apart from the viridis cells and the magenta never-seen ones; lost
/// stretches orange-red, thicker, so a short loss still shows on a 1400 px map.
const cv::Scalar kSightClear(255, 230, 0);
const cv::Scalar kSightLost(0, 70, 255);

void draw_sight_line(cv::Mat& img, const std::vector<cv::Point2d>& points, bool lost) {
  std::vector<cv::Point> line;
  for (const cv::Point2d& p : points) line.push_back(fixed(centre_coords(p)));
  draw_track_piece(img, line, lost ? kSightLost : kSightClear, lost ? 4 : 2);
}

void draw_sight_piece(cv::Mat& img, const cv::Point2d& a, const cv::Point2d& b, bool lost) { draw_sight_line(img, {a, b}, lost); }

/// A pilot or an antenna: a diamond, white-cased.
void draw_observer(cv::Mat& img, const cv::Point2d& p) {
  const cv::Point2d c = centre_coords(p);
  for (int pass = 0; pass < 2; ++pass) {
    const double r = pass == 0 ? 10.0 : 7.0;
    const std::vector<cv::Point> d = {fixed(c + cv::Point2d(0, -r)), fixed(c + cv::Point2d(r, 0)), fixed(c + cv::Point2d(0, r)),
                                      fixed(c + cv::Point2d(-r, 0))};
    cv::fillConvexPoly(img, d, pass == 0 ? kWhite : kInk, cv::LINE_AA, kShift);
  }
}

/// Waypoints, their numbers, the path and the warnings, in map pixels. Fills the dot radius, the
/// label stride and the label boxes of `L`.
OverlaySummary draw_overlays(const HeatmapInput& in, const MapFrame& frame, cv::Mat3b& map, HeatmapLayout& L) {
  std::vector<cv::Point2d> wp_px, warn_px;
  for (const Vec3& w : in.waypoints) wp_px.push_back(frame.to_map(w.x(), w.y()));
  for (const MapMarker& m : in.warnings) warn_px.push_back(frame.to_map(m.xy.x(), m.xy.y()));
  const double wp_spacing_px = wp_px.empty() ? INFINITY : std::sqrt(double(frame.size.area()) / double(wp_px.size()));
  OverlaySummary sum;
  sum.waypoints = wp_px.size();
  sum.warnings = warn_px.size();
  sum.crowded = wp_spacing_px < kCrowdedSpacingPx;
  // Dots shrink as the map fills up: about a tenth of the typical spacing, 2 … 5 px.
  if (!wp_px.empty()) L.dot_radius_px = sum.crowded ? 1 : std::clamp(int(std::lround(0.1 * wp_spacing_px)), 2, 5);
  LabelPlacer placer(frame.size, kLabelStyle);
  for (const cv::Point2d& p : warn_px) placer.block_disc(p, kCrossHalfPx + 2);
  std::vector<std::optional<PlacedLabel>> warning_labels(warn_px.size());
  // Warnings matter more than waypoint numbers: their labels are placed first, may cover waypoint
  // dots, and are forced onto the map when no free spot is left.
  for (std::size_t k = 0; k < warn_px.size(); ++k) {
    if (in.warnings[k].label.empty()) continue;
    warning_labels[k] = placer.place(warn_px[k], kCrossHalfPx, hershey_text(in.warnings[k].label), true);
    if (warning_labels[k]) L.label_boxes.push_back(warning_labels[k]->box);
  }
  for (const cv::Point2d& p : wp_px) placer.block_disc(p, L.dot_radius_px + 1);
  const WaypointLabels wp_labels = place_waypoint_labels(placer, wp_px, L.dot_radius_px);
  L.label_stride = wp_labels.stride;
  for (const PlacedLabel& l : wp_labels.labels) L.label_boxes.push_back(l.box);
  sum.numbered = !wp_labels.labels.empty();

  if (!in.track.empty()) draw_track(map, in, frame);
  else if (in.draw_path && wp_px.size() >= 2) draw_path(map, wp_px, wp_spacing_px, sum.crowded);
  for (const MapSightPiece& p : in.sight) {
    std::vector<cv::Point2d> line = {frame.to_map(p.a.x(), p.a.y())};
    for (const Vec2& v : p.via) line.push_back(frame.to_map(v.x(), v.y()));
    line.push_back(frame.to_map(p.b.x(), p.b.y()));
    draw_sight_line(map, line, p.lost);
  }
  // Trigger positions under the waypoints: the numbered waypoints stay readable on top.
  for (const Vec3& c : in.cameras) draw_camera(map, frame.to_map(c.x(), c.y()));
  sum.cameras = in.cameras.size();
  for (std::size_t k = 0; k < wp_px.size(); ++k) {
    const bool added = k < in.waypoint_added.size() && in.waypoint_added[k] != 0;
    draw_dot(map, wp_px[k], L.dot_radius_px, sum.crowded, added);
    sum.added += added ? 1 : 0;
  }
  for (std::size_t k = 0; k < wp_labels.labels.size(); ++k)
    draw_label(map, wp_labels.labels[k], std::to_string(wp_labels.waypoint[k] + 1), kInk);
  for (const cv::Point2d& p : warn_px) draw_cross(map, p, kCrossHalfPx);
  for (std::size_t k = 0; k < warn_px.size(); ++k)
    if (warning_labels[k]) draw_label(map, *warning_labels[k], hershey_text(in.warnings[k].label), kWarningText);
  for (const MapMarker& m : in.observers) {
    const cv::Point2d p = frame.to_map(m.xy.x(), m.xy.y());
    draw_observer(map, p);
    if (const auto label = placer.place(p, 10, hershey_text(m.label), true)) draw_label(map, *label, hershey_text(m.label), kInk);
  }
  return sum;
}

/// Legend rows in order, with the height of each and the extra space above it (colour-bar steps
/// are shorter than other rows and touch). Positions follow once the column widths are known.
struct LegendPlan {
  std::vector<int> row_height, gap_before;
};

LegendPlan legend_rows(const HeatmapInput& in, const CellStats& st, const OverlaySummary& ov, HeatmapLayout& L) {
  LegendPlan plan;
  auto add = [&](LegendSymbol symbol, int bin, std::string text, std::string value, TextStyle style, int height, int gap) {
    LegendRow r;
    r.symbol = symbol;
    r.bin = bin;
    r.text = std::move(text);
    r.value = std::move(value);
    r.style = style;
    L.legend.push_back(std::move(r));
    plan.row_height.push_back(height);
    plan.gap_before.push_back(gap);
  };
  const CountBins& bins = st.bins;
  add(LegendSymbol::kNone, 0, in.legend_heading.empty() ? "Coverage" : hershey_text(in.legend_heading), "% of target",
      kHeadingStyle, kRowPx + 4, 0);
  for (const std::string& note : in.legend_notes) add(LegendSymbol::kNone, 0, hershey_text(note), "", kSmallStyle, kRowPx - 8, 0);
  // Binned values other than counts (revisit seconds) bring their own labels.
  auto bin_label = [&](int b) {
    return std::size_t(b) <= in.bin_labels.size() ? hershey_text(in.bin_labels[std::size_t(b) - 1]) : bins.label(b);
  };
  for (int b = bins.bins; b >= 1; --b)
    add(LegendSymbol::kCount, b, bin_label(b), format_share(st.cells_in_bin[std::size_t(b)], st.target_cells), kLegendStyle,
        kBarRowPx, b == bins.bins ? 4 : 0);
  add(LegendSymbol::kNeverSeen, 0, "never seen", format_share(st.cells_in_bin[0], st.target_cells), kLegendStyle, kRowPx, 10);
  add(LegendSymbol::kNoSurface, 0, "no surface (not a target)", "", kLegendStyle, kRowPx, 14);
  add(LegendSymbol::kOutside, 0, "outside the area", "", kLegendStyle, kRowPx, 0);
  if (ov.waypoints > 0 || ov.warnings > 0 || ov.cameras > 0)
    add(LegendSymbol::kNone, 0, "Flight plan", "", kHeadingStyle, kRowPx + 4, 22);
  if (ov.waypoints > 0) {
    const std::size_t n = ov.waypoints;
    std::string text = "waypoint, every " + ordinal(L.label_stride) + " numbered";
    if (L.label_stride <= 1) text = "waypoint, numbered";
    if (n > 2 && std::size_t(L.label_stride) >= n - 1) text = "waypoint, first and last numbered";
    if (!ov.numbered) text = "waypoint";
    add(LegendSymbol::kWaypoint, 0, text, std::to_string(n - ov.added), kLegendStyle, kRowPx, 4);
    if (ov.added > 0)
      add(LegendSymbol::kAddedWaypoint, 0, "waypoint added to the plan", std::to_string(ov.added), kLegendStyle, kRowPx, 0);
    if (in.draw_path && n >= 2 && in.track.empty()) add(LegendSymbol::kPath, 0, "flight path", "", kLegendStyle, kRowPx, 0);
  }
  if (ov.cameras > 0)
    add(LegendSymbol::kCamera, 0, hershey_text(in.cameras_label), std::to_string(ov.cameras), kLegendStyle, kRowPx,
        ov.waypoints > 0 ? 0 : 4);
  if (!in.track.empty()) {
    if (ov.waypoints == 0) add(LegendSymbol::kNone, 0, "Flight path", "", kHeadingStyle, kRowPx + 4, 22);
    const bool valued =
        std::any_of(in.track.begin(), in.track.end(), [](const MapTrackPiece& p) { return std::isfinite(p.value); }) &&
        !in.track_bins.empty();
    if (valued) {
      L.track_bins = int(in.track_bins.size());
      for (std::size_t b = 0; b < in.track_bins.size(); ++b) {
        const double lo = b == 0 ? 0.0 : in.track_bins[b - 1];
        add(LegendSymbol::kTrackValue, int(b),
            fmt::format("{} {:.3g}-{:.3g} {}", in.track_value_name, lo, in.track_bins[b], in.track_value_unit), "", kLegendStyle,
            kRowPx, b == 0 ? 4 : 0);
      }
    } else {
      add(LegendSymbol::kTrackStraight, 0, "straight flight", "", kLegendStyle, kRowPx, 4);
      add(LegendSymbol::kTrackArc, 0, "turn at the minimum radius", "", kLegendStyle, kRowPx, 0);
    }
    add(LegendSymbol::kTrackStart, 0, "start; arrows: direction", "", kLegendStyle, kRowPx + 4, 0);
  }
  if (ov.warnings > 0) add(LegendSymbol::kWarning, 0, "warning", std::to_string(ov.warnings), kLegendStyle, kRowPx, 0);
  if (!in.sight.empty() || !in.observers.empty()) {
    add(LegendSymbol::kNone, 0, "Line of sight", "", kHeadingStyle, kRowPx + 4, 22);
    if (!in.sight.empty()) {
      add(LegendSymbol::kSightClear, 0, "in the pilot's sight", "", kLegendStyle, kRowPx, 4);
      add(LegendSymbol::kSightLost, 0, "line of sight lost", "", kLegendStyle, kRowPx, 0);
    }
    if (!in.observers.empty())
      add(LegendSymbol::kObserver, 0, "pilot / antenna", std::to_string(in.observers.size()), kLegendStyle, kRowPx, 0);
  }
  // The map is always north up; the arrow says so at a glance, the note gives the raster.
  add(LegendSymbol::kNorth, 0, "north up", "", kLegendStyle, kRowPx + 6, 14);
  const coverage::Target& t = *in.target;
  add(LegendSymbol::kNone, 0,
      in.full_nx > 0
          ? fmt::format("cell {:g} m, {} x {} cells", in.full_resolution_m, in.full_nx, in.full_ny)
          : fmt::format("cell {:g} m", t.resolution_m) + ", " + std::to_string(t.nx) + " x " + std::to_string(t.ny) + " cells",
      "", kSmallStyle, kRowPx - 6, 4);
  if (in.hillshade) add(LegendSymbol::kNone, 0, "colours shaded by the relief (hillshade)", "", kSmallStyle, kRowPx - 6, 0);
  return plan;
}

/// Width of the legend: text column, gap, share column; small notes may run on into the share
/// column.
int legend_width(const HeatmapLayout& L) {
  int text_w = 0, value_w = 0, note_w = 0;
  for (const LegendRow& r : L.legend) {
    const int indent = r.symbol == LegendSymbol::kNone ? 0 : kSwatchWidthPx + kSwatchTextGapPx;
    if (r.symbol == LegendSymbol::kNone && r.style.scale < kLegendStyle.scale) {
      note_w = std::max(note_w, text_size(r.text, r.style).width);
      continue;
    }
    text_w = std::max(text_w, indent + text_size(r.text, r.style).width);
    if (!r.value.empty())
      value_w = std::max(value_w, text_size(r.value, r.symbol == LegendSymbol::kNone ? kSmallStyle : r.style).width);
  }
  return std::max(text_w + kValueGapPx + value_w, note_w);
}

/// Places the legend rows from (legend_x, top) down; returns the bottom.
int place_legend(const LegendPlan& plan, int legend_x, int legend_w, int top, HeatmapLayout& L) {
  int y = top;
  for (std::size_t k = 0; k < L.legend.size(); ++k) {
    LegendRow& r = L.legend[k];
    y += plan.gap_before[k];
    const int h = plan.row_height[k];
    const int th = text_size("0", r.style).height;
    const bool bar = r.symbol == LegendSymbol::kCount;
    if (r.symbol != LegendSymbol::kNone)
      r.swatch = bar ? cv::Rect(legend_x, y, kSwatchWidthPx, h) : cv::Rect(legend_x, y + 4, kSwatchWidthPx, h - 8);
    const int indent = r.symbol == LegendSymbol::kNone ? 0 : kSwatchWidthPx + kSwatchTextGapPx;
    r.text_origin = {legend_x + indent, y + (h + th) / 2};
    if (!r.value.empty()) {
      const TextStyle vs = r.symbol == LegendSymbol::kNone ? kSmallStyle : r.style;
      r.value_origin = {legend_x + legend_w - text_size(r.value, vs).width, y + (h + th) / 2};
    }
    y += h;
  }
  return y;
}

/// Canvas geometry: map, legend, scale bar under the map, canvas size and title.
void layout_canvas(const HeatmapInput& in, const cv::Size& map_size, const LegendPlan& plan, HeatmapLayout& L) {
  const coverage::Target& t = *in.target;
  const int legend_w = legend_width(L);
  TextStyle title_style = kTitleStyle;
  const int title_h = text_size("Ag", kTitleStyle).height;
  const int title_band = in.title.empty() ? kMarginPx : kMarginPx + title_h + 20;
  L.map = cv::Rect(kMarginPx, title_band, map_size.width, map_size.height);
  const int legend_x = L.map.x + L.map.width + kLegendGapPx;
  const int legend_bottom = place_legend(plan, legend_x, legend_w, L.map.y, L);

  // Scale bar: a round length near a quarter of the map width. On a narrow map a quarter of the
  // width is too short to label; the bar may then reach into the gap before the legend.
  const double m_per_px = t.nx * t.resolution_m / map_size.width;
  const double bar_max_px =
      std::max(kScaleBarShare * map_size.width, std::min<double>(kMinScaleBarPx, map_size.width + kLegendGapPx - 8));
  L.scale_bar_m = round_length(bar_max_px * m_per_px);
  L.scale_bar_px = std::max(1, int(std::lround(L.scale_bar_m / m_per_px)));
  L.scale_bar_origin = {L.map.x, L.map.y + L.map.height + 16};
  const int small_h = text_size("0", kSmallStyle).height;
  const int bottom = L.scale_bar_origin.y + kScaleBarHeightPx + 8 + small_h;
  L.canvas = {legend_x + legend_w + kMarginPx, std::max(bottom, legend_bottom) + kMarginPx};
  L.title = fit_title(hershey_text(in.title), title_style, L.canvas.width - 2 * kMarginPx);
  L.title_style = title_style;
  L.title_origin = {kMarginPx, kMarginPx + title_h};
}

/// One legend row's swatch.
void draw_swatch(cv::Mat& canvas, const LegendRow& r, const HeatmapLayout& L, bool crowded) {
  const cv::Rect& s = r.swatch;
  const cv::Point2d mid(s.x + s.width / 2.0, s.y + s.height / 2.0);
  switch (r.symbol) {
    case LegendSymbol::kNone: break;
    case LegendSymbol::kCount: canvas(s).setTo(scalar(count_colour(r.bin))); break;
    case LegendSymbol::kNeverSeen:
      canvas(s).setTo(scalar(never_seen_colour()));
      cv::rectangle(canvas, s.tl() - cv::Point(1, 1), s.br(), kFrame, 1);
      break;
    case LegendSymbol::kNoSurface:
      draw_hatch(canvas, s);
      cv::rectangle(canvas, s.tl() - cv::Point(1, 1), s.br(), kFrame, 1);
      break;
    case LegendSymbol::kOutside:  // framed: it is nearly the page colour
      canvas(s).setTo(scalar(outside_colour()));
      cv::rectangle(canvas, s.tl() - cv::Point(1, 1), s.br(), kFrame, 1);
      break;
    case LegendSymbol::kWaypoint:
    case LegendSymbol::kAddedWaypoint:
      draw_dot(canvas, mid, crowded ? 2 : std::max(L.dot_radius_px, 4), crowded, r.symbol == LegendSymbol::kAddedWaypoint);
      break;
    case LegendSymbol::kPath: {
      const cv::Point a = fixed(centre_coords({double(s.x), mid.y})), b = fixed(centre_coords({double(s.x + s.width), mid.y}));
      cv::line(canvas, a, b, kInk, 2, cv::LINE_AA, kShift);
      break;
    }
    case LegendSymbol::kTrackStraight:
    case LegendSymbol::kTrackArc:
    case LegendSymbol::kTrackValue: {
      const std::vector<cv::Point> line = {fixed(centre_coords({double(s.x), mid.y})),
                                           fixed(centre_coords({double(s.x + s.width), mid.y}))};
      const cv::Scalar colour = r.symbol == LegendSymbol::kTrackValue ? track_value_colour(r.bin, L.track_bins)
                                : r.symbol == LegendSymbol::kTrackArc ? kTrackArc
                                                                      : kTrackStraight;
      draw_track_piece(canvas, line, colour, 3);
      break;
    }
    case LegendSymbol::kTrackStart: draw_start(canvas, mid, kStartRadiusPx); break;
    case LegendSymbol::kSightClear:
    case LegendSymbol::kSightLost:
      draw_sight_piece(canvas, {double(s.x) + 0.5, mid.y + 0.5}, {double(s.x + s.width) + 0.5, mid.y + 0.5},
                       r.symbol == LegendSymbol::kSightLost);
      break;
    case LegendSymbol::kObserver: draw_observer(canvas, {mid.x + 0.5, mid.y + 0.5}); break;
    case LegendSymbol::kCamera: draw_camera(canvas, mid); break;
    case LegendSymbol::kWarning: draw_cross(canvas, mid, kCrossHalfPx); break;
    case LegendSymbol::kNorth: {
      const cv::Point tip(cvRound(mid.x), s.y);
      const std::vector<std::vector<cv::Point>> arrow = {
          {tip, tip + cv::Point(-7, s.height), tip + cv::Point(0, s.height - 5), tip + cv::Point(7, s.height)}};
      cv::fillPoly(canvas, arrow, kInk, cv::LINE_AA);
      break;
    }
  }
}

/// The legend's texts and swatches, and one frame around the whole colour bar, so it reads as a
/// bar rather than loose swatches.
void draw_legend(cv::Mat& canvas, const HeatmapLayout& L, const CountBins& bins, bool crowded) {
  for (const LegendRow& r : L.legend) {
    draw_text(canvas, r.text, r.text_origin, r.style, kInk);
    if (!r.value.empty())
      draw_text(canvas, r.value, r.value_origin, r.symbol == LegendSymbol::kNone ? kSmallStyle : r.style, kInk);
    draw_swatch(canvas, r, L, crowded);
  }
  if (const LegendRow* top = L.find(LegendSymbol::kCount, bins.bins)) {
    const LegendRow* low = L.find(LegendSymbol::kCount, 1);
    cv::rectangle(canvas, top->swatch.tl() - cv::Point(1, 1), low->swatch.br(), kFrame, 1);
  }
}

/// Scale bar: four alternating segments, "0" and the length under its ends.
void draw_scale_bar(cv::Mat& canvas, const HeatmapLayout& L) {
  const cv::Point o = L.scale_bar_origin;
  for (int k = 0; k < 4; ++k) {
    const int xa = o.x + L.scale_bar_px * k / 4, xb = o.x + L.scale_bar_px * (k + 1) / 4;
    cv::rectangle(canvas, cv::Rect(xa, o.y, std::max(1, xb - xa), kScaleBarHeightPx), k % 2 == 0 ? kInk : kWhite, cv::FILLED);
  }
  cv::rectangle(canvas, cv::Rect(o.x, o.y, L.scale_bar_px, kScaleBarHeightPx), kInk, 1);
  const int small_h = text_size("0", kSmallStyle).height;
  const int label_y = o.y + kScaleBarHeightPx + 6 + small_h;
  draw_text(canvas, "0", {o.x - text_size("0", kSmallStyle).width / 2, label_y}, kSmallStyle, kInk);
  const std::string len = format_length(L.scale_bar_m);
  draw_text(canvas, len, {o.x + L.scale_bar_px - text_size(len, kSmallStyle).width / 2, label_y}, kSmallStyle, kInk);
}

// `in` with the classes of a switched legend: their bins as counts, their labels and notes.
HeatmapInput with_classes(const HeatmapInput& in, MapClasses classes) {
  HeatmapInput out = in;
  out.count = std::move(classes.bin);
  out.bin_labels = std::move(classes.labels);
  out.legend_heading = std::move(classes.heading);
  out.legend_notes.insert(out.legend_notes.begin(), classes.notes.begin(), classes.notes.end());
  out.full_count_histogram = std::move(classes.full_histogram);
  return out;
}

}  // namespace

RenderedHeatmap render_heatmap(const HeatmapInput& original) {
  validate(original);
  std::optional<HeatmapInput> switched;
  if (auto classes = split_dominant_class(original)) switched = with_classes(original, std::move(*classes));
  const HeatmapInput& in = switched ? *switched : original;
  const MapFrame frame = map_frame(in);
  const CellStats stats = cell_stats(in);
  cv::Mat3b map = draw_cells(in, frame.size, stats.bins);
  RenderedHeatmap result;
  HeatmapLayout& L = result.layout;
  const OverlaySummary overlays = draw_overlays(in, frame, map, L);
  const LegendPlan legend = legend_rows(in, stats, overlays, L);
  layout_canvas(in, frame.size, legend, L);

  cv::Mat3b canvas(L.canvas, cv::Vec3b(255, 255, 255));
  map.copyTo(canvas(L.map));
  cv::rectangle(canvas, L.map.tl() - cv::Point(1, 1), L.map.br(), kFrame, 1);
  if (!L.title.empty()) draw_text(canvas, L.title, L.title_origin, L.title_style, kInk);
  draw_legend(canvas, L, stats.bins, overlays.crowded);
  draw_scale_bar(canvas, L);
  result.image = canvas;
  return result;
}

}  // namespace vantage::report::detail
