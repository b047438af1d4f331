// vantage plan waypoints | fill-gaps: generate the waypoints that cover an area (lattice,
// art-gallery, greedy vantage sets), or extend an existing plan to a target coverage. Every
// result is audited by the same kernel as `vantage audit`.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "common_options.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/parallel.hpp"
#include "vantage/coverage/metrics.hpp"
#include "vantage/geometry/extrude.hpp"
#include "vantage/io/area_geojson.hpp"
#include "vantage/io/atomic_file.hpp"
#include "vantage/io/dem.hpp"
#include "vantage/io/flight_plan.hpp"
#include "vantage/io/georeference.hpp"
#include "vantage/io/mesh.hpp"
#include "vantage/io/plan_resolve.hpp"
#include "vantage/io/waypoints_csv.hpp"
#include "vantage/optimize/altitude_optimizer.hpp"
#include "vantage/plan/fill_gaps.hpp"
#include "vantage/plan/obstacles.hpp"
#include "vantage/plan/tour_order.hpp"
#include "vantage/plan/waypoint_generator.hpp"
#include "vantage/report/georaster.hpp"
#include "vantage/report/heatmap.hpp"

namespace vantage::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// Where the surface comes from: meshes, prism obstacles, or neither (the plane z = 0, the
/// paper's Section 2).
struct PlanSceneInputs {
  std::vector<std::string> meshes;
  std::string dem;
  std::string up = "z";
  double scale = 1.0;
  std::string obstacles;
  double level_height_m = plan::kDefaultLevelHeight_m;
  double ground_margin_m = 10.0;
};

/// Candidate and set-cover options shared by `waypoints` (greedy) and `fill-gaps`.
struct CandidateInputs {
  double zmin_m = 4.0;
  double zmax_m = 120.0;
  std::vector<double> heights_m;
  int levels = 4;
  double spacing = 0.5;
  std::size_t max_candidates = 20000;
  double clearance_m = 0.5;
  double separation_m = 1.0;
  double target_coverage = 0.99;
};

struct PlanScene {
  scene::Scene scene;
  std::vector<geometry::Prism> obstacles;
  geometry::MultiPolygon area;
  std::vector<std::string> inputs;
  std::optional<io::Georeference> georef;
  std::size_t triangles = 0;
  std::string label;  // for titles
  bool terrain = false;  // a DEM or prisms are part of the scene: heatmaps over their hillshade
  std::vector<std::string> warnings;
};

void add_plan_scene_options(CLI::App* app, PlanSceneInputs& in) {
  app->add_option("--mesh", in.meshes, "Mesh file(s) assimp reads; repeatable (default: the plane z = 0, or --obstacles)");
  app->add_option("--dem", in.dem, "DEM raster GDAL reads (GeoTIFF, ASCII grid …); with --mesh: buildings on terrain");
  app->add_option("--up", in.up, "Up axis of the mesh files: z (default) or y (glTF)")->check(CLI::IsMember({"z", "y"}));
  app->add_option("--scale", in.scale, "Scale factor applied to mesh coordinates (default 1)");
  app->add_option("--obstacles", in.obstacles,
                  "Prism obstacles: GeoJSON footprints with a `height` (m) or `levels` property; standing on z = 0, or on --dem");
  app->add_option("--level-height", in.level_height_m, "Metres per level for `levels` (default 3)");
  app->add_option("--ground-margin", in.ground_margin_m,
                  "Without --mesh: the ground plane extends this far beyond the area, metres (default 10)");
}

void add_candidate_options(CLI::App* app, CandidateInputs& in) {
  app->add_option("--zmin", in.zmin_m, "Lowest waypoint height above the surface, metres (default 4, the paper's H_min)");
  app->add_option("--zmax", in.zmax_m, "Highest waypoint height above the surface, metres (default 120)");
  app->add_option("--heights", in.heights_m, "Greedy: candidate heights above the surface, metres (default: --levels of --zmax)")
      ->delimiter(',');
  app->add_option("--levels", in.levels, "Greedy: candidate heights zmax·k/levels, k = 1..levels (default 4)");
  app->add_option("--candidate-spacing", in.spacing, "Greedy: candidate XY spacing as a fraction of the footprint radius (default 0.5)");
  app->add_option("--max-candidates", in.max_candidates, "Greedy: at most this many candidates; spacing grows (default 20000)");
  app->add_option("--clearance", in.clearance_m, "C2: least distance from a waypoint to any surface, metres (default 0.5)");
  app->add_option("--separation", in.separation_m, "C1: least distance between greedy waypoints, metres (default 1)");
  app->add_option("--target-coverage", in.target_coverage, "Greedy: stop at this fraction of the target area (default 0.99)");
}

plan::VantageSetParams vantage_params(const CandidateInputs& c, double fov_deg) {
  plan::VantageSetParams p;
  p.candidates.min_height_m = c.zmin_m;
  p.candidates.max_height_m = c.zmax_m;
  p.candidates.heights_m = c.heights_m;
  p.candidates.levels = c.levels;
  p.candidates.spacing_factor = c.spacing;
  p.candidates.max_candidates = c.max_candidates;
  p.candidates.clearance_m = c.clearance_m;
  p.candidates.fov_deg = fov_deg;
  p.cover.target_fraction = c.target_coverage;
  p.cover.min_separation_m = c.separation_m;
  p.validate();
  return p;
}

PlanScene build_plan_scene(const PlanSceneInputs& in, const TargetInputs& target, bool verbose) {
  PlanScene ps;
  if (!(in.ground_margin_m >= 0.0) || !std::isfinite(in.ground_margin_m))
    throw_usage_error("--ground-margin must be 0 or positive metres");
  // A surface with a georeference may take an area in lat/lon or another CRS: converted once the
  // scene (and its CRS) is known. On the bare plane the area is the frame itself.
  const bool surface_given = !in.meshes.empty() || !in.dem.empty();
  std::optional<io::AreaFile> area_file;
  if (!target.area.empty()) area_file = io::read_area_file(target.area);
  if (!target.area_crs.empty() && target.area.empty()) throw_usage_error("--area-crs needs --area");
  if (area_file && !surface_given) {
    const std::string crs = !target.area_crs.empty() ? target.area_crs : area_file->crs;
    if (!crs.empty() && crs != "local")
      throw_input_error(target.area, 0, "area is in " + crs + ", but without --mesh or --dem there is no CRS to convert it to");
    ps.area = area_file->area;
  }
  if (!in.obstacles.empty()) {
    ps.obstacles = plan::read_footprints_geojson(in.obstacles, in.level_height_m);
    ps.terrain = true;  // the hillshade outlines the prisms on the heatmap
    ps.inputs.push_back(in.obstacles);
  }
  if (!surface_given && ps.area.empty()) {
    if (ps.obstacles.empty()) throw_usage_error("--area is required without --mesh or --obstacles");
    const auto [lo, hi] = geometry::footprint_bounds(ps.obstacles);
    const Vec2 m = Vec2::Constant(in.ground_margin_m);
    ps.area = geometry::rectangle(lo - m, hi + m);
  }
  io::MeshLoadOptions mo;
  mo.up = in.up == "y" ? io::UpAxis::kY : io::UpAxis::kZ;
  mo.scale = in.scale;
  for (const auto& path : in.meshes) {
    auto r = io::load_mesh(path, mo);
    if (verbose) std::printf("mesh %s: %zu triangles\n", path.c_str(), r.mesh.triangle_count());
    ps.triangles += r.mesh.triangle_count();
    ps.inputs.push_back(path);
    ps.scene.add_mesh(std::move(r.mesh));
  }
  if (!in.dem.empty()) {
    io::Dem dem = io::load_dem(in.dem);
    ps.terrain = true;
    if (verbose) std::printf("dem %s: %d x %d cells\n", in.dem.c_str(), dem.heights.nx, dem.heights.ny);
    ps.inputs.push_back(in.dem);
    if (!dem.crs_wkt.empty()) ps.georef.emplace(dem.crs_wkt);
    // Obstacles stand on the terrain: on the lowest DEM height under each footprint.
    for (auto& p : ps.obstacles) {
      const double base = geometry::lowest_ground_under(dem.heights, p.footprint);
      if (std::isnan(base)) throw Error(ErrorCategory::kInput, "obstacle " + p.source + " lies outside the DEM " + in.dem);
      p.base_z_m = base;
    }
    ps.scene.add_height_field(std::move(dem.heights));
  }
  if (!in.meshes.empty() && !ps.georef) ps.georef = io::read_georeference_sidecar(in.meshes.front());
  geometry::TriangleMesh built;
  if (!surface_given) {
    // The paper's Section 2 setting: flat ground z = 0 over the area (and the obstacles).
    auto [lo, hi] = ps.area.bounds();
    if (!ps.obstacles.empty()) {
      const auto [olo, ohi] = geometry::footprint_bounds(ps.obstacles);
      lo = lo.cwiseMin(olo), hi = hi.cwiseMax(ohi);
    }
    const Vec2 m = Vec2::Constant(in.ground_margin_m);
    built = geometry::ground_rectangle(lo - m, hi + m, 0.0);
  }
  for (const auto& o : ps.obstacles) built.append(geometry::extrude_prism(o));
  if (!built.triangles.empty()) {
    ps.triangles += built.triangle_count();
    ps.scene.add_mesh(std::move(built));
  }
  ps.scene.commit();
  if (area_file && surface_given) {
    std::string note;
    ps.area = io::area_in_local_frame(*area_file, target.area, target.area_crs, ps.georef ? &*ps.georef : nullptr,
                                      ps.scene.bounds(), &note);
    if (verbose && note != "in the input coordinates") std::printf("area %s: %s\n", target.area.c_str(), note.c_str());
  }
  if (ps.area.empty()) ps.area = geometry::rectangle(ps.scene.bounds().min.head<2>(), ps.scene.bounds().max.head<2>());
  if (!ps.obstacles.empty())
    for (const auto& p : plan::check_obstacles_in_area(ps.obstacles, ps.area)) ps.warnings.push_back("obstacle " + p);
  ps.label = !in.meshes.empty() ? fs::path(in.meshes.front()).filename().string()
             : !in.dem.empty()       ? fs::path(in.dem).filename().string()
             : !in.obstacles.empty() ? fs::path(in.obstacles).filename().string()
                                     : std::string("plane z = 0");
  return ps;
}

coverage::SamplingOptions plan_sampling(const std::optional<double>& resolution_m, const geometry::MultiPolygon& area) {
  coverage::SamplingOptions s;
  if (resolution_m) {
    if (!(*resolution_m > 0 && std::isfinite(*resolution_m))) throw_usage_error("--resolution must be a positive number of metres");
    s.resolution_m = *resolution_m;
  }
  s.area = area;
  return s;
}

void check_out_dir(const std::string& out) {
  if (fs::exists(out) && !fs::is_directory(out)) throw_usage_error("--out " + out + " exists and is not a directory");
}

/// The format an --out-plan file is written in, checked before any work.
std::optional<io::PlanFormat> out_plan_format(const std::string& path, const std::string& name, bool have_georef) {
  if (path.empty()) return std::nullopt;
  std::optional<io::PlanFormat> f = name.empty() ? io::plan_format_from_extension(path) : io::plan_format_from_name(name);
  if (!f) throw_usage_error("--out-plan: cannot tell the format of '" + path + "'; give --plan-format qgc|wpl|kml|kmz|litchi|wpml|csv");
  if (!have_georef && !io::plan_format_supports(*f, io::PositionKind::kLocal, io::AltitudeFrame::kLocal))
    throw_usage_error("--out-plan: " + std::string(io::plan_format_name(*f)) +
                      " stores lat/lon, but the input has no georeference (a <mesh>.georef.json sidecar); use .csv");
  return f;
}

io::SurfaceQuery surface_query(const scene::Scene& scene) {
  return [&scene](double x, double y) -> std::optional<double> {
    const auto hit = scene.top_surface(x, y);
    if (!hit) return std::nullopt;
    return hit->position.z();
  };
}

std::vector<Waypoint> to_waypoints(const std::vector<Vec3>& positions) {
  std::vector<Waypoint> w(positions.size());
  for (std::size_t k = 0; k < positions.size(); ++k) w[k].position = positions[k];
  return w;
}

struct Audit {
  coverage::CoverageResult result;
  coverage::CoverageMetrics metrics;
  std::size_t below_surface = 0;
};

Audit audit(const coverage::VisibilityKernel& kernel, const std::vector<Vec3>& positions) {
  Audit a;
  a.result = kernel.accumulate(positions);
  a.metrics = coverage::compute_metrics(kernel.target(), a.result);
  a.below_surface = a.result.cameras_below_surface;
  return a;
}

void write_heatmap(const std::string& path, const coverage::Target& target, const Audit& a,
                   const std::vector<Vec3>& positions, const std::string& title, bool path_lines,
                   bool terrain, std::vector<char> added = {}) {
  report::HeatmapInput hm;
  if (terrain) hm.hillshade = report::hillshade(target);
  hm.target = &target;
  hm.count = a.result.count;
  hm.waypoints = positions;
  hm.waypoint_added = std::move(added);
  hm.draw_path = path_lines;
  hm.title = title;
  report::write_coverage_heatmap(path, hm);
}

void write_json(const std::string& path, const json& j) {
  io::write_file_atomically(path, [&](std::ostream& os) { os << j.dump(2) << '\n'; });
}

json camera_json(const coverage::VisibilityOptions& vis) {
  return {{"fov_deg", vis.cone.fov_deg},
          {"max_range_m", std::isfinite(vis.max_range_m) ? json(vis.max_range_m) : json(nullptr)},
          {"max_gsd_cm", std::isfinite(vis.max_gsd_cm) ? json(vis.max_gsd_cm) : json(nullptr)},
          {"max_incidence_deg", vis.max_incidence_deg}};
}

// ---------------------------------------------------------------------------------------------
// plan waypoints

struct WaypointsOptions {
  PlanSceneInputs scene;
  CameraInputs camera;
  TargetInputs target;
  CandidateInputs candidates;
  std::string method = "greedy";
  std::string out;
  std::string out_plan;
  std::string plan_format;
  std::optional<double> altitude_m;
  double z_step_m = 0.0;
  std::uint64_t seed = 1;
  int lattice_trials = 256;
  bool optimize_altitudes = false;
  double optimize_seconds = 30.0;
  int threads = 0;
  bool quiet = false;
};

void run_waypoints(const WaypointsOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (o.threads < 0) throw_usage_error("--threads must be 0 (all cores) or positive");
  ThreadLimit limit(o.threads);
  check_out_dir(o.out);
  const auto vis = visibility_options(o.camera);
  plan::GeneratorParams gp;
  gp.lattice.height_m = o.altitude_m.value_or(o.candidates.zmax_m);
  gp.lattice.fov_deg = vis.cone.fov_deg;
  gp.lattice.z_step_m = o.z_step_m;
  gp.lattice.min_height_m = o.candidates.zmin_m;
  gp.lattice.trials = o.lattice_trials;
  gp.lattice.seed = o.seed;
  gp.art_gallery.fov_deg = vis.cone.fov_deg;
  gp.art_gallery.zmin_m = o.candidates.zmin_m;
  gp.art_gallery.zmax_m = o.candidates.zmax_m;
  gp.art_gallery.c2_m = o.candidates.clearance_m;
  gp.greedy = vantage_params(o.candidates, vis.cone.fov_deg);
  const auto generator = plan::make_waypoint_generator(o.method, gp);
  if (!generator) throw_usage_error("--method must be lattice, art-gallery or greedy (got '" + o.method + "')");
  if (o.method == "lattice") gp.lattice.validate();
  if (o.method == "art-gallery") {
    gp.art_gallery.validate();
    if (o.scene.obstacles.empty() && o.scene.meshes.empty() && o.target.area.empty())
      throw_usage_error("--method art-gallery needs --area (and usually --obstacles)");
  }

  PlanScene ps = build_plan_scene(o.scene, o.target, !o.quiet);
  const auto plan_format = out_plan_format(o.out_plan, o.plan_format, ps.georef.has_value());
  // Art-gallery refuses such obstacles with an error of its own; the others only warn.
  if (o.method != "art-gallery")
    for (const auto& w : ps.warnings) std::fprintf(stderr, "vantage: warning: %s\n", w.c_str());
  const auto target = coverage::build_raster_target(ps.scene, plan_sampling(o.target.resolution_m, ps.area));
  if (!o.quiet)
    std::printf("target: %zu samples at %.3g m (%.1f m2 of surface in an area of %.1f m2)\n", target.size(),
                target.resolution_m, target.total_area_m2(), ps.area.area());
  coverage::VisibilityKernel kernel(ps.scene, target, vis);

  plan::PlanningProblem problem{&ps.scene, &kernel, &ps.area, &ps.obstacles};
  const auto tg = std::chrono::steady_clock::now();
  const plan::GeneratedWaypoints g = generator->generate(problem);
  const double plan_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - tg).count();
  if (g.positions.empty()) throw Error(ErrorCategory::kInput, o.method + ": no waypoint was produced");
  // Chosen order is no flight order: fly them as a short open tour instead.
  std::vector<Vec3> positions;
  for (const std::size_t k : plan::short_tour_order(g.positions)) positions.push_back(g.positions[k]);
  json optimized = nullptr;
  if (o.optimize_altitudes) {
    // Issue 4's optimizer on the generated XY: keep the coverage the method reached (or the
    // target, if lower) and lower the mean height above the surface.
    const Audit before = audit(kernel, positions);
    optimize::AltitudeParams ap;
    ap.zmin_m = o.candidates.zmin_m;
    ap.zmax_m = o.candidates.zmax_m;
    ap.clearance_m = o.candidates.clearance_m;
    ap.separation_m = o.candidates.separation_m;
    ap.target_coverage = std::min(o.candidates.target_coverage, before.metrics.coverage);
    ap.seed = o.seed;
    ap.max_seconds = o.optimize_seconds;
    std::vector<Vec2> xy;
    std::vector<double> z0;
    for (const Vec3& p : positions) xy.push_back(p.head<2>()), z0.push_back(p.z());
    const optimize::AltitudeConstraints constraints(ps.scene, xy, ap);
    const auto r = optimize::optimize_altitudes(kernel, constraints, z0);
    double mean_before = 0.0;
    for (std::size_t k = 0; k < positions.size(); ++k) {
      mean_before += constraints.height_above_surface(k, positions[k].z()) / static_cast<double>(positions.size());
      positions[k].z() = r.z[k];
    }
    optimized = {{"status", std::string(optimize::status_name(r.status))}, {"coverage_before", before.metrics.coverage},
                 {"target_coverage", *ap.target_coverage}, {"mean_height_before_m", mean_before},
                 {"mean_height_after_m", r.mean_height_above_surface_m}, {"evaluations", r.evaluations},
                 {"seconds", r.seconds}};
  }
  const Audit a = audit(kernel, positions);

  io::ensure_directory(o.out);
  const fs::path dir(o.out);
  io::write_waypoints_csv((dir / "waypoints.csv").string(), to_waypoints(positions));
  char title[256];
  std::snprintf(title, sizeof title, "%s - %s: %zu waypoints, coverage %.2f %%", ps.label.c_str(), o.method.c_str(),
                positions.size(), 100.0 * a.metrics.coverage);
  write_heatmap((dir / "coverage.png").string(), target, a, positions, title, true, ps.terrain);
  if (plan_format) {
    const auto fp = io::plan_from_waypoints(to_waypoints(positions), nullptr, ps.georef ? &*ps.georef : nullptr,
                                            surface_query(ps.scene), std::nullopt);
    io::write_flight_plan(o.out_plan, fp, *plan_format);
  }

  json j;
  j["count"] = positions.size();
  j["method"] = o.method;
  j["bound"] = g.bound ? json(*g.bound) : json(nullptr);
  j["bound_kind"] = g.bound_kind.empty() ? json(nullptr) : json(g.bound_kind);
  j["coverage"] = a.metrics.coverage;
  j["covered_area_m2"] = a.metrics.covered_area_m2;
  j["target_area_m2"] = a.metrics.target_area_m2;
  j["uncovered_area_m2"] = a.metrics.uncovered_area_m2;
  j["hole_count"] = a.metrics.hole_count;
  j["route_length_m"] = plan::route_length(positions, false);
  j["status"] = plan::generation_status_name(g.status);
  if (!g.status_message.empty()) j["status_message"] = g.status_message;
  j["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  j["planning_seconds"] = plan_s;
  j["samples"] = target.size();
  j["resolution_m"] = target.resolution_m;
  j["camera"] = camera_json(vis);
  j["zmin_m"] = o.candidates.zmin_m;
  j["zmax_m"] = o.candidates.zmax_m;
  j["seed"] = o.seed;
  j["inputs"] = ps.inputs;
  j["obstacles"] = ps.obstacles.size();
  j["waypoints_below_surface"] = a.below_surface;
  j["altitude_optimizer"] = optimized;
  json details = json::object();
  for (const auto& [k, v] : g.numbers) details[k] = v;
  for (const auto& [k, v] : g.texts) details[k] = v;
  for (const auto& [k, v] : g.lists) details[k] = v;
  j["details"] = details;
  std::vector<std::string> warnings = ps.warnings;
  warnings.insert(warnings.end(), g.warnings.begin(), g.warnings.end());
  j["warnings"] = warnings;
  json wps = json::array();
  for (std::size_t k = 0; k < positions.size(); ++k)
    wps.push_back({{"x", positions[k].x()}, {"y", positions[k].y()}, {"z", positions[k].z()},
                   {"seen_area_m2", a.result.camera_seen_area_m2[k]}, {"unique_area_m2", a.result.camera_unique_area_m2[k]}});
  j["waypoints"] = wps;
  write_json((dir / "waypoints.json").string(), j);

  std::printf("%s: %zu waypoints", o.method.c_str(), positions.size());
  if (g.bound) std::printf(" (%s bound %.0f)", g.bound_kind == "kershner_lower" ? "Kershner lower" : "Algorithm 1 upper", *g.bound);
  std::printf(", audited coverage %.2f %% of %.1f m2, %.2f s\n", 100.0 * a.metrics.coverage, a.metrics.target_area_m2,
              j["seconds"].get<double>());
  for (const auto& w : g.warnings) std::fprintf(stderr, "vantage: warning: %s\n", w.c_str());
  if (g.status != plan::GenerationStatus::kComplete) std::fprintf(stderr, "vantage: warning: %s\n", g.status_message.c_str());
  std::printf("wrote %s/waypoints.csv, waypoints.json, coverage.png%s%s\n", o.out.c_str(), plan_format ? ", " : "",
              o.out_plan.c_str());
}

// ---------------------------------------------------------------------------------------------
// plan fill-gaps

struct FillGapsOptions {
  PlanSceneInputs scene;
  CameraInputs camera;
  TargetInputs target;
  CandidateInputs candidates;
  std::string waypoints;
  std::string plan;
  std::string out;
  bool closed = false;
  int threads = 0;
  bool quiet = false;
};

void run_fill_gaps(const FillGapsOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (o.threads < 0) throw_usage_error("--threads must be 0 (all cores) or positive");
  if (o.waypoints.empty() == o.plan.empty()) throw_usage_error("give exactly one of --waypoints CSV and --plan FILE");
  ThreadLimit limit(o.threads);
  check_out_dir(o.out);
  const auto vis = visibility_options(o.camera);
  const auto params = vantage_params(o.candidates, vis.cone.fov_deg);
  PlanScene ps = build_plan_scene(o.scene, o.target, !o.quiet);
  for (const auto& w : ps.warnings) std::fprintf(stderr, "vantage: warning: %s\n", w.c_str());

  std::vector<Waypoint> original;
  std::optional<io::FlightPlan> flight_plan;
  std::optional<io::PlanFormat> format;
  if (!o.plan.empty()) {
    format = io::detect_plan_format(o.plan);
    flight_plan = io::read_flight_plan(o.plan);
    original = io::resolve_plan(*flight_plan, ps.georef ? &*ps.georef : nullptr, surface_query(ps.scene));
  } else {
    original = io::read_waypoints_csv(o.waypoints);
  }
  std::vector<Vec3> positions;
  for (const auto& w : original) positions.push_back(w.position);

  const auto target = coverage::build_raster_target(ps.scene, plan_sampling(o.target.resolution_m, ps.area));
  coverage::VisibilityKernel kernel(ps.scene, target, vis);
  const plan::FillGapsResult r = plan::plan_fill_gaps(kernel, ps.scene, ps.area, positions, params, o.closed);
  const Audit a = audit(kernel, r.route);

  // New waypoints keep the yaw and altitude reference of nothing: they are local positions.
  std::vector<Waypoint> route(r.route.size());
  for (std::size_t k = 0; k < r.route.size(); ++k) {
    if (r.origin[k] >= 0) route[k] = original[static_cast<std::size_t>(r.origin[k])];
    route[k].position = r.route[k];
  }
  io::ensure_directory(o.out);
  const fs::path dir(o.out);
  io::write_waypoints_csv((dir / "waypoints.csv").string(), route);
  std::string plan_out;
  if (flight_plan) {
    plan_out = (dir / fs::path(o.plan).filename()).string();
    const auto fp = io::plan_from_waypoints(route, &*flight_plan, ps.georef ? &*ps.georef : nullptr, surface_query(ps.scene),
                                            std::nullopt);
    io::write_flight_plan(plan_out, fp, *format);
  }
  char title[256];
  std::snprintf(title, sizeof title, "%s - fill-gaps: %zu + %zu waypoints, coverage %.2f %% (was %.2f %%)", ps.label.c_str(),
                positions.size(), r.added, 100.0 * a.metrics.coverage, 100.0 * r.coverage_before);
  std::vector<char> added(r.route.size(), 0);
  for (std::size_t k = 0; k < r.route.size(); ++k) added[k] = r.origin[k] < 0 ? 1 : 0;
  write_heatmap((dir / "coverage.png").string(), target, a, r.route, title, true, ps.terrain, std::move(added));

  json j;
  j["count_before"] = positions.size();
  j["added"] = r.added;
  j["count"] = r.route.size();
  j["coverage_before"] = r.coverage_before;
  j["coverage"] = a.metrics.coverage;
  j["target_coverage"] = params.cover.target_fraction;
  j["status"] = r.added == 0 && r.coverage_before >= params.cover.target_fraction
                    ? "already_met"
                    : plan::set_cover_status_name(r.vantage.cover.status);
  j["reachable_coverage"] = r.vantage.cover.reachable_fraction;
  j["route_length_before_m"] = r.length_before_m;
  j["route_length_m"] = r.length_after_m;
  j["closed"] = o.closed;
  j["candidates"] = r.vantage.candidates.positions.size();
  j["inserted_at"] = json::array();
  for (std::size_t k = 0; k < r.origin.size(); ++k)
    if (r.origin[k] < 0) j["inserted_at"].push_back(k);
  j["camera"] = camera_json(vis);
  j["inputs"] = ps.inputs;
  j["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_json((dir / "fill_gaps.json").string(), j);

  std::printf("fill-gaps: %zu waypoints covered %.2f %%; added %zu, audited coverage now %.2f %%, route %.1f -> %.1f m\n",
              positions.size(), 100.0 * r.coverage_before, r.added, 100.0 * a.metrics.coverage, r.length_before_m,
              r.length_after_m);
  if (r.vantage.cover.status == plan::SetCoverStatus::kUnreachable)
    std::fprintf(stderr,
                 "vantage: warning: target coverage %.2f %% not reached: all candidates with the plan cover only %.2f %%\n",
                 100.0 * params.cover.target_fraction, 100.0 * r.vantage.cover.reachable_fraction);
  std::printf("wrote %s/waypoints.csv, fill_gaps.json, coverage.png%s%s\n", o.out.c_str(), plan_out.empty() ? "" : ", ",
              plan_out.c_str());
}

void setup_waypoints(CLI::App& plan) {
  auto o = std::make_shared<WaypointsOptions>();
  auto* sub = plan.add_subcommand("waypoints", "Generate waypoints that cover an area, then audit them");
  add_plan_scene_options(sub, o->scene);
  add_target_options(sub, o->target);
  add_camera_options(sub, o->camera);
  add_candidate_options(sub, o->candidates);
  sub->add_option("--method", o->method, "lattice (Section 2), art-gallery (Algorithm 1) or greedy (vantage sets; default)")
      ->check(CLI::IsMember(plan::waypoint_generator_names()));
  sub->add_option("--out", o->out, "Output directory (waypoints.csv, waypoints.json, coverage.png)")->required();
  sub->add_option("--out-plan", o->out_plan, "Also write a flight plan (.plan .waypoints .kml .kmz .csv)");
  sub->add_option("--plan-format", o->plan_format, "Format of --out-plan when its extension is ambiguous");
  sub->add_option("--altitude", o->altitude_m, "Lattice: height above the highest surface, metres (default --zmax)");
  sub->add_option("--z-step", o->z_step_m, "Lattice: sweep the height down in these steps while the count holds (0 = off)");
  sub->add_option("--lattice-trials", o->lattice_trials, "Lattice: random (λ, x0, y0) trials per polygon (default 256)");
  sub->add_option("--seed", o->seed, "Random seed of the lattice search and the altitude optimizer (default 1)");
  sub->add_flag("--optimize-altitudes", o->optimize_altitudes,
                "Then lower each waypoint's altitude with the altitude optimizer, keeping the coverage reached");
  sub->add_option("--optimize-seconds", o->optimize_seconds, "Time budget of --optimize-altitudes, seconds (default 30)");
  sub->add_option("--threads", o->threads, "Worker threads (default 0 = all cores)");
  sub->add_flag("-q,--quiet", o->quiet, "Print only the result lines");
  sub->callback([o] { run_waypoints(*o); });
}

void setup_fill_gaps(CLI::App& plan) {
  auto o = std::make_shared<FillGapsOptions>();
  auto* sub = plan.add_subcommand("fill-gaps", "Add the fewest waypoints that bring an existing plan to a target coverage");
  add_plan_scene_options(sub, o->scene);
  add_target_options(sub, o->target);
  add_camera_options(sub, o->camera);
  add_candidate_options(sub, o->candidates);
  sub->add_option("--waypoints", o->waypoints, "Existing waypoints CSV x,y,z[,yaw]");
  sub->add_option("--plan", o->plan, "Existing flight plan (.plan .waypoints .kml .kmz .csv …); written back in its format");
  sub->add_option("--out", o->out, "Output directory (waypoints.csv, fill_gaps.json, coverage.png, the plan)")->required();
  sub->add_flag("--closed", o->closed, "The route returns to its first waypoint (insertion cost counts that leg)");
  sub->add_option("--threads", o->threads, "Worker threads (default 0 = all cores)");
  sub->add_flag("-q,--quiet", o->quiet, "Print only the result lines");
  sub->callback([o] { run_fill_gaps(*o); });
}

}  // namespace

void setup_plan(CLI::App& app) {
  auto* plan = app.add_subcommand("plan", "Plan waypoints: cover an area, or fill the gaps of a plan");
  plan->require_subcommand(1);
  setup_waypoints(*plan);
  setup_fill_gaps(*plan);
}

}  // namespace vantage::cli
