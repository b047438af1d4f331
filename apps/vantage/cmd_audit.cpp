// vantage audit: ray-trace a flight plan's camera positions against the surface and report
// the coverage it really has, and whether its legs are safe.
#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <map>
#include <string>
#include <vector>
#include <memory>
#include <optional>
#include <functional>
#include <limits>

#include "audit_photos.hpp"
#include "commands.hpp"
#include "options.hpp"
#include "sight_options.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/parallel.hpp"
#include "vantage/coverage/audit.hpp"
#include "vantage/coverage/flown.hpp"
#include "vantage/coverage/mpi_world.hpp"
#include "vantage/coverage/sampling.hpp"
#include "vantage/coverage/trajectory.hpp"
#include "vantage/io/camera_events.hpp"
#include "vantage/coverage/surface_target.hpp"
#include "vantage/report/audit_files.hpp"
#include "vantage/report/text.hpp"
#include "vantage/site/photo_source.hpp"

namespace vantage::cli {
namespace {

struct AuditOptions {
  site::SiteInputs site;
  site::PlanInputs plan;
  coverage::AuditSettings audit;
  CameraChoice camera;
  RunOptions run;
  std::string out_plan;
  std::string plan_format;
  std::string hillshade = "auto";
  bool samples_csv = false;
  std::vector<std::string> cameras;  ///< --cameras waypoints|events|along-track STEP
  std::optional<double> speed_mps;   ///< --speed, for time-triggered cameras
  bool tiled = false;                ///< --tiled: trace the raster in tiles that fit --max-memory
  int tile_rows = 0;                 ///< --tile-rows N: tiles of N rows (implies --tiled)
  std::optional<double> video_step_m;  ///< --video-step, frame spacing on the plan's video stretches
  site::PhotoInputs photos;            ///< --photos: audit what was flown (photo_audit.cpp)
  double match_distance_m = coverage::kDefaultMatchDistance_m;  ///< --match-distance, planned vs flown
  const CLI::Option* camera_option = nullptr;  ///< --camera, to know whether it was given
  SightOptions sight;                  ///< --pilot, --gcs, --rth-altitude …
};

// The camera model --cameras asks for (empty model: choose from the plan).
struct CameraChoice {
  std::string model;  // "", "waypoints", "events" or "along-track"
  std::optional<double> step_m;
  std::string step_source;  // the option that set step_m
};

CameraChoice camera_choice(const AuditOptions& o) {
  CameraChoice c;
  if (o.speed_mps && !(*o.speed_mps > 0.0 && std::isfinite(*o.speed_mps))) throw_usage_error("--speed must be a positive number of m/s");
  if (o.video_step_m && !(*o.video_step_m > 0.0 && std::isfinite(*o.video_step_m)))
    throw_usage_error("--video-step must be a positive number of metres");
  if (o.cameras.empty()) {
    if (o.audit.along_track_m) c.model = "along-track", c.step_m = o.audit.along_track_m, c.step_source = "--along-track";
    return c;
  }
  c.model = o.cameras[0];
  if (c.model == "along-track") {
    if (o.cameras.size() != 2) throw_usage_error("--cameras along-track needs a STEP in metres");
    double step = 0.0;
    try {
      std::size_t used = 0;
      step = std::stod(o.cameras[1], &used);
      if (used != o.cameras[1].size()) step = NAN;
    } catch (const std::exception&) {
      step = NAN;
    }
    if (!(step > 0.0 && std::isfinite(step))) throw_usage_error("--cameras along-track STEP must be a positive number of metres");
    if (o.audit.along_track_m && *o.audit.along_track_m != step)
      throw_usage_error("--along-track and --cameras along-track give different steps; give one");
    c.step_m = step;
    c.step_source = "--cameras along-track";
  } else if (c.model == "waypoints" || c.model == "events") {
    if (o.cameras.size() != 1) throw_usage_error("--cameras " + c.model + " takes no STEP");
    if (o.audit.along_track_m) throw_usage_error("--along-track contradicts --cameras " + c.model);
  } else {
    throw_usage_error("--cameras must be waypoints, events or along-track STEP");
  }
  return c;
}

// The cameras of the audit and why: the plan's events by default when it has any.
struct Cameras {
  std::string model, reason;
  std::vector<Vec3> positions;
  std::vector<Waypoint> posed;       // per position, with the plan's attitude at that photo (events)
  std::vector<std::string> sources;  // per position: camera_rule_name
  std::vector<std::string> items;    // per position: the item whose rule placed it
  std::map<std::string, std::size_t> counts;
  std::vector<std::string> notes;
};

Cameras place_cameras(const CameraChoice& choice, const site::LoadedPlan& plan, const AuditOptions& o) {
  Cameras c;
  const bool has_rules = plan.plan && io::plan_has_camera_rules(*plan.plan);
  c.model = choice.model;
  if (c.model.empty()) {
    c.model = has_rules ? "events" : "waypoints";
    c.reason = has_rules ? "the plan's camera triggers (the default when a plan has any; --cameras waypoints for photos at the waypoints)"
                         : "a photo at each waypoint (the plan has no camera trigger; the default then)";
  } else {
    c.reason = "--cameras " + c.model;
  }
  const auto item_label = [&](std::size_t item) {
    return plan.plan && item < plan.plan->items.size() ? plan.plan->items[item].source_location : std::string();
  };
  if (c.model == "events") {
    if (!has_rules)
      throw_input_error(plan.source, 0, "--cameras events: the plan has no camera trigger or action (206, 214, 2000, 203, Litchi, WPML)");
    io::CameraEventOptions eo;
    eo.speed_mps = o.speed_mps;
    if (o.video_step_m) eo.video_step_m = *o.video_step_m;
    const io::CameraEvents ev = io::plan_camera_events(*plan.plan, plan.waypoints, plan.report, eo);
    for (const auto& e : ev.events) {
      c.positions.push_back(e.position);
      Waypoint w;
      w.position = e.position;
      w.yaw_deg = e.yaw_deg, w.pitch_deg = e.pitch_deg, w.roll_deg = e.roll_deg;
      w.yaw_source = e.yaw_source, w.pitch_source = e.pitch_source, w.roll_source = e.roll_source;
      c.posed.push_back(std::move(w));
      c.sources.emplace_back(io::camera_rule_name(e.rule));
      c.items.push_back(item_label(e.item_index));
    }
    c.counts = ev.counts;
    c.notes = ev.notes;
    return c;
  }
  const auto positions = plan.positions();
  if (c.model == "along-track") {
    c.positions = coverage::along_track_positions(positions, *choice.step_m, o.audit.closed);
    c.sources.assign(c.positions.size(), "along_track");
    c.items.assign(c.positions.size(), "");
  } else {
    c.positions = positions;
    c.sources.assign(c.positions.size(), "waypoint");
    c.items.reserve(positions.size());
    for (std::size_t k = 0; k < positions.size(); ++k)
      c.items.push_back(k < plan.report.waypoints.size() ? item_label(plan.report.waypoints[k].item_index) : "");
  }
  c.counts[c.sources.empty() ? "waypoint" : c.sources.front()] = c.positions.size();
  return c;
}

std::string counts_text(const std::map<std::string, std::size_t>& counts) {
  std::string s;
  for (const auto& [rule, n] : counts) s += (s.empty() ? "" : ", ") + fmt::format("{} {}", rule, n);
  return s;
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
  if (!a.legs.empty()) fmt::print("legs: {}, {} unsafe (closer than {:.1f} m or through geometry)\n", a.legs.size(), unsafe, clearance_m);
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
    fmt::print("target: {} surface samples on {} triangles at {:.3g} m ({})\n", target.size(), target.faces,
               target.resolution_m, report::area_text(target.total_area_m2()));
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
                               const coverage::Target* target, const CameraChoice& choice, const Cameras& cams,
                               const std::vector<std::string>& plan_losses) {
  report::AuditFiles files;
  files.site = &site, files.plan = &plan, files.target = target;
  files.settings = o.audit;
  files.hillshade = hillshade_on(o.hillshade, site);
  files.samples_csv = o.samples_csv;
  files.threads = max_threads();
  files.started = run.started;
  files.camera_preset = o.camera.preset;
  files.settings.along_track_m = choice.step_m;
  files.camera_model = cams.model;
  files.camera_model_reason = cams.reason;
  files.camera_sources = cams.sources;
  files.camera_items = cams.items;
  files.camera_counts = cams.counts;
  files.camera_notes = cams.notes;
  files.camera_notes.insert(files.camera_notes.end(), plan_losses.begin(), plan_losses.end());
  files.along_track_source = choice.step_source;
  // Video stretches have no frame spacing in any plan format: say which one the audit used.
  if (const auto v = cams.counts.find("video"); v != cams.counts.end() && v->second > 0) {
    files.video_step_m = o.video_step_m.value_or(io::CameraEventOptions{}.video_step_m);
    files.video_step_source = o.video_step_m ? "--video-step" : "default (--video-step to change)";
  }
  return files;
}

// The cameras with their attitudes: the plan's at trigger events, none (along the track) for video frames.
std::vector<Waypoint> posed_cameras(const Cameras& cams) {
  if (cams.model == "events") return cams.posed;
  std::vector<Waypoint> w(cams.positions.size());
  for (std::size_t k = 0; k < w.size(); ++k) w[k].position = cams.positions[k];
  return w;
}

// A plan in other coordinates than the surface (a local CSV over a national-grid mesh, a missing
// --crs/--origin) audits to 0 % without an error; say why before the numbers do.
void warn_cameras_off_area(const site::Site& site, const std::vector<Vec3>& positions) {
  if (positions.empty()) return;
  const auto [lo, hi] = site.area.bounds();
  const double reach_m = std::max(100.0, std::max(hi.x() - lo.x(), hi.y() - lo.y()));
  for (const Vec3& p : positions)
    if (p.x() > lo.x() - reach_m && p.x() < hi.x() + reach_m && p.y() > lo.y() - reach_m && p.y() < hi.y() + reach_m) return;
  const Vec3& p = positions.front();
  warn(fmt::format("all {} cameras lie far off the area of interest (x {:.2f}..{:.2f}, y {:.2f}..{:.2f}; the first at {:.2f}, {:.2f}): "
                   "is the plan in the surface's coordinates? (--crs/--origin, or a plan in lon/lat)",
                   positions.size(), lo.x(), hi.x(), lo.y(), hi.y(), p.x(), p.y()));
}

// The audit of the plan's own cameras (untiled).
coverage::Audit planned_audit(const site::Site& site, const coverage::Target& target, const site::LoadedPlan& plan, const Cameras& cams,
                              const coverage::AuditSettings& settings, const std::function<void(double)>& progress = {}) {
  return cams.model == "waypoints" ? coverage::audit_plan(site.scene, target, plan.waypoints, settings, progress)
         : cams.model == "events"  ? coverage::audit_cameras(site.scene, target, plan.positions(), cams.posed, settings, progress)
                                   : coverage::audit_cameras(site.scene, target, plan.positions(), cams.positions, settings, progress);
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
coverage::Audit trace_tiled(const AuditOptions& o, const site::Site& site, const site::LoadedPlan& plan, const Cameras& cams,
                            const coverage::AuditSettings& settings, const coverage::TileSink& sink,
                            const std::function<void(double)>& progress) {
  const coverage::SamplingOptions sampling = tiled_sampling(site);
  coverage::MpiWorld* world = mpi_world();
  return cams.model == "waypoints"
             ? coverage::audit_plan_tiled(site.scene, sampling, plan.waypoints, settings, o.tile_rows, sink, progress, world)
             : coverage::audit_cameras_tiled(site.scene, sampling, plan.positions(), posed_cameras(cams), settings, o.tile_rows,
                                             sink, progress, world);
}

// --tiled / --tile-rows (or MPI ranks): the raster traced in bands of rows, each band's cells
// written to coverage.tif and reduced into the heatmap as soon as it is traced; coverage.json at the end.
coverage::Audit tiled_audit(const AuditOptions& o, Run& run, const site::Site& site, const site::LoadedPlan& plan, const Cameras& cams,
                            const coverage::AuditSettings& settings, report::AuditFiles& files,
                            const std::function<void(double)>& progress) {
  check_tiled_options(o);
  const coverage::RasterPlan raster = coverage::plan_raster(site.scene, tiled_sampling(site));
  report::TiledAuditFiles out(run.out, site, raster.frame);
  const auto sink = [&](const coverage::Target& band, const coverage::CoverageResult& r) { out.add(band, r); };
  coverage::Audit audit = trace_tiled(o, site, plan, cams, settings, sink, progress);
  // Every rank's outcome before anything is written: a rank that failed fails the run.
  if (coverage::MpiWorld* world = mpi_world()) world->gather_outcomes();
  audit.video = cams.model == "along-track";
  const auto& t = *audit.tiling;
  const int ranks = mpi_world() ? mpi_world()->size() : 1;
  if (!o.run.quiet)
    fmt::print("target: {} x {} cells at {:.3g} m, {} samples, traced in {} tiles of {} rows (largest {} samples){}\n", t.frame.nx,
               t.frame.ny, t.frame.resolution_m, audit.metrics.samples, t.tiles, t.rows_per_tile, t.largest_tile_samples,
               ranks > 1 ? fmt::format(" on {} MPI ranks", ranks) : "");
  files.audit = &audit;
  out.finish(files);
  warn("a tiled audit writes no holes.geojson: the largest holes are listed in coverage.json");
  return audit;
}

// A survey's CameraCalc says which sensor side runs across the track; --orientation overrides.
void apply_plan_orientation(AuditOptions& o, const site::LoadedPlan& plan) {
  if (!o.audit.visibility.frustum || !o.camera.orientation.empty() || !plan.plan || !plan.plan->camera_portrait) return;
  o.audit.visibility.frustum->portrait = *plan.plan->camera_portrait;
  if (!o.run.quiet)
    fmt::print("camera: {} (CameraCalc.Landscape of {})\n", *plan.plan->camera_portrait ? "portrait" : "landscape",
               plan.plan->camera_portrait_source);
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
  const CameraChoice choice = camera_choice(o);
  const site::Site site = site::load_site(o.site);
  const site::LoadedPlan plan = site::load_plan(o.plan, site);
  apply_plan_orientation(o, plan);
  const Cameras cams = place_cameras(choice, plan, o);
  coverage::AuditSettings settings = o.audit;
  settings.along_track_m.reset();
  trace_tiled(o, site, plan, cams, settings, {}, {});
}

// --photos without --plan/--waypoints: no plan, no legs; the photos are the cameras.
site::LoadedPlan photos_only_plan(const AuditOptions& o) {
  site::LoadedPlan p;
  p.source = o.photos.path;
  return p;
}

// The photos as cameras (Cameras of place_cameras), in LoadedPhotos::used order.
Cameras photo_cameras(const site::LoadedPhotos& photos) {
  Cameras c;
  c.model = "photos";
  c.reason = "the photos of " + photos.source + " (--photos)";
  c.posed = photos.cameras();
  for (const auto& p : photos.used) {
    c.positions.push_back(p.pose.position);
    c.sources.emplace_back("photo");
    c.items.push_back(p.file);
  }
  c.counts["photo"] = c.positions.size();
  return c;
}

void run_audit(const AuditOptions& in) {
  if (mpi_world() && mpi_world()->rank() != 0) return run_audit_rank(in);
  AuditOptions o = in;
  const bool photos_given = !o.photos.path.empty();
  const bool plan_given = !o.plan.waypoints.empty() || !o.plan.plan.empty();
  if (photos_given) {
    check_photo_options(o.camera, o.camera_option && o.camera_option->count() > 0, o.tiled || o.tile_rows > 0 || mpi_world(),
                        !o.cameras.empty(), o.out_plan, o.match_distance_m);
    o.photos.home = o.plan.home;
    o.photos.validate();
  }
  o.camera.apply(o.audit.visibility, o.audit.attitude);
  Run run(o.run);
  o.site.budget = o.audit.visibility.budget = run.budget;
  if (plan_given || !photos_given) o.plan.validate();
  o.audit.validate();
  o.sight.validate();
  const CameraChoice choice = camera_choice(o);
  const site::Site site = site::load_site(o.site);
  const auto format = site::out_plan_format(o.out_plan, o.plan_format, site, site::input_plan_format(o.plan));
  print_site(site, o.run.quiet);
  site::LoadedPlan plan = plan_given || !photos_given ? site::load_plan(o.plan, site) : photos_only_plan(o);
  apply_plan_orientation(o, plan);
  std::optional<site::LoadedPhotos> photos;
  if (photos_given) {
    photos = site::load_photos(o.photos, site);
    print_photos(*photos, o.run.quiet);
    apply_photo_camera(*photos, o.camera, o.audit.visibility, o.run.quiet);
  }
  // A tiled audit builds its target tile by tile, during the trace; MPI ranks share the tiles.
  const bool tiled = o.tiled || o.tile_rows > 0 || mpi_world();
  const std::optional<coverage::Target> target = tiled ? std::nullopt : std::optional(audit_target(o, site));
  std::atomic<int> shown{-1};
  const auto progress = progress_printer(o.run.quiet, shown);
  const std::vector<std::string> plan_losses = stage_out_plan(o, run, format, plan, site);
  const std::optional<Cameras> planned = plan_given ? std::optional(place_cameras(choice, plan, o)) : std::nullopt;
  const std::optional<Cameras> photo_cams = photos ? std::optional(photo_cameras(*photos)) : std::nullopt;
  const Cameras& cams = photo_cams ? *photo_cams : *planned;  // not a copy: a long plan's labels are most of its memory
  if (!o.run.quiet && planned)
    fmt::print("{}cameras: {} ({}), from {}\n", photos ? "planned " : "", planned->positions.size(), counts_text(planned->counts),
               planned->reason);
  if (planned)
    for (const auto& note : planned->notes) warn(note);
  warn_cameras_off_area(site, cams.positions);
  coverage::AuditSettings settings = o.audit;
  settings.along_track_m.reset();
  // Cameras at the waypoints take the plan's own yaw, pitch and roll (frustum cameras); trigger
  // positions take the attitude in force where they fire, looking along the leg when the plan
  // states no heading; along-track frames look along the track.
  report::AuditFiles files = audit_files(o, run, site, plan, nullptr, choice, cams, plan_losses);
  // Before the trace: an observer outside the site fails at once, and nothing is written.
  const SightResults sight = run_sight(o.sight, site, plan, o.plan.home, plan.positions(), o.audit.closed, o.audit.clearance_m, o.run.quiet,
                                       target ? &*target : nullptr);
  files.line_of_sight = sight.los ? &*sight.los : nullptr;
  files.rth = sight.rth ? &*sight.rth : nullptr;
  // Cameras placed, output plan staged, home taken: the trace and the files need only the
  // waypoints now, and a long plan's items would double what the audit holds per waypoint.
  plan.release_plan_items();
  coverage::Audit audit;
  std::optional<coverage::FlownComparison> flown;
  if (target && photos) {
    // What was flown: the photos are the cameras; the plan (if any) only gives the legs and the comparison.
    audit = coverage::audit_cameras(site.scene, *target, plan.positions(), cams.posed, settings, progress);
    mark_photo_poses(audit.poses, cams.posed.size());
    if (planned) {
      const coverage::Audit plan_audit = planned_audit(site, *target, plan, *planned, settings);
      flown = coverage::compare_flown(*target, plan_audit.result, audit.result, plan_audit.cameras, plan_audit.poses, audit.cameras,
                                      audit.poses, o.match_distance_m);
      files.flown = &*flown;
    }
    files.photos = &*photos;
  } else if (target) {
    audit = planned_audit(site, *target, plan, cams, settings, progress);
  } else {
    audit = tiled_audit(o, run, site, plan, cams, settings, files, progress);
  }
  audit.video = cams.model == "along-track";
  end_progress(progress);
  if (audit.below_surface > 0) warn(fmt::format("{} waypoint(s) below the surface see nothing", audit.below_surface));
  if (target) {
    files.target = &*target;
    files.audit = &audit;
    report::write_audit_files(run.out, files);
  }
  run.commit();
  const bool surface = o.camera.target == "surface";
  if (flown) print_flown(*flown);
  print_audit(audit, o.audit.clearance_m,
              fmt::format("{}/coverage.json, {}{}{}{}", o.run.out,
                          surface       ? "coverage.ply, facades.png"
                          : audit.tiling ? "coverage.png, coverage.tif"
                                         : "coverage.png, coverage.tif, holes.geojson",
                          o.samples_csv ? ", samples.csv" : "", o.out_plan.empty() ? "" : ", ", o.out_plan));
}

}  // namespace

void setup_audit(CLI::App& app) {
  auto o = std::make_shared<AuditOptions>();
  auto* sub = app.add_subcommand("audit", "Ray-trace a plan's camera positions and report the coverage it really has");
  add_site_options(sub, o->site);
  add_plan_options(sub, o->plan);
  add_run_options(sub, o->run, "Output directory (coverage.json, coverage.png, coverage.tif, holes.geojson)");
  add_out_plan_options(sub, o->out_plan, o->plan_format, "Also write the plan's waypoints as this plan file (format from the extension)");
  add_camera_options(sub, o->audit.visibility);
  add_frustum_options(sub, o->camera);
  sub->add_option("--along-track", o->audit.along_track_m,
                  "Video mode: a camera position every STEP metres along the legs (= --cameras along-track STEP)");
  sub->add_option("--cameras", o->cameras,
                  "Camera positions: waypoints (a photo at each), events (where the plan's triggers fire: 206, 214, 2000, 203, "
                  "Litchi and WPML actions) or along-track STEP; default: events when the plan has any, else waypoints")
      ->expected(1, 2);
  sub->add_option("--speed", o->speed_mps, "Ground speed for time-triggered cameras when the plan states none, m/s");
  sub->add_option("--video-step", o->video_step_m,
                  "Spacing of the frames audited on the plan's video stretches (Litchi 2/3, WPML startRecord, 2500), metres "
                  "(default 2)");
  sub->add_flag("--closed", o->audit.closed, "The route returns from the last waypoint to the first");
  sub->add_option("--clearance", o->audit.clearance_m, "Flag legs passing closer than this to any surface, metres (default 5)");
  add_hillshade_option(sub, o->hillshade);
  sub->add_flag("--samples-csv", o->samples_csv, "Also write samples.csv (i,j,x,y,z,count per target sample)");
  sub->add_flag("--tiled", o->tiled,
                "Trace the raster target in tiles (bands of rows) that fit --max-memory, writing coverage.tif as it goes: "
                "the same results in bounded memory, for targets too large to hold");
  sub->add_option("--tile-rows", o->tile_rows, "Tiles of this many raster rows (rounded up to a multiple of 4; implies --tiled)");
  add_photo_options(sub, o->photos, o->match_distance_m);
  o->camera_option = sub->get_option("--camera");
  add_sight_options(sub, o->sight);
  sub->callback([o]() { run_audit(*o); });
}

}  // namespace vantage::cli
