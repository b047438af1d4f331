#pragma once
/// The re-fly plan of a flight that missed part of its plan: where to photograph again so that
/// the photos taken and the new ones together see what the plan would have seen.
#include <cstddef>
#include <vector>

#include "vantage/core/types.hpp"
#include "vantage/coverage/audit.hpp"
#include "vantage/coverage/flown.hpp"
#include "vantage/geometry/polygon.hpp"
#include "vantage/plan/vantage_sets.hpp"

namespace vantage::plan {

struct ReflyResult {
  /// In flight order (an open route), each with the attitude to photograph at: the planned
  /// cameras that got no photo keep the plan's; added viewpoints have none (along the track).
  std::vector<Waypoint> waypoints;
  std::size_t from_missing = 0;    ///< planned cameras with no photo, flown again as planned
  std::size_t added = 0;           ///< viewpoints for what those still miss (fill-gaps' set cover)
  double planned_area_m2 = 0.0;    ///< seen by the plan's cameras
  double lost_area_m2 = 0.0;       ///< of that, seen by no photo
  double recovered_area_m2 = 0.0;  ///< of the lost area, seen by the re-fly (audited, not the set cover's count)
  double length_m = 0.0;           ///< the open route through the re-fly waypoints
  /// Share of the plan's seen area that the photos and the re-fly see together (1 when the plan saw nothing).
  double share_of_planned() const {
    return planned_area_m2 > 0.0 ? (planned_area_m2 - lost_area_m2 + recovered_area_m2) / planned_area_m2 : 1.0;
  }
};

/// Share of the plan's seen area the re-fly aims to bring back (what candidates can reach of the
/// rest is a status of the set cover, not an error).
inline constexpr double kReflyTargetShare = 0.998;

/// The re-fly of `flown` (compare_flown of the plan's cameras `planned_cameras` against the
/// photos, over `target`): the missing planned cameras first, then — for the lost samples they
/// still miss (photos taken off their planned position or attitude) — the fewest candidates over
/// `area` that see them, each inserted where it lengthens the route least. Audited with
/// `settings` over `scene`. Empty (nothing lost) when the photos saw all the plan saw.
ReflyResult plan_refly(const scene::Scene& scene, const coverage::Target& target, const geometry::MultiPolygon& area,
                       const coverage::AuditSettings& settings, const std::vector<Waypoint>& planned_cameras,
                       const coverage::FlownComparison& flown, const VantageSetParams& params);

}  // namespace vantage::plan
