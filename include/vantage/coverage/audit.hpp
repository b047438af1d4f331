#pragma once
/// An audit of a plan as one call: its camera positions (photos at the waypoints, or video
/// along the legs), the kernel's coverage, the metrics, the legs' clearance and the waypoints
/// below the surface — what `vantage audit` reports.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "vantage/camera/frustum.hpp"
#include "vantage/core/types.hpp"
#include "vantage/coverage/metrics.hpp"
#include "vantage/coverage/result.hpp"
#include "vantage/coverage/surface_metrics.hpp"
#include "vantage/coverage/target.hpp"
#include "vantage/coverage/tiled_audit.hpp"
#include "vantage/coverage/visibility.hpp"
#include "vantage/scene/leg_clearance.hpp"
#include "vantage/scene/scene.hpp"

namespace vantage::coverage {

struct AuditSettings {
  VisibilityOptions visibility;
  std::optional<double> along_track_m;  ///< video mode: a camera at most this far apart along the legs
  bool closed = false;                  ///< the route returns from the last waypoint to the first
  double clearance_m = 5.0;             ///< legs closer than this to a surface are unsafe
  camera::AttitudeOverrides attitude;   ///< where a frustum camera's heading and pitch come from
  /// Throws a usage error naming --along-track or --clearance when out of range.
  void validate() const;
};

/// How a tiled audit ran.
struct AuditTiling {
  RasterFrame frame;  ///< the whole raster
  int tiles = 0, rows_per_tile = 0;
  std::size_t largest_tile_samples = 0;
  std::vector<float> seen_gsd_cm;  ///< best GSD of every seen sample, ascending (the result has no per-sample arrays)
};

struct Audit {
  std::vector<Vec3> waypoints;  ///< as given
  std::vector<Vec3> cameras;    ///< traced positions (= waypoints in photo mode)
  CoverageResult result;
  CoverageMetrics metrics;
  std::vector<scene::LegClearance> legs;
  std::size_t below_surface = 0;          ///< waypoints inside a building or the ground
  std::vector<std::string> warnings;      ///< one per waypoint below the surface (the first 20)
  double trace_seconds = 0.0;             ///< wall time of the kernel
  bool video = false;                     ///< cameras along the legs (AuditSettings::along_track_m)
  std::vector<camera::PoseRecord> poses;  ///< per traced camera: the attitude used and where it came from
  std::optional<SurfaceMetrics> surface;  ///< for a surface target: metrics by class and per triangle
  std::optional<AuditTiling> tiling;      ///< set by the tiled audits: result then holds per-camera totals only
  /// Legs through geometry or closer than `clearance_m`, in leg order.
  std::vector<const scene::LegClearance*> unsafe_legs(double clearance_m) const;
};

/// The audit's cameras posed as it posed them (Audit::poses' attitudes; nadir where it has none). O(cameras).
std::vector<camera::Pose> posed_cameras(const Audit& audit);

/// Audits `waypoints` over `target` (built on `scene`). `progress` as in
/// VisibilityKernel::accumulate. Legs are checked at half the sampling resolution (0.5 to 10 m).
/// Identical results on any thread count.
Audit audit_plan(const scene::Scene& scene, const Target& target, const std::vector<Vec3>& waypoints,
                 const AuditSettings& settings, const std::function<void(double)>& progress = {});

/// audit_plan with the plan's waypoints: their yaw, pitch and roll (with AuditSettings::attitude)
/// pose frustum cameras. On a surface target it also traces the visible sets once more for the
/// class metrics (Audit::surface).
Audit audit_plan(const scene::Scene& scene, const Target& target, const std::vector<Waypoint>& waypoints,
                 const AuditSettings& settings, const std::function<void(double)>& progress = {});

/// Audits `waypoints` (their legs and the waypoints below the surface) with the cameras at
/// `cameras` instead: the positions the plan's camera triggers fire at (io/camera_events.hpp).
/// settings.along_track_m must be unset (usage error otherwise). Audit::video is false.
/// Cost: one kernel pass over `cameras`, plus the legs' clearance.
Audit audit_cameras(const scene::Scene& scene, const Target& target, const std::vector<Vec3>& waypoints,
                    const std::vector<Vec3>& cameras, const AuditSettings& settings,
                    const std::function<void(double)>& progress = {});
/// The same with posed cameras: each camera's yaw / pitch / roll (and their sources) as the plan
/// commands them at that photo (io::CameraEvent), resolved like waypoints' (frustum.hpp
/// resolve_attitudes: --heading / --gimbal-pitch still override). Same cost.
Audit audit_cameras(const scene::Scene& scene, const Target& target, const std::vector<Vec3>& waypoints,
                    const std::vector<Waypoint>& cameras, const AuditSettings& settings,
                    const std::function<void(double)>& progress = {});

/// Audits several routes flown together (a fleet): their cameras traced in one pass, their legs
/// checked route by route (no leg joins the end of one route to the start of the next).
/// Audit::waypoints and ::legs are the routes' concatenated in order.
Audit audit_routes(const scene::Scene& scene, const Target& target, const std::vector<std::vector<Vec3>>& routes,
                   const AuditSettings& settings, const std::function<void(double)>& progress = {});
/// audit_routes with waypoints (their attitudes, as in audit_plan).
Audit audit_routes(const scene::Scene& scene, const Target& target, const std::vector<std::vector<Waypoint>>& routes,
                   const AuditSettings& settings, const std::function<void(double)>& progress = {});

/// audit_plan over the raster of `sampling`, traced in tiles of `rows_per_tile` rows (0 = as many
/// as the memory budget allows; coverage/tiled_audit.hpp): Audit::result holds the per-camera
/// totals (no per-sample arrays), Audit::tiling how it ran; `sink` gets every band and its result
/// in raster order (to write per-cell files by blocks). The totals and metrics are the untiled
/// audit's, bit for bit. Raster targets only. Cost: the untiled audit + one cull per camera and tile.
/// With an `exchange`, the bands are shared among its ranks (audit_raster_tiled): on rank 0 the
/// audit is the one-process audit; on another rank only Audit::tiling is set (no legs, no metrics).
Audit audit_plan_tiled(const scene::Scene& scene, const SamplingOptions& sampling, const std::vector<Waypoint>& waypoints,
                       const AuditSettings& settings, int rows_per_tile, const TileSink& sink,
                       const std::function<void(double)>& progress = {}, BandExchange* exchange = nullptr);
/// audit_cameras traced in tiles, as audit_plan_tiled.
Audit audit_cameras_tiled(const scene::Scene& scene, const SamplingOptions& sampling, const std::vector<Vec3>& waypoints,
                          const std::vector<Waypoint>& cameras, const AuditSettings& settings, int rows_per_tile,
                          const TileSink& sink, const std::function<void(double)>& progress = {},
                          BandExchange* exchange = nullptr);

}  // namespace vantage::coverage
