#include "vantage/report/profile_plot.hpp"

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "report/heatmap_render.hpp"
#include "report/map_sidecar.hpp"
#include "vantage/core/error.hpp"
#include "vantage/io/atomic_file.hpp"

namespace vantage::report {

namespace {

constexpr int kPanelHeightPx = 300;
constexpr int kLeftPx = 90, kRightPx = 90, kTopPx = 46, kBottomPx = 46;
const cv::Scalar kInk(35, 35, 35), kGrid(225, 225, 225), kGround(185, 185, 185), kAltitude(140, 60, 20), kSpeed(0, 120, 240);
constexpr double kFont = 0.45;

// A round step giving about `ticks` intervals over `span`.
double nice_step(double span, int ticks) {
  const double raw = span / std::max(1, ticks);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) return m * mag;
  return 10.0 * mag;
}

void text(cv::Mat& img, const std::string& s, cv::Point at, const cv::Scalar& colour, double scale = kFont) {
  cv::putText(img, detail::hershey_text(s), at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

int text_width(const std::string& s, double scale = kFont) {
  int base = 0;
  return cv::getTextSize(detail::hershey_text(s), cv::FONT_HERSHEY_SIMPLEX, scale, 1, &base).width;
}

cv::Mat3b render_profile(const ProfileInput& in, int width) {
  const std::size_t n = in.distance_m.size();
  cv::Mat3b img(kPanelHeightPx, width, cv::Vec3b(255, 255, 255));
  const cv::Rect plot(kLeftPx, kTopPx, std::max(10, width - kLeftPx - kRightPx), kPanelHeightPx - kTopPx - kBottomPx);
  const double s0 = in.distance_m.front(), s1 = std::max(in.distance_m.back(), s0 + 1e-9);
  double zlo = INFINITY, zhi = -INFINITY;
  for (std::size_t k = 0; k < n; ++k) {
    zlo = std::min(zlo, in.altitude_m[k]), zhi = std::max(zhi, in.altitude_m[k]);
    if (std::isfinite(in.ground_m[k])) zlo = std::min(zlo, in.ground_m[k]), zhi = std::max(zhi, in.ground_m[k]);
  }
  const double zpad = std::max(1.0, 0.08 * (zhi - zlo));
  zlo -= zpad, zhi += zpad;
  auto X = [&](double s) { return plot.x + (s - s0) / (s1 - s0) * plot.width; };
  auto Y = [&](double z) { return plot.y + plot.height - (z - zlo) / (zhi - zlo) * plot.height; };
  // Grid and axes.
  const double sx = nice_step(s1 - s0, 8), sz = nice_step(zhi - zlo, 5);
  // Distances in km once the path is longer than 10 km, every tick in the same unit.
  const bool km = s1 - s0 >= 10000.0;
  for (double s = std::ceil(s0 / sx) * sx; s <= s1 + 1e-9; s += sx) {
    const int x = int(std::lround(X(s)));
    cv::line(img, {x, plot.y}, {x, plot.y + plot.height}, kGrid, 1);
    const std::string t = km ? fmt::format("{:g}", s / 1000.0) : fmt::format("{:g}", s);
    text(img, t, {x - text_width(t) / 2, plot.y + plot.height + 18}, kInk);
  }
  for (double z = std::ceil(zlo / sz) * sz; z <= zhi + 1e-9; z += sz) {
    const int y = int(std::lround(Y(z)));
    cv::line(img, {plot.x, y}, {plot.x + plot.width, y}, kGrid, 1);
    const std::string t = fmt::format("{:g}", std::abs(z) < 1e-9 * sz ? 0.0 : z);  // no "-0"
    text(img, t, {plot.x - 8 - text_width(t), y + 5}, kAltitude);
  }
  // The surface under the path, filled down to the axis.
  for (std::size_t k = 0; k + 1 < n; ++k) {
    if (!std::isfinite(in.ground_m[k]) || !std::isfinite(in.ground_m[k + 1])) continue;
    const std::vector<cv::Point> quad = {{int(X(in.distance_m[k])), int(Y(in.ground_m[k]))},
                                         {int(X(in.distance_m[k + 1])), int(Y(in.ground_m[k + 1]))},
                                         {int(X(in.distance_m[k + 1])), plot.y + plot.height},
                                         {int(X(in.distance_m[k])), plot.y + plot.height}};
    cv::fillConvexPoly(img, quad, kGround, cv::LINE_AA);
  }
  std::vector<cv::Point> alt;
  for (std::size_t k = 0; k < n; ++k)
    alt.emplace_back(int(std::lround(X(in.distance_m[k]))), int(std::lround(Y(in.altitude_m[k]))));
  cv::polylines(img, alt, false, kAltitude, 2, cv::LINE_AA);
  // Speed on its own axis at the right.
  if (!in.speed_mps.empty()) {
    const double vmax = std::max(1e-9, *std::max_element(in.speed_mps.begin(), in.speed_mps.end())) * 1.1;
    auto V = [&](double v) { return plot.y + plot.height - v / vmax * plot.height; };
    const double sv = nice_step(vmax, 5);
    for (double v = 0; v <= vmax + 1e-9; v += sv) {
      const std::string t = fmt::format("{:g}", v);
      text(img, t, {plot.x + plot.width + 8, int(std::lround(V(v))) + 5}, kSpeed);
    }
    std::vector<cv::Point> sp;
    for (std::size_t k = 0; k < n; ++k)
      sp.emplace_back(int(std::lround(X(in.distance_m[k]))), int(std::lround(V(in.speed_mps[k]))));
    cv::polylines(img, sp, false, kSpeed, 2, cv::LINE_AA);
    text(img, "speed (m/s)", {width - 8 - text_width("speed (m/s)"), plot.y - 10}, kSpeed);
  }
  for (double w : in.waypoint_m) {
    const int x = int(std::lround(X(w)));
    const std::vector<cv::Point> tri = {{x, plot.y}, {x - 5, plot.y - 9}, {x + 5, plot.y - 9}};
    cv::fillConvexPoly(img, tri, kInk, cv::LINE_AA);
  }
  cv::rectangle(img, plot, kInk, 1);
  text(img, "altitude (m)", {8, plot.y - 10}, kAltitude);
  text(img, std::string("distance along the path (") + (km ? "km" : "m") + "); grey: the surface under it; triangles: waypoints",
       {plot.x, plot.y + plot.height + 38}, kInk);
  text(img, in.title, {plot.x, 22}, kInk, 0.55);
  return img;
}

}  // namespace

void write_map_with_profile(const std::string& path, const HeatmapInput& map, const ProfileInput& p,
                            const std::string& map_json_path) {
  const std::size_t n = p.distance_m.size();
  if (n < 2 || p.altitude_m.size() != n || p.ground_m.size() != n || (!p.speed_mps.empty() && p.speed_mps.size() != n))
    throw Error(ErrorCategory::kInternal, "profile: distance, altitude, ground and speed differ in size", path);
  detail::RenderedHeatmap top;
  cv::Mat out;
  try {
    top = detail::render_heatmap(map);
    const cv::Mat3b panel = render_profile(p, top.image.cols);
    cv::vconcat(top.image, panel, out);
  } catch (const cv::Exception& e) {
    throw Error(ErrorCategory::kInternal, "map with profile: OpenCV failed while drawing: " + e.msg, path);
  }
  io::write_path_atomically(path, [&](const std::string& tmp) {
    if (!cv::imwrite(tmp, out)) throw_io_error(path, "cannot write PNG");
  });
  if (!map_json_path.empty()) detail::write_map_sidecar(map_json_path, path, map, top.layout);
}

}  // namespace vantage::report
