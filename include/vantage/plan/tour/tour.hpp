#pragma once
/// A fixed-wing tour as it is flown: the waypoints in flight order, the pose (position and
/// heading) at which each is passed, the Dubins legs between them, its metrics, and the densified
/// path an autopilot or a video audit follows. Built from any of the tour methods' results.
#include <cstddef>
#include <string>
#include <vector>

#include "vantage/core/types.hpp"
#include "vantage/plan/tour/dubins.hpp"
#include "vantage/plan/tour/headings.hpp"
#include "vantage/plan/turns.hpp"

namespace vantage::plan::tour {

/// A tour through input waypoints. A value type; thread-safe to read.
struct Tour {
  std::string method;              ///< the method that produced it (alternating, dp, …)
  double turn_radius_m = 1.0;      ///< ρ
  bool closed = true;              ///< a loop back to the first waypoint (surveillance circuit)
  std::vector<std::size_t> order;  ///< 0-based input indices in flight order
  std::vector<Pose2> poses;        ///< where and how order[k] is passed (within δ of it)
  std::vector<DubinsPath> legs;    ///< legs[k]: poses[k] → poses[k + 1]; closed adds the leg back to poses[0]

  /// Sum of the legs, metres.
  double length_m() const;
};

/// The tour through `points` in `order` with the given passing poses: computes the legs. Throws
/// vantage::Error (internal) when the sizes do not match.
Tour make_tour(std::string method, std::vector<std::size_t> order, std::vector<Pose2> poses, double turn_radius_m, bool closed);

/// The tour of a heading result: each waypoint passed exactly at its position.
Tour make_tour(std::string method, const std::vector<Vec2>& points, const HeadedTour& headed, double turn_radius_m, bool closed);

/// What a tour costs and how it flies.
struct TourMetrics {
  double length_m = 0.0;       ///< total path length
  double straight_m = 0.0;     ///< on straight pieces
  double arc_m = 0.0;          ///< on arcs at radius ρ
  int turns = 0;               ///< turns (runs of arcs in one direction, see kSharpTurnRad)
  int sharp_turns = 0;         ///< turns sweeping more than kSharpTurnRad
  double flight_time_s = 0.0;  ///< length / speed (the Dubins model: constant speed)
};

/// Metrics of `tour` at constant speed v > 0 m/s (throws a usage error naming --speed otherwise).
/// Pieces shorter than 1 µm are ignored (a word's empty segment). O(legs).
TourMetrics tour_metrics(const Tour& tour, double speed_mps);

/// One point of the densified path.
struct PathPoint {
  double s = 0.0;       ///< arc length from the start, metres (horizontal)
  Vec3 position;        ///< x, y on the Dubins path; z interpolated linearly in s along each leg
  double theta = 0.0;   ///< heading, radians CCW from +x, in [0, 2π)
  bool on_arc = false;  ///< on a turning piece
  std::size_t leg = 0;  ///< index into Tour::legs
};

/// The path every `step_m` metres along each leg, with each leg's end point (so every passing
/// pose is a point of the path) and, for a closed tour, the start again at the end. `z` is the
/// height of each input waypoint (indexed like the input, not the order). Throws a usage error
/// naming --step for a step that is not positive, or one that would give more than
/// `max_points` points. O(length / step).
std::vector<PathPoint> densify(const Tour& tour, const std::vector<double>& z, double step_m,
                               std::size_t max_points = 20'000'000);

/// The path as waypoints for an autopilot that flies straight lines between them (no Dubins
/// legs): every passing pose, the ends of the straight pieces, and points along each arc at most
/// `arc_step_deg` of heading apart (15°: the chord strays at most ρ·(1 − cos 7.5°) ≈ 0.9 % of ρ
/// from the arc). Same point type as densify(); closed tours end at the start again. O(legs).
std::vector<PathPoint> flyable_points(const Tour& tour, const std::vector<double>& z, double arc_step_deg = 15.0);

/// Radians CCW from +x → degrees clockwise from north (+y), in [0, 360): what ground stations and
/// the tour files show.
double compass_deg(double theta);

}  // namespace vantage::plan::tour
