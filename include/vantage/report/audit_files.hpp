#pragma once
/// The files of an audit (coverage.json, coverage.png, coverage.tif, holes.geojson, and
/// samples.csv on request; for a surface target coverage.ply and facades.png instead of the
/// rasters), from the site, the plan and the audit.
#include <chrono>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "vantage/coverage/audit.hpp"
#include "vantage/coverage/control_points.hpp"
#include "vantage/coverage/flown.hpp"
#include "vantage/coverage/line_of_sight.hpp"
#include "vantage/coverage/reachability.hpp"
#include "vantage/coverage/reconstruction.hpp"
#include "vantage/coverage/return_to_home.hpp"
#include "vantage/io/staged_directory.hpp"
#include "vantage/report/georaster.hpp"
#include "vantage/site/photo_source.hpp"
#include "vantage/site/plan_source.hpp"
#include "vantage/site/site.hpp"

namespace vantage::report {

struct AuditFiles {
  const site::Site* site = nullptr;
  const site::LoadedPlan* plan = nullptr;
  const coverage::Target* target = nullptr;
  const coverage::Audit* audit = nullptr;
  coverage::AuditSettings settings;
  bool hillshade = false;                         ///< terrain shading under the heatmap
  bool samples_csv = false;                       ///< also samples.csv
  int threads = 0;                                ///< worker threads used (for the record)
  std::chrono::steady_clock::time_point started;  ///< start of the run: coverage.json's `seconds`
  /// How the audit's cameras were placed: "waypoints", "events" or "along-track", and why.
  std::string camera_model = "waypoints";
  std::string camera_model_reason;
  /// Per Audit::cameras entry: the rule that placed it, and the plan item whose rule placed it
  /// ("" = none). Views of the caller's vectors (a long plan's labels are not copied), which
  /// must outlive write_audit_files / TiledAuditFiles::finish.
  std::span<const std::string> camera_sources;
  std::span<const std::string> camera_items;
  std::map<std::string, std::size_t> camera_counts;  ///< cameras per rule
  std::vector<std::string> camera_notes;             ///< assumptions of the camera placement
  /// Where settings.along_track_m came from in video mode ("--along-track", "--cameras along-track").
  std::string along_track_source;
  /// Frame spacing of the plan's video stretches (events mode), metres, and where it came from
  /// ("--video-step", or the default); unset when the plan records no video.
  std::optional<double> video_step_m;
  std::string video_step_source;
  std::string camera_preset;                         ///< --camera-preset, for the record
  const site::LoadedPhotos* photos = nullptr;        ///< `audit --photos`: coverage.json `photos`
  const coverage::FlownComparison* flown = nullptr;  ///< with a plan as well: coverage.json `flown`
  /// --pilot / --gcs and --rth-altitude results (coverage.json records, the heatmap's sight
  /// colours and observers); nullptr = not asked for.
  const coverage::LineOfSight* line_of_sight = nullptr;
  const coverage::ReturnToHome* rth = nullptr;
  /// --gcps: which cameras see each control point (coverage.json `gcps`, crosses on the heatmap for those under 3).
  const std::vector<coverage::ControlPointView>* gcps = nullptr;
  /// --reconstructability: the whole target's statistics and blocks (coverage.json
  /// `reconstruction`), where d_max came from, and the per-sample values (samples.csv columns,
  /// reconstructability.png, coverage.tif band 3; nullptr in a tiled audit, which keeps none).
  const coverage::Reconstruction* reconstruction = nullptr;
  const coverage::SampleReconstruction* recon_samples = nullptr;
  std::string recon_dmax_source;
  /// With --reconstructability: the unseen area unreachable from any flyable viewpoint and missed
  /// (coverage.json `reconstruction`), and each sample's class (holes.geojson `class`, samples.csv
  /// `reach`; nullptr in a tiled audit).
  const coverage::Reachability* reachability = nullptr;
  const std::vector<coverage::Reach>* reach_samples = nullptr;
  bool view3d = true;  ///< write view3d.html (--no-view3d: not)
};

/// reconstructability.png's values and scale (the 3D view's too): q per sample where it has 2+
/// views within d_max, NaN elsewhere; the colour bar from 0 to the 99th percentile of q, at
/// least twice the target.
std::vector<float> reconstructability_values(const coverage::SampleReconstruction& samples);
double reconstructability_scale_hi(const coverage::Reconstruction& rec, const std::vector<float>& values);

/// Writes the audit's files into `out` (staged: nothing appears until out.commit()).
void write_audit_files(io::StagedDirectory& out, const AuditFiles& files);
/// Writes coverage.json alone to `path` (atomically), the same bytes write_audit_files writes
/// there: for callers that want the record without the rasters (the Python binding's
/// Audit.summary). `files.samples_csv` and `hillshade` are ignored.
void write_audit_json(const std::string& path, const AuditFiles& files);

/// The per-cell files of a tiled audit (coverage/tiled_audit.hpp), fed tile by tile as the
/// trace goes: coverage.tif written by blocks (the untiled file cell for cell), and the heatmap's
/// raster reduced to at most kTiledHeatmapCells per side — each of its cells the least count of
/// the cells it holds, so that a hole never disappears (the PNG is 1400 px wide). view3d.html
/// draws the same reduced cells, merged further to kTiledView3dTriangles, with the worst GSD.
/// Memory: 20 bytes per reduced cell and GDAL's block cache.
class TiledAuditFiles {
 public:
  static constexpr int kTiledHeatmapCells = 1000;
  /// view3d.html's triangles: a tiled audit runs where memory is short, and the page of 2 M
  /// triangles would take some 200 MB to build; 250 000 take a tenth (cells merged further).
  static constexpr std::size_t kTiledView3dTriangles = 250'000;
  TiledAuditFiles(io::StagedDirectory& out, const site::Site& site, const coverage::RasterFrame& frame);
  ~TiledAuditFiles();
  /// The TileSink of the trace.
  void add(const coverage::Target& band, const coverage::CoverageResult& result);
  /// Closes coverage.tif and writes coverage.png (+ coverage.map.json), view3d.html (unless
  /// files.view3d is false) and coverage.json.
  /// `files.audit` must be a tiled audit (Audit::tiling set); files.target is ignored.
  void finish(const AuditFiles& files);
  /// Cells of the raster per side of a heatmap cell.
  int reduction() const { return factor_; }

 private:
  io::StagedDirectory& out_;
  coverage::RasterFrame frame_;
  int factor_ = 1, rnx_ = 0, rny_ = 0;
  std::vector<std::uint32_t> least_;  // per reduced cell: least count, UINT32_MAX = no target cell
  std::vector<double> zsum_;
  std::vector<std::uint32_t> cells_;
  std::vector<float> gsd_;  // per reduced cell: the worst best-GSD of its seen cells (0: none), for view3d.html
  std::unique_ptr<CoverageGeoTiffWriter> tif_;
  // The reduced cells merged k × k as a target of its own (one sample per merged cell holding a
  // target cell) and their least counts and worst GSDs.
  coverage::Target merged_target(int k, coverage::CoverageResult& cells) const;
};

/// The georeferencing of the result rasters (empty without a georeference).
GeoFrame geo_frame(const site::Site& site);

}  // namespace vantage::report
