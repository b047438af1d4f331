#pragma once
/// coverage.gpkg: a georeferenced run's results as one GeoPackage (GDAL's GPKG driver) in the
/// site's CRS, the layers that apply — waypoints, legs, holes, footprints, path, photos — each
/// with a default style in the `layer_styles` table so that QGIS opens them readable. Field
/// names: docs/formats.md "coverage.gpkg".
#include <optional>
#include <string>
#include <vector>

#include "vantage/camera/frustum.hpp"
#include "vantage/core/types.hpp"
#include "vantage/coverage/audit.hpp"
#include "vantage/coverage/line_of_sight.hpp"
#include "vantage/coverage/path_sight.hpp"
#include "vantage/coverage/result.hpp"
#include "vantage/coverage/target.hpp"
#include "vantage/coverage/visibility.hpp"
#include "vantage/io/staged_directory.hpp"
#include "vantage/scene/leg_clearance.hpp"
#include "vantage/site/photo_source.hpp"
#include "vantage/site/site.hpp"

namespace vantage::report {

/// One flown line of the `path` layer (a tour's or trajectory's aircraft): positions (local
/// frame) and the time at each, seconds from its start (the M values).
struct GpkgPath {
  std::size_t uav = 1;
  std::vector<Vec3> points;
  std::vector<double> t_s;
  double length_m = 0.0;
  std::optional<double> max_speed_mps;  ///< a trajectory's speed profile; unset at constant speed
};

/// What goes into coverage.gpkg. Layers without data are left out (no holes layer without a
/// per-sample result, no legs without `legs`, no path or photos unless given).
struct GpkgContent {
  const site::Site* site = nullptr;                         ///< CRS, the area (footprints are clipped by it), surface heights
  const coverage::VisibilityOptions* visibility = nullptr;  ///< the camera model of the footprints and GSD
  /// The plan as flown: `waypoints` layer, 1-based `index`. visit/uav: a tour's order (0 = not visited).
  std::vector<Waypoint> waypoints;
  std::vector<std::size_t> visit, uav;
  /// The traced cameras (footprints layer) and their attitudes (same length, or empty: nadir).
  std::vector<Vec3> cameras;
  std::vector<camera::Attitude> attitudes;
  /// Per-camera seen/unique areas and the per-sample counts (holes); null = no such fields / no holes layer.
  const coverage::CoverageResult* result = nullptr;
  const coverage::Target* target = nullptr;
  /// The cameras are the waypoints one for one (photo mode): waypoints get their seen/unique areas.
  bool cameras_are_waypoints = false;
  bool legs_layer = false;                               ///< write the legs layer (from `legs`)
  std::vector<scene::LegClearance> legs;                 ///< the legs' clearance
  double clearance_m = 5.0;                              ///< a leg closer than this is unsafe
  const coverage::LineOfSight* line_of_sight = nullptr;  ///< legs' los_share when measured
  std::vector<GpkgPath> paths;
  const site::LoadedPhotos* photos = nullptr;
  /// A tour's or a trajectory's flown paths, cut into legs (coverage/path_sight.hpp): with
  /// `line_of_sight`, the `sight_legs` layer (each leg as flown, its line-of-sight shares).
  const std::vector<coverage::FlownPath>* flown_paths = nullptr;
};

/// Writes coverage.gpkg at `path` (atomically). Needs site->georef (usage error otherwise).
/// Throws vantage::Error (kIo) naming the file when GDAL cannot write it.
void write_coverage_gpkg(const std::string& path, const GpkgContent& content);

/// write_coverage_gpkg into `out` as coverage.gpkg when the site is georeferenced; nothing otherwise.
void write_coverage_gpkg_if_georeferenced(io::StagedDirectory& out, const GpkgContent& content);

/// The content of a tour or trajectory: `waypoints` (local frame) with visit and uav 0 (not
/// visited) until add_visits; no legs (the path is what is flown).
GpkgContent flight_gpkg(const site::Site& site, const coverage::VisibilityOptions& vis, const std::vector<Vec3>& waypoints);
/// Marks the waypoints `order` visits (indices into content.waypoints, in flight order) as
/// visited by aircraft `uav` (1-based): visit = 1-based place in the order; a waypoint keeps its first visit.
void add_visits(GpkgContent& content, const std::vector<std::size_t>& order, std::size_t uav);

/// The traced cameras of `audit` (positions, attitudes, per-camera areas) and, over `target`
/// (null: none), its holes.
void set_audit(GpkgContent& content, const coverage::Audit& audit, const coverage::Target* target);

/// coverage.gpkg of a planned route (plan waypoints, fill-gaps, optimize) into `out` when the
/// site is georeferenced: its waypoints as the cameras (posed as an audit poses them: the plan's
/// yaw else along-track, nadir), legs checked as an audit checks them at its default clearance
/// (5 m), footprints and the holes of `result` over `target`.
void write_route_gpkg(io::StagedDirectory& out, const site::Site& site, const coverage::VisibilityOptions& vis,
                      const coverage::Target& target, const coverage::CoverageResult& result, std::vector<Waypoint> route);

/// The legs of `waypoints` with their clearance, checked as an audit checks them (every
/// resolution/2, 0.5 to 10 m, search radius max(500, 10·clearance)).
std::vector<scene::LegClearance> plan_legs(const site::Site& site, const std::vector<Vec3>& waypoints, double resolution_m,
                                           double clearance_m, bool closed = false);

/// The ground footprint of a camera at `position` on the plane z = `ground_z` (local frame, a
/// closed ring, counter-clockwise): the frustum's four corners, or the cone's circle of radius
/// (z − ground_z)·tan(α/2) as a 64-gon. Empty when the camera is not above the plane or a
/// frustum corner ray misses it (the horizon in view).
std::vector<Vec2> camera_footprint(const coverage::VisibilityOptions& vis, const Vec3& position, const camera::Attitude& att,
                                   double ground_z);

}  // namespace vantage::report
