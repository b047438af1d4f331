#pragma once
/// coverage.json and samples.csv: the machine-readable results of an audit.
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "vantage/camera/frustum.hpp"
#include "vantage/core/types.hpp"
#include "vantage/coverage/control_points.hpp"
#include "vantage/coverage/flown.hpp"
#include "vantage/coverage/line_of_sight.hpp"
#include "vantage/coverage/metrics.hpp"
#include "vantage/coverage/reachability.hpp"
#include "vantage/coverage/reconstruction.hpp"
#include "vantage/coverage/result.hpp"
#include "vantage/coverage/return_to_home.hpp"
#include "vantage/coverage/surface_metrics.hpp"
#include "vantage/coverage/target.hpp"
#include "vantage/io/plan_resolve.hpp"
#include "vantage/scene/leg_clearance.hpp"
#include "vantage/site/photo_source.hpp"

namespace vantage::report {

/// What the audit knew besides the kernel's result. The per-waypoint and per-camera records are
/// views of the caller's vectors (not copies: a long plan's records are most of an audit's
/// memory); they must outlive write_coverage_json.
struct AuditContext {
  std::vector<std::string> inputs;                   ///< mesh / DEM / plan files
  std::span<const Waypoint> waypoints;               ///< the plan's waypoints (photo positions)
  std::size_t cameras = 0;                           ///< camera positions traced (= waypoints in photo mode)
  std::string mode = "photo";                        ///< "photo" (waypoints), "events" or "video" (along-track)
  std::string camera_model_reason;                   ///< why these cameras (the default or --cameras)
  std::span<const Vec3> camera_positions;            ///< every traced camera, local frame
  std::span<const std::string> camera_sources;       ///< per camera: the rule that placed it
  std::string camera_source_fallback;                ///< every camera's rule when camera_sources is empty ("" = null)
  std::span<const std::string> camera_items;         ///< per camera: the plan item of that rule
  std::map<std::string, std::size_t> camera_events;  ///< cameras per rule
  double along_track_step_m = 0.0;                   ///< video mode only
  std::string along_track_source;                    ///< video mode: the option that set the step
  std::optional<double> video_step_m;                ///< events with video stretches: frame spacing, metres
  std::string video_step_source;                     ///< where video_step_m came from
  double fov_deg = 90.0;
  double pixel_pitch_um = 0.0, focal_mm = 0.0;
  double max_range_m = 0.0, max_gsd_cm = 0.0, max_incidence_deg = 90.0;  ///< 0 / 90 = no limit
  std::size_t triangles = 0;
  int threads = 0;
  double seconds = 0.0;        ///< wall time of the whole audit
  double trace_seconds = 0.0;  ///< wall time of the visibility kernel
  std::vector<std::string> warnings;
  std::span<const io::ResolvedAltitude> altitudes;         ///< per waypoint: how its z was obtained (its description)
  std::string crs;                                         ///< CRS name of the input coordinates ("" = none)
  std::optional<std::array<double, 4>> geographic_bounds;  ///< lat_min, lon_min, lat_max, lon_max of the target
  std::span<const scene::LegClearance> legs;
  double clearance_m = 0.0;                           ///< legs closer than this are flagged unsafe
  std::optional<camera::FrustumCamera> frustum;       ///< the camera model when it is a frustum (else the cone)
  std::string camera_preset;                          ///< its --camera-preset name, if any
  std::span<const camera::PoseRecord> poses;          ///< per traced camera (written for a frustum)
  const coverage::SurfaceMetrics* surface = nullptr;  ///< a surface target's class metrics
  /// A tiled audit's result has no per-sample arrays: the best GSD of every seen sample (each
  /// of area seen_sample_area_m2) for the GSD histogram.
  const std::vector<float>* seen_gsd_cm = nullptr;
  float seen_sample_area_m2 = 0.0f;
  /// `audit --photos`: the photos used (the first cameras, in order) and skipped (coverage.json `photos`).
  const site::LoadedPhotos* photos = nullptr;
  /// `audit --plan --photos`: planned vs flown (coverage.json `flown`).
  const coverage::FlownComparison* flown = nullptr;
  /// --pilot / --gcs: the line of sight along the legs (one LegSight per entry of `legs`), and
  /// --rth-altitude: the way home. nullptr = not asked for (no keys written).
  const coverage::LineOfSight* line_of_sight = nullptr;
  const coverage::ReturnToHome* rth = nullptr;
  /// --gcps: the control points and the cameras that see each. nullptr = none given (no key written).
  const std::vector<coverage::ControlPointView>* gcps = nullptr;
  /// --reconstructability: the statistics and blocks, and where d_max came from. nullptr = not asked for.
  const coverage::Reconstruction* reconstruction = nullptr;
  std::string recon_dmax_source;
  /// With it: the unseen area unreachable and missed (keys of `reconstruction`). nullptr = none.
  const coverage::Reachability* reachability = nullptr;
};

/// Writes coverage.json (keys documented in the README), atomically: record by record, as
/// nlohmann's dump(2) of the whole document would (the same bytes), in memory independent of
/// the number of waypoints, cameras and legs.
void write_coverage_json(const std::string& path, const coverage::Target& target, const coverage::CoverageResult& result,
                         const coverage::CoverageMetrics& metrics, const AuditContext& context);

/// One of coverage.json's largest holes.
struct HoleRecord {
  double area_m2 = 0.0;
  Vec2 centroid = Vec2::Zero();  ///< local frame
  std::size_t cells = 0;
};

/// One waypoint of coverage.json (its photo's areas in photo mode only).
struct AuditWaypointRecord {
  std::size_t index = 0;
  Vec3 position = Vec3::Zero();  ///< local frame
  std::string altitude_reference;
  std::optional<double> seen_area_m2, unique_area_m2;
};

/// One leg of coverage.json.
struct AuditLegRecord {
  std::size_t from = 0, to = 0;  ///< 0-based waypoints
  double min_clearance_m = 0.0;
  Vec3 at = Vec3::Zero();  ///< where the clearance is least
  bool intersects = false, unsafe = false;
};

/// The figures of a coverage.json that summaries show. Its scalar keys are written and read
/// through one key table (coverage_json.cpp), so the writer and the reader cannot drift apart.
struct AuditSummary {
  double coverage = 0.0, covered_area_m2 = 0.0, target_area_m2 = 0.0, uncovered_area_m2 = 0.0;
  std::size_t samples = 0, covered_samples = 0;
  double resolution_m = 0.0;
  std::size_t cameras = 0;
  std::string mode = "photo";
  /// `flown` (audit --plan --photos): the planned cameras no photo was matched to.
  std::optional<std::size_t> missing_photos;
  std::uint64_t rays_cast = 0, footprint_pairs = 0, cameras_below_surface = 0;
  double gsd_median_cm = 0.0, gsd_p95_cm = 0.0, gsd_max_cm = 0.0;
  std::size_t hole_count = 0;
  std::vector<HoleRecord> holes;                  ///< the largest, largest first
  std::vector<double> multiplicity_histogram_m2;  ///< area seen by k cameras, k = 0, 1, …
  std::vector<AuditWaypointRecord> waypoints;
  std::vector<AuditLegRecord> leg_records;  ///< `legs` of them
  std::size_t legs = 0, unsafe_legs = 0;
  double clearance_m = 0.0;  ///< legs closer than this are unsafe
  std::size_t triangles = 0;
  std::vector<std::string> inputs, warnings;
  std::size_t threads = 0;
  double seconds = 0.0, trace_seconds = 0.0;
  /// The `line_of_sight` and `rth` records, when the audit had them.
  bool line_of_sight = false;
  std::size_t legs_with_loss = 0;
  double lost_length_m = 0.0, los_max_distance_m = 0.0, fresnel_share = 1.0;
  bool rth = false;
  double rth_altitude_m = 0.0, rth_unsafe_share = 0.0, min_safe_rth_altitude_m = 0.0;
};

/// Reads the summary of a coverage.json; absent keys keep their defaults; a malformed file or
/// a key of the wrong type is a kInput error naming the file.
AuditSummary read_coverage_json(const std::string& path);

/// Writes samples.csv: one row per target sample `i,j,x,y,z,count`, atomically; with `recon`
/// (--reconstructability) also `recon,parallax_deg,tri_error_cm` (tri_error empty below two views),
/// and with `reach` the last column `reach` (seen, missed or unreachable).
void write_samples_csv(const std::string& path, const coverage::Target& target, const coverage::CoverageResult& result,
                       const coverage::SampleReconstruction* recon = nullptr,
                       const std::vector<coverage::Reach>* reach = nullptr);

}  // namespace vantage::report
