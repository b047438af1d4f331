#pragma once
/// Headings for a fixed visiting order of a Dubins tour (paper Sec. 2.2.2): the alternating
/// algorithm of Savla et al. (every other leg straight) and the dynamic programme over
/// discretised headings that is the strong baseline the other methods are compared to.
#include <cstddef>
#include <vector>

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
HeadedTour alternating_headings(const std::vector<Vec2>& points, const std::vector<std::size_t>& order,
                                double turn_radius_m, bool closed);

/// The shortest tour over a candidate set of headings per point, by dynamic programming along
/// the order. The candidates are `headings` equally spaced values (the first at 0) plus the
/// directions of the point's two legs (towards its successor, from its predecessor), so the
/// alternating algorithm's choice is among them and the result is never longer than
/// alternating_headings on the same order. Cost: O(n · C²) open, O(n · C³) closed (every start
/// heading tried), C = headings + 2. Throws vantage::Error for ρ ≤ 0, headings < 1, or fewer
/// than two points.
HeadedTour dp_headings(const std::vector<Vec2>& points, const std::vector<std::size_t>& order, double turn_radius_m,
                       int headings, bool closed);

}  // namespace vantage::plan::tour
