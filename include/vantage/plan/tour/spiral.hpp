#pragma once
/// The spiral algorithm of the paper's Sec. 2.2.2 (after Savla et al.): the waypoints are peeled
/// into nested convex hulls ("onion layers"), each layer is flown counter-clockwise, entered at
/// its point nearest to where the previous layer was left, and the layers are chained inward, so
/// that the path winds like a spiral whose turns are gentle when the layers are large against ρ.
#include <cstddef>
#include <vector>

#include "vantage/core/types.hpp"
#include "vantage/plan/tour/headings.hpp"

namespace vantage::plan::tour {

/// The onion layers of `points`: layer 0 is the convex hull, layer 1 the hull of what remains,
/// and so on. Each layer lists point indices counter-clockwise, starting at its lowest-x (then
/// lowest-y) vertex; points on a hull edge (collinear, to 1e-9 of the points' extent) and
/// duplicates of a vertex belong to that layer, in their place along the edge. A layer of
/// collinear points lists them from one end to the other; the last layer may hold 1 or 2
/// points. Every index appears exactly once. Cost: O(L · n log n) for L layers. Throws nothing
/// (non-finite coordinates give an unspecified partition).
std::vector<std::vector<std::size_t>> convex_layers(const std::vector<Vec2>& points);

/// The headings a car flying `order` takes when it passes each point along the traversal: the
/// bisector of the incoming and outgoing chord directions (radians CCW from +x). An end of an
/// open order takes its one chord; a point where the path reverses turns left (the spiral's
/// sense); a zero-length chord (a duplicate point) is skipped. O(n).
std::vector<double> traversal_headings(const std::vector<Vec2>& points, const std::vector<std::size_t>& order, bool closed);

/// The onion layers of the points `subset` (indices into `points`), as above.
std::vector<std::vector<std::size_t>> convex_layers(const std::vector<Vec2>& points, const std::vector<std::size_t>& subset);

/// The layers chained into one open spiral path: layer 0 from its position `first` (modulo its
/// size), each layer flown in its (counter-clockwise) order, each next one entered at its point
/// nearest to where the previous one was left (ties: the first in layer order). O(n).
std::vector<std::size_t> chain_layers(const std::vector<Vec2>& points, const std::vector<std::vector<std::size_t>>& layers,
                                      std::size_t first);

/// The spiral order of the points `subset`: chain_layers of their convex_layers from the outer
/// layer's first vertex (lowest x). An open path: a closed tour adds the leg back itself.
/// O(L · m log m) for m points in L layers.
std::vector<std::size_t> spiral_order(const std::vector<Vec2>& points, const std::vector<std::size_t>& subset);

/// The spiral tour: spiral_order of all points from the outer hull's first vertex, the headings
/// of traversal_headings, the legs shortest Dubins paths between them at radius ρ (length by
/// dubins_tour_length). A closed tour flies from the innermost layer straight back out to its
/// start. Deterministic. Throws vantage::Error for ρ ≤ 0 or not finite, fewer than two points,
/// or a non-finite coordinate (naming the waypoint, 1-based). Cost as convex_layers.
HeadedTour spiral_tour(const std::vector<Vec2>& points, double turn_radius_m, bool closed);

}  // namespace vantage::plan::tour
