// vantage audit: ray-trace a flight plan's camera positions against the surface and report
// the coverage it really has, and whether its legs are safe.
#include <atomic>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>

#include "commands.hpp"
#include "common_options.hpp"
#include "plan_inputs.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/parallel.hpp"
#include "vantage/coverage/metrics.hpp"
#include "vantage/coverage/trajectory.hpp"
#include "vantage/io/atomic_file.hpp"
#include "vantage/report/coverage_json.hpp"
#include "vantage/report/georaster.hpp"
#include "vantage/report/heatmap.hpp"
#include "vantage/scene/leg_clearance.hpp"

namespace vantage::cli {
namespace {

struct AuditOptions {
  SceneInputs scene;
  CameraInputs camera;
  TargetInputs target;
  PlanInputs plan;
  std::string out;
  std::string out_plan;
  std::optional<double> along_track_m;
  bool closed = false;
  bool samples_csv = false;
  double clearance_m = 5.0;
  std::string hillshade = "auto";
  int threads = 0;
  bool quiet = false;
};

std::string area_text(double m2) {
  char buf[64];
  if (m2 >= 1e6)
    std::snprintf(buf, sizeof buf, "%.3f km2", m2 / 1e6);
  else
    std::snprintf(buf, sizeof buf, "%.1f m2", m2);
  return buf;
}

std::function<void(double)> progress_printer(bool enabled, std::atomic<int>& shown) {
  if (!enabled) return {};
  return [&shown](double f) {
    const int pct = static_cast<int>(f * 100.0);
    int prev = shown.load();
    while (pct > prev && !shown.compare_exchange_weak(prev, pct)) {
    }
    if (pct > prev) std::fprintf(stderr, "\rtracing %3d %%", pct);
  };
}

void run_audit(const AuditOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (o.threads < 0) throw_usage_error("--threads must be 0 (all cores) or positive");
  if (!(o.clearance_m >= 0)) throw_usage_error("--clearance must be 0 or more metres");
  ThreadLimit limit(o.threads);
  const auto vis = visibility_options(o.camera);
  if (std::filesystem::exists(o.out) && !std::filesystem::is_directory(o.out))
    throw_usage_error("--out " + o.out + " exists and is not a directory");
  if (o.plan.waypoints.empty() == o.plan.plan.empty()) throw_usage_error("give exactly one of --waypoints CSV or --plan FILE");

  if (!o.out_plan.empty() && !io::plan_format_from_extension(o.out_plan))
    throw_usage_error("--out-plan " + o.out_plan + ": unknown plan format extension (.plan, .waypoints, .kml, .kmz, .csv)");

  SceneLoad loaded = load_scene(o.scene, !o.quiet);
  const auto georef = resolve_georeference(o.plan, o.scene, loaded);
  const auto plan = load_plan(o.plan, georef ? &*georef : nullptr, loaded.scene);
  const auto& waypoints = plan.waypoints;
  const auto sampling = sampling_options(o.target, loaded, georef ? &*georef : nullptr, !o.quiet);
  const auto target = coverage::build_raster_target(loaded.scene, sampling);
  if (!o.quiet)
    std::printf("target: %zu samples on a %d x %d raster at %.3g m%s\n", target.size(), target.nx, target.ny,
                target.resolution_m,
                o.target.resolution_m ? ""
                : sampling.frame      ? " (the DEM's cells; set --resolution to resample)"
                                      : " (default resolution; set --resolution)");

  std::vector<Vec3> wp_pos;
  for (const auto& w : waypoints) wp_pos.push_back(w.position);
  const bool video = o.along_track_m.has_value();
  const std::vector<Vec3> cameras = video ? coverage::along_track_positions(wp_pos, *o.along_track_m, o.closed) : wp_pos;

  coverage::VisibilityKernel kernel(loaded.scene, target, vis);
  report::AuditContext ctx;
  std::size_t below = 0;
  for (std::size_t k = 0; k < waypoints.size(); ++k)
    if (kernel.below_surface(wp_pos[k])) {
      ++below;
      if (ctx.warnings.size() < 20) ctx.warnings.push_back("waypoint " + std::to_string(k + 1) + " is below the surface; it sees nothing");
    }
  if (below > 0) std::fprintf(stderr, "vantage: warning: %zu waypoint(s) below the surface see nothing\n", below);
  for (const auto& note : plan.report.notes) ctx.warnings.push_back(note);

  std::atomic<int> shown{-1};
  const auto progress = progress_printer(!o.quiet && stderr_is_terminal(), shown);
  const auto tk = std::chrono::steady_clock::now();
  const auto result = kernel.accumulate(cameras, progress);
  if (progress) std::fprintf(stderr, "\r              \r");
  const double trace_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - tk).count();
  const auto metrics = coverage::compute_metrics(target, result);
  // Legs are checked at a step of half the sampling resolution (at least 0.5 m, at most 10 m).
  ctx.legs = scene::leg_clearances(loaded.scene, wp_pos, o.closed, std::clamp(target.resolution_m / 2, 0.5, 10.0),
                                   std::max(500.0, 10.0 * o.clearance_m));
  ctx.clearance_m = o.clearance_m;

  ctx.inputs = loaded.inputs;
  ctx.inputs.push_back(plan.source);
  ctx.waypoints = waypoints;
  for (const auto& r : plan.report.waypoints) ctx.altitude_references.push_back(r.description);
  ctx.cameras = cameras.size();
  ctx.mode = video ? "video" : "photo";
  ctx.along_track_step_m = o.along_track_m.value_or(0.0);
  ctx.fov_deg = vis.cone.fov_deg;
  ctx.pixel_pitch_um = vis.optics.pixel_pitch_um;
  ctx.focal_mm = vis.optics.focal_mm;
  ctx.max_range_m = o.camera.max_range_m.value_or(0.0);
  ctx.max_gsd_cm = o.camera.max_gsd_cm.value_or(0.0);
  ctx.max_incidence_deg = vis.max_incidence_deg;
  ctx.triangles = loaded.triangles;
  ctx.threads = max_threads();
  ctx.trace_seconds = trace_s;
  report::GeoFrame geo;
  if (georef) {
    ctx.crs = georef->crs_name();
    geo.crs_wkt = georef->definition();
    geo.offset = georef->origin();
    const Vec3 lo(target.x0, target.y0, 0), hi(target.x0 + target.nx * target.resolution_m, target.y0 + target.ny * target.resolution_m, 0);
    std::array<double, 4> g{INFINITY, INFINITY, -INFINITY, -INFINITY};
    for (const Vec3& c : {lo, hi, Vec3(lo.x(), hi.y(), 0), Vec3(hi.x(), lo.y(), 0)}) {
      const Vec3 ll = georef->wgs84_from_local(c);
      g[0] = std::min(g[0], ll.x()), g[1] = std::min(g[1], ll.y()), g[2] = std::max(g[2], ll.x()), g[3] = std::max(g[3], ll.y());
    }
    ctx.geographic_bounds = g;
  }

  io::ensure_directory(o.out);
  const std::filesystem::path dir(o.out);
  report::HeatmapInput hm;
  hm.target = &target;
  hm.count = result.count;
  hm.waypoints = wp_pos;
  hm.draw_path = video || !ctx.legs.empty();
  const bool shade = o.hillshade == "on" || (o.hillshade == "auto" && loaded.dem.has_value());
  if (shade) hm.hillshade = report::hillshade(target);
  // Every unsafe spot gets a cross; only the worst few get a label, or labels would bury the map
  // (a long survey over a ridge can have a hundred).
  constexpr std::size_t kLabelledLegs = 12;
  std::vector<const scene::LegClearance*> unsafe_legs;
  for (const auto& l : ctx.legs)
    if (l.intersects || l.min_clearance_m < o.clearance_m) unsafe_legs.push_back(&l);
  const std::size_t unsafe = unsafe_legs.size();
  std::vector<const scene::LegClearance*> worst = unsafe_legs;
  std::stable_sort(worst.begin(), worst.end(), [](const scene::LegClearance* a, const scene::LegClearance* b) {
    return a->intersects != b->intersects ? a->intersects : a->min_clearance_m < b->min_clearance_m;
  });
  if (worst.size() > kLabelledLegs) worst.resize(kLabelledLegs);
  for (const auto* l : unsafe_legs) {
    char label[96] = "";
    if (std::find(worst.begin(), worst.end(), l) != worst.end())
      std::snprintf(label, sizeof label, "leg %zu-%zu %s", l->from + 1, l->to + 1,
                    l->intersects ? "hits geometry" : (std::to_string(static_cast<int>(l->min_clearance_m)) + " m").c_str());
    hm.warnings.push_back({l->at.head<2>(), label});
  }
  char title[256];
  std::snprintf(title, sizeof title, "%s - coverage %s of %s, %zu waypoints%s", inputs_title(o.scene).c_str(),
                percent_text(metrics.coverage).c_str(), area_text(metrics.target_area_m2).c_str(), waypoints.size(), video ? " (video)" : "");
  hm.title = title;
  report::write_coverage_heatmap((dir / "coverage.png").string(), hm);
  report::write_coverage_geotiff((dir / "coverage.tif").string(), target, result, geo);
  report::write_holes_geojson((dir / "holes.geojson").string(), target, result, geo);
  if (o.samples_csv) report::write_samples_csv((dir / "samples.csv").string(), target, result);
  if (!o.out_plan.empty()) write_plan(o.out_plan, waypoints, plan, georef ? &*georef : nullptr, loaded.scene);
  ctx.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  report::write_coverage_json((dir / "coverage.json").string(), target, result, metrics, ctx);

  std::printf("coverage: %.2f %% (%s of %s), %zu cameras, %llu rays in %.2f s\n", 100.0 * metrics.coverage,
              area_text(metrics.covered_area_m2).c_str(), area_text(metrics.target_area_m2).c_str(), cameras.size(),
              static_cast<unsigned long long>(result.rays_cast), trace_s);
  if (metrics.covered_samples > 0)
    std::printf("best GSD: median %.2f cm, 95th percentile %.2f cm\n", metrics.gsd_median_cm, metrics.gsd_p95_cm);
  if (!metrics.holes.empty())
    std::printf("largest hole: %s at (%.2f, %.2f); %zu holes in all\n", area_text(metrics.holes[0].area_m2).c_str(),
                metrics.holes[0].centroid.x(), metrics.holes[0].centroid.y(), metrics.hole_count);
  if (!ctx.legs.empty()) {
    std::printf("legs: %zu, %zu unsafe (closer than %.1f m or through geometry)\n", ctx.legs.size(), unsafe, o.clearance_m);
    if (unsafe > 0) std::fprintf(stderr, "vantage: warning: %zu leg(s) unsafe; see \"legs\" in coverage.json\n", unsafe);
  }
  std::printf("wrote %s/coverage.json, coverage.png, coverage.tif, holes.geojson%s%s%s\n", o.out.c_str(),
              o.samples_csv ? ", samples.csv" : "", o.out_plan.empty() ? "" : ", ", o.out_plan.c_str());
}

}  // namespace

void setup_audit(CLI::App& app) {
  auto opt = std::make_shared<AuditOptions>();
  auto* sub = app.add_subcommand("audit", "Ray-trace a plan's camera positions and report the coverage it really has");
  add_scene_options(sub, opt->scene);
  add_plan_options(sub, opt->plan);
  sub->add_option("--out", opt->out, "Output directory (coverage.json, coverage.png, coverage.tif, holes.geojson)")->required();
  sub->add_option("--out-plan", opt->out_plan, "Also write the plan's waypoints as this plan file (format from the extension)");
  add_camera_options(sub, opt->camera);
  add_target_options(sub, opt->target);
  sub->add_option("--along-track", opt->along_track_m, "Video mode: a camera position every STEP metres along the legs");
  sub->add_flag("--closed", opt->closed, "The route returns from the last waypoint to the first");
  sub->add_option("--clearance", opt->clearance_m, "Flag legs passing closer than this to any surface, metres (default 5)");
  sub->add_option("--hillshade", opt->hillshade, "Hillshade under the heatmap: auto (on for DEMs), on, off")
      ->check(CLI::IsMember({"auto", "on", "off"}));
  sub->add_flag("--samples-csv", opt->samples_csv, "Also write samples.csv (i,j,x,y,z,count per target sample)");
  sub->add_option("--threads", opt->threads, "Worker threads (default 0 = all cores)");
  sub->add_flag("-q,--quiet", opt->quiet, "Print only the result lines");
  sub->callback([opt]() { run_audit(*opt); });
}

}  // namespace vantage::cli
