#pragma once
/// Between flight plans (each format's altitude semantics) and local waypoints (one z in the
/// input's local frame): resolve_plan for auditing a plan, plan_from_waypoints for exporting one.
/// Every assumption is reported per waypoint, since home elevation and the surface used for
/// "above terrain" are where plans and reality part (format notes §3.8, §4.2).
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "vantage/core/types.hpp"
#include "vantage/io/flight_plan.hpp"
#include "vantage/io/georeference.hpp"

namespace vantage::io {

/// Height of the surface (terrain or mesh top) at local (x, y), as local z in metres; nullopt
/// where there is no surface. An empty function means "no surface anywhere". Called once per
/// waypoint (and once for home), from the calling thread.
using SurfaceQuery = std::function<std::optional<double>(double x_m, double y_m)>;

/// Where the home altitude used for relative-to-home items came from.
enum class HomeSource {
  kNone,     ///< no relative item, so no home was needed
  kPlan,     ///< the plan's home altitude (AMSL)
  kSurface,  ///< the surface under the plan's home position
  kDerived,  ///< plan_from_waypoints: the surface under the first waypoint (no home given)
};

/// How one waypoint's z was obtained.
struct ResolvedAltitude {
  std::size_t item_index = 0;  ///< index into FlightPlan::items
  AltitudeFrame frame = AltitudeFrame::kAmsl;
  AltitudeReference reference = AltitudeReference::kLocal;
  double plan_altitude_m = 0;  ///< the altitude as the plan states it, in `frame`
  double base_z_m = 0;         ///< local z it was added to (home, surface, or −origin for AMSL)
  std::string description;     ///< one line for reports, e.g. "60 m above home (z 1650.0 from the plan)"
};

struct ResolveReport {
  std::vector<ResolvedAltitude> waypoints;  ///< one per returned waypoint, same order
  HomeSource home_source = HomeSource::kNone;
  std::optional<Vec3> home_local;  ///< home in the local frame when one was used
  /// Plan-wide assumptions: the reader's notes, the vertical datum, terrain-frame caveats.
  std::vector<std::string> notes;
};

/// Local waypoints of every position item of `plan`, in plan order, z resolved as:
/// AMSL passes through (z = alt − origin U); relative-to-home adds the home z (the plan's home
/// altitude, else the surface at home; error "relative plan with no home" otherwise);
/// above-terrain adds surface_z under the waypoint and clamp-to-ground takes it (error naming
/// the waypoint when there is no surface there); local z passes through. Geographic positions
/// need `georef` (error "plan is in lat/lon but the input has no CRS; give --crs/--origin").
/// `report` may be null. Throws vantage::Error (kInput) naming the plan file and waypoint.
std::vector<Waypoint> resolve_plan(const FlightPlan& plan, const Georeference* georef, const SurfaceQuery& surface_z,
                                   ResolveReport* report = nullptr);

/// A plan holding `waypoints` (local frame), for writing with write_flight_plan.
/// With a `template_plan` holding as many position items as there are waypoints, its items are
/// kept one for one (commands, params, names, .plan JSON, non-position items in between) and
/// only positions, altitudes and yaw change (a waypoint within 1 mm of its template item keeps
/// the template's lat/lon and altitude exactly, so a plan passed through is not rewritten by the
/// projection's round trip); otherwise the template's items before its first and after its last
/// position item are kept around new NAV_WAYPOINT items. Its home, speed, notes and source
/// document are kept in both cases.
/// `frame`: the altitude frame of every position item; nullopt keeps each template item's
/// frame (clamp-to-ground becomes AMSL) and uses the template's first frame for new items, else
/// AMSL with a georeference and local z without. Positions are lat/lon (needs `georef`) unless
/// the frame is kLocal. Relative-to-home needs a home: the template's, else the surface under
/// the first waypoint (then set as the plan's home). Above-terrain needs surface_z under each
/// waypoint. Throws vantage::Error (kUsage for an impossible request, kInput for missing data).
FlightPlan plan_from_waypoints(const std::vector<Waypoint>& waypoints, const FlightPlan* template_plan,
                               const Georeference* georef, const SurfaceQuery& surface_z, std::optional<AltitudeFrame> frame);

}  // namespace vantage::io
