#pragma once
// What counts as a sharp turn, for tours and trajectories alike (tour.json and trajectory.json
// `sharp_turns`, the comparison tables).
#include <cmath>

namespace vantage::plan {

/// A turn is a maximal run of the ground track turning one way (for a Dubins tour: arcs in one
/// direction, followed across waypoints and legs until a straight piece or a turn the other way).
/// A sharp turn is a turn that sweeps more than this: 120°, i.e. the heading changes by more than
/// 120° within about 2ρ of flight — a near reversal, which blurs video and costs time at the
/// minimum radius.
inline constexpr double kSharpTurnRad = 2.0 * M_PI / 3.0;

}  // namespace vantage::plan
