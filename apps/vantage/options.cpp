#include "options.hpp"

#include <fmt/core.h>
#include <unistd.h>

#include <filesystem>
#include <system_error>

#include "vantage/core/error.hpp"

namespace vantage::cli {

void add_site_options(CLI::App* app, site::SiteInputs& in) {
  app->add_option("--mesh", in.meshes,
                  "Mesh file(s) assimp reads (OBJ, PLY, STL, glTF/GLB, DAE, 3DS, FBX …); repeatable");
  app->add_option("--dem", in.dem, "DEM raster GDAL reads (GeoTIFF, ASCII grid, DTED, .hgt …); with --mesh: buildings on terrain");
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
}

void add_camera_options(CLI::App* app, coverage::VisibilityOptions& vis) {
  app->add_option("--camera-fov", vis.cone.fov_deg, "Full cone angle α of the downward camera, degrees (default 90)");
  app->add_option("--max-range", vis.max_range_m, "Ignore samples farther than this slant range, metres (default: no limit)");
  app->add_option("--max-gsd", vis.max_gsd_cm, "Ignore samples seen coarser than this GSD, cm (default: no limit)");
  app->add_option("--max-incidence", vis.max_incidence_deg,
                  "Ignore samples seen at more than this angle from their normal, degrees (default 90 = off)");
  app->add_option("--pixel-pitch", vis.optics.pixel_pitch_um, "Sensor pixel pitch, µm, for GSD (default 2.41)");
  app->add_option("--focal", vis.optics.focal_mm, "Lens focal length, mm, for GSD (default 8.8)");
}

void RunOptions::validate() const {
  if (threads < 0) throw_usage_error("--threads must be 0 (all cores) or positive");
}

namespace {
const RunOptions& validated(const RunOptions& o) {
  o.validate();
  return o;
}
}  // namespace

Run::Run(const RunOptions& o)
    : started(std::chrono::steady_clock::now()), limit(validated(o).threads), out(o.out) {}

void add_run_options(CLI::App* app, RunOptions& run, const std::string& out_help) {
  app->add_option("--out", run.out, out_help)->required();
  app->add_option("--threads", run.threads, "Worker threads (default 0 = all cores)");
  app->add_flag("-q,--quiet", run.quiet, "Print only the result lines");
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
  app->add_option("--hillshade", mode, "Hillshade under the heatmap: auto (on for DEMs and prisms), on, off")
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
  const char* how = site.resolution_m ? "" : site.grid ? " (the DEM's cells; set --resolution to resample)"
                                                       : " (default resolution; set --resolution)";
  fmt::print("target: {} samples on a {} x {} raster at {:.3g} m{}\n", t.size(), t.nx, t.ny, t.resolution_m, how);
}

std::function<void(double)> progress_printer(bool quiet, std::atomic<int>& shown) {
  if (quiet || ::isatty(STDERR_FILENO) != 1) return {};
  return [&shown](double f) {
    const int pct = static_cast<int>(f * 100.0);
    int prev = shown.load();
    while (pct > prev && !shown.compare_exchange_weak(prev, pct)) {
    }
    if (pct > prev) fmt::print(stderr, "\rtracing {:3d} %", pct);
  };
}

void end_progress(const std::function<void(double)>& progress) {
  if (progress) fmt::print(stderr, "\r              \r");
}

}  // namespace vantage::cli
