#pragma once
/// Headings for a fixed visiting order of a Dubins tour (paper Sec. 2.2.2): the alternating
/// algorithm of Savla et al. (every other leg straight), the dynamic programme over discretised
/// headings that is the strong baseline the other methods are compared to, and the same
/// programme over candidate poses in each waypoint's δ-neighbourhood (the DTSPN of Sec. 2.2.2).
#include <cstddef>
#include <vector>

#include "vantage/core/budget.hpp"
#include "vantage/core/types.hpp"
#include "vantage/plan/tour/dubins.hpp"

namespace vantage::plan::tour {

/// A tour through points in a fixed order with a heading at each point.
struct HeadedTour {
  std::vector<std::size_t> order;  ///< indices into the points, in flight order
  std::vector<double> theta;       ///< heading at order[k], radians CCW from +x
  double length_m = 0.0;           ///< sum of the Dubins legs (closing leg included when closed)
};

/// Sum of the shortest Dubins legs between consecutive (point, heading) pairs of `tour` at
/// radius ρ, closing leg included when `closed`. O(n).
double dubins_tour_length(const std::vector<Vec2>& points, const HeadedTour& tour, double turn_radius_m, bool closed);

/// The alternating algorithm: legs 0→1, 2→3, … are straight (both ends head along the leg);
/// the others are Dubins paths between those headings. A closed tour of odd length ends with
/// one more point headed towards its successor. Throws vantage::Error for ρ ≤ 0 or an order
/// with fewer than two points. O(n).
HeadedTour alternating_headings(const std::vector<Vec2>& points, const std::vector<std::size_t>& order, double turn_radius_m,
                                bool closed);

/// The shortest tour over a candidate set of headings per point, by dynamic programming along
/// the order. The candidates are `headings` equally spaced values (the first at 0) plus the
/// directions of the point's two legs (towards its successor, from its predecessor), so the
/// alternating algorithm's choice is among them and the result is never longer than
/// alternating_headings on the same order. Cost: O(n · C²) open, O(n · C³) closed (every start
/// heading tried, all in one pass over the legs), C = headings + 2; a pair's Dubins length is
/// computed only when a lower bound says it could improve the best so far, which never changes
/// the result (1 000 waypoints, 16 headings, closed: 0.05 s). Throws vantage::Error for ρ ≤ 0, headings < 1, or fewer
/// than two points. Past `budget` (Budget::exceeded) the exact sweep gives up and the result is
/// alternating_headings on the same order, with a stop counted on the budget (stopped_at_budget).
HeadedTour dp_headings(const std::vector<Vec2>& points, const std::vector<std::size_t>& order, double turn_radius_m, int headings,
                       bool closed, const Budget& budget = {});

/// A tour through δ-neighbourhoods: each waypoint order[k] is passed at poses[k], which lies
/// within δ of it, with that pose's heading.
struct NeighbourhoodTour {
  std::vector<std::size_t> order;  ///< indices into the points, in flight order
  std::vector<Pose2> poses;        ///< where order[k] is passed (metres) and the heading there (radians CCW from +x)
  double length_m = 0.0;           ///< sum of the Dubins legs (closing leg included when closed)
  /// Whether the tour is the DP optimum over all candidate poses. Open tours always are; a closed
  /// tour is when the start search proved it (see dp_neighbourhoods), otherwise it is the best
  /// loop found by the passes run — still never longer than dp_headings.
  bool exact = true;
};

/// Sum of the shortest Dubins legs between consecutive poses of `tour` at radius ρ, closing leg
/// included when `closed`. O(n).
double dubins_tour_length(const NeighbourhoodTour& tour, double turn_radius_m, bool closed);

/// The shortest tour over candidate poses in each waypoint's disc of radius δ = `delta_m`
/// (metres), by dynamic programming along the fixed order. Candidate positions: the waypoint and
/// `boundary_samples` points equally spaced on its circle of radius δ (the first at angle 0);
/// candidate headings at each: the `headings` uniform values of dp_headings plus the directions
/// from that position to the next waypoint and from the previous waypoint to it. So
/// C = (boundary_samples + 1)·(headings + 2) candidates per waypoint, those of dp_headings among
/// them. δ = 0 returns exactly dp_headings' tour (its headings at the waypoints, its length).
/// The result is never longer than dp_headings on the same order, and every pose lies within
/// δ of its waypoint.
///
/// Cost, open: one pass over the n · C² pairs; a pair's Dubins length is computed only when a
/// cheap lower bound (the chord and the headings' deviations from it) says it could improve the
/// best so far — 15 % of them on 1 000 random waypoints in ETSP order (C = 162: 1.7 s here).
/// Closed: the start pose is one of C candidates, and the exact programme would run one pass per
/// start (O(n · C³)). Instead, two open passes — one with a free start, one flown backwards with
/// a free end — bound from below the best loop through each start, and the free pass's paths
/// closed on themselves give a first loop (dp_headings' tour if that is shorter). The starts
/// whose bound is below the best loop so far are then run exactly, lowest bound first, 32 per
/// pass (a pass costs about one open pass plus O(32) per computed pair), until none is left
/// (`exact` true) or 4 passes have run. On those 1 000 waypoints 19 starts had a bound below the
/// first loop and one pass proved the optimum: 5.6 s in all. Memory O(32 · n · C).
/// Single-threaded, deterministic.
/// Throws vantage::Error (usage) for ρ ≤ 0, headings < 1, δ < 0 or not finite, boundary_samples
/// < 1 when δ > 0, or fewer than two points. Past `budget` the result is dp_headings' tour (or its
/// fallback), `exact` false, with a stop counted on the budget.
NeighbourhoodTour dp_neighbourhoods(const std::vector<Vec2>& points, const std::vector<std::size_t>& order, double turn_radius_m,
                                    int headings, double delta_m, int boundary_samples, bool closed, const Budget& budget = {});

}  // namespace vantage::plan::tour
