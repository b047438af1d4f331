#pragma once
/// Dubins paths: the shortest path of a car that moves forward only, at constant speed, with a
/// minimum turning radius ρ (the paper's eq. 1, the fixed-wing model of Sec. 2.2.2). Dubins (1957)
/// showed that it is one of six words of arcs (L left, R right, of radius ρ) and straight
/// segments (S): LSL, LSR, RSL, RSR, RLR, LRL. Each word has a closed form; the shortest feasible
/// one is the path. Frame: local metric XY, headings in radians counter-clockwise from +x.
#include <array>
#include <cstddef>
#include <vector>

namespace vantage::plan::tour {

/// A configuration of the car: position (metres) and heading θ (radians, CCW from +x; any value,
/// read modulo 2π).
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

/// The six Dubins words, in the order they are tried (a tie goes to the earlier one).
enum class DubinsWord { kLSL, kLSR, kRSL, kRSR, kRLR, kLRL };

/// What a piece of a Dubins path does: turn left, go straight, turn right (at radius ρ).
enum class SegmentKind { kLeft, kStraight, kRight };

/// "LSL", "RLR", …
const char* to_string(DubinsWord word);

/// The three segment kinds of a word (LSR → left, straight, right).
std::array<SegmentKind, 3> segment_kinds(DubinsWord word);

/// One point along a Dubins path.
struct DubinsSample {
  double s = 0.0;                             ///< arc length from the start, metres
  Pose2 pose;                                 ///< position and heading (heading in [0, 2π))
  SegmentKind kind = SegmentKind::kStraight;  ///< the segment the point lies on
  int segment = 0;                            ///< its index, 0..2
  /// True on a turning segment (kind is left or right).
  bool on_arc() const { return kind != SegmentKind::kStraight; }
};

/// A shortest Dubins path between two configurations. A value type; thread-safe to read.
struct DubinsPath {
  Pose2 start;
  double turn_radius_m = 1.0;  ///< ρ
  DubinsWord word = DubinsWord::kLSL;
  std::array<double, 3> segment_m{0, 0, 0};  ///< lengths of the word's three segments, metres

  /// Total length, metres.
  double length() const { return segment_m[0] + segment_m[1] + segment_m[2]; }
  /// The configuration at arc length s (clamped to [0, length()]), heading in [0, 2π). O(1).
  Pose2 point_at(double s) const;
  /// Points at s = 0, step, 2·step, … and at the end (s = length()), so the last sample is the
  /// target configuration. step > 0 metres (throws vantage::Error otherwise). O(length / step).
  std::vector<DubinsSample> sample(double step_m) const;
};

/// Length (metres) of the shortest Dubins path from `from` to `to` at turning radius ρ > 0.
/// Allocation-free, deterministic; O(1). Equals shortest_dubins_path(from, to, ρ).length().
double dubins_length(const Pose2& from, const Pose2& to, double turn_radius_m);

/// The shortest Dubins path from `from` to `to` at turning radius ρ > 0 (throws vantage::Error
/// when ρ is not positive and finite). Arcs that are 2π short of zero by rounding are zero.
/// Deterministic; O(1).
DubinsPath shortest_dubins_path(const Pose2& from, const Pose2& to, double turn_radius_m);

}  // namespace vantage::plan::tour
