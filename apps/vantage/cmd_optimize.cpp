// vantage optimize: refine a plan's waypoint altitudes against measured, occlusion-aware coverage
// (x, y fixed), and compare with the uniform-height and paper-rule baselines.
#include <fmt/core.h>

#include <chrono>
#include <limits>
#include <memory>

#include "commands.hpp"
#include "optimize_options.hpp"
#include "vantage/core/parallel.hpp"
#include "vantage/coverage/sampling.hpp"
#include "vantage/optimize/altitude_study.hpp"
#include "vantage/report/optimize_files.hpp"

namespace vantage::cli {
namespace {

void print_study(const optimize::AltitudeStudy& s, const std::string& out, const std::string& plan_name) {
  fmt::print("coverage: before {:.2f} % -> after {:.2f} %; mean height above the surface {:.1f} -> {:.1f} m ({})\n",
             100.0 * s.before.coverage, 100.0 * s.after.coverage, s.before.mean_height_above_surface_m,
             s.after.mean_height_above_surface_m, optimize::status_name(s.result.status));
  fmt::print("GSD mean / p95 / worst-over-best: before {:.2f} / {:.2f} cm / {:.1f}, after {:.2f} / {:.2f} cm / {:.1f}\n",
             s.before.mean_gsd_cm, s.before.gsd_p95_cm, s.before.gsd_ratio, s.after.mean_gsd_cm, s.after.gsd_p95_cm,
             s.after.gsd_ratio);
  fmt::print(
      "baselines: uniform {:.1f} m -> {:.2f} %, GSD {:.2f} / {:.2f} cm / {:.1f}; paper_rule mean {:.1f} m -> {:.2f} %, "
      "GSD {:.2f} / {:.2f} cm / {:.1f}\n",
      s.uniform.height_m, 100.0 * s.uniform_eval.coverage, s.uniform_eval.mean_gsd_cm, s.uniform_eval.gsd_p95_cm,
      s.uniform_eval.gsd_ratio, s.paper_eval.mean_height_above_surface_m, 100.0 * s.paper_eval.coverage, s.paper_eval.mean_gsd_cm,
      s.paper_eval.gsd_p95_cm, s.paper_eval.gsd_ratio);
  if (s.recon)
    fmt::print(
        "reconstructability p05 of the samples the start sees: before {:.3f} -> after {:.3f} (of the target {:.3f} -> {:.3f}; "
        "share at q "
        ">= "
        "{:g}: {:.1f} % -> {:.1f} %; dmax {:.1f} m), {} sweeps, {} evaluations, {} moves in {:.1f} s\n",
        s.recon->before.p05, s.recon->after.p05, s.recon->before.target_p05, s.recon->after.target_p05, s.recon->target,
        100.0 * s.recon->before.share_at_target, 100.0 * s.recon->after.share_at_target, s.recon->dmax_m, s.recon->sweeps,
        s.recon->evaluations, s.recon->moves, s.recon->seconds);
  fmt::print("{} evaluations, {} rays in {:.2f} s; input violations: {}\n", s.result.evaluations, s.result.rays, s.result.seconds,
             s.input_violations.size());
  fmt::print("wrote {}/optimized.csv, optimize.json, before.png, after.png, gsd_before.png, gsd_after.png{}{}{}\n", out,
             view3d_listed(out), plan_name.empty() ? "" : ", ", plan_name);
}

// The run's budgets: optimize's own --max-seconds bounds the whole run too.
RunOptions optimize_run_options(const OptimizeOptions& o) {
  RunOptions run_options = o.run;
  run_options.max_seconds = o.params.max_seconds;  // optimize's own --max-seconds bounds the whole run too
  // A probe may straddle the budget and the best plan's audits come after it: the README's
  // promise is the whole run within 2x --max-seconds.
  run_options.finish_seconds = o.params.max_seconds;
  return run_options;
}

// The parameters checked and bound to the run's budget, before anything is loaded.
optimize::AltitudeParams checked_params(OptimizeOptions& o, const Run& run) {
  o.visibility.budget = run.budget;
  o.plan.validate();
  optimize::AltitudeParams params = o.params;
  params.budget = run.budget;
  params.objective = optimize::parse_objective(o.objective);
  params.validate();
  o.visibility.validate();
  return params;
}

CommandOutcome optimize_site(OptimizeOptions& o, Run& run, const optimize::AltitudeParams& params, const site::Site& site) {
  const site::LoadedPlan plan = site::load_plan(o.plan, site);
  const coverage::Target target = coverage::build_site_target(site);
  print_target(target, site, o.run.quiet);
  std::vector<Vec2> xy;
  std::vector<double> z_before;
  for (const auto& w : plan.waypoints) xy.push_back(w.position.head<2>()), z_before.push_back(w.position.z());
  const optimize::AltitudeConstraints constraints(site.scene, xy, params);
  const coverage::VisibilityKernel kernel(site.scene, target, o.visibility);
  const optimize::AltitudeStudy study = optimize::study_altitudes(kernel, constraints, z_before);
  if (!o.run.quiet)
    for (const auto& v : study.input_violations) warn("input " + v.message());
  std::vector<std::string> inputs = site.inputs;
  inputs.push_back(plan.source);
  const report::OptimizeContext ctx{
      inputs, params, o.visibility.cone.fov_deg, target.resolution_m, target.size(), o.visibility.max_gsd_cm, max_threads()};
  const std::string plan_name =
      report::write_optimize_files(run.out, {&site, &plan, &target, &constraints, &study, ctx, hillshade_on(o.hillshade, site),
                                             run.started, &o.visibility, o.run.write_view3d(o.batch_row)});
  run.commit();
  if (!o.batch_row) print_study(study, o.run.out, plan_name);
  CommandOutcome out;
  out.coverage = study.after.coverage, out.covered_area_m2 = study.after.covered_area_m2;
  out.gsd_p95_cm = study.after.coverage > 0.0 ? study.after.gsd_p95_cm : std::numeric_limits<double>::quiet_NaN();
  return out;
}

void run_optimize(const OptimizeOptions& in) {
  OptimizeOptions o = in;
  Run run(optimize_run_options(o));
  const optimize::AltitudeParams params = checked_params(o, run);
  o.site.budget = run.budget;
  const site::Site site = site::load_site(o.site);
  print_site(site, o.run.quiet);
  optimize_site(o, run, params, site);
}

}  // namespace

CommandOutcome run_optimize_on(const OptimizeOptions& in, const site::Site& site) {
  OptimizeOptions o = in;
  Run run(optimize_run_options(o));
  const optimize::AltitudeParams params = checked_params(o, run);
  return optimize_site(o, run, params, site);
}

void add_optimize_options(CLI::App* sub, OptimizeOptions& o, bool site_options) {
  if (site_options) add_site_options(sub, o.site);
  add_plan_options(sub, o.plan);
  add_run_options(sub, o.run,
                  "Output directory (optimized.csv, optimize.json, before.png, after.png, gsd_before.png, gsd_after.png)", false);
  add_camera_options(sub, o.visibility);
  auto& p = o.params;
  sub->add_option("--zmin", p.zmin_m, "Lowest altitude, metres above the surface under each waypoint (default 10)");
  sub->add_option("--zmax", p.zmax_m, "Highest altitude, metres above the surface (default 120, the 400 ft limit)");
  sub->add_flag("--absolute", p.absolute, "--zmin/--zmax are local z, not heights above the surface");
  sub->add_option("--clearance", p.clearance_m, "C2: minimum distance from every surface, metres (default 5; 0 = off)");
  sub->add_option("--separation", p.separation_m, "C1: minimum distance between waypoints, metres (default 5; 0 = off)");
  sub->add_option(
      "--objective", o.objective,
      "What to minimise at the coverage kept: gsd-mean (default: mean best GSD of the seen samples), "
      "gsd-p95 (its 95th percentile), height-mean (mean height above the surface) or recon-p05 (as gsd-mean, then raise "
      "the 5th percentile of reconstructability within --coverage-tolerance)");
  sub->add_option("--recon-dmax", p.recon_dmax_m,
                  "recon-p05: d_max of the reconstructability heuristic, metres (default: as audit --reconstructability)");
  sub->add_option("--target-coverage", p.target_coverage,
                  "Minimise the objective subject to coverage >= F (0 < F <= 1); default: maximise coverage");
  sub->add_option("--coverage-tolerance", p.coverage_tolerance,
                  "Coverage difference counted as equal when lowering heights (fraction, default 0.001)");
  sub->add_option("--max-gsd-ratio", p.max_gsd_ratio, "Keep the worst over the best GSD of seen samples <= K");
  sub->add_option("--relief-c", p.relief_c_m,
                  "c of the paper's Algorithm 1: relief allowed over the even ground, metres (default 0.2, Table 4)");
  sub->add_option("--seed", p.seed, "Seed of the multi-start probes (default 1)");
  sub->add_option("--max-evaluations", p.max_evaluations, "Stop after this many coverage evaluations (0 = no limit)");
  sub->add_option("--max-seconds", p.max_seconds, "Stop after this many seconds (0 = no limit)");
  add_hillshade_option(sub, o.hillshade);
}

void setup_optimize(CLI::App& app) {
  auto o = std::make_shared<OptimizeOptions>();
  auto* sub = app.add_subcommand("optimize", "Refine waypoint altitudes (x, y fixed) against measured coverage");
  add_optimize_options(sub, *o);
  sub->callback([o]() { run_optimize(*o); });
}

}  // namespace vantage::cli
