#include "options.hpp"

#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "vantage/camera/frustum_spec.hpp"
#include "vantage/core/budget.hpp"
#include "vantage/core/error.hpp"
#include "vantage/coverage/plan_cameras.hpp"
#include "vantage/report/html_report.hpp"

namespace vantage::cli {

void add_site_options(CLI::App* app, site::SiteInputs& in) {
  app->add_option("--mesh", in.meshes, "Mesh file(s) assimp reads (OBJ, PLY, STL, glTF/GLB, DAE, 3DS, FBX …); repeatable");
  app->add_option("--dem", in.dem,
                  "DEM raster GDAL reads (GeoTIFF, ASCII grid, DTED, .hgt …); with --mesh: buildings on terrain");
  app->add_option("--up", in.up, "Up axis of the mesh files: z (default) or y (glTF)")->check(CLI::IsMember({"z", "y"}));
  app->add_option("--scale", in.scale, "Scale factor applied to mesh coordinates (default 1)");
  app->add_option("--obstacles", in.obstacles,
                  "Prism obstacles: GeoJSON footprints with a `height` (m) or `levels` property; standing on z = 0, or on --dem");
  app->add_option("--level-height", in.level_height_m, "Metres per level for `levels` (default 3)");
  app->add_option("--ground-margin", in.ground_margin_m,
                  "Without --mesh/--dem: the ground plane z = 0 extends this far beyond the area, metres (default 10)");
  app->add_option("--crs", in.crs,
                  "CRS of the mesh coordinates (EPSG:xxxx, WKT or PROJ string); default: the mesh's .georef.json sidecar or the "
                  "DEM's CRS");
  app->add_option("--origin", in.origin, "Where the mesh's (0,0,0) lies in --crs: E,N[,U] (default 0,0,0)")
      ->delimiter(',')
      ->expected(2, 3);
  app->add_option("--area", in.area,
                  "Area of interest: GeoJSON Polygon/MultiPolygon with holes, in the input's coordinates, or WGS84 lon/lat "
                  "(RFC 7946), or the CRS of its crs member (default: the surface's XY bounds)");
  app->add_option("--area-crs", in.area_crs, "CRS of the --area coordinates (EPSG:xxxx, WKT, PROJ; \"local\" = the input's)");
  app->add_option("--resolution", in.resolution_m,
                  "Target sample spacing, metres (default: the DEM's cells, else about 250k cells over the area)");
}

void add_plan_options(CLI::App* app, site::PlanInputs& in) {
  app->add_option("--waypoints", in.waypoints, "Waypoints CSV x,y,z[,yaw] in the input's coordinates");
  app->add_option("--plan", in.plan,
                  "Flight plan: QGroundControl .plan, MAVLink WPL (.waypoints/.txt), KML/KMZ, Litchi CSV, DJI WPML .kmz");
  app->add_option("--kml-relative", in.kml_relative, "How KML relativeToGround is read: auto, terrain or takeoff")
      ->check(CLI::IsMember({"auto", "terrain", "takeoff"}));
  app->add_option("--altitude-default", in.altitude_default_m,
                  "Height of a 2-D KML (no altitudes), metres above the terrain (above takeoff with --kml-relative takeoff)");
  app->add_option("--home", in.home,
                  "Home/takeoff for relative altitudes: LAT,LON[,ALT m AMSL], first-waypoint or surface (default: the plan's)");
}

void add_camera_options(CLI::App* app, coverage::VisibilityOptions& vis) {
  app->add_option("--camera-fov", vis.cone.fov_deg, "Full cone angle α of the downward camera, degrees (default 90)");
  app->add_option("--max-range", vis.max_range_m, "Ignore samples farther than this slant range, metres (default: no limit)");
  app->add_option("--max-gsd", vis.max_gsd_cm, "Ignore samples seen coarser than this GSD, cm (default: no limit)");
  app->add_option("--max-incidence", vis.max_incidence_deg,
                  "Ignore samples seen at more than this angle from their normal, degrees (default 90 = off)");
  app->add_option("--pixel-pitch", vis.optics.pixel_pitch_um, "Sensor pixel pitch, µm, for GSD (default 2.41)");
  app->add_option("--focal", vis.optics.focal_mm, "Lens focal length, mm, for GSD (default 8.8)");
  // VANTAGE_HEIGHT_FIELD=0 traces pure DEMs with Embree instead of the exact height-field walk:
  // for checking that both give the same files (README, bench --dem).
  if (const char* e = std::getenv("VANTAGE_HEIGHT_FIELD")) vis.height_field_walk = std::string(e) != "0";
}

namespace {
// "13.2x8.8" -> {13.2, 8.8}; a usage error naming `option` otherwise.
std::pair<double, double> parse_pair(const std::string& text, const std::string& option) {
  const auto x = text.find_first_of("xX");
  try {
    if (x == std::string::npos) throw std::invalid_argument(text);
    std::size_t used = 0;
    const double a = std::stod(text.substr(0, x), &used);
    if (used != x) throw std::invalid_argument(text);
    const std::string rest = text.substr(x + 1);
    const double b = std::stod(rest, &used);
    if (used != rest.size()) throw std::invalid_argument(text);
    if (!(a > 0 && b > 0 && std::isfinite(a) && std::isfinite(b))) throw std::invalid_argument(text);
    return {a, b};
  } catch (const std::exception&) {
    throw_usage_error(option + " must be WxH with two positive numbers (e.g. 13.2x8.8), got '" + text + "'");
  }
}
}  // namespace

void add_frustum_options(CLI::App* app, CameraChoice& c) {
  app->add_option("--camera", c.model, "Camera model: cone (the paper's downward cone, default) or frustum (a real sensor)")
      ->check(CLI::IsMember({"cone", "frustum"}));
  std::string names;
  for (const auto& p : camera::camera_presets()) names += (names.empty() ? "" : ", ") + p.name;
  app->add_option("--camera-preset", c.preset, "Frustum camera from the presets table: " + names + " (implies --camera frustum)");
  app->add_option("--sensor", c.sensor, "Frustum sensor size WxH in mm, long side first (default 13.2x8.8)");
  app->add_option("--image", c.image, "Frustum image size WxH in pixels, long side first (default 5472x3648)");
  app->add_option("--orientation", c.orientation,
                  "Frustum sensor as flown: landscape (long side across) or portrait; default: the plan's (QGC "
                  "CameraCalc.Landscape), else landscape")
      ->check(CLI::IsMember({"landscape", "portrait"}));
  app->add_option("--heading", c.heading,
                  "Camera heading: along-track (towards the next waypoint) or fixed DEG (clockwise from north); default: "
                  "the plan's yaw, else along-track")
      ->expected(1, 2);
  app->add_option("--gimbal-pitch", c.gimbal_pitch_deg,
                  "Gimbal pitch for every camera, degrees (-90 nadir, 0 horizontal); default: the plan's, else -90");
  app->add_option(
         "--target", c.target,
         "What is covered: raster (the top surface on an XY grid, default) or surface (every triangle: roofs, walls, ground)")
      ->check(CLI::IsMember({"raster", "surface"}));
  app->add_option("--seed", c.seed,
                  "Seed of the surface target's stratified samples and of the reachability directions (default 1)");
  c.focal = app->get_option("--focal");
  c.pitch = app->get_option("--pixel-pitch");
}

void CameraChoice::apply(coverage::VisibilityOptions& vis, camera::AttitudeOverrides& att) const {
  if (!heading.empty()) {
    if (heading[0] == "along-track" && heading.size() == 1) {
      att.heading = "along-track";
    } else if (heading[0] == "fixed" && heading.size() == 2) {
      att.heading = "fixed";
      try {
        std::size_t used = 0;
        att.fixed_heading_deg = std::stod(heading[1], &used);
        if (used != heading[1].size()) throw std::invalid_argument(heading[1]);
      } catch (const std::exception&) {
        throw_usage_error("--heading fixed needs a number of degrees, got '" + heading[1] + "'");
      }
    } else {
      throw_usage_error("--heading must be along-track or fixed DEG");
    }
  }
  att.gimbal_pitch_deg = gimbal_pitch_deg;
  att.validate();
  const bool frustum = model == "frustum" || !preset.empty();
  if (!frustum) {
    for (const auto& [given, name] : {std::pair{!sensor.empty(), "--sensor"}, std::pair{!image.empty(), "--image"},
                                      std::pair{!orientation.empty(), "--orientation"}})
      if (given) throw_usage_error(std::string(name) + " needs --camera frustum (or --camera-preset)");
    return;
  }
  camera::FrustumSpec spec;
  spec.preset = preset;
  if (!sensor.empty()) {
    const auto [w, h] = parse_pair(sensor, "--sensor");
    spec.sensor_mm = {w, h};
  }
  if (!image.empty()) {
    const auto [w, h] = parse_pair(image, "--image");
    spec.image_px = {w, h};
  }
  if (pitch && pitch->count() > 0) spec.pixel_pitch_um = vis.optics.pixel_pitch_um;
  if (focal && focal->count() > 0) spec.focal_mm = vis.optics.focal_mm;
  spec.portrait = orientation == "portrait";
  coverage::use_frustum(vis, camera::make_frustum(spec));
}

void RunOptions::validate() const {
  if (out.empty()) throw_usage_error("--out must not be empty");
  if (threads < 0) throw_usage_error("--threads must be 0 (all cores) or positive");
  if (!max_memory.empty()) (void)parse_size(max_memory, "--max-memory");
  if (!(max_seconds >= 0.0) || !std::isfinite(max_seconds)) throw_usage_error("--max-seconds must be 0 (no limit) or positive");
}

namespace {
// The budget of this process's one run, for main's closing note (a loop stopped at it).
Budget the_run_budget;

// Validates and starts the run's budget (--max-seconds, --max-memory) before any input is read:
// every library call of the command gets it.
Budget run_budget_of(const RunOptions& o) {
  o.validate();
  the_run_budget = Budget(o.max_seconds, o.finish_seconds, o.max_memory.empty() ? 0 : parse_size(o.max_memory, "--max-memory"));
  return the_run_budget;
}
}  // namespace

const Budget& run_budget() { return the_run_budget; }

Run::Run(const RunOptions& o)
    : started(std::chrono::steady_clock::now()), budget(run_budget_of(o)), limit(o.threads), out(o.out) {}

WorkerRun::WorkerRun(const RunOptions& o) : budget(run_budget_of(o)), limit(o.threads) {}

namespace {
coverage::MpiWorld* the_mpi_world = nullptr;
int the_exit_code = 0;
}  // namespace
void set_exit_code(int code) { the_exit_code = code; }
int requested_exit_code() { return the_exit_code; }
coverage::MpiWorld* mpi_world() { return the_mpi_world; }
void set_mpi_world(coverage::MpiWorld* world) { the_mpi_world = world; }

void Run::commit() {
  report::HtmlReportOptions page;
  page.out = out.path("report.html");
  report::write_html_report(out.staged_out(), page);
  out.commit();
}

void add_run_options(CLI::App* app, RunOptions& run, const std::string& out_help, bool time_option) {
  app->add_option("--out", run.out, out_help)->required();
  app->add_option("--threads", run.threads, "Worker threads (default 0 = all cores)");
  app->add_flag("-q,--quiet", run.quiet, "Print only the result lines");
  app->add_option("--max-memory", run.max_memory,
                  "Memory budget, e.g. 500M or 4G (default: 3/4 of physical RAM); inputs needing more are refused");
  if (time_option) app->add_option("--max-seconds", run.max_seconds, "Wall-clock budget of the run, seconds (0 = no limit)");
  auto* off = app->add_flag("--no-view3d", run.no_view3d, "Do not write view3d.html (the 3D view; report.html then links none)");
  app->add_flag("--view3d", run.view3d, "Write view3d.html: the default, except in a row of vantage batch")->excludes(off);
}

std::string view3d_listed(const std::string& out) {
  return std::filesystem::is_regular_file(std::filesystem::path(out) / "view3d.html") ? ", view3d.html" : "";
}

void add_out_plan_options(CLI::App* app, std::string& out_plan, std::string& plan_format, const std::string& out_help) {
  app->add_option("--out-plan", out_plan, out_help);
  app->add_option("--plan-format", plan_format, "Format of --out-plan when its extension is ambiguous");
}

void MeshOutput::check() const {
  if (std::filesystem::path(out).extension() != ".obj")
    throw_usage_error("--out: only Wavefront .obj is written (got '" + out + "')");
  std::error_code ec;
  if (!force && std::filesystem::exists(out, ec)) throw_usage_error("--out '" + out + "' exists; pass --force to overwrite it");
}

void add_mesh_output_options(CLI::App* app, MeshOutput& output) {
  app->add_option("--out", output.out, "Output .obj file (written atomically)")->required();
  app->add_flag("--force", output.force, "Overwrite --out when it exists");
}

void add_hillshade_option(CLI::App* app, std::string& mode) {
  app->add_option("--hillshade", mode, "Hillshade under the heatmap: auto (on for meshes, DEMs and prisms), on, off")
      ->check(CLI::IsMember({"auto", "on", "off"}));
}

bool hillshade_on(const std::string& mode, const site::Site& site) { return mode == "on" || (mode == "auto" && site.terrain); }

void warn(const std::string& message) { fmt::print(stderr, "vantage: warning: {}\n", message); }

void print_site(const site::Site& site, bool quiet, bool warnings) {
  if (!quiet)
    for (const auto& line : site.log) fmt::print("{}\n", line);
  if (warnings)
    for (const auto& w : site.warnings) warn(w);
}

void print_target(const coverage::Target& t, const site::Site& site, bool quiet) {
  if (quiet) return;
  const char* how = site.resolution_m ? ""
                    : site.grid       ? " (the DEM's cells; set --resolution to resample)"
                                      : " (default resolution; set --resolution)";
  fmt::print("target: {} samples on a {} x {} raster at {:.3g} m{}\n", t.size(), t.nx, t.ny, t.resolution_m, how);
}

std::function<void(double)> progress_printer(bool quiet, std::atomic<int>& shown) {
  // VANTAGE_PROGRESS=lines: one line per percent on a pipe too, for a caller that reads them (the
  // QGIS provider's progress bar, docs/qgis.md).
  const char* mode = std::getenv("VANTAGE_PROGRESS");
  const bool lines = mode && std::string(mode) == "lines";
  if (quiet || (!lines && ::isatty(STDERR_FILENO) != 1)) return {};
  return [&shown, lines](double f) {
    const int pct = static_cast<int>(f * 100.0);
    int prev = shown.load();
    while (pct > prev && !shown.compare_exchange_weak(prev, pct)) {
    }
    if (pct <= prev) return;
    if (!lines) return fmt::print(stderr, "\rtracing {:3d} %", pct);
    fmt::print(stderr, "tracing {:3d} %\n", pct);
    std::fflush(stderr);
  };
}

void end_progress(const std::function<void(double)>& progress) {
  if (progress) fmt::print(stderr, "\r              \r");
}

void FleetOptions::validate(int uavs) const {
  if (uavs < 1) throw_usage_error("--uavs must be at least 1");
  (void)mode();
  if (horizon_s && (!(*horizon_s > 0.0) || !std::isfinite(*horizon_s)))
    throw_usage_error("--horizon must be a positive number of seconds");
  if (revisit_s && (!(*revisit_s > 0.0) || !std::isfinite(*revisit_s)))
    throw_usage_error("--revisit must be a positive number of seconds");
  if (max_uavs && *max_uavs < 1) throw_usage_error("--max-uavs must be at least 1");
  if (max_uavs && !revisit_s) throw_usage_error("--max-uavs needs --revisit S: the p95 revisit interval to reach");
}

void add_fleet_options(CLI::App* app, FleetOptions& o) {
  app->add_option("--fleet", o.fleet,
                  "With --uavs K: partition (each aircraft its own loop through a share of the waypoints, default) or "
                  "spaced (all on one loop, period/K apart)")
      ->check(CLI::IsMember({"spaced", "partition"}));
  app->add_option("--horizon", o.horizon_s,
                  "Revisit: seconds of flight the loops repeat over (default 3 periods of the longest)");
  app->add_option("--revisit", o.revisit_s, "Revisit: report the area share revisited within this many seconds");
  app->add_option("--max-uavs", o.max_uavs, "With --revisit S: the smallest K <= N (and mode) whose p95 revisit is <= S");
}

report::FleetRecord fleet_record(const FleetOptions& o, const std::vector<coverage::TimedRoute>& routes,
                                 const std::vector<std::vector<std::size_t>>& orders, const std::vector<double>& lengths_m,
                                 const plan::fleet::FleetEvaluation& e, const std::optional<plan::fleet::FleetSizing>& sizing) {
  report::FleetRecord r;
  r.uavs = routes.size();
  r.mode = routes.size() > 1 ? o.fleet : "single";
  for (std::size_t k = 0; k < routes.size(); ++k) {
    report::FleetAircraftRecord a;
    a.uav = k + 1;
    a.waypoints = orders[std::min(k, orders.size() - 1)];
    a.period_s = routes[k].period_s;
    a.start_offset_s = routes[k].offset_s;
    a.length_m = lengths_m[std::min(k, lengths_m.size() - 1)];
    a.time_s = routes[k].period_s;
    r.aircraft.push_back(std::move(a));
  }
  if (routes.size() > 1) r.min_separation_m = e.min_separation_m;
  r.horizon_s = e.horizon_s;
  r.revisit = e.summary;
  r.revisit_within_s = e.within_s;
  r.revisited_within_share = e.within_share;
  if (sizing) {
    for (const auto& p : sizing->curve) r.curve.push_back({std::size_t(p.uavs), plan::fleet::fleet_mode_name(p.mode), p.p95_s});
    if (sizing->smallest) r.smallest_uavs = std::size_t(sizing->smallest->uavs);
  }
  return r;
}

report::FleetRecord write_fleet_evaluation(io::StagedDirectory& out, const site::Site& site, const coverage::Target& target,
                                           const coverage::VisibilityOptions& visibility, const FleetOptions& o,
                                           const std::vector<coverage::TimedRoute>& routes,
                                           const std::vector<std::vector<std::size_t>>& orders,
                                           const std::vector<double>& lengths_m, const plan::fleet::RoutesFor& routes_for,
                                           plan::PlannerStatus status, coverage::RevisitResult* revisit_out) {
  const plan::BudgetWatch watch(visibility.budget);  // --max-uavs plans fleets again
  const coverage::VisibilityKernel kernel(site.scene, target, visibility);
  const double horizon_s = o.horizon_s.value_or(0.0);
  const plan::fleet::FleetEvaluation evaluation = plan::fleet::evaluate_fleet(kernel, routes, horizon_s, o.revisit_s);
  std::optional<plan::fleet::FleetSizing> sizing;
  if (o.max_uavs) sizing = plan::fleet::size_fleet(kernel, *o.max_uavs, *o.revisit_s, horizon_s, routes_for);
  report::FleetRecord record = fleet_record(o, routes, orders, lengths_m, evaluation, sizing);
  record.status = plan::planner_status_name(plan::worse(status, watch.status()));
  report::write_fleet_files(out, {&site, &target, &evaluation.revisit, record});
  if (revisit_out) *revisit_out = evaluation.revisit;
  return record;
}

void print_fleet(const report::FleetRecord& r, const std::string& out) {
  if (r.uavs > 1) fmt::print("fleet: {} UAVs, {}; least separation {:.1f} m\n", r.uavs, r.mode, r.min_separation_m.value_or(0.0));
  fmt::print("revisit over {:.0f} s: mean {:.1f} s, p50 {:.1f} s, p95 {:.1f} s, max {:.1f} s (seen {:.1f} % of the area)\n",
             r.horizon_s, r.revisit.mean_s, r.revisit.p50_s, r.revisit.p95_s, r.revisit.max_s, 100.0 * r.revisit.seen_share);
  if (r.revisited_within_share)
    fmt::print("revisited within {:g} s: {:.1f} % of the area\n", *r.revisit_within_s, 100.0 * *r.revisited_within_share);
  if (!r.curve.empty()) {
    fmt::print("UAVs -> p95 revisit:\n");
    for (const auto& c : r.curve) fmt::print("  {} {}: {:.1f} s\n", c.uavs, c.mode, c.p95_s);
    if (r.smallest_uavs) {
      const auto best = std::find_if(r.curve.begin(), r.curve.end(), [&](const auto& c) { return c.uavs == *r.smallest_uavs; });
      std::string mode = best->mode;
      double p95 = best->p95_s;
      for (const auto& c : r.curve)
        if (c.uavs == *r.smallest_uavs && c.p95_s < p95) mode = c.mode, p95 = c.p95_s;
      fmt::print("smallest fleet with p95 revisit <= {:g} s: {} UAV{} ({})\n", *r.revisit_within_s, *r.smallest_uavs,
                 *r.smallest_uavs > 1 ? "s" : "", mode);
    } else {
      fmt::print("no fleet of up to {} UAVs reaches p95 revisit <= {:g} s\n", r.curve.back().uavs, *r.revisit_within_s);
    }
  }
  fmt::print("wrote {}/fleet.json, revisit.png\n", out);
}

}  // namespace vantage::cli
