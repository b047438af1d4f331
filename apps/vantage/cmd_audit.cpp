// vantage audit: ray-trace a flight plan's camera positions against the surface and report
// the coverage it really has, and whether its legs are safe.
#include <fmt/core.h>

#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "audit_options.hpp"
#include "commands.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/parallel.hpp"
#include "vantage/coverage/audit.hpp"
#include "vantage/coverage/control_points.hpp"
#include "vantage/coverage/flown.hpp"
#include "vantage/coverage/mpi_world.hpp"
#include "vantage/coverage/plan_cameras.hpp"
#include "vantage/coverage/sampling.hpp"
#include "vantage/coverage/surface_target.hpp"
#include "vantage/report/audit_files.hpp"
#include "vantage/report/text.hpp"
#include "vantage/site/control_points.hpp"
#include "vantage/site/photo_source.hpp"

namespace vantage::cli {
namespace {

// --cameras, --along-track, --speed and --video-step as the library's choice of cameras.
coverage::CameraChoice camera_choice(const AuditOptions& o, const Budget& budget) {
  coverage::CameraChoice c;
  c.budget = budget;
  c.speed_mps = o.speed_mps, c.video_step_m = o.video_step_m, c.closed = o.audit.closed;
  c.along_track_m = o.audit.along_track_m;
  if (o.cameras.empty()) {
    if (c.along_track_m) c.model = "along-track";
    c.validate();
    return c;
  }
  c.model = o.cameras[0];
  if (c.model == "along-track") {
    if (o.cameras.size() != 2) throw_usage_error("--cameras along-track needs a STEP in metres");
    double step = NAN;
    try {
      std::size_t used = 0;
      step = std::stod(o.cameras[1], &used);
      if (used != o.cameras[1].size()) step = NAN;
    } catch (const std::exception&) {
    }
    c.along_track_m = step;
  } else if ((c.model == "waypoints" || c.model == "events") && o.cameras.size() != 1) {
    throw_usage_error("--cameras " + c.model + " takes no STEP");
  }
  c.validate();
  if (o.audit.along_track_m && *o.audit.along_track_m != *c.along_track_m)
    throw_usage_error("--along-track and --cameras along-track give different steps; give one");
  return c;
}

// The option that set the along-track step (coverage.json along_track_source), "" without one.
std::string step_source(const AuditOptions& o) {
  if (!o.cameras.empty()) return o.cameras[0] == "along-track" ? "--cameras along-track" : "";
  return o.audit.along_track_m ? "--along-track" : "";
}

void print_audit(const coverage::Audit& a, double clearance_m, const std::string& written) {
  const auto& m = a.metrics;
  fmt::print("coverage: {:.2f} % ({} of {}), {} cameras, {} rays in {:.2f} s\n", 100.0 * m.coverage,
             report::area_text(m.covered_area_m2), report::area_text(m.target_area_m2), a.cameras.size(), a.result.rays_cast,
             a.trace_seconds);
  if (m.covered_samples > 0) fmt::print("best GSD: median {:.2f} cm, 95th percentile {:.2f} cm\n", m.gsd_median_cm, m.gsd_p95_cm);
  if (a.surface)
    for (const auto& c : a.surface->classes)
      if (c.samples > 0)
        fmt::print("  {:<7} {:6.2f} % of {}, seen from 2+ directions {:.0f}° apart: {:.2f} %\n",
                   coverage::surface_class_name(c.surface_class), 100.0 * c.coverage, report::area_text(c.area_m2),
                   a.surface->min_separation_deg, 100.0 * c.multi_view_share);
  if (!m.holes.empty())
    fmt::print("largest hole: {} at ({:.2f}, {:.2f}); {} holes in all\n", report::area_text(m.holes[0].area_m2),
               m.holes[0].centroid.x(), m.holes[0].centroid.y(), m.hole_count);
  const std::size_t unsafe = a.unsafe_legs(clearance_m).size();
  if (!a.legs.empty())
    fmt::print("legs: {}, {} unsafe (closer than {:.1f} m or through geometry)\n", a.legs.size(), unsafe, clearance_m);
  if (unsafe > 0) warn(fmt::format("{} leg(s) unsafe; see \"legs\" in coverage.json", unsafe));
  fmt::print("wrote {}\n", written);
}

// The audit's target: the top surface on a raster, or every triangle with --target surface.
coverage::Target audit_target(const AuditOptions& o, const site::Site& site) {
  if (o.camera.target != "surface") {
    coverage::Target target = coverage::build_site_target(site);
    print_target(target, site, o.run.quiet);
    return target;
  }
  coverage::Target target = coverage::build_site_surface_target(site, o.camera.seed);
  if (!o.run.quiet)
    fmt::print("target: {} surface samples on {} triangles at {:.3g} m ({})\n", target.size(), target.faces, target.resolution_m,
               report::area_text(target.total_area_m2()));
  return target;
}

// The output plan holds the plan's own waypoints, so it is written (staged) before the audit: a
// plan that cannot be written fails first. Returns what the format drops (also warned).
std::vector<std::string> stage_out_plan(const AuditOptions& o, Run& run, const std::optional<io::PlanFormat>& format,
                                        const site::LoadedPlan& plan, const site::Site& site) {
  std::vector<std::string> losses;
  if (!format) return losses;
  if (plan.plan)
    for (const auto& loss : io::plan_write_losses(*plan.plan, *format)) {
      warn("--out-plan: " + loss);
      losses.push_back("--out-plan: " + loss);
    }
  site::write_plan_staged(run.out, o.out_plan, *format, plan.waypoints, &plan, site);
  return losses;
}

// What write_audit_files needs of the run.
report::AuditFiles audit_files(const AuditOptions& o, const Run& run, const site::Site& site, const site::LoadedPlan& plan,
                               const coverage::CameraChoice& choice, const coverage::PlanCameras& cams,
                               const std::vector<std::string>& plan_losses) {
  report::AuditFiles files;
  files.site = &site, files.plan = &plan;
  files.settings = o.audit;
  files.hillshade = hillshade_on(o.hillshade, site);
  files.samples_csv = o.samples_csv;
  files.view3d = o.run.write_view3d(o.batch_row);
  files.threads = max_threads();
  files.started = run.started;
  files.camera_preset = o.camera.preset;
  files.settings.along_track_m = choice.along_track_m;
  files.camera_model = cams.model;
  files.camera_model_reason = cams.reason;
  files.camera_sources = cams.sources;
  files.camera_items = cams.items;
  files.camera_counts = cams.counts;
  files.camera_notes = cams.notes;
  files.camera_notes.insert(files.camera_notes.end(), plan_losses.begin(), plan_losses.end());
  files.along_track_source = step_source(o);
  // Video stretches have no frame spacing in any plan format: say which one the audit used.
  if (cams.video_step_m) {
    files.video_step_m = *cams.video_step_m;
    files.video_step_source = o.video_step_m ? "--video-step" : "default (--video-step to change)";
  }
  return files;
}

void check_tiled_options(const AuditOptions& o) {
  if (o.tile_rows < 0) throw_usage_error("--tile-rows must be a positive number of rows");
  if (o.camera.target == "surface") throw_usage_error("--tiled traces a raster target; --target surface is not tiled");
  if (o.samples_csv) throw_usage_error("--samples-csv is not written by a tiled audit (--tiled, --tile-rows)");
}

// The whole raster's sampling of a tiled audit: tiles are checked against --max-memory instead of the sample cap.
coverage::SamplingOptions tiled_sampling(const site::Site& site) {
  coverage::SamplingOptions sampling = coverage::site_sampling(site);
  sampling.max_samples = std::numeric_limits<std::size_t>::max();
  return sampling;
}

// The cameras traced in tiles, the bands shared among the MPI ranks when there are several.
coverage::Audit trace_tiled(const AuditOptions& o, const site::Site& site, const site::LoadedPlan& plan,
                            const coverage::PlanCameras& cams, const coverage::TileSink& sink,
                            const std::function<void(double)>& progress) {
  return coverage::audit_plan_cameras_tiled(site.scene, tiled_sampling(site), plan, cams, o.audit, o.tile_rows, sink, progress,
                                            mpi_world());
}

// --gcps: placed before the trace (a bad file fails before any work), seen after it.
class ControlPoints {
 public:
  ControlPoints(const std::string& path, const std::string& crs, const site::Site& site) {
    if (!path.empty()) points_ = site::load_control_points(path, crs, site);
    else if (!crs.empty()) throw_usage_error("--gcps-crs without --gcps");
  }
  // The views of the audit's cameras, nullptr without --gcps (the files' `gcps`).
  const std::vector<coverage::ControlPointView>* trace(const site::Site& site, const coverage::Audit& audit,
                                                       const coverage::VisibilityOptions& vis) {
    if (points_.empty()) return nullptr;
    views_ = coverage::control_point_views(site.scene, audit, points_, vis);
    return &views_;
  }
  void print(bool quiet) const {
    if (views_.empty()) return;
    std::string weak;
    std::size_t ok = 0;
    for (const auto& g : views_) {
      ok += g.ok() ? 1 : 0;
      if (!g.ok()) weak += fmt::format("{}{} ({})", weak.empty() ? "" : ", ", g.id, g.photos());
      if (std::abs(g.above_surface_m) > 0.5)
        warn(fmt::format("control point {} is {:.2f} m {} the surface: is its z in the site's vertical datum?", g.id,
                         std::abs(g.above_surface_m), g.above_surface_m > 0 ? "above" : "below"));
    }
    if (!quiet)
      fmt::print("control points: {} of {} seen by at least {} photos\n", ok, views_.size(), coverage::kMinControlPointPhotos);
    if (!weak.empty())
      warn(fmt::format("control point(s) seen by fewer than {} photos, which cannot be measured: {}",
                       coverage::kMinControlPointPhotos, weak));
  }

 private:
  std::vector<site::PlacedControlPoint> points_;
  std::vector<coverage::ControlPointView> views_;
};

// --tiled / --tile-rows (or MPI ranks): the raster traced in bands of rows, each band's cells
// written to coverage.tif and reduced into the heatmap as soon as it is traced; coverage.json at the end.
coverage::Audit tiled_audit(const AuditOptions& o, Run& run, const site::Site& site, const site::LoadedPlan& plan,
                            const coverage::PlanCameras& cams, report::AuditFiles& files, ControlPoints& gcps,
                            AuditReconstruction& recon, const std::function<void(double)>& progress) {
  check_tiled_options(o);
  const coverage::RasterPlan raster = coverage::plan_raster(site.scene, tiled_sampling(site));
  report::TiledAuditFiles out(run.out, site, raster.frame);
  const auto sink = [&](const coverage::Target& band, const coverage::CoverageResult& r) { out.add(band, r); };
  coverage::Audit audit = trace_tiled(o, site, plan, cams, sink, progress);
  // Every rank's outcome before anything is written: a rank that failed fails the run.
  if (coverage::MpiWorld* world = mpi_world()) world->gather_outcomes();
  const auto& t = *audit.tiling;
  const int ranks = mpi_world() ? mpi_world()->size() : 1;
  if (!o.run.quiet)
    fmt::print("target: {} x {} cells at {:.3g} m, {} samples, traced in {} tiles of {} rows (largest {} samples){}\n",
               t.frame.nx, t.frame.ny, t.frame.resolution_m, audit.metrics.samples, t.tiles, t.rows_per_tile,
               t.largest_tile_samples, ranks > 1 ? fmt::format(" on {} MPI ranks", ranks) : "");
  files.audit = &audit;
  files.gcps = gcps.trace(site, audit, o.audit.visibility);
  recon.run_tiled(site, audit, tiled_sampling(site), o.audit.visibility);
  recon.attach(files);
  out.finish(files);
  warn("a tiled audit writes no holes.geojson: the largest holes are listed in coverage.json");
  return audit;
}

// --tiled, --tile-rows or MPI ranks; without them, a raster too large for --max-memory is traced in
// tiles all the same (the same results), and said. A surface target, --samples-csv and --photos
// need the whole target: there the untiled audit's refusal names what it needs.
bool traced_in_tiles(const AuditOptions& o, const site::Site& site, bool photos) {
  if (o.tiled || o.tile_rows > 0 || mpi_world()) return true;
  if (o.camera.target == "surface" || photos || o.samples_csv) return false;
  if (coverage::raster_target_fits(site.scene, coverage::site_sampling(site))) return false;
  if (!o.run.quiet)
    fmt::print("target: the whole sample raster does not fit --max-memory: traced in tiles (as --tiled; the same results)\n");
  return true;
}

// A survey's CameraCalc says which sensor side runs across the track; --orientation overrides.
void apply_plan_orientation(AuditOptions& o, const site::LoadedPlan& plan) {
  if (!o.camera.orientation.empty()) return;
  if (const auto line = coverage::adopt_plan_orientation(o.audit.visibility, plan); line && !o.run.quiet)
    fmt::print("{}\n", *line);
}

// A worker rank of `mpirun -n K vantage audit`: the inputs and cameras rank 0 has, its share of
// the tiles traced and sent to rank 0; it writes nothing (rank 0 writes every file).
void run_audit_rank(const AuditOptions& in) {
  AuditOptions o = in;
  o.camera.apply(o.audit.visibility, o.audit.attitude);
  const WorkerRun run(o.run);
  o.site.budget = o.audit.visibility.budget = run.budget;
  o.plan.validate();
  o.audit.validate();
  check_tiled_options(o);
  const coverage::CameraChoice choice = camera_choice(o, run.budget);
  const site::Site site = site::load_site(o.site);
  const site::LoadedPlan plan = site::load_plan(o.plan, site);
  apply_plan_orientation(o, plan);
  trace_tiled(o, site, plan, coverage::plan_cameras(plan, choice), {}, {});
}

// --photos without --plan/--waypoints: no plan, no legs; the photos are the cameras.
site::LoadedPlan photos_only_plan(const AuditOptions& o) {
  site::LoadedPlan p;
  p.source = o.photos.path;
  return p;
}

// Usage checks of --photos (before anything is read), then the options every audit validates.
void validate_options(AuditOptions& o, bool photos_given, bool plan_given) {
  if (photos_given) {
    check_photo_options(o.camera, o.camera_option && o.camera_option->count() > 0, o.tiled || o.tile_rows > 0 || mpi_world(),
                        !o.cameras.empty(), !o.out_plan.empty() && o.plan.waypoints.empty() && o.plan.plan.empty(),
                        o.match_distance_m);
    o.photos.home = o.plan.home;
    o.photos.validate();
  }
  o.camera.apply(o.audit.visibility, o.audit.attitude);
  if (plan_given || !photos_given) o.plan.validate();
  o.audit.validate();
  o.sight.validate();
  o.recon.seed = o.camera.seed;
  o.recon.validate();
}

// The photos of --photos, placed on the site, and the frustum their EXIF describes.
std::optional<site::LoadedPhotos> load_photos(AuditOptions& o, const site::Site& site) {
  if (o.photos.path.empty()) return std::nullopt;
  site::LoadedPhotos photos = site::load_photos(o.photos, site);
  print_photos(photos, o.run.quiet);
  apply_photo_camera(photos, o.camera, o.audit.visibility, o.run.quiet);
  return photos;
}

// The cameras line, the notes of their placement, and a warning when they miss the area.
void print_cameras(const std::optional<coverage::PlanCameras>& planned, const coverage::PlanCameras& cams, const site::Site& site,
                   bool quiet) {
  if (!quiet && planned)
    fmt::print("{}cameras: {} ({}), from {}\n", cams.model == "photos" ? "planned " : "", planned->positions.size(),
               coverage::camera_counts_text(planned->counts), planned->reason);
  if (planned)
    for (const auto& note : planned->notes) warn(note);
  if (const auto off = coverage::cameras_off_area(site.area, cams.positions)) warn(*off);
}

// The untiled audit: the plan's cameras, or the photos (and with a plan, planned vs flown).
coverage::Audit trace_untiled(const AuditOptions& o, const site::Site& site, const coverage::Target& target,
                              const site::LoadedPlan& plan, const coverage::PlanCameras& cams,
                              const std::optional<coverage::PlanCameras>& planned,
                              std::optional<coverage::FlownComparison>& flown, const std::function<void(double)>& progress) {
  if (cams.model != "photos") return coverage::audit_plan_cameras(site.scene, target, plan, cams, o.audit, progress);
  coverage::FlownAudit f = coverage::audit_photos_flown(site.scene, target, plan, cams, planned ? &*planned : nullptr, o.audit,
                                                        o.match_distance_m, progress);
  flown = std::move(f.flown);
  return std::move(f.audit);
}

// The files an audit wrote, for the last line.
std::string written_files(const AuditOptions& o, const coverage::Audit& audit, bool flown, bool out_plan_written, bool georef) {
  const bool recon_map = o.recon.on && !audit.tiling && o.camera.target != "surface";
  return fmt::format("{}/coverage.json, {}{}{}{}{}{}{}", o.run.out,
                     o.camera.target == "surface" ? "coverage.ply, facades.png"
                     : audit.tiling               ? "coverage.png, coverage.tif"
                     : flown                      ? "coverage.png, coverage_planned.png, coverage.tif, holes.geojson"
                                                  : "coverage.png, coverage.tif, holes.geojson",
                     recon_map ? ", reconstructability.png" : "", georef ? ", coverage.gpkg" : "",
                     o.samples_csv ? ", samples.csv" : "", view3d_listed(o.run.out), out_plan_written ? ", " : "",
                     out_plan_written ? o.out_plan : "");
}

// The summary of a finished audit (a batch's row).
CommandOutcome outcome_of(const coverage::Audit& audit, double clearance_m) {
  const auto& m = audit.metrics;
  CommandOutcome out;
  out.coverage = m.coverage, out.covered_area_m2 = m.covered_area_m2, out.holes = m.hole_count;
  out.unsafe_legs = audit.unsafe_legs(clearance_m).size();
  out.gsd_p95_cm = m.covered_samples > 0 ? m.gsd_p95_cm : std::numeric_limits<double>::quiet_NaN();
  return out;
}

// The audit once the options are checked, the run is set up and the site is loaded.
CommandOutcome audit_site(AuditOptions& o, Run& run, const coverage::CameraChoice& choice, const site::Site& site) {
  const bool photos_given = !o.photos.path.empty();
  const bool plan_given = !o.plan.waypoints.empty() || !o.plan.plan.empty();
  const auto format = site::out_plan_format(o.out_plan, o.plan_format, site, site::input_plan_format(o.plan));
  print_site(site, o.run.quiet);
  site::LoadedPlan plan = plan_given || !photos_given ? site::load_plan(o.plan, site) : photos_only_plan(o);
  apply_plan_orientation(o, plan);
  const std::optional<site::LoadedPhotos> photos = load_photos(o, site);
  ControlPoints gcps(o.gcps, o.gcps_crs, site);
  AuditReconstruction recon(o.recon);
  // A tiled audit builds its target tile by tile, during the trace; MPI ranks share the tiles.
  const bool tiled = traced_in_tiles(o, site, photos_given);
  const std::optional<coverage::Target> target = tiled ? std::nullopt : std::optional(audit_target(o, site));
  std::atomic<int> shown{-1};
  const auto progress = progress_printer(o.run.quiet, shown);
  // With --photos, --out-plan is the re-fly plan, written after the trace.
  const bool refly = photos_given && format;
  const std::vector<std::string> plan_losses = refly ? std::vector<std::string>{} : stage_out_plan(o, run, format, plan, site);
  const auto planned = plan_given ? std::optional(coverage::plan_cameras(plan, choice)) : std::nullopt;
  const auto photo_cams = photos ? std::optional(coverage::photo_cameras(*photos)) : std::nullopt;
  const coverage::PlanCameras& cams =
      photo_cams ? *photo_cams : *planned;  // not a copy: a long plan's labels are most of its memory
  print_cameras(planned, cams, site, o.run.quiet);
  report::AuditFiles files = audit_files(o, run, site, plan, choice, cams, plan_losses);
  // Before the trace: an observer outside the site fails at once, and nothing is written.
  const SightResults sight = run_sight(o.sight, site, plan, o.plan.home, plan.positions(), o.audit.closed, o.audit.clearance_m,
                                       o.run.quiet, target ? &*target : nullptr);
  files.line_of_sight = sight.los ? &*sight.los : nullptr;
  files.rth = sight.rth ? &*sight.rth : nullptr;
  // Cameras placed, output plan staged, home taken: the trace and the files need only the
  // waypoints now, and a long plan's items would double what the audit holds per waypoint.
  if (!refly) plan.release_plan_items();  // (the re-fly plan keeps the plan's home, speed and frame)
  std::optional<coverage::FlownComparison> flown;
  const coverage::Audit audit = target ? trace_untiled(o, site, *target, plan, cams, planned, flown, progress)
                                       : tiled_audit(o, run, site, plan, cams, files, gcps, recon, progress);
  end_progress(progress);
  if (audit.below_surface > 0) warn(fmt::format("{} waypoint(s) below the surface see nothing", audit.below_surface));
  const auto refly_plan =
      refly && flown ? std::optional(stage_refly(run.out, o.out_plan, *format, site, plan, *planned, *target, o.audit, *flown))
                     : std::nullopt;
  if (target) {
    files.target = &*target, files.audit = &audit;
    files.gcps = gcps.trace(site, audit, o.audit.visibility);
    files.photos = photos ? &*photos : nullptr;
    files.flown = flown ? &*flown : nullptr;
    recon.run(site, audit, *target, o.audit.visibility);
    recon.attach(files);
    report::write_audit_files(run.out, files);
  }
  run.commit();
  if (o.batch_row) return outcome_of(audit, o.audit.clearance_m);
  if (flown) print_flown(*flown);
  gcps.print(o.run.quiet);
  recon.print(o.run.quiet);
  if (refly_plan) print_refly(*refly_plan, o.out_plan, plan.plan && plan.plan->speed_mps ? plan.plan->speed_mps : o.speed_mps);
  const bool plan_written = !o.out_plan.empty() && !(refly_plan && refly_plan->waypoints.empty());
  print_audit(audit, o.audit.clearance_m,
              written_files(o, audit, flown && o.camera.target != "surface", plan_written, site.georef.has_value()));
  return outcome_of(audit, o.audit.clearance_m);
}

void run_audit(const AuditOptions& in) {
  if (mpi_world() && mpi_world()->rank() != 0) return run_audit_rank(in);
  AuditOptions o = in;
  validate_options(o, !o.photos.path.empty(), !o.plan.waypoints.empty() || !o.plan.plan.empty());
  Run run(o.run);
  o.site.budget = o.audit.visibility.budget = run.budget;
  const coverage::CameraChoice choice = camera_choice(o, run.budget);
  const site::Site site = site::load_site(o.site);
  audit_site(o, run, choice, site);
}

}  // namespace

CommandOutcome run_audit_on(const AuditOptions& in, const site::Site& site) {
  AuditOptions o = in;
  validate_options(o, !o.photos.path.empty(), !o.plan.waypoints.empty() || !o.plan.plan.empty());
  Run run(o.run);
  o.audit.visibility.budget = run.budget;
  const coverage::CameraChoice choice = camera_choice(o, run.budget);
  return audit_site(o, run, choice, site);
}

void add_audit_options(CLI::App* sub, AuditOptions& o, bool site_options) {
  if (site_options) add_site_options(sub, o.site);
  add_plan_options(sub, o.plan);
  add_run_options(sub, o.run, "Output directory (coverage.json, coverage.png, coverage.tif, holes.geojson)");
  add_out_plan_options(sub, o.out_plan, o.plan_format,
                       "Also write the plan's waypoints as this plan file (format from the extension); with --photos, the re-fly "
                       "plan of what the flight lost");
  add_camera_options(sub, o.audit.visibility);
  add_frustum_options(sub, o.camera);
  sub->add_option("--along-track", o.audit.along_track_m,
                  "Video mode: a camera position every STEP metres along the legs (= --cameras along-track STEP)");
  sub->add_option("--cameras", o.cameras,
                  "Camera positions: waypoints (a photo at each), events (where the plan's triggers fire: 206, 214, 2000, 203, "
                  "Litchi and WPML actions) or along-track STEP; default: events when the plan has any, else waypoints")
      ->expected(1, 2);
  sub->add_option("--speed", o.speed_mps, "Ground speed for time-triggered cameras when the plan states none, m/s");
  sub->add_option("--video-step", o.video_step_m,
                  "Spacing of the frames audited on the plan's video stretches (Litchi 2/3, WPML startRecord, 2500), metres "
                  "(default 2)");
  sub->add_flag("--closed", o.audit.closed, "The route returns from the last waypoint to the first");
  sub->add_option("--clearance", o.audit.clearance_m, "Flag legs passing closer than this to any surface, metres (default 5)");
  add_hillshade_option(sub, o.hillshade);
  sub->add_flag("--samples-csv", o.samples_csv, "Also write samples.csv (i,j,x,y,z,count per target sample)");
  sub->add_flag("--tiled", o.tiled,
                "Trace the raster target in tiles (bands of rows) that fit --max-memory, writing coverage.tif as it goes: "
                "the same results in bounded memory, for targets too large to hold");
  sub->add_option("--tile-rows", o.tile_rows, "Tiles of this many raster rows (rounded up to a multiple of 4; implies --tiled)");
  add_photo_options(sub, o.photos, o.match_distance_m);
  o.camera_option = sub->get_option("--camera");
  add_sight_options(sub, o.sight);
  sub->add_option(
      "--gcps", o.gcps,
      "Ground control points, a CSV id,x,y[,z] (header optional; site coordinates, or --gcps-crs): how many photos see "
      "each (at least 3 to be measured)");
  sub->add_option("--gcps-crs", o.gcps_crs, "CRS of --gcps (EPSG code, WKT or PROJ string; EPSG:4326 in lon,lat order)");
  add_recon_options(sub, o.recon);
}

void setup_audit(CLI::App& app) {
  auto o = std::make_shared<AuditOptions>();
  auto* sub = app.add_subcommand("audit", "Ray-trace a plan's camera positions and report the coverage it really has");
  add_audit_options(sub, *o);
  sub->callback([o]() { run_audit(*o); });
}

}  // namespace vantage::cli
