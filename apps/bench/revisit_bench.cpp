// vantage bench --revisit: the revisit kernel (issue 13's benchmark) against a plain video-mode
// audit of the same camera positions, on a flat 1000 × 1000 m plane with 1M samples.
#include <fmt/core.h>

#include <cmath>
#include <vector>

#include "bench.hpp"
#include "bench_support.hpp"
#include "vantage/coverage/revisit.hpp"
#include "vantage/coverage/sampling.hpp"
#include "vantage/geometry/procedural.hpp"
#include "vantage/scene/scene.hpp"

namespace vantage::bench {

void run_revisit_bench(const RevisitBenchOptions& o) {
  geometry::PlaneParams pp;
  pp.size_x_m = pp.size_y_m = 1000.0;
  pp.triangles = 20'000;
  scene::Scene scene;
  scene.add_mesh(geometry::make_plane(pp));
  scene.commit();
  coverage::SamplingOptions so;
  so.resolution_m = 1000.0 / std::sqrt(o.samples_millions * 1e6);
  const coverage::Target target = coverage::build_raster_target(scene, so);
  coverage::VisibilityOptions vis;  // 90° cone: 60 m high, a 60 m footprint radius
  const coverage::VisibilityKernel kernel(scene, target, vis);
  // Three aircraft on concentric loops (radii 150, 300, 450 m) at 20 m/s, `positions` each.
  std::vector<coverage::TimedRoute> routes;
  double longest = 0.0;
  for (double radius : {150.0, 300.0, 450.0}) {
    coverage::TimedRoute r;
    r.period_s = 2.0 * M_PI * radius / 20.0;
    longest = std::max(longest, r.period_s);
    for (int i = 0; i < o.positions; ++i) {
      const double phi = 2.0 * M_PI * i / o.positions;
      r.positions.emplace_back(500.0 + radius * std::cos(phi), 500.0 + radius * std::sin(phi), 60.0);
      r.times_s.push_back(r.period_s * i / o.positions);
    }
    routes.push_back(std::move(r));
  }
  coverage::RevisitSettings settings;
  settings.horizon_s = 3.0 * longest;
  settings.continuous_s = 1.5 * longest / o.positions;
  // The plain video audit of what is flown over the same horizon: every position of every lap.
  std::vector<Vec3> flown;
  for (const auto& r : routes)
    for (double lap = 0.0; lap * r.period_s < settings.horizon_s; ++lap)
      for (std::size_t i = 0; i < r.positions.size(); ++i)
        if (lap * r.period_s + r.times_s[i] < settings.horizon_s) flown.push_back(r.positions[i]);
  coverage::RevisitResult res;
  const double revisit_s = median_seconds(o.repeats, [&] { res = coverage::revisit(kernel, routes, settings); });
  const double audit_s = median_seconds(o.repeats, [&] { (void)kernel.accumulate(flown); });
  const coverage::RevisitSummary s = coverage::summarize_revisit(target, res);
  fmt::print("revisit: {} samples, 3 aircraft x {} positions, horizon {:.0f} s ({} camera events)\n", target.size(), o.positions,
             settings.horizon_s, res.events);
  fmt::print("  revisit kernel {:.3f} s, plain video audit of the {} flown positions {:.3f} s: ratio {:.2f} (target <= 3)\n",
             revisit_s, flown.size(), audit_s, revisit_s / audit_s);
  fmt::print("  p50 {:.1f} s, p95 {:.1f} s, max {:.1f} s, seen {:.1f} %\n", s.p50_s, s.p95_s, s.max_s, 100.0 * s.seen_share);
}

}  // namespace vantage::bench
