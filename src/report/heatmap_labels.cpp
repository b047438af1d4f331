// Collision-aware label placement for the heatmap (waypoint numbers, warning texts).
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>

#include "report/heatmap_render.hpp"

namespace vantage::report::detail {

namespace {
// Share of a stride's labels that must fit before we accept it. Below 1 so that a few labels lost
// in a dense corner do not force a coarser numbering on the whole map.
constexpr double kMinPlacedShare = 0.9;
// Gap between a symbol's edge and its label, pixels.
constexpr double kLabelGapPx = 2.0;
}  // namespace

LabelPlacer::LabelPlacer(cv::Size area, TextStyle style) : occupied_(area, 0), style_(style) {}

void LabelPlacer::block_disc(const cv::Point2d& centre, double radius_px) {
  cv::circle(occupied_, cv::Point(cvRound(centre.x), cvRound(centre.y)), std::max(1, cvRound(radius_px)),
             cv::Scalar(255), cv::FILLED);
}

std::optional<PlacedLabel> LabelPlacer::place(const cv::Point2d& anchor, double clearance_px,
                                              const std::string& text) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, style_.scale, style_.thickness, &baseline);
  // The white halo drawn around the text is one stroke wider on each side.
  const int halo = style_.thickness + 1;
  const int w = size.width + 2 * halo;
  const int h = size.height + baseline + 2 * halo;
  const double d = clearance_px + kLabelGapPx;
  // Upper right first (reads naturally next to a dot), then the other corners.
  const std::array<cv::Point2d, 4> corners = {cv::Point2d(anchor.x + d, anchor.y - d - h),
                                              cv::Point2d(anchor.x + d, anchor.y + d),
                                              cv::Point2d(anchor.x - d - w, anchor.y - d - h),
                                              cv::Point2d(anchor.x - d - w, anchor.y + d)};
  const cv::Rect area(0, 0, occupied_.cols, occupied_.rows);
  for (const cv::Point2d& c : corners) {
    const cv::Rect box(cvRound(c.x), cvRound(c.y), w, h);
    if ((box & area) != box) continue;
    if (cv::countNonZero(occupied_(box)) > 0) continue;
    occupied_(box).setTo(255);
    return PlacedLabel{box, cv::Point(box.x + halo, box.y + halo + size.height)};
  }
  return std::nullopt;
}

LabelPlacer LabelPlacer::clone() const {
  LabelPlacer copy(*this);
  copy.occupied_ = occupied_.clone();
  return copy;
}

WaypointLabels place_waypoint_labels(const LabelPlacer& placer, const std::vector<cv::Point2d>& anchors,
                                     double clearance_px) {
  WaypointLabels best;
  const std::size_t n = anchors.size();
  if (n == 0) return best;
  for (std::size_t stride = 1;; ) {
    // The first and the last waypoint always get a number: they tell where the plan starts and ends.
    std::vector<std::size_t> wanted = {0};
    if (n > 1) wanted.push_back(n - 1);
    for (std::size_t i = stride - 1; i + 1 < n; i += stride)
      if (i != 0) wanted.push_back(i);
    LabelPlacer trial = placer.clone();
    WaypointLabels result;
    result.stride = static_cast<int>(stride);
    for (std::size_t i : wanted) {
      if (auto label = trial.place(anchors[i], clearance_px, std::to_string(i + 1))) {
        result.waypoint.push_back(i);
        result.labels.push_back(*label);
      }
    }
    const bool good = static_cast<double>(result.labels.size()) >= kMinPlacedShare * static_cast<double>(wanted.size());
    best = std::move(result);
    if (good || stride >= n) break;
    // 1, 2, 5, 10, 20, 50, …: round strides so that a reader can count along the path.
    const std::size_t decade = [&] {
      std::size_t p = 1;
      while (p * 10 <= stride) p *= 10;
      return p;
    }();
    const std::size_t lead = stride / decade;
    stride = lead == 1 ? 2 * decade : lead == 2 ? 5 * decade : 10 * decade;
  }
  return best;
}

}  // namespace vantage::report::detail
