#pragma once
/// Coverage heatmaps as PNG (OpenCV). Pure rendering: takes a raster target, per-sample values
/// and overlays, writes one image atomically.
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "vantage/core/types.hpp"
#include "vantage/coverage/target.hpp"

namespace vantage::report {

/// A marker the map should show (an unsafe leg spot, a hole centroid …), input coordinates.
struct MapMarker {
  Vec2 xy;
  std::string label;
};

/// A piece of a flown path, input coordinates: a straight segment or an arc at the turning radius.
struct MapTrackPiece {
  std::vector<Vec2> points;  ///< a polyline, ≥ 2 points
  bool arc = false;
  bool start = false;  ///< an aircraft starts at its first point (marked)
  /// When finite: the piece is coloured by this value's bin (HeatmapInput::track_bins) instead of
  /// the straight/arc colours — a speed or an altitude.
  double value = std::numeric_limits<double>::quiet_NaN();
};

/// A stretch of the route coloured by the pilot's line of sight (coverage/line_of_sight.hpp).
struct MapSightPiece {
  Vec2 a, b;                   ///< input coordinates
  bool lost = false;           ///< out of every observer's sight (drawn thick, in a colour of its own)
  std::vector<Vec2> via = {};  ///< points between a and b of a curved stretch (a flown path's), in order
};

struct HeatmapInput {
  const coverage::Target* target = nullptr;  ///< must be a raster target
  std::vector<std::uint32_t> count;          ///< per sample multiplicity (size = target samples)
  std::vector<Vec3> waypoints;               ///< drawn as numbered dots (1-based numbers)
  std::vector<char> waypoint_added;          ///< optional, per waypoint: 1 = added by the planner (drawn apart)
  bool draw_path = false;                    ///< connect the waypoints in order
  /// Camera positions between the waypoints (where a plan's triggers fire), drawn as small dark
  /// dots under the numbered waypoints; empty: none drawn.
  std::vector<Vec3> cameras;
  std::string cameras_label = "camera position (plan trigger)";  ///< their legend row
  /// The flown path (a tour), drawn instead of the straight waypoint path when not empty:
  /// straight pieces and arcs in two colours, the start marked, arrows in the flight direction.
  std::vector<MapTrackPiece> track;
  /// Upper edges of the colour bins of the pieces' values, ascending (at most 6); with
  /// `track_value_name` ("speed", "m/s") for the legend. Unused when no piece has a value.
  std::vector<double> track_bins;
  std::string track_value_name, track_value_unit;
  /// When not empty: `count` holds a bin (1 … at most 7, 0 = never seen) of another value, and
  /// bin_labels[b − 1] names bin b in the legend (e.g. "<= 60 s"), under `legend_heading`.
  std::vector<std::string> bin_labels;
  std::string legend_heading;
  std::vector<std::string> legend_notes;  ///< small lines under the heading (what the colours show)
  /// Optional, per sample: the best GSD, cm (inf = not seen). When one class of the multiplicity
  /// legend holds nearly every target cell and doubling bins of the counts do not split it, the
  /// map shows GSD bins instead (heatmap_classes.hpp); empty: never.
  std::vector<float> gsd_cm;
  std::string title;                            ///< e.g. "city_small — coverage 93.4 %"
  std::optional<std::vector<float>> hillshade;  ///< optional, per raster cell, 0..1, shown under the colours
  std::vector<MapMarker> warnings;              ///< drawn as red crosses with labels
  /// The route by line of sight, drawn over the path: in sight thin cyan, lost thick orange.
  std::vector<MapSightPiece> sight;
  /// The pilots and radio antennas, drawn as labelled diamonds.
  std::vector<MapMarker> observers;
  int long_side_px = 1400;  ///< output size of the long side of the map (≥ 1000)
  /// A map of a reduced raster (a tiled audit's): when not empty, the cells of the full raster
  /// seen exactly k times, [k], so that the legend states the true shares and colour bins, and
  /// the full raster's cell size and size for its note.
  std::vector<std::uint64_t> full_count_histogram;
  double full_resolution_m = 0.0;
  int full_nx = 0, full_ny = 0;
};

/// Renders a multiplicity heatmap: discrete colours for 1, 2, … seen counts with a colour bar,
/// never-seen target cells in a distinct colour, no-target cells in another, waypoints numbered,
/// a scale bar in metres and the title. Writes PNG to `path` atomically and, when `map_json_path`
/// is not empty, the map's sidecar there (map rectangle, extent, legend rows, waypoints: what the
/// HTML report's zoomable viewer reads).
void write_coverage_heatmap(const std::string& path, const HeatmapInput& input, const std::string& map_json_path = "");

/// Silences OpenCV's own logging (its warnings would precede vantage's one-line errors on
/// stderr); failures still come back as exceptions. Process-wide, call once at start.
void quiet_opencv();

}  // namespace vantage::report
