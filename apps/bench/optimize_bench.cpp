// The optimizer benchmark (issues 4 and 10): time of optimizing the altitudes of a lattice plan,
// with the GSD and the height objective, over the time of one full audit of the same plan, for
// `vantage bench --optimize`.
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
// One full audit of the plan timed: wall and process CPU seconds (other processes' load
// lengthens wall time, hardly CPU time) and the kernel trace alone; every timing is kept.
struct AuditClock {
  const coverage::VisibilityKernel& kernel;
  const optimize::AltitudeConstraints& constraints;
  const std::vector<double>& z0;
  std::vector<Vec3> cameras;
  std::vector<double> wall, cpu, trace;
  void time() {
    trace.push_back(seconds_of([&] { kernel.accumulate(cameras); }));
    const double c0 = cpu_seconds();
    wall.push_back(seconds_of([&] { optimize::evaluate_plan(kernel, constraints, z0); }));
    cpu.push_back(cpu_seconds() - c0);
  }
};

// Each optimizer run is timed between two audits and divided by their mean: on a machine whose
// load changes (other builds), a ratio of neighbouring timings holds where a ratio of medians
// taken minutes apart does not. Prints the medians of the repeats.
void bench_objective(optimize::Objective objective, const scene::Scene& scene, const std::vector<Vec2>& xy,
                     optimize::AltitudeParams params, const optimize::PlanEvaluation& before, AuditClock& clock, int repeats) {
  params.objective = objective;
  const optimize::AltitudeConstraints oc(scene, xy, params);
  std::vector<double> t_opts, ratios, trace_ratios, cpu_ratios;
  optimize::OptimizeResult res;
  auto mean_last_two = [](const std::vector<double>& v) { return 0.5 * (v[v.size() - 2] + v.back()); };
  for (int r = 0; r < repeats; ++r) {
    clock.time();
    const double c0 = cpu_seconds();
    const double t = seconds_of([&] { res = optimize::optimize_altitudes(clock.kernel, oc, clock.z0); });
    const double c = cpu_seconds() - c0;
    clock.time();
    t_opts.push_back(t);
    ratios.push_back(t / mean_last_two(clock.wall));
    trace_ratios.push_back(t / mean_last_two(clock.trace));
    cpu_ratios.push_back(c / mean_last_two(clock.cpu));
  }
  const auto after = optimize::evaluate_plan(clock.kernel, oc, res.z);
  std::printf(
      "  %s: %.3f s = %.1f x one audit (target <= 20; CPU time %.1f x; %.1f x the kernel trace alone), "
      "%llu evaluations, %llu camera traces, %llu rays, %d rounds, %s\n",
      std::string(optimize::objective_name(objective)).c_str(), median(t_opts), median(ratios), median(cpu_ratios),
      median(trace_ratios), static_cast<unsigned long long>(res.evaluations), static_cast<unsigned long long>(res.camera_traces),
      static_cast<unsigned long long>(res.rays), res.sweeps, std::string(optimize::status_name(res.status)).c_str());
  std::printf("    coverage %.2f %% -> %.2f %%, mean height %.1f -> %.1f m, mean GSD %.2f -> %.2f cm, worst/best %.1f -> %.1f\n",
              100.0 * before.coverage, 100.0 * after.coverage, before.mean_height_above_surface_m,
              after.mean_height_above_surface_m, before.mean_gsd_cm, after.mean_gsd_cm, before.gsd_ratio, after.gsd_ratio);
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
  AuditClock clock{kernel, constraints, z0, optimize::plan_positions(constraints, z0), {}, {}, {}};
  clock.time();
  const auto before = optimize::evaluate_plan(kernel, constraints, z0);
  std::printf("optimize bench: %s, %zu samples at %.3g m, %zu waypoints at %.0f m, %d thread(s), median of %d\n", o.mesh.c_str(),
              target.size(), target.resolution_m, xy.size(), o.height_m, max_threads(), o.repeats);
  for (auto objective : {optimize::Objective::kGsdMean, optimize::Objective::kHeightMean})
    bench_objective(objective, scene, xy, params, before, clock, o.repeats);
  std::printf("  one audit: %.4f s (kernel trace %.4f s + metrics), median of %zu; before: coverage %.2f %%, mean GSD %.2f cm\n",
              median(clock.wall), median(clock.trace), clock.wall.size(), 100.0 * before.coverage, before.mean_gsd_cm);
}

}  // namespace vantage::bench
