// vantage bench --tiles: a raster audit traced in tiles (coverage/tiled_audit.hpp) against the
// same audit untiled — time (interleaved, medians) and peak memory of each — on a procedural
// city, checking on the way that both give the same totals.
#include <fmt/core.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "bench.hpp"
#include "bench_support.hpp"
#include "vantage/core/budget.hpp"
#include "vantage/coverage/metrics.hpp"
#include "vantage/coverage/sampling.hpp"
#include "vantage/coverage/tiled_audit.hpp"
#include "vantage/coverage/visibility.hpp"
#include "vantage/geometry/procedural.hpp"

namespace vantage::bench {

void run_tiles_bench(const TilesBenchOptions& o) {
  geometry::CityParams cp;
  cp.size_x_m = cp.size_y_m = o.size_m;
  cp.triangles = o.triangles;
  scene::Scene scene;
  scene.add_mesh(geometry::make_city(cp));
  scene.commit();
  coverage::SamplingOptions so;
  so.resolution_m = o.size_m / std::sqrt(o.samples_millions * 1e6);
  so.max_samples = static_cast<std::size_t>(o.samples_millions * 1.1e6) + 1;
  std::vector<camera::Pose> cams;
  const int side = std::max(1, static_cast<int>(std::lround(std::sqrt(o.cameras))));
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i) cams.push_back({Vec3((i + 0.5) * o.size_m / side, (j + 0.5) * o.size_m / side, 200.0), {}});
  const coverage::VisibilityOptions vis;

  coverage::CoverageMetrics whole_m, tiled_m;
  coverage::TiledCoverage tiled;
  double whole_peak = 0, tiled_peak = 0;
  const double base = rss_mb();
  auto run_whole = [&] {
    reset_peak_rss();
    const coverage::Target t = coverage::build_raster_target(scene, so);
    const coverage::VisibilityKernel k(scene, t, vis);
    const auto r = k.accumulate(cams);
    whole_m = coverage::compute_metrics(t, r);
    whole_peak = peak_rss_mb() - base;
  };
  const int rows_whole = static_cast<int>(std::ceil(o.size_m / so.resolution_m));
  const int rows = o.tile_rows > 0 ? o.tile_rows : std::max(4, rows_whole / 16 / 4 * 4);
  auto run_tiled = [&] {
    reset_peak_rss();
    tiled = coverage::audit_raster_tiled(scene, so, cams, vis, rows);
    tiled_m = tiled.metrics;
    tiled_peak = peak_rss_mb() - base;
  };
  // Interleaved, so that a change in machine load falls on both.
  std::vector<double> tw, tt;
  for (int k = 0; k < o.repeats; ++k) {
    tw.push_back(median_seconds(1, run_whole));
    tt.push_back(median_seconds(1, run_tiled));
  }
  if (whole_m.covered_area_m2 != tiled_m.covered_area_m2 || whole_m.gsd_mean_cm != tiled_m.gsd_mean_cm ||
      whole_m.hole_count != tiled_m.hole_count)
    throw std::runtime_error("tiled and untiled audits differ");
  const double mw = median(tw), mt = median(tt);
  fmt::print("tiles: city {:.0f} m, {} triangles, {} samples at {:.3g} m, {} cameras, {} tiles of {} rows\n", o.size_m,
             scene.triangle_count(), whole_m.samples, so.resolution_m, cams.size(), tiled.tiles, tiled.rows_per_tile);
  fmt::print("  untiled {:.3f} s, peak +{:.0f} MB; tiled {:.3f} s, peak +{:.0f} MB (median of {})\n", mw, whole_peak, mt,
             tiled_peak, o.repeats);
  fmt::print("  tiling overhead {:+.1f} % (target <= 10 %), memory {:.2f}x untiled; coverage {:.2f} % in both, {} holes\n",
             100.0 * (mt / mw - 1.0), tiled_peak / std::max(1.0, whole_peak), 100.0 * whole_m.coverage, whole_m.hole_count);
}

}  // namespace vantage::bench
