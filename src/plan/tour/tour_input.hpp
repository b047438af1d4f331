#pragma once
// The input checks every tour construction method makes first, so that they all refuse the same
// bad input with the same one-line message.
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "vantage/core/error.hpp"
#include "vantage/core/types.hpp"

namespace vantage::plan::tour::detail {

// Every coordinate finite; the message names the waypoint 1-based, as a user counts the lines
// of a waypoint file.
inline void check_points_finite(const std::vector<Vec2>& points) {
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite())
      throw Error(ErrorCategory::kInput, "waypoint " + std::to_string(i + 1) + " has a non-finite coordinate");
}

// ρ positive and finite, every coordinate finite, at least two waypoints.
inline void check_tour_input(const std::vector<Vec2>& points, double turn_radius_m) {
  if (!(turn_radius_m > 0.0) || !std::isfinite(turn_radius_m))
    throw_usage_error("`turn_radius` must be a positive number of metres");
  check_points_finite(points);
  if (points.size() < 2) throw_usage_error("a tour needs at least two waypoints");
}

}  // namespace vantage::plan::tour::detail
