#pragma once
/// A plan that photographs at every waypoint, in each format's own words (the re-fly plan of
/// `audit --photos --out-plan`: a pilot flies it and the camera fires where it must).
#include "vantage/io/flight_plan.hpp"

namespace vantage::io {

/// Adds a photo on reaching every position item of `plan`: a MAVLink IMAGE_START_CAPTURE (2000,
/// one image) after it for QGC and WPL, a photo action for Litchi and DJI WPML. KML, KMZ and the
/// local CSV have no camera actions (an audit fires at their waypoints). With `return_home` a
/// MAVLink plan then ends with RETURN_TO_LAUNCH (20). Camera actions already on an item stay.
void add_photo_at_each_waypoint(FlightPlan& plan, PlanFormat format, bool return_home);

}  // namespace vantage::io
