// Collision-aware label placement for the heatmap (waypoint numbers, warning texts).
#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "report/heatmap_render.hpp"

namespace vantage::report::detail {

namespace {
// Share of a stride's labels that must fit before we accept it. Below 1 so that a few labels lost
// in a dense corner do not force a coarser numbering on the whole map.
constexpr double kMinPlacedShare = 0.9;
// Largest share of the map that waypoint numbers may cover: they sit on plates that hide the
// colours below, and the colours are what the map is for.
constexpr double kMaxLabelCover = 0.06;
// Gap between a symbol's edge and its label, pixels.
constexpr double kLabelGapPx = 2.0;
// 1, 2, 5, 10, 20, 50, …: round strides, so that a reader can count along the path.
std::size_t next_round_stride(std::size_t stride) {
  std::size_t decade = 1;
  while (decade * 10 <= stride) decade *= 10;
  const std::size_t lead = stride / decade;
  return lead == 1 ? 2 * decade : lead == 2 ? 5 * decade : 10 * decade;
}
}  // namespace

LabelPlacer::LabelPlacer(cv::Size area, TextStyle style) : occupied_(area, 0), style_(style) {}

void LabelPlacer::block_disc(const cv::Point2d& centre, double radius_px) {
  cv::circle(occupied_, cv::Point(cvRound(centre.x), cvRound(centre.y)), std::max(1, cvRound(radius_px)), cv::Scalar(255),
             cv::FILLED);
}

cv::Size LabelPlacer::box_size(const std::string& text) const {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, style_.scale, style_.thickness, &baseline);
  return {size.width + 2 * padding(), size.height + baseline + 2 * padding()};
}

std::optional<PlacedLabel> LabelPlacer::place(const cv::Point2d& anchor, double clearance_px, const std::string& text,
                                              bool force) {
  const int text_h = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, style_.scale, style_.thickness, nullptr).height;
  const cv::Size box_px = box_size(text);
  const int w = box_px.width, h = box_px.height, pad = padding();
  const double d = clearance_px + kLabelGapPx;
  // Upper right first (reads naturally next to a dot), then the other corners, then the sides.
  const std::array<cv::Point2d, 6> positions = {
      cv::Point2d(anchor.x + d, anchor.y - d - h),     cv::Point2d(anchor.x + d, anchor.y + d),
      cv::Point2d(anchor.x - d - w, anchor.y - d - h), cv::Point2d(anchor.x - d - w, anchor.y + d),
      cv::Point2d(anchor.x + d, anchor.y - h / 2.0),   cv::Point2d(anchor.x - d - w, anchor.y - h / 2.0)};
  const cv::Rect area(0, 0, occupied_.cols, occupied_.rows);
  const auto take = [&](const cv::Rect& box) {
    occupied_(box).setTo(255);
    return PlacedLabel{box, cv::Point(box.x + pad, box.y + pad + text_h)};
  };
  for (const cv::Point2d& c : positions) {
    const cv::Rect box(cvRound(c.x), cvRound(c.y), w, h);
    if ((box & area) != box) continue;
    if (cv::countNonZero(occupied_(box)) > 0) continue;
    return take(box);
  }
  if (!force) return std::nullopt;
  // Nothing free: the upper right corner, pushed back inside the area.
  cv::Rect box(cvRound(positions[0].x), cvRound(positions[0].y), w, h);
  box.x = std::clamp(box.x, 0, std::max(0, area.width - w));
  box.y = std::clamp(box.y, 0, std::max(0, area.height - h));
  box &= area;
  if (box.empty()) return std::nullopt;
  return take(box);
}

LabelPlacer LabelPlacer::clone() const {
  LabelPlacer copy(*this);
  copy.occupied_ = occupied_.clone();
  return copy;
}

WaypointLabels place_waypoint_labels(const LabelPlacer& placer, const std::vector<cv::Point2d>& anchors, double clearance_px) {
  WaypointLabels best;
  const std::size_t n = anchors.size();
  if (n == 0) return best;
  for (std::size_t stride = 1;;) {
    // The first and the last waypoint always get a number: they tell where the plan starts and ends.
    std::vector<std::size_t> wanted = {0};
    if (n > 1) wanted.push_back(n - 1);
    for (std::size_t i = stride - 1; i + 1 < n; i += stride)
      if (i != 0) wanted.push_back(i);
    // Skip strides whose labels could not fit under the cover limit even if every one were a
    // single digit: that saves simulating them on plans with thousands of waypoints.
    const bool hopeless = static_cast<double>(wanted.size()) * placer.box_size("8").area() >
                          kMaxLabelCover * static_cast<double>(placer.area().area());
    if (hopeless && stride < n) {
      stride = next_round_stride(stride);
      continue;
    }
    LabelPlacer trial = placer.clone();
    WaypointLabels result;
    result.stride = static_cast<int>(stride);
    for (std::size_t i : wanted) {
      // Start and end are forced onto the map even when dots cover it all: a reader needs them most.
      const bool force = i == 0 || i + 1 == n;
      if (auto label = trial.place(anchors[i], clearance_px, std::to_string(i + 1), force)) {
        result.waypoint.push_back(i);
        result.labels.push_back(*label);
      }
    }
    double cover_px = 0.0;
    for (const PlacedLabel& l : result.labels) cover_px += l.box.area();
    const bool good = static_cast<double>(result.labels.size()) >= kMinPlacedShare * static_cast<double>(wanted.size()) &&
                      cover_px <= kMaxLabelCover * static_cast<double>(placer.area().area());
    best = std::move(result);
    if (good || stride >= n) break;
    stride = next_round_stride(stride);
  }
  return best;
}

}  // namespace vantage::report::detail
