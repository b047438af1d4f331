#include "vantage/report/gsd_map.hpp"

#include <fmt/format.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "report/heatmap_render.hpp"
#include "vantage/core/error.hpp"
#include "vantage/io/atomic_file.hpp"

namespace vantage::report {

namespace {
constexpr int kMarginPx = 40, kTitlePx = 40, kBarPx = 110;
}  // namespace

std::pair<double, double> gsd_scale(const std::vector<const std::vector<float>*>& maps) {
  std::vector<float> all;
  for (const auto* m : maps)
    for (float g : *m)
      if (std::isfinite(g)) all.push_back(g);
  if (all.empty()) return {0.0, 1.0};
  std::sort(all.begin(), all.end());
  const double lo = all.front();
  double hi = all[std::min(all.size() - 1, static_cast<std::size_t>(0.99 * static_cast<double>(all.size())))];
  if (!(hi > lo)) hi = lo + 1e-3;
  return {lo, hi};
}

void write_gsd_map(const std::string& path, const GsdMapInput& in) {
  const auto* t = in.target;
  if (!t || !t->is_raster()) throw_usage_error("GSD map: needs a raster target");
  if (in.best_gsd_cm.size() != t->size()) throw_usage_error("GSD map: one GSD per target sample expected");
  const int longest = std::max(200, in.long_side_px);
  const double px = static_cast<double>(longest) / std::max(t->nx, t->ny);
  const int w = std::max(1, static_cast<int>(std::lround(t->nx * px))), h = std::max(1, static_cast<int>(std::lround(t->ny * px)));
  // A band under the map says what the two colours outside the ramp mean.
  constexpr int kKeyPx = 28;
  cv::Mat image(h + kTitlePx + 2 * kMarginPx + kKeyPx, w + kBarPx + 2 * kMarginPx, CV_8UC3, cv::Scalar(255, 255, 255));
  // Viridis ramp of 256 steps, the same perceptual scale as the coverage heatmaps' colour bar.
  cv::Mat ramp(1, 256, CV_8UC1), colours;
  for (int k = 0; k < 256; ++k) ramp.at<std::uint8_t>(0, k) = static_cast<std::uint8_t>(k);
  cv::applyColorMap(ramp, colours, cv::COLORMAP_VIRIDIS);
  const double lo = in.scale_lo_cm, hi = std::max(in.scale_hi_cm, lo + 1e-9);
  auto colour_of = [&](double g) {
    const int k = static_cast<int>(std::clamp((g - lo) / (hi - lo), 0.0, 1.0) * 255.0 + 0.5);
    return colours.at<cv::Vec3b>(0, k);
  };
  const cv::Rect map(kMarginPx, kMarginPx + kTitlePx, w, h);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const int i = std::min(t->nx - 1, static_cast<int>(c / px));
      const int j = std::min(t->ny - 1, t->ny - 1 - static_cast<int>(r / px));
      const int s = t->cell_sample[static_cast<std::size_t>(j) * t->nx + i];
      cv::Vec3b v(200, 200, 200);
      if (s >= 0) {
        const float g = in.best_gsd_cm[static_cast<std::size_t>(s)];
        v = std::isfinite(g) ? colour_of(g) : cv::Vec3b(255, 0, 255);
      }
      image.at<cv::Vec3b>(map.y + r, map.x + c) = v;
    }
  for (const Vec3& p : in.waypoints) {
    const cv::Point q(map.x + static_cast<int>((p.x() - t->x0) / t->resolution_m * px),
                      map.y + h - static_cast<int>((p.y() - t->y0) / t->resolution_m * px));
    cv::circle(image, q, 6, cv::Scalar(0, 0, 0), cv::FILLED, cv::LINE_AA);
    cv::circle(image, q, 4, cv::Scalar(255, 255, 255), cv::FILLED, cv::LINE_AA);
  }
  cv::putText(image, detail::hershey_text(in.title), cv::Point(kMarginPx, kMarginPx + 12), cv::FONT_HERSHEY_SIMPLEX, 0.5,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  // Colour bar: finest at the bottom, five labelled ticks; the top is "≥" the upper value.
  const cv::Rect bar(map.x + w + 20, map.y, 24, h);
  for (int r = 0; r < h; ++r)
    cv::line(image, cv::Point(bar.x, bar.y + r), cv::Point(bar.x + bar.width - 1, bar.y + r),
             cv::Scalar(colour_of(hi - (hi - lo) * r / std::max(1, h - 1))), 1);
  cv::rectangle(image, bar, cv::Scalar(0, 0, 0), 1);
  for (int k = 0; k <= 4; ++k) {
    const int y = bar.y + (h - 1) * (4 - k) / 4;
    const double v = lo + (hi - lo) * k / 4.0;
    cv::putText(image, fmt::format("{}{:.2f} cm", k == 4 ? ">=" : "", v), cv::Point(bar.x + bar.width + 4, y + 5),
                cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  cv::putText(image, "GSD", cv::Point(bar.x, bar.y - 8), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  const int ky = map.y + h + 10;
  const std::pair<cv::Scalar, const char*> keys[] = {{cv::Scalar(255, 0, 255), "never seen"},
                                                     {cv::Scalar(200, 200, 200), "no target (outside the area or no surface)"}};
  int kx = map.x;
  for (const auto& [colour, text] : keys) {
    cv::rectangle(image, cv::Rect(kx, ky, 22, 12), colour, cv::FILLED);
    cv::rectangle(image, cv::Rect(kx, ky, 22, 12), cv::Scalar(90, 90, 90), 1);
    cv::putText(image, text, cv::Point(kx + 30, ky + 11), cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    int base = 0;
    kx += 30 + cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, 0.42, 1, &base).width + 30;
  }
  io::write_path_atomically(path, [&](const std::string& tmp) {
    bool ok = false;
    try {
      ok = cv::imwrite(tmp, image);
    } catch (const cv::Exception& e) {
      throw_io_error(path, "cannot write PNG: " + e.msg);
    }
    if (!ok) throw_io_error(path, "cannot write PNG");
  });
}

}  // namespace vantage::report
