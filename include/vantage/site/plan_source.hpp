#pragma once
/// The plan side of a command: the waypoints it audits or refines, read from a local CSV or a
/// flight plan in any format (altitudes resolved against the site), and written back.
#include <optional>
#include <string>
#include <vector>

#include "vantage/core/types.hpp"
#include "vantage/io/flight_plan.hpp"
#include "vantage/io/plan_resolve.hpp"
#include "vantage/io/staged_directory.hpp"
#include "vantage/site/site.hpp"

namespace vantage::site {

/// --waypoints or --plan (exactly one) and how KML's relativeToGround is read.
struct PlanInputs {
  std::string waypoints;              ///< local CSV x,y,z[,yaw]
  std::string plan;                   ///< flight plan: .plan, WPL, KML/KMZ, Litchi CSV, DJI WPML
  std::string kml_relative = "auto";  ///< "auto", "terrain" or "takeoff"
  /// --home: "LAT,LON[,ALT]" (ALT m AMSL; without it the surface there), "first-waypoint" (on
  /// the surface under the first waypoint) or "surface" (the plan's home position, on the
  /// surface); empty: the plan's own home. Replaces the plan's home for relative altitudes.
  std::string home;
  std::optional<double> altitude_default_m;  ///< --altitude-default: height of a 2-D KML, metres
  /// Throws a usage error unless exactly one of waypoints and plan is given, or --home is malformed.
  void validate() const;
};

/// The plan as read: local waypoints plus, for a flight plan, the plan itself (the template its
/// rewritten form keeps every other item of).
struct LoadedPlan {
  std::vector<Waypoint> waypoints;     ///< local frame, altitudes resolved
  std::optional<io::FlightPlan> plan;  ///< when read from --plan
  io::ResolveReport report;            ///< per waypoint: how its z was obtained
  std::string source;                  ///< the file read

  std::vector<Vec3> positions() const;
  /// The format the plan was read in (kLocalCsv for --waypoints).
  io::PlanFormat format() const;
  /// Frees the flight plan's items (the template of an output plan, the source of its camera
  /// events, item labels and home) once a command has taken what it needs from them: a long
  /// plan's items are most of what it holds, ~0.5 KB each (issue 33). The waypoints, their
  /// report, the source and the plan's other fields stay; the plan can no longer be written back.
  void release_plan_items();
};

/// Reads and resolves the plan against the site (surface, georeference). Throws vantage::Error
/// naming the file and line/item, and for a plan without a waypoint.
LoadedPlan load_plan(const PlanInputs& inputs, const Site& site);

/// The format of the plan `inputs` names: kLocalCsv for --waypoints, io::detect_plan_format of
/// --plan (which may open the file), nullopt when neither is given. Throws as detect_plan_format.
std::optional<io::PlanFormat> input_plan_format(const PlanInputs& inputs);

/// The format an output plan `path` is written in: `format_name` (qgc, wpl, kml, kmz, litchi,
/// wpml, csv) when given, else from the extension, keeping `input_format` (the plan read) where
/// the extension is ambiguous (io::plan_format_for_output); nullopt when `path` is empty (no
/// output plan). Throws a usage error (call it before any work) when the format is unknown or
/// still ambiguous, or stores lat/lon but the site has no georeference; kIo naming `path` when
/// it is a directory or its folder exists but cannot be written (so the run fails before work).
std::optional<io::PlanFormat> out_plan_format(const std::string& path, const std::string& format_name, const Site& site,
                                              std::optional<io::PlanFormat> input_format = std::nullopt);

/// Writes `waypoints` (local frame) as a plan in `format`, atomically. With `source` (a plan
/// read by load_plan) its other items pass through unchanged; a local CSV without a source is
/// the waypoint CSV x,y,z[,yaw].
void write_plan(const std::string& path, io::PlanFormat format, const std::vector<Waypoint>& waypoints, const LoadedPlan* source,
                const Site& site);

/// write_plan into `out`'s staging folder for `final_path` (io::StagedDirectory::path_for, so it
/// lands there on commit). Errors name `final_path`, the user's path, never the staging file.
void write_plan_staged(io::StagedDirectory& out, const std::string& final_path, io::PlanFormat format,
                       const std::vector<Waypoint>& waypoints, const LoadedPlan* source, const Site& site);
/// The re-fly waypoints of `audit --photos --out-plan` as a plan in `format`, staged as
/// write_plan_staged: the source plan's home, speed and altitude frame (of its first position
/// item), a photo at every waypoint and a return to launch (io::add_photo_at_each_waypoint), and
/// none of the source's items (its surveys and triggers would fire again).
void write_refly_plan_staged(io::StagedDirectory& out, const std::string& final_path, io::PlanFormat format,
                             const std::vector<Waypoint>& waypoints, const LoadedPlan& source, const Site& site);

/// Waypoints at `positions` with nothing else set.
std::vector<Waypoint> waypoints_at(const std::vector<Vec3>& positions);

}  // namespace vantage::site
