// vantage plan waypoints | fill-gaps: generate the waypoints that cover an area (lattice,
// art-gallery, greedy vantage sets), or extend an existing plan to a target coverage. Every
// result is audited by the same kernel as `vantage audit`.
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "fill_gaps_options.hpp"
#include "vantage/core/parallel.hpp"
#include "vantage/coverage/metrics.hpp"
#include "vantage/coverage/sampling.hpp"
#include "vantage/plan/fill_gaps.hpp"
#include "vantage/plan/waypoint_planning.hpp"
#include "vantage/report/plan_files.hpp"
#include "vantage/report/text.hpp"

namespace vantage::cli {
namespace {

void add_candidate_options(CLI::App* app, plan::CandidateOptions& in) {
  app->add_option("--zmin", in.zmin_m, "Lowest waypoint height above the surface, metres (default 4, the paper's H_min)");
  app->add_option("--zmax", in.zmax_m, "Highest waypoint height above the surface, metres (default 120)");
  app->add_option("--heights", in.heights_m, "Greedy: candidate heights above the surface, metres (default: --levels of --zmax)")
      ->delimiter(',');
  app->add_option("--levels", in.levels, "Greedy: candidate heights zmax·k/levels, k = 1..levels (default 4)");
  app->add_option("--candidate-spacing", in.spacing,
                  "Greedy: candidate XY spacing as a fraction of the footprint radius (default 0.5)");
  app->add_option("--max-candidates", in.max_candidates, "Greedy: at most this many candidates; spacing grows (default 20000)");
  app->add_option("--clearance", in.clearance_m, "C2: least distance from a waypoint to any surface, metres (default 0.5)");
  app->add_option("--separation", in.separation_m, "C1: least distance between greedy waypoints, metres (default 1)");
  app->add_option("--target-coverage", in.target_coverage, "Greedy: stop at this fraction of the target area (default 0.99)");
}

struct WaypointsOptions {
  site::SiteInputs site;
  coverage::VisibilityOptions visibility;
  plan::WaypointPlanningParams params;
  RunOptions run;
  std::string out_plan;
  std::string plan_format;
};

void print_planned(const report::WaypointsRecord& r, const plan::PlannedWaypoints& p, const WaypointsOptions& o) {
  fmt::print("{}: {} waypoints", r.method, r.count);
  if (r.bound)
    fmt::print(" ({} bound {:.0f})", r.bound_kind == "kershner_lower" ? "Kershner lower" : "Algorithm 1 upper", *r.bound);
  fmt::print(", audited coverage {:.2f} % of {:.1f} m2, {:.2f} s\n", 100.0 * r.coverage, r.target_area_m2, r.seconds);
  for (const auto& w : p.generated.warnings) warn(w);
  if (p.generated.status != plan::GenerationStatus::kComplete) warn(p.generated.status_message);
  fmt::print("wrote {}/waypoints.csv, waypoints.json, coverage.png{}{}{}\n", o.run.out, view3d_listed(o.run.out),
             o.out_plan.empty() ? "" : ", ", o.out_plan);
}

void run_waypoints(const WaypointsOptions& in) {
  WaypointsOptions o = in;
  Run run(o.run);
  o.site.budget = o.visibility.budget = o.params.budget = run.budget;
  o.visibility.validate();
  o.params.generator_params(o.visibility.cone.fov_deg);  // option errors before any loading
  const site::Site site = site::load_site(o.site);
  const auto format = site::out_plan_format(o.out_plan, o.plan_format, site);
  // Art-gallery refuses obstacles outside the area with an error of its own; the others warn.
  print_site(site, o.run.quiet, o.params.method != "art-gallery");
  const coverage::Target target = coverage::build_site_target(site);
  if (!o.run.quiet)
    fmt::print("target: {} samples at {:.3g} m ({:.1f} m2 of surface in an area of {:.1f} m2)\n", target.size(),
               target.resolution_m, target.total_area_m2(), site.area.area());
  const coverage::VisibilityKernel kernel(site.scene, target, o.visibility);
  const plan::PlannedWaypoints planned = plan::plan_waypoints(site, kernel, o.params);
  const auto record = report::write_waypoints_files(
      run.out, {&site, &target, &o.visibility, &o.params, &planned, o.out_plan, format, run.started, o.run.write_view3d()});
  run.commit();
  print_planned(record, planned, o);
}

void print_filled(const report::FillGapsRecord& r, const plan::FillGapsResult& f, const std::string& out,
                  const std::string& plan_out) {
  fmt::print("fill-gaps: {} waypoints covered {:.2f} %; added {}, audited coverage now {:.2f} %, route {:.1f} -> {:.1f} m\n",
             r.count_before, 100.0 * r.coverage_before, r.added, 100.0 * r.coverage, r.route_length_before_m, r.route_length_m);
  if (f.vantage.cover.status == plan::SetCoverStatus::kUnreachable)
    warn(fmt::format("target coverage {:.2f} % not reached: all candidates with the plan cover only {:.2f} %",
                     100.0 * r.target_coverage, 100.0 * r.reachable_coverage));
  if (f.reachability)
    fmt::print("unseen before filling: {}: {} unreachable from any candidate viewpoint (none aimed at it), {} missed\n",
               report::area_text(f.reachability->unseen_area_m2), report::area_text(f.reachability->unreachable_area_m2),
               report::area_text(f.reachability->missed_area_m2));
  fmt::print("wrote {}/waypoints.csv, fill_gaps.json, coverage.png{}{}{}\n", out, view3d_listed(out),
             plan_out.empty() ? "" : ", ", plan_out);
}

// The flyable space of the candidates for the reachability test: from their lowest height over
// the surface, out to the slant range of a cone footprint's edge from their highest (at most
// --max-range), within 75° of a sample's normal (at most --max-incidence).
coverage::ReachabilityOptions fill_reach(const FillGapsOptions& o) {
  coverage::ReachabilityOptions r;
  const auto& c = o.candidates;
  const double top = c.heights_m.empty() ? c.zmax_m : *std::max_element(c.heights_m.begin(), c.heights_m.end());
  r.zmin_m = c.zmin_m;
  r.dmax_m = std::min(top / std::cos(0.5 * o.visibility.cone.fov_deg * M_PI / 180.0), o.visibility.max_range_m);
  r.max_incidence_deg = std::min(r.max_incidence_deg, o.visibility.max_incidence_deg);
  r.validate();
  return r;
}

// The candidates' parameters, checked and bound to the run's budget before anything is loaded.
plan::VantageSetParams checked_fill_params(FillGapsOptions& o, const Run& run) {
  o.visibility.budget = run.budget;
  o.plan.validate();
  camera::AttitudeOverrides unused;  // fill-gaps poses the plan's cameras as the plan states them
  o.camera.apply(o.visibility, unused);
  o.visibility.validate();
  validate_recon_fill(o);
  auto params = o.candidates.vantage_set_params(o.visibility.cone.fov_deg);
  params.cover.budget = run.budget;
  return params;
}

CommandOutcome fill_site(const FillGapsOptions& o, Run& run, const plan::VantageSetParams& params, const site::Site& site) {
  if (o.objective == "reconstructability") return fill_site_recon(o, run, params, site);
  const site::LoadedPlan plan = site::load_plan(o.plan, site);
  const coverage::Target target = coverage::build_site_target(site);
  const coverage::VisibilityKernel kernel(site.scene, target, o.visibility);
  const coverage::ReachabilityOptions reach = fill_reach(o);
  const plan::FillGapsResult r = plan::plan_fill_gaps(kernel, site.scene, site.area, plan.positions(), params, o.closed, &reach);
  const coverage::CoverageResult audit = kernel.accumulate(r.route);
  const coverage::CoverageMetrics m = coverage::compute_metrics(target, audit);
  const double coverage = m.coverage;
  const auto record = report::write_fill_gaps_files(
      run.out, {&site, &target, &o.visibility, &plan, &r, &audit, coverage, params.cover.target_fraction, o.closed, run.started,
                o.run.write_view3d(o.batch_row)});
  run.commit();
  if (!o.batch_row)
    print_filled(record, r, o.run.out,
                 plan.plan ? (std::filesystem::path(o.run.out) / std::filesystem::path(plan.source).filename()).string() : "");
  CommandOutcome out;
  out.coverage = m.coverage, out.covered_area_m2 = m.covered_area_m2, out.holes = m.hole_count;
  out.gsd_p95_cm = m.covered_samples > 0 ? m.gsd_p95_cm : std::numeric_limits<double>::quiet_NaN();
  return out;
}

void run_fill_gaps(const FillGapsOptions& in) {
  FillGapsOptions o = in;
  Run run(o.run);
  const plan::VantageSetParams params = checked_fill_params(o, run);
  o.site.budget = run.budget;
  const site::Site site = site::load_site(o.site);
  print_site(site, o.run.quiet);
  fill_site(o, run, params, site);
}

}  // namespace

CommandOutcome run_fill_gaps_on(const FillGapsOptions& in, const site::Site& site) {
  FillGapsOptions o = in;
  Run run(o.run);
  const plan::VantageSetParams params = checked_fill_params(o, run);
  return fill_site(o, run, params, site);
}

void add_fill_gaps_options(CLI::App* sub, FillGapsOptions& o, bool site_options) {
  if (site_options) add_site_options(sub, o.site);
  add_plan_options(sub, o.plan);
  add_camera_options(sub, o.visibility);
  add_candidate_options(sub, o.candidates);
  add_run_options(sub, o.run, "Output directory (waypoints.csv, fill_gaps.json, coverage.png, the plan)");
  sub->add_flag("--closed", o.closed, "The route returns to its first waypoint (insertion cost counts that leg)");
  sub->add_option("--objective", o.objective,
                  "coverage (cover the samples the plan misses, default) or reconstructability (add cameras until q >= "
                  "--recon-target on --target-coverage of the area)")
      ->check(CLI::IsMember({"coverage", "reconstructability"}));
  sub->add_option("--pitch-candidates", o.pitch_candidates_deg,
                  "Reconstructability: candidate camera angles off nadir, degrees in [0, 90) (default 0; oblique ones need "
                  "--camera frustum and are tried facing N, E, S, W)")
      ->delimiter(',');
  sub->add_option("--recon-dmax", o.recon_dmax_m,
                  "Reconstructability: range beyond which a view does not count, metres (default: twice the median camera "
                  "height over the surface, along the optical axis)");
  sub->add_option("--recon-target", o.recon_target, "Reconstructability: q a sample needs to count as reconstructed (default 1)");
  sub->add_option("--camera", o.camera.model,
                  "Camera model: cone (the paper's downward cone, default) or frustum (a real sensor)")
      ->check(CLI::IsMember({"cone", "frustum"}));
  sub->add_option("--camera-preset", o.camera.preset, "Frustum camera from the presets table (implies --camera frustum)");
}

namespace {

void setup_waypoints(CLI::App& parent) {
  auto o = std::make_shared<WaypointsOptions>();
  auto* sub = parent.add_subcommand("waypoints", "Generate waypoints that cover an area, then audit them");
  add_site_options(sub, o->site);
  add_camera_options(sub, o->visibility);
  add_candidate_options(sub, o->params.candidates);
  auto& p = o->params;
  sub->add_option("--method", p.method, "lattice (Section 2), art-gallery (Algorithm 1) or greedy (vantage sets; default)")
      ->check(CLI::IsMember(plan::waypoint_generator_names()));
  add_run_options(sub, o->run, "Output directory (waypoints.csv, waypoints.json, coverage.png)");
  add_out_plan_options(sub, o->out_plan, o->plan_format, "Also write a flight plan (.plan .waypoints .kml .kmz .csv)");
  sub->add_option("--altitude", p.altitude_m, "Lattice: height above the highest surface, metres (default --zmax)");
  sub->add_option("--z-step", p.z_step_m, "Lattice: sweep the height down in these steps while the count holds (0 = off)");
  sub->add_option("--relief-c", p.relief_c_m,
                  "Art-gallery: c of Algorithm 1, relief allowed over the even ground, metres (default 0.2, Table 4)");
  sub->add_option("--lattice-trials", p.lattice_trials, "Lattice: random (λ, x0, y0) trials per polygon (default 256)");
  sub->add_option("--seed", p.seed, "Random seed of the lattice search and the altitude optimizer (default 1)");
  sub->add_flag("--optimize-altitudes", p.optimize_altitudes,
                "Then lower each waypoint's altitude with the altitude optimizer, keeping the coverage reached");
  sub->add_option("--optimize-seconds", p.optimize_seconds, "Time budget of --optimize-altitudes, seconds (default 30)");
  sub->callback([o] { run_waypoints(*o); });
}

void setup_fill_gaps(CLI::App& parent) {
  auto o = std::make_shared<FillGapsOptions>();
  auto* sub = parent.add_subcommand("fill-gaps", "Add the fewest waypoints that bring an existing plan to a target coverage");
  add_fill_gaps_options(sub, *o);
  sub->callback([o] { run_fill_gaps(*o); });
}

}  // namespace

void setup_plan(CLI::App& app) {
  auto* plan = app.add_subcommand(
      "plan",
      "Plan waypoints that cover an area, fill the gaps of a plan, or fly them: tour (fixed-wing), trajectory (multirotor)");
  plan->require_subcommand(1);
  setup_waypoints(*plan);
  setup_fill_gaps(*plan);
  setup_tour(*plan);
  setup_trajectory(*plan);
  setup_plan_methods(*plan);
}

}  // namespace vantage::cli
