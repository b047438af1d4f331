#pragma once
/// Private to the coverage heatmap: palette, layout, label placement and drawing. Split from
/// heatmap.cpp so that the tests can ask where things were drawn and which colour a count got.
/// OpenCV types are fine here: this header lives in src/ and never reaches the public API.
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "vantage/report/heatmap.hpp"

namespace vantage::report::detail {

/// Counts 1 … 7 get a colour each and everything from 8 up shares one ("8+"): readers cannot tell
/// neighbouring steps of a longer discrete ramp apart, and the colour bar would grow past the map.
inline constexpr int kMaxCountBins = 8;

/// The bins of the colour bar for one image: 1 … bins; the last one is open ("8+") when counts
/// above kMaxCountBins exist. bins = 0 when no cell was seen at all.
struct CountBins {
  int bins = 0;
  bool open_top = false;

  /// 0 for never seen, else 1 … bins.
  int bin_of(std::uint32_t count) const;
  /// Legend text, e.g. "seen by 1 camera", "seen by 3 cameras", "seen by 8+ cameras".
  std::string label(int bin) const;
};

/// Bins for a largest count of `max_count`.
CountBins make_count_bins(std::uint32_t max_count);

/// BGR colour of count bin 1 … kMaxCountBins. Fixed across images (not stretched to the largest
/// count) so that heatmaps of two plans of the same area can be compared side by side.
cv::Vec3b count_colour(int bin);
/// `colour` under a hillshade value (0..1; not finite: unshaded): times 0.55 + 0.45 · shade, the
/// floor keeping the darkest slopes from turning every colour black. Shared by every map.
cv::Vec3b shaded(cv::Vec3b colour, float shade);
/// BGR colours of the cell classes that are not counts.
cv::Vec3b never_seen_colour();
cv::Vec3b no_surface_colour();  ///< base colour; every few pixels a darker hatch line
cv::Vec3b outside_colour();

/// A Hershey font size: cv::putText scale and stroke thickness.
struct TextStyle {
  double scale = 0.5;
  int thickness = 1;
};

/// Hershey fonts only have printable ASCII: maps common typography (— – · × ° ² µ …) to ASCII and
/// anything else to '?', so that a title like "city — 93 %" does not render as "city ??? 93 %".
std::string hershey_text(const std::string& utf8);

/// What a legend row shows in its swatch.
enum class LegendSymbol {
  kNone,
  kCount,
  kNeverSeen,
  kNoSurface,
  kOutside,
  kWaypoint,
  kAddedWaypoint,
  kPath,
  kTrackStraight,
  kTrackArc,
  kTrackValue,
  kTrackStart,
  kWarning,
  kNorth,
  kCamera,
  kSightClear,
  kSightLost,
  kObserver
};

/// One row of the legend, canvas pixels.
struct LegendRow {
  LegendSymbol symbol = LegendSymbol::kNone;  ///< kNone: a heading or a note, no swatch
  int bin = 0;                                ///< for kCount
  std::string text;                           ///< left column
  std::string value;                          ///< right column (share of target cells), may be empty
  TextStyle style;
  cv::Rect swatch;
  cv::Point text_origin, value_origin;
};

/// Where everything went. All rectangles in canvas pixels unless a name says map pixels.
struct HeatmapLayout {
  cv::Size canvas;
  std::string title;  ///< ASCII, possibly shortened to fit
  TextStyle title_style;
  cv::Point title_origin;
  /// The map. Raster cell (i, j) covers columns [i·w/nx, (i+1)·w/nx) and, north up, rows
  /// [(ny-1-j)·h/ny, (ny-j)·h/ny) of this rectangle.
  cv::Rect map;
  std::vector<LegendRow> legend;
  cv::Point scale_bar_origin;  ///< left end, top of the bar
  int scale_bar_px = 0;
  double scale_bar_m = 0.0;
  int dot_radius_px = 0;
  int label_stride = 0;               ///< every k-th waypoint numbered (0: no waypoints)
  int track_bins = 0;                 ///< value bins of a valued track (0: straight/arc colours)
  std::vector<cv::Rect> label_boxes;  ///< map pixels, one per placed waypoint or warning label

  /// The legend row with this symbol (and bin, for kCount), or nullptr.
  const LegendRow* find(LegendSymbol symbol, int bin = 0) const;
};

struct RenderedHeatmap {
  cv::Mat image;  ///< 8-bit BGR
  HeatmapLayout layout;
};

/// Validates `input` (throws vantage::Error naming the mismatch) and draws the heatmap.
/// Single-threaded; O(canvas pixels + waypoints · label area).
RenderedHeatmap render_heatmap(const HeatmapInput& input);

/// A label placed next to an anchor, map pixels: `box` is what it covers, `origin` goes to putText.
struct PlacedLabel {
  cv::Rect box;
  cv::Point origin;
};

/// Places text labels in an area without overlapping each other or blocked symbols (greedy: the
/// first free one of six positions around the anchor wins). Cheap to copy via clone().
class LabelPlacer {
 public:
  LabelPlacer(cv::Size area, TextStyle style);
  /// Marks a disc (a symbol) that labels must not cover.
  void block_disc(const cv::Point2d& centre, double radius_px);
  /// Places `text` beside a symbol of radius `clearance_px` at `anchor`; nullopt when no position
  /// is free and inside the area, unless `force`: then it goes to the upper right, moved inside the
  /// area, covering whatever is there. A placed label blocks its box.
  std::optional<PlacedLabel> place(const cv::Point2d& anchor, double clearance_px, const std::string& text, bool force = false);
  LabelPlacer clone() const;
  cv::Size area() const { return occupied_.size(); }
  /// Size of the box a label with `text` takes, plate included.
  cv::Size box_size(const std::string& text) const;

 private:
  /// Room around the text for the plate drawn behind it.
  int padding() const { return style_.thickness + 1; }

  cv::Mat1b occupied_;
  TextStyle style_;
};

/// Numbers for waypoints at `anchors` (map pixels): every k-th (and the first and last), with k the
/// smallest of 1, 2, 5, 10, 20, … for which nearly all of them fit without collisions and together
/// they cover only a small share of the map.
struct WaypointLabels {
  int stride = 0;
  std::vector<std::size_t> waypoint;  ///< 0-based index of each placed label
  std::vector<PlacedLabel> labels;
};
WaypointLabels place_waypoint_labels(const LabelPlacer& placer, const std::vector<cv::Point2d>& anchors, double clearance_px);

}  // namespace vantage::report::detail
