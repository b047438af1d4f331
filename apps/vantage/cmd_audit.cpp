// vantage audit: ray-trace a flight plan's camera positions against the surface and report
// the coverage it really has.
#include <atomic>
#include <chrono>
#include <functional>
#include <cstdio>
#include <filesystem>

#include "commands.hpp"
#include "common_options.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/parallel.hpp"
#include "vantage/coverage/metrics.hpp"
#include "vantage/coverage/trajectory.hpp"
#include "vantage/io/atomic_file.hpp"
#include "vantage/io/waypoints_csv.hpp"
#include "vantage/report/coverage_json.hpp"
#include "vantage/report/heatmap.hpp"

namespace vantage::cli {
namespace {

struct AuditOptions {
  SceneInputs scene;
  CameraInputs camera;
  TargetInputs target;
  std::string waypoints;
  std::string out;
  std::optional<double> along_track_m;
  bool closed = false;
  bool samples_csv = false;
  int threads = 0;
  bool quiet = false;
};

void run_audit(const AuditOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (o.threads < 0) throw_usage_error("--threads must be 0 (all cores) or positive");
  ThreadLimit limit(o.threads);
  const auto vis = visibility_options(o.camera);
  if (std::filesystem::exists(o.out) && !std::filesystem::is_directory(o.out))
    throw_usage_error("--out " + o.out + " exists and is not a directory");
  const auto waypoints = io::read_waypoints_csv(o.waypoints);

  SceneLoad loaded = load_scene(o.scene, !o.quiet);
  const auto sampling = sampling_options(o.target, loaded);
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
      if (ctx.warnings.size() < 20)
        ctx.warnings.push_back("waypoint " + std::to_string(k) + " is below the surface; it sees nothing");
    }
  if (below > 0) std::fprintf(stderr, "vantage: warning: %zu waypoint(s) below the surface see nothing\n", below);

  const auto tk = std::chrono::steady_clock::now();
  std::function<void(double)> progress;
  std::atomic<int> shown{-1};
  if (!o.quiet && stderr_is_terminal())
    progress = [&shown](double f) {
      const int pct = static_cast<int>(f * 100.0);
      int prev = shown.load();
      while (pct > prev && !shown.compare_exchange_weak(prev, pct)) {
      }
      if (pct > prev) std::fprintf(stderr, "\rtracing %3d %%", pct);
    };
  const auto result = kernel.accumulate(cameras, progress);
  if (progress) std::fprintf(stderr, "\r              \r");
  const double trace_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - tk).count();
  const auto metrics = coverage::compute_metrics(target, result);

  ctx.inputs = loaded.inputs;
  ctx.inputs.push_back(o.waypoints);
  ctx.waypoints = waypoints;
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

  io::ensure_directory(o.out);
  const std::filesystem::path dir(o.out);
  report::HeatmapInput hm;
  hm.target = &target;
  hm.count = result.count;
  hm.waypoints = wp_pos;
  hm.draw_path = video;
  char title[256];
  std::snprintf(title, sizeof title, "%s - coverage %.1f %% of %.0f m2, %zu waypoints%s",
                inputs_title(o.scene).c_str(), 100.0 * metrics.coverage,
                metrics.target_area_m2, waypoints.size(), video ? " (video)" : "");
  hm.title = title;
  report::write_coverage_heatmap((dir / "coverage.png").string(), hm);
  if (o.samples_csv) report::write_samples_csv((dir / "samples.csv").string(), target, result);
  ctx.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  report::write_coverage_json((dir / "coverage.json").string(), target, result, metrics, ctx);

  std::printf("coverage: %.2f %% (%.1f of %.1f m2), %zu cameras, %llu rays in %.2f s\n", 100.0 * metrics.coverage,
              metrics.covered_area_m2, metrics.target_area_m2, cameras.size(),
              static_cast<unsigned long long>(result.rays_cast), trace_s);
  if (metrics.covered_samples > 0)
    std::printf("best GSD: median %.2f cm, 95th percentile %.2f cm\n", metrics.gsd_median_cm, metrics.gsd_p95_cm);
  if (!metrics.holes.empty())
    std::printf("largest hole: %.1f m2 at (%.2f, %.2f); %zu holes in all\n", metrics.holes[0].area_m2,
                metrics.holes[0].centroid.x(), metrics.holes[0].centroid.y(), metrics.hole_count);
  std::printf("wrote %s/coverage.json, coverage.png%s\n", o.out.c_str(), o.samples_csv ? ", samples.csv" : "");
}

}  // namespace

void setup_audit(CLI::App& app) {
  auto opt = std::make_shared<AuditOptions>();
  auto* sub = app.add_subcommand("audit", "Ray-trace a plan's camera positions and report the coverage it really has");
  add_scene_options(sub, opt->scene);
  sub->add_option("--waypoints", opt->waypoints, "Waypoints CSV x,y,z[,yaw] in mesh coordinates")->required();
  sub->add_option("--out", opt->out, "Output directory (coverage.json, coverage.png)")->required();
  add_camera_options(sub, opt->camera);
  add_target_options(sub, opt->target);
  sub->add_option("--along-track", opt->along_track_m, "Video mode: a camera position every STEP metres along the legs");
  sub->add_flag("--closed", opt->closed, "Video mode: the route returns from the last waypoint to the first");
  sub->add_flag("--samples-csv", opt->samples_csv, "Also write samples.csv (i,j,x,y,z,count per target sample)");
  sub->add_option("--threads", opt->threads, "Worker threads (default 0 = all cores)");
  sub->add_flag("-q,--quiet", opt->quiet, "Print only the result lines");
  sub->callback([opt]() { run_audit(*opt); });
}

}  // namespace vantage::cli
