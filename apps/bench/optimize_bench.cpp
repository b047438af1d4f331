// The optimizer benchmark (issue 4): time of optimizing the altitudes of a lattice plan over the
// time of one full audit of the same plan, for `vantage bench --optimize`.
#include <cstdio>
#include <string>
#include <vector>

#include "bench.hpp"
#include "bench_support.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/parallel.hpp"
#include "vantage/coverage/visibility.hpp"
#include "vantage/io/mesh.hpp"
#include "vantage/optimize/altitude_optimizer.hpp"
#include "vantage/optimize/plan_evaluation.hpp"

namespace vantage::bench {

namespace {
// side × side lattice over `box`; points where no height keeps the clearance (hugging a tall
// wall) are left out, as a planner would.
std::vector<Vec2> feasible_lattice(const scene::Scene& scene, const Aabb3& box, int side,
                                   const optimize::AltitudeParams& params) {
  std::vector<Vec2> xy;
  for (const Vec2& q : lattice_xy(box, side)) {
    try {
      optimize::AltitudeConstraints one(scene, {q}, params);
      xy.push_back(q);
    } catch (const Error&) {
    }
  }
  return xy;
}
}  // namespace

void run_optimize_bench(const OptimizeBenchOptions& o) {
  if (o.side < 1) throw_usage_error("--optimize-side must be at least 1");
  if (o.repeats < 1) throw_usage_error("--repeats must be at least 1");
  ThreadLimit limit(o.threads);
  auto loaded = io::load_mesh(o.mesh);
  const Aabb3 b = loaded.mesh.bounds();
  const scene::Scene scene = mesh_scene(std::move(loaded.mesh));
  const auto target = raster_target(scene, o.resolution_m);
  coverage::VisibilityOptions vo;
  vo.cone.fov_deg = o.fov_deg;
  const coverage::VisibilityKernel kernel(scene, target, vo);

  // The lattice plan, `height_m` above the surface.
  optimize::AltitudeParams params;
  params.seed = o.seed;
  const std::vector<Vec2> xy = feasible_lattice(scene, b, o.side, params);
  const optimize::AltitudeConstraints constraints(scene, xy, params);
  std::vector<double> z0(xy.size());
  for (std::size_t i = 0; i < xy.size(); ++i) z0[i] = constraints.surface_z(i) + o.height_m;
  const auto cameras = optimize::plan_positions(constraints, z0);

  // Medians of the repeats, each timing taken in the same run of the program.
  std::vector<double> t_traces, t_audits, t_opts;
  optimize::OptimizeResult res;
  for (int r = 0; r < o.repeats; ++r) {
    t_traces.push_back(seconds_of([&] { kernel.accumulate(cameras); }));
    t_audits.push_back(seconds_of([&] { optimize::evaluate_plan(kernel, constraints, z0); }));
    t_opts.push_back(seconds_of([&] { res = optimize::optimize_altitudes(kernel, constraints, z0); }));
  }
  const double t_trace = median(t_traces), t_audit = median(t_audits), t_opt = median(t_opts);
  const auto before = optimize::evaluate_plan(kernel, constraints, z0);
  const auto after = optimize::evaluate_plan(kernel, constraints, res.z);
  std::printf("optimize bench: %s, %zu samples at %.3g m, %zu waypoints at %.0f m, %d thread(s), median of %d\n",
              o.mesh.c_str(), target.size(), target.resolution_m, xy.size(), o.height_m, max_threads(), o.repeats);
  std::printf("  coverage %.2f %% -> %.2f %%, mean height %.1f -> %.1f m, status %s\n", 100.0 * before.coverage,
              100.0 * after.coverage, before.mean_height_above_surface_m, after.mean_height_above_surface_m,
              std::string(optimize::status_name(res.status)).c_str());
  std::printf("  optimizer: %.3f s, %llu evaluations, %llu camera traces, %llu rays, %d rounds\n", t_opt,
              static_cast<unsigned long long>(res.evaluations), static_cast<unsigned long long>(res.camera_traces),
              static_cast<unsigned long long>(res.rays), res.sweeps);
  std::printf("  one audit: %.4f s (kernel trace %.4f s + metrics)\n", t_audit, t_trace);
  std::printf("  ratio optimize / audit: %.1f (target <= 20); optimize / kernel trace alone: %.1f\n", t_opt / t_audit,
              t_opt / t_trace);
}

}  // namespace vantage::bench
