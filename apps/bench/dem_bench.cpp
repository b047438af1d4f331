// vantage bench --dem: issue 3's benchmark. A real DEM resampled to 4000 × 4000 cells: load and
// build time and peak memory, then the audit kernel against GDAL's own viewshed
// (GDALViewshedGenerate, in-process, one call per observer) on the same DEM and cameras in the
// same run, each viewshed masked by the camera cone: times, their ratio and the cell agreement.
// The kernel runs both ways: with the exact height-field walk (VisibilityOptions::
// height_field_walk, the default on a pure DEM, the "vantage" figures) and on Embree, and the walk is checked
// against Embree ray by ray on every ray of the audit (agreement, grazing rays).
// GDAL itself is what is measured: its calls are in io/gdal_raster (the raster and its viewshed).
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "bench.hpp"
#include "bench_support.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/parallel.hpp"
#include "vantage/coverage/sampling.hpp"
#include "vantage/coverage/visibility.hpp"
#include "vantage/io/dem.hpp"
#include "vantage/io/gdal_raster.hpp"
#include "vantage/scene/height_field_occluder.hpp"
#include "vantage/scene/scene.hpp"

#ifndef VANTAGE_SHARED_DATA
#define VANTAGE_SHARED_DATA "../shared/data"
#endif

namespace vantage::bench {
namespace {

// The resampled DEM lives in GDAL's in-memory file system: load_dem reads it like a file, and
// GDAL's viewshed reads the very same raster.
constexpr const char* kMemPath = "/vsimem/vantage_bench_dem.tif";

struct Camera {
  Vec3 p;                // position (DEM CRS), over a cell centre
  int col = 0, row = 0;  // that cell, GDAL order (row 0 north)
  double bound_m = 0;    // radius that holds the whole cone footprint on this terrain
};

// Heights of the square window of cells within `radius` of (col, row), north-first, clipped to
// the raster; returns the window's first column and row.
std::vector<float> read_window(const io::GdalRaster& dem, int col, int row, int radius_cells, int& c0, int& r0, int& w, int& h) {
  c0 = std::max(0, col - radius_cells);
  r0 = std::max(0, row - radius_cells);
  w = std::min(dem.width(), col + radius_cells + 1) - c0;
  h = std::min(dem.height(), row + radius_cells + 1) - r0;
  return dem.read(c0, r0, w, h);
}

// The cone reaches farther over terrain that falls away from the camera (R = (z_cam − z)·tan α/2,
// eq. 6): grow a window from twice the flat-ground radius until the cone over its lowest cell
// fits in it. (A cliff just outside the window could still reach farther; such cells have no
// sample and are left out on both sides.) `limit_m` keeps neighbouring windows apart.
double cone_bound(const io::GdalRaster& dem, const Camera& cam, double agl_m, double cell, double tan_half, double limit_m) {
  double radius = std::min(2.0 * agl_m * tan_half, limit_m);
  for (;;) {
    int c0, r0, w, h;
    const auto z = read_window(dem, cam.col, cam.row, static_cast<int>(std::ceil(radius / cell)), c0, r0, w, h);
    const double reach = (cam.p.z() - *std::min_element(z.begin(), z.end())) * tan_half;
    if (reach <= radius) return reach;
    if (radius >= limit_m)
      throw Error(ErrorCategory::kInternal,
                  "a camera cone reaches beyond half the camera spacing; use fewer cameras or a narrower cone");
    radius = std::min(1.5 * reach, limit_m);
  }
}

struct Agreement {
  std::uint64_t cells = 0, agree = 0, vantage_only = 0, gdal_only = 0, both_visible = 0;
};

// The height-field walk against Embree on every ray of the kernel: rays whose seen / hidden
// differ, rays that graze the surface (|vertical clearance| < 1 mm, where float rounding decides
// either way), the disagreements that are not grazing (must be 0), and samples whose audit
// result differs between the two kernels.
struct RayAgreement {
  std::uint64_t rays = 0, differ = 0, grazing = 0, differ_grazing = 0, differ_not_grazing = 0, samples_differ = 0;
  std::uint64_t skips = 0, cells = 0, exact_tests = 0;  // the walk's steps, summed over the rays
};
constexpr double kGrazingM = 1e-3;

// The resampled DEM's grid as GDAL's viewshed sees it: (west, north) is the north-west corner,
// row 0 in the north.
struct Grid {
  double west = 0, north = 0, cell_m = 0;
  int nx = 0, ny = 0;
  double cell() const { return cell_m; }
  double y_south() const { return north - ny * cell_m; }
};

// Every figure the benchmark reports, filled step by step.
struct DemFigures {
  std::string path;
  Grid grid;
  double resample_s = 0, load_s = 0, build_s = 0, rss_before_mb = 0, peak_build_mb = 0;
  std::size_t triangles = 0, cameras = 0, samples = 0;
  double fov_deg = 0, footprint_radius_m = 0, agl_m = 0, max_bound_m = 0, target_s = 0;
  std::uint64_t rays_cast = 0;
  // The kernel on its default path (the height-field walk on this pure DEM) on all threads and
  // on one; the kernel forced onto Embree on one; bare loops over the kernel's recorded rays.
  double kernel_s = 0, kernel1_s = 0, kernel_embree1_s = 0, bare_s = 0, bare1_s = 0, bare_hf1_s = 0, gdal_s = 0;
  double gdal_over_vantage1_per_repeat = 0;  // the median over repeats of each repeat's GDAL / vantage (1 thread)
  bool height_field = false;
  Agreement ag;
  RayAgreement rays;
};

// Step 2: load + build, with the peak memory they add to what was resident; fills f's grid.
scene::Scene load_and_build(DemFigures& f) {
  reset_peak_rss();
  f.rss_before_mb = rss_mb();
  auto t0 = Clock::now();
  io::Dem dem = io::load_dem(kMemPath);
  f.load_s = seconds_since(t0);
  const io::DemGrid& dg = dem.grid;
  f.grid = {dg.west_m, dg.north_m(), dg.cell_x_m, dg.width, dg.height};
  if (!dg.square_cells()) throw_input_error(f.path, 0, "bench --dem needs square cells");
  t0 = Clock::now();
  scene::Scene scene;
  scene.add_height_field(std::move(dem.heights));
  scene.commit();
  f.build_s = seconds_since(t0);
  f.peak_build_mb = peak_rss_mb();
  f.triangles = scene.triangle_count();
  return scene;
}

// Step 3: `count` cameras on a lattice over the DEM, each over a cell centre, `agl_m` above the
// terrain under it, each with the radius that holds its cone footprint.
std::vector<Camera> place_cameras(const scene::Scene& scene, const io::GdalRaster& dem, const DemFigures& f, int count,
                                  double tan_half) {
  const Grid& g = f.grid;
  const double cell = g.cell();
  const int cols = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(count))));
  const int rows = (count + cols - 1) / cols;
  const double spacing_x = g.nx * cell / cols, spacing_y = g.ny * cell / rows;
  std::vector<Camera> cams;
  for (int k = 0; k < count; ++k) {
    Camera c;
    c.col = std::clamp(static_cast<int>(((k % cols) + 0.5) * spacing_x / cell), 0, g.nx - 1);
    c.row = std::clamp(static_cast<int>(((k / cols) + 0.5) * spacing_y / cell), 0, g.ny - 1);
    const double x = g.west + (c.col + 0.5) * cell, y = g.north - (c.row + 0.5) * cell;
    const auto top = scene.top_surface(x, y);
    if (!top) throw_input_error(f.path, 0, "no terrain under camera " + std::to_string(k) + " (nodata)");
    c.p = Vec3(x, y, top->position.z() + f.agl_m);
    c.bound_m = cone_bound(dem, c, f.agl_m, cell, tan_half, 0.5 * std::min(spacing_x, spacing_y) - 2 * cell);
    cams.push_back(c);
  }
  return cams;
}

// Step 4: the DEM's own cells inside a square around each camera that holds its cone. The
// squares do not overlap (cone_bound caps them at half the spacing), so a sample's count is
// whether its one camera sees it — directly comparable with that camera's viewshed.
coverage::SamplingOptions cone_sampling(const Grid& g, const std::vector<Camera>& cams) {
  const double cell = g.cell();
  coverage::SamplingOptions so;
  so.frame = coverage::RasterFrame{g.west, g.y_south(), cell, g.nx, g.ny};
  geometry::MultiPolygon area;
  for (const auto& c : cams) {
    const double r = std::ceil(c.bound_m / cell + 1) * cell;
    area.polygons.push_back(geometry::rectangle(c.p.head<2>() - Vec2(r, r), c.p.head<2>() + Vec2(r, r)).polygons.front());
  }
  so.area = area;
  return so;
}

// Every recorded ray through Embree and through the height field (figures in f.rays).
void compare_rays(const scene::Scene& scene, const coverage::RecordedRays& rec, DemFigures& f) {
  const scene::HeightFieldOccluder* hf = scene.height_field_occluder();
  if (!hf) return;
  constexpr float kHit = -INFINITY;
  for (std::size_t p = 0; p < rec.packets.size(); ++p) {
    const scene::RayPacket16& r = rec.packets[p];
    scene::RayPacket16 e = r, h = r;
    scene.occluded16(rec.masks[p], e, true);
    hf->occluded16(rec.masks[p], h);
    for (int k = 0; k < 16; ++k) {
      if (rec.masks[p].valid[k] == 0) continue;
      ++f.rays.rays;
      const double c = hf->min_clearance(Vec3(r.org_x[k], r.org_y[k], r.org_z[k]), Vec3(r.dir_x[k], r.dir_y[k], r.dir_z[k]),
                                         r.tnear[k], r.tfar[k]);
      const auto steps = hf->walk_steps(Vec3(r.org_x[k], r.org_y[k], r.org_z[k]), Vec3(r.dir_x[k], r.dir_y[k], r.dir_z[k]),
                                        r.tnear[k], r.tfar[k]);
      f.rays.skips += static_cast<std::uint64_t>(steps.skips);
      f.rays.cells += static_cast<std::uint64_t>(steps.cells);
      f.rays.exact_tests += static_cast<std::uint64_t>(steps.exact_tests);
      const bool grazing = std::abs(c) < kGrazingM;
      f.rays.grazing += grazing;
      if ((e.tfar[k] == kHit) == (h.tfar[k] == kHit)) continue;
      ++f.rays.differ;
      (grazing ? f.rays.differ_grazing : f.rays.differ_not_grazing) += 1;
    }
  }
}

// Adds to `ag` the cells of camera c's viewshed `vs` inside its cone, compared with what the
// kernel saw there.
void compare_viewshed(const io::Viewshed& vs, const io::GdalRaster& dem, const Grid& g, const camera::ConeCamera& cone,
                      const Camera& c, const coverage::Target& target, const coverage::CoverageResult& result, Agreement& ag) {
  const double cell = g.cell(), y_south = g.y_south();
  const int w = vs.width, h = vs.height, oc = vs.col0, orow = vs.row0;
  const std::vector<std::uint8_t> vis = vs.visible();
  const std::vector<float> z = dem.read(oc, orow, w, h);
  for (int row = 0; row < h; ++row)
    for (int col = 0; col < w; ++col) {
      const std::size_t k = static_cast<std::size_t>(row) * w + col;
      const int i = oc + col, j = g.ny - 1 - (orow + row);  // target rows run south first
      const Vec3 s(g.west + (i + 0.5) * cell, y_south + (j + 0.5) * cell, z[k]);
      if (!cone.contains(c.p, s)) continue;  // the mask: only cells inside the camera cone
      const std::int32_t sample = target.cell_sample[static_cast<std::size_t>(j) * g.nx + i];
      if (sample < 0) continue;  // no surface there (cannot happen on a filled DEM)
      const bool gdal = vis[k] != 0, v = result.count[static_cast<std::size_t>(sample)] > 0;
      ++ag.cells;
      ag.agree += gdal == v;
      ag.vantage_only += v && !gdal;
      ag.gdal_only += gdal && !v;
      ag.both_visible += gdal && v;
    }
}

// GDAL's viewshed per observer on the same raster, one pass over every camera: observer `agl_m`
// above its cell, target on the ground, no curvature (the Embree scene is flat too), GDAL's
// default edge mode, range just past the cone's reach. GDAL runs one observer on one thread.
// Returns the seconds; with `compare`, adds its cells inside the cones to f.ag.
double gdal_pass(const io::GdalRaster& dem, const std::vector<Camera>& cams, const camera::ConeCamera& cone,
                 const coverage::Target& target, const coverage::CoverageResult& result, bool compare, DemFigures& f) {
  const double cell = f.grid.cell();
  double total = 0;
  for (const auto& c : cams) {
    auto t0 = Clock::now();
    io::Viewshed vs = dem.viewshed(c.p.x(), c.p.y(), f.agl_m, c.bound_m + cell);
    total += seconds_since(t0);
    if (compare) compare_viewshed(vs, dem, f.grid, cone, c, target, result, f.ag);
    t0 = Clock::now();
    vs.close();
    total += seconds_since(t0);
  }
  return total;
}

// Step 5: the contenders, each repeat timing every one of them once, back to back: the kernel
// on its default path on all threads and on one, the same kernel forced onto Embree on one, and
// GDAL's viewshed over every camera (one thread). A shared machine's speed drifts over seconds;
// interleaved, the drift is the same for all of them, and the vantage/GDAL ratio is also taken
// per repeat (its median reported beside the ratio of the medians). Then bare Embree and bare
// height-field loops over the kernel's recorded rays. Leaves the default kernel's result in
// `result`; the walk's and Embree's results are compared sample by sample, GDAL's cell by cell.
void time_contenders(const scene::Scene& scene, const coverage::VisibilityKernel& kernel,
                     const coverage::VisibilityKernel& embree_kernel, const io::GdalRaster& dem, const std::vector<Camera>& cams,
                     const camera::ConeCamera& cone, const coverage::Target& target, int repeats,
                     coverage::CoverageResult& result, DemFigures& f) {
  std::vector<Vec3> positions;
  for (const auto& c : cams) positions.push_back(c.p);
  f.height_field = kernel.uses_height_field();
  result = kernel.accumulate(positions);
  const coverage::CoverageResult embree_result = embree_kernel.accumulate(positions);
  std::vector<double> all, one_thread, embree1, gdal, ratio;
  for (int r = 0; r < repeats; ++r) {
    all.push_back(seconds_of([&] { kernel.accumulate(positions); }));
    {
      ThreadLimit one(1);
      one_thread.push_back(seconds_of([&] { kernel.accumulate(positions); }));
      embree1.push_back(seconds_of([&] { embree_kernel.accumulate(positions); }));
    }
    gdal.push_back(gdal_pass(dem, cams, cone, target, result, r + 1 == repeats, f));
    ratio.push_back(gdal.back() / one_thread.back());
  }
  f.kernel_s = median(all), f.kernel1_s = median(one_thread), f.kernel_embree1_s = median(embree1), f.gdal_s = median(gdal);
  f.gdal_over_vantage1_per_repeat = median(ratio);
  for (std::size_t s = 0; s < result.count.size(); ++s)
    f.rays.samples_differ +=
        (result.count[s] != embree_result.count[s] || result.best_range_m[s] != embree_result.best_range_m[s]) ? 1 : 0;
  auto rec = kernel.record_rays(positions);
  f.bare_s = median_seconds(repeats, [&] { kernel.trace_recorded(rec); });
  {
    ThreadLimit one(1);
    f.bare1_s = median_seconds(repeats, [&] { kernel.trace_recorded(rec); });
    if (f.height_field) f.bare_hf1_s = median_seconds(repeats, [&] { kernel.trace_recorded(rec, true); });
  }
  compare_rays(scene, rec, f);
  f.rays_cast = result.rays_cast;
}

double share(std::uint64_t part, std::uint64_t cells) {
  return cells ? static_cast<double>(part) / static_cast<double>(cells) : 0.0;
}

nlohmann::ordered_json to_json(const DemFigures& f, int repeats) {
  const double n_cams = static_cast<double>(f.cameras);
  nlohmann::ordered_json j;
  j["scene"] = "dem";
  j["dem"] = f.path;
  j["size"] = {f.grid.nx, f.grid.ny};
  j["cell_m"] = f.grid.cell();
  j["resample_s"] = f.resample_s;
  j["load_s"] = f.load_s;
  j["build_s"] = f.build_s;
  j["load_build_s"] = f.load_s + f.build_s;
  j["rss_before_load_mb"] = f.rss_before_mb;
  j["peak_rss_load_build_mb"] = f.peak_build_mb;
  j["load_build_added_mb"] = f.peak_build_mb - f.rss_before_mb;
  j["triangles_equivalent"] = f.triangles;
  j["cameras"] = f.cameras;
  j["camera_agl_m"] = f.agl_m;
  j["fov_deg"] = f.fov_deg;
  j["footprint_radius_flat_m"] = f.footprint_radius_m;
  j["footprint_bound_max_m"] = f.max_bound_m;
  j["samples"] = f.samples;
  j["target_s"] = f.target_s;
  j["rays_cast"] = f.rays_cast;
  j["threads"] = max_threads();
  j["tracer"] = f.height_field ? "height_field" : "embree";
  j["kernel_s"] = f.kernel_s;
  j["kernel_1thread_s"] = f.kernel1_s;
  j["kernel_embree_1thread_s"] = f.kernel_embree1_s;
  j["bare_embree_s"] = f.bare_s;
  j["bare_embree_1thread_s"] = f.bare1_s;
  j["bare_height_field_1thread_s"] = f.bare_hf1_s;
  j["gdal_viewshed_s"] = f.gdal_s;
  j["vantage_ms_per_camera"] = 1e3 * f.kernel_s / n_cams;
  j["vantage_ms_per_camera_1t"] = 1e3 * f.kernel1_s / n_cams;
  j["vantage_1thread_ms_per_camera"] = 1e3 * f.kernel1_s / n_cams;
  j["vantage_embree_ms_per_camera_1t"] = 1e3 * f.kernel_embree1_s / n_cams;
  j["bare_embree_ms_per_camera"] = 1e3 * f.bare1_s / n_cams;
  j["bare_embree_ms_per_camera_all_threads"] = 1e3 * f.bare_s / n_cams;
  j["bare_height_field_ms_per_camera"] = 1e3 * f.bare_hf1_s / n_cams;
  j["gdal_ms_per_observer"] = 1e3 * f.gdal_s / n_cams;
  j["gdal_over_vantage_1thread"] = f.gdal_s / f.kernel1_s;
  j["gdal_over_vantage_1thread_per_repeat"] = f.gdal_over_vantage1_per_repeat;
  j["gdal_over_vantage"] = f.gdal_s / f.kernel_s;
  j["thread_scaling"] = f.kernel1_s / f.kernel_s;
  j["cone_cells"] = f.ag.cells;
  // Two agreements: the height-field walk against Embree ray by ray (exact against exact), and
  // vantage against GDAL's approximate viewshed cell by cell.
  j["agreement"] = {{"rays", f.rays.rays},
                    {"rays_differ", f.rays.differ},
                    {"grazing_rays", f.rays.grazing},
                    {"rays_differ_grazing", f.rays.differ_grazing},
                    {"rays_differ_not_grazing", f.rays.differ_not_grazing},
                    {"samples_differ", f.rays.samples_differ},
                    {"walk_skips_per_ray", share(f.rays.skips, f.rays.rays)},
                    {"walk_cells_per_ray", share(f.rays.cells, f.rays.rays)},
                    {"walk_exact_tests_per_ray", share(f.rays.exact_tests, f.rays.rays)},
                    {"gdal_cells", f.ag.cells},
                    {"gdal_cells_agree", share(f.ag.agree, f.ag.cells)}};
  j["gdal_agreement"] = share(f.ag.agree, f.ag.cells);
  j["vantage_only_fraction"] = share(f.ag.vantage_only, f.ag.cells);
  j["gdal_only_fraction"] = share(f.ag.gdal_only, f.ag.cells);
  j["visible_fraction"] = share(f.ag.both_visible + f.ag.vantage_only, f.ag.cells);
  j["peak_rss_mb"] = peak_rss_mb();
  j["repeats"] = repeats;
  return j;
}

void print_human(const DemFigures& f) {
  const double n_cams = static_cast<double>(f.cameras);
  std::printf("dem        %s resampled to %d x %d cells of %.2f m (%.2f s)\n", f.path.c_str(), f.grid.nx, f.grid.ny,
              f.grid.cell(), f.resample_s);
  std::printf("           load %.2f s + build %.2f s = %.2f s; peak RSS %.0f MB (%.0f MB on top of %.0f MB before)\n", f.load_s,
              f.build_s, f.load_s + f.build_s, f.peak_build_mb, f.peak_build_mb - f.rss_before_mb, f.rss_before_mb);
  std::printf("           %zu cameras %.1f m above the terrain, %.0f deg cone (%.0f m radius on flat ground, %.0f m at most)\n",
              f.cameras, f.agl_m, f.fov_deg, f.footprint_radius_m, f.max_bound_m);
  std::printf(
      "           vantage  %.3f ms/camera on 1 thread (%s), %.3f ms/camera on %d threads (%.2fx); %zu samples, %llu rays\n",
      1e3 * f.kernel1_s / n_cams, f.height_field ? "height-field walk" : "Embree", 1e3 * f.kernel_s / n_cams, max_threads(),
      f.kernel1_s / f.kernel_s, f.samples, static_cast<unsigned long long>(f.rays_cast));
  std::printf(
      "           1 thread: vantage on Embree %.3f ms/camera; bare Embree %.3f ms/camera (%.3f on %d threads); "
      "bare height field %.3f ms/camera\n",
      1e3 * f.kernel_embree1_s / n_cams, 1e3 * f.bare1_s / n_cams, 1e3 * f.bare_s / n_cams, max_threads(),
      1e3 * f.bare_hf1_s / n_cams);
  std::printf(
      "           height field vs Embree: %llu of %llu rays differ (%llu grazing, %llu not); %llu rays graze the "
      "surface (|clearance| < 1 mm); %llu samples differ\n",
      static_cast<unsigned long long>(f.rays.differ), static_cast<unsigned long long>(f.rays.rays),
      static_cast<unsigned long long>(f.rays.differ_grazing), static_cast<unsigned long long>(f.rays.differ_not_grazing),
      static_cast<unsigned long long>(f.rays.grazing), static_cast<unsigned long long>(f.rays.samples_differ));
  std::printf("           the walk per ray: %.2f pyramid skips, %.2f cells one by one, %.2f exact triangle tests\n",
              share(f.rays.skips, f.rays.rays), share(f.rays.cells, f.rays.rays), share(f.rays.exact_tests, f.rays.rays));
  std::printf(
      "           GDAL viewshed %.3f ms/observer (1 thread): %.2fx vantage's 1-thread time (%.2fx as the median of each "
      "repeat's ratio), %.2fx its %d-thread time\n",
      1e3 * f.gdal_s / n_cams, f.gdal_s / f.kernel1_s, f.gdal_over_vantage1_per_repeat, f.gdal_s / f.kernel_s, max_threads());
  std::printf("           agreement inside the cones: %.3f %% of %llu cells (vantage only %.3f %%, GDAL only %.3f %%)\n",
              100.0 * share(f.ag.agree, f.ag.cells), static_cast<unsigned long long>(f.ag.cells),
              100.0 * share(f.ag.vantage_only, f.ag.cells), 100.0 * share(f.ag.gdal_only, f.ag.cells));
  std::fflush(stdout);
}

}  // namespace

void run_dem_bench(const DemBenchOptions& o) {
  if (o.size < 2) throw_usage_error("--dem-size must be at least 2");
  if (o.cameras < 1) throw_usage_error("--dem-cameras must be at least 1");
  if (o.repeats < 1) throw_usage_error("--repeats must be at least 1");
  if (!(o.fov_deg > 0 && o.fov_deg < 180)) throw_usage_error("--camera-fov must be in (0, 180) degrees");
  DemFigures f;
  f.path = o.dem.empty() ? std::string(VANTAGE_SHARED_DATA) + "/terrain/mt_rainier_utm10n_90m_crop36km_filled.tif" : o.dem;
  if (!std::filesystem::exists(f.path)) throw_usage_error("bench --dem: no DEM at " + f.path + "; give --dem FILE");
  // Step 1: resample (not timed as loading: it stands for a 4000 × 4000 DEM on disk).
  auto t0 = Clock::now();
  const io::GdalRaster dem = io::GdalRaster::resample(f.path, o.size, kMemPath);
  f.resample_s = seconds_since(t0);
  const scene::Scene scene = load_and_build(f);

  // The camera height gives the requested footprint radius on flat ground.
  camera::ConeCamera cone;
  cone.fov_deg = o.fov_deg;
  f.fov_deg = o.fov_deg;
  f.footprint_radius_m = o.footprint_radius_m;
  f.agl_m = o.footprint_radius_m / cone.tan_half();
  const std::vector<Camera> cams = place_cameras(scene, dem, f, o.cameras, cone.tan_half());
  for (const auto& c : cams) f.max_bound_m = std::max(f.max_bound_m, c.bound_m);
  f.cameras = cams.size();

  const coverage::SamplingOptions so = cone_sampling(f.grid, cams);
  t0 = Clock::now();
  const auto target = coverage::build_raster_target(scene, so);
  f.target_s = seconds_since(t0);
  f.samples = target.size();

  coverage::VisibilityOptions vo;
  vo.cone = cone;
  vo.height_field_walk = false;
  const coverage::VisibilityKernel embree_kernel(scene, target, vo);
  vo.height_field_walk = true;
  const coverage::VisibilityKernel kernel(scene, target, vo);
  coverage::CoverageResult result;
  time_contenders(scene, kernel, embree_kernel, dem, cams, cone, target, o.repeats, result, f);

  const auto j = to_json(f, o.repeats);
  if (o.json) print_json_line(j);
  else print_human(f);
}

}  // namespace vantage::bench
