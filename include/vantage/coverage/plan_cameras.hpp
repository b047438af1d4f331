#pragma once
/// The cameras a plan fires, chosen in one place for every caller: a photo at each waypoint, the
/// plan's own triggers (camera events: distance, time, single photos, video stretches), frames
/// along the track, or the photos that were flown; with the reason for the choice and the notes
/// (assumptions) it made. And the audit of a loaded plan as flown with those cameras.
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "vantage/camera/frustum.hpp"
#include "vantage/core/budget.hpp"
#include "vantage/core/types.hpp"
#include "vantage/coverage/audit.hpp"
#include "vantage/coverage/flown.hpp"
#include "vantage/coverage/target.hpp"
#include "vantage/geometry/polygon.hpp"
#include "vantage/site/photo_source.hpp"
#include "vantage/site/plan_source.hpp"
#include "vantage/site/site.hpp"

namespace vantage::coverage {

/// Which cameras to place (`vantage audit --cameras`, --along-track, --speed, --video-step).
struct CameraChoice {
  /// "" (choose from the plan: its triggers when it has any, else the waypoints), "waypoints",
  /// "events" or "along-track".
  std::string model;
  std::optional<double> along_track_m;  ///< "along-track": a camera every STEP metres along the legs
  std::optional<double> speed_mps;      ///< ground speed for time triggers when the plan states none
  std::optional<double> video_step_m;   ///< frame spacing on video stretches (default io::CameraEventOptions's)
  bool closed = false;                  ///< the route returns from the last waypoint to the first
  Budget budget;                        ///< the memory the camera positions may take
  /// Throws a usage error for an unknown model, "along-track" without a positive step, a step with
  /// another model, or a non-positive speed or video step.
  void validate() const;
};

/// The placed cameras, one entry per camera in firing order in every per-camera vector.
struct PlanCameras {
  std::string model;                          ///< "waypoints", "events", "along-track" or "photos"
  std::string reason;                         ///< why these cameras (the default or the choice)
  std::vector<Vec3> positions;                ///< local frame
  std::vector<Waypoint> posed;                ///< "events", "photos": with the attitude the plan (or the photo) states there
  std::vector<std::string> sources;           ///< the rule that placed each (io::camera_rule_name, "photo")
  std::vector<std::string> items;             ///< the plan item of that rule (its source location), or the photo file
  std::map<std::string, std::size_t> counts;  ///< cameras per source
  std::vector<std::string> notes;             ///< the assumptions made (speed used, triggers left on …)
  std::optional<double> video_step_m;         ///< the frame spacing used, when some cameras are video frames
  /// The cameras as waypoints: `posed`, else the positions with no attitude (they look along the track).
  std::vector<Waypoint> posed_cameras() const;
  /// Along-track frames: the audit is a video audit.
  bool video() const { return model == "along-track"; }
};

/// The cameras `plan` fires under `choice` (validated first). Throws vantage::Error (kInput,
/// naming the plan) for "events" on a plan without a camera command, and as
/// io::plan_camera_events (a time trigger without a speed, a bad trigger value). O(items + cameras).
PlanCameras plan_cameras(const site::LoadedPlan& plan, const CameraChoice& choice);

/// The photos as the cameras (model "photos"), in LoadedPhotos::used order. O(photos).
PlanCameras photo_cameras(const site::LoadedPhotos& photos);

/// "rule n, rule n, …" of PlanCameras::counts, in name order.
std::string camera_counts_text(const std::map<std::string, std::size_t>& counts);

/// A QGC survey's CameraCalc says which sensor side runs across the track. When `vis` traces a
/// frustum and the plan states an orientation, sets it and returns the line saying so
/// ("camera: portrait (CameraCalc.Landscape of …)"); nullopt otherwise (the caller's
/// orientation stands). O(1).
std::optional<std::string> adopt_plan_orientation(VisibilityOptions& vis, const site::LoadedPlan& plan);

/// Traces `f` instead of the cone; the optics (GSD limits, coverage.json) become the frustum's.
void use_frustum(VisibilityOptions& vis, const camera::FrustumCamera& f);

/// A warning when every camera lies far (more than the area's size, at least 100 m) outside the
/// area's bounding box — a plan in other coordinates than the surface audits to 0 % without an
/// error; nullopt otherwise or without cameras. O(cameras).
std::optional<std::string> cameras_off_area(const geometry::MultiPolygon& area, const std::vector<Vec3>& positions);

/// The audit of `plan` as flown with `cameras` (of plan_cameras or photo_cameras): the kernel
/// over the cameras, the plan's legs. settings.along_track_m is ignored (the cameras say it);
/// Audit::video is set for along-track frames. Identical results on any thread count.
Audit audit_plan_cameras(const scene::Scene& scene, const Target& target, const site::LoadedPlan& plan,
                         const PlanCameras& cameras, AuditSettings settings, const std::function<void(double)>& progress = {});

/// audit_plan_cameras traced in tiles over the raster of `sampling` (audit_plan_tiled's
/// contract: `sink` gets every band, `exchange` shares them among ranks).
Audit audit_plan_cameras_tiled(const scene::Scene& scene, const SamplingOptions& sampling, const site::LoadedPlan& plan,
                               const PlanCameras& cameras, AuditSettings settings, int rows_per_tile, const TileSink& sink,
                               const std::function<void(double)>& progress = {}, BandExchange* exchange = nullptr);

/// A plan audited as flown, in one call: its cameras and their audit.
struct PlanAudit {
  PlanCameras cameras;
  Audit audit;
};
/// plan_cameras, then audit_plan_cameras over `target`. With a frustum in settings.visibility the
/// plan's CameraCalc orientation is adopted unless `keep_orientation`. Throws as both.
PlanAudit audit_plan_as_flown(const site::Site& site, const Target& target, const site::LoadedPlan& plan,
                              const CameraChoice& choice, AuditSettings settings, bool keep_orientation = false,
                              const std::function<void(double)>& progress = {});

/// What was flown: `photos` (of photo_cameras) audited over `target` with the plan's legs (a
/// plan without waypoints has none), their attitude sources reading "photo:<tag>" where the
/// resolver says "plan:<tag>". With `planned` (the plan's own cameras) also the plan's audit
/// and the comparison of the two (compare_flown, photos matched within `match_distance_m`).
struct FlownAudit {
  Audit audit;
  std::optional<FlownComparison> flown;
};
FlownAudit audit_photos_flown(const scene::Scene& scene, const Target& target, const site::LoadedPlan& plan,
                              const PlanCameras& photos, const PlanCameras* planned, const AuditSettings& settings,
                              double match_distance_m, const std::function<void(double)>& progress = {});

}  // namespace vantage::coverage
