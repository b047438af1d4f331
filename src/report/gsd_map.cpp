#include "vantage/report/gsd_map.hpp"

#include <fmt/format.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>

#include "json_file.hpp"
#include "report/heatmap_render.hpp"
#include "report/map_sidecar.hpp"
#include "vantage/core/error.hpp"
#include "vantage/io/atomic_file.hpp"

namespace vantage::report {

namespace {
constexpr int kMarginPx = 40, kTitlePx = 40, kBarPx = 110;
// Bins of the colour bar the sidecar's legend lists (the bar's five ticks bound them).
constexpr int kLegendBins = 4;

}  // namespace

std::pair<double, double> gsd_scale(std::initializer_list<std::span<const float>> maps) {
  std::vector<float> all;
  for (const std::span<const float> m : maps)
    for (float g : m)
      if (std::isfinite(g)) all.push_back(g);
  if (all.empty()) return {0.0, 1.0};
  std::sort(all.begin(), all.end());
  const double lo = all.front();
  double hi = all[std::min(all.size() - 1, static_cast<std::size_t>(0.99 * static_cast<double>(all.size())))];
  if (!(hi > lo)) hi = lo + 1e-3;
  return {lo, hi};
}

void write_gsd_map(const std::string& path, const GsdMapInput& in, const std::string& map_json_path) {
  const auto* t = in.target;
  if (!t || !t->is_raster()) throw_usage_error("GSD map: needs a raster target");
  if (in.best_gsd_cm.size() != t->size()) throw_usage_error("GSD map: one GSD per target sample expected");
  if (in.hillshade && in.hillshade->size() != std::size_t(t->nx) * std::size_t(t->ny))
    throw_usage_error("GSD map: one hillshade value per raster cell expected");
  const int longest = std::max(200, in.long_side_px);
  const double px = static_cast<double>(longest) / std::max(t->nx, t->ny);
  const int w = std::max(1, static_cast<int>(std::lround(t->nx * px))),
            h = std::max(1, static_cast<int>(std::lround(t->ny * px)));
  // A band under the map says what the two colours outside the ramp mean.
  constexpr int kKeyPx = 28;
  cv::Mat image(h + kTitlePx + 2 * kMarginPx + kKeyPx, w + kBarPx + 2 * kMarginPx, CV_8UC3, cv::Scalar(255, 255, 255));
  // Viridis ramp of 256 steps, the same perceptual scale as the coverage heatmaps' colour bar.
  cv::Mat ramp(1, 256, CV_8UC1), colours;
  for (int k = 0; k < 256; ++k) ramp.at<std::uint8_t>(0, k) = static_cast<std::uint8_t>(k);
  cv::applyColorMap(ramp, colours, cv::COLORMAP_VIRIDIS);
  const double lo = in.scale_lo_cm, hi = std::max(in.scale_hi_cm, lo + 1e-9);
  const std::string unit = in.unit.empty() ? "" : " " + in.unit;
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
        v = std::isfinite(g) ? colour_of(g) : cv::Vec3b(kGsdMissingRgb[2], kGsdMissingRgb[1], kGsdMissingRgb[0]);
      }
      if (in.hillshade) v = detail::shaded(v, (*in.hillshade)[static_cast<std::size_t>(j) * t->nx + i]);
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
    cv::putText(image, fmt::format("{}{:.2f}{}", k == 4 ? ">=" : "", v, unit), cv::Point(bar.x + bar.width + 4, y + 5),
                cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  cv::putText(image, detail::hershey_text(in.quantity), cv::Point(bar.x, bar.y - 8), cv::FONT_HERSHEY_SIMPLEX, 0.45,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  const int ky = map.y + h + 10;
  const std::pair<cv::Scalar, const char*> keys[] = {
      {cv::Scalar(kGsdMissingRgb[2], kGsdMissingRgb[1], kGsdMissingRgb[0]), in.missing_label.c_str()},
      {cv::Scalar(200, 200, 200), "no target (outside the area or no surface)"}};
  int kx = map.x;
  std::vector<cv::Rect> key_swatch;
  for (const auto& [colour, text] : keys) {
    key_swatch.emplace_back(kx, ky, 22, 12);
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
  if (map_json_path.empty()) return;
  // The sidecar: what the report's viewer needs to show the map zoomable, with its legend as
  // text (each swatch cut out of this PNG) and its waypoints and holes as markers.
  nlohmann::ordered_json j;
  j["title"] = in.title;
  j["canvas_px"] = {image.cols, image.rows};
  j["map_px"] = {map.x, map.y, map.width, map.height};
  j["extent"] = {t->x0, t->y0, t->x0 + t->nx * t->resolution_m, t->y0 + t->ny * t->resolution_m};
  // Shares of the target area per bin of the colour bar (the top bin holds the clamped values).
  std::array<double, kLegendBins> bin_area{};
  double unseen = 0.0, total = 0.0;
  for (std::size_t k = 0; k < in.best_gsd_cm.size(); ++k) {
    const double a = t->area_m2[k], g = in.best_gsd_cm[k];
    total += a;
    if (!std::isfinite(g)) {
      unseen += a;
      continue;
    }
    const int b = std::clamp(static_cast<int>(std::floor((g - lo) / (hi - lo) * kLegendBins)), 0, kLegendBins - 1);
    bin_area[static_cast<std::size_t>(b)] += a;
  }
  auto share = [&](double a) { return total > 0 ? fmt::format("{:.1f} %", 100.0 * a / total) : std::string("–"); };
  auto& legend = j["legend"] = nlohmann::ordered_json::array();
  legend.push_back({{"text", in.legend_heading}, {"value", "share of area"}, {"heading", true}});
  for (int b = 0; b < kLegendBins; ++b) {
    const double v0 = lo + (hi - lo) * b / kLegendBins, v1 = lo + (hi - lo) * (b + 1) / kLegendBins;
    // A slice of the colour bar from the middle of the bin (the bar runs finest at the bottom).
    const int y_mid = bar.y + static_cast<int>(std::lround((h - 1) * (1.0 - (b + 0.5) / kLegendBins)));
    const int sh = std::min(12, h);
    const int sy = std::clamp(y_mid - sh / 2, bar.y, bar.y + h - sh);
    legend.push_back(
        {{"text", b + 1 == kLegendBins ? fmt::format("≥ {:.2f}{}", v0, unit) : fmt::format("{:.2f} – {:.2f}{}", v0, v1, unit)},
         {"value", share(bin_area[static_cast<std::size_t>(b)])},
         {"heading", false},
         {"swatch_px", {bar.x + 1, sy, bar.width - 2, sh}}});
  }
  legend.push_back({{"text", in.missing_label},
                    {"value", share(unseen)},
                    {"heading", false},
                    {"swatch_px", {key_swatch[0].x, key_swatch[0].y, key_swatch[0].width, key_swatch[0].height}}});
  legend.push_back({{"text", "no target (outside the area or no surface)"},
                    {"value", ""},
                    {"heading", false},
                    {"swatch_px", {key_swatch[1].x, key_swatch[1].y, key_swatch[1].width, key_swatch[1].height}}});
  auto& wps = j["waypoints"] = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < in.waypoints.size(); ++i)
    wps.push_back({{"number", i + 1},
                   {"x", in.waypoints[i].x()},
                   {"y", in.waypoints[i].y()},
                   {"z", in.waypoints[i].z()},
                   {"added", false}});
  // Never-seen regions, as the audit finds them (8-connected cells, largest first).
  std::vector<std::uint32_t> seen(in.best_gsd_cm.size());
  for (std::size_t k = 0; k < seen.size(); ++k) seen[k] = std::isfinite(in.best_gsd_cm[k]) ? 1u : 0u;
  detail::put_sidecar_holes(j, *t, seen);
  detail::write_json_file(map_json_path, j);
}

}  // namespace vantage::report
