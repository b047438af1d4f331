// vantage plan trajectory: the smooth, timed 3D trajectory a multirotor flies through a plan's
// waypoints (paper Sec. 3.2.2: SOM order, Bézier curves, LIO), or a baseline of the paper's
// comparison, checked for clearance along the whole curve and audited as video.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "commands.hpp"
#include "options.hpp"
#include "sight_options.hpp"
#include "vantage/core/budget.hpp"
#include "vantage/core/error.hpp"
#include "vantage/coverage/audit.hpp"
#include "vantage/coverage/sampling.hpp"
#include "vantage/plan/compare.hpp"
#include "vantage/plan/fleet/fleet_plans.hpp"
#include "vantage/plan/flown_path.hpp"
#include "vantage/plan/trajectory/plan_trajectory.hpp"
#include "vantage/report/fleet_files.hpp"
#include "vantage/report/text.hpp"
#include "vantage/report/tour_files.hpp"
#include "vantage/report/trajectory_files.hpp"

namespace vantage::cli {
namespace {

namespace tj = plan::trajectory;
namespace fleet = plan::fleet;

struct TrajectoryOptions {
  site::SiteInputs site;
  site::PlanInputs plan;
  coverage::VisibilityOptions visibility;
  tj::TrajectoryParams params;
  RunOptions run;
  bool paper_limits = false;
  bool compare = false;
  double along_track_m = 5.0;
  double plan_step_m = 5.0;
  int uavs = 1;
  FleetOptions fleet;
  std::string out_plan;
  std::string plan_format;
  SightOptions sight;  ///< --pilot, --gcs, --rth-altitude … along the flown curves
};

void print_trajectory(const report::TrajectoryRecord& r, const TrajectoryOptions& o) {
  if (!r.auto_summary.empty()) fmt::print("{}\n", r.auto_summary);
  if (r.fleet == "partition") {
    fmt::print(
        "{} trajectories of {} UAVs through {} waypoints{}: every waypoint visited and every UAV back in {:.1f} s "
        "(UAV {}, the slowest), {:.1f} m in all\n",
        r.method, r.uavs, r.count, r.periodic ? " (periodic loops)" : " (closed, from rest to rest)", r.time_s, r.slowest_uav,
        r.length_m);
    for (const auto& a : r.aircraft)
      fmt::print("  UAV {}: {} waypoints, {:.1f} m in {:.1f} s{}\n", a.uav, a.count, a.length_m, a.time_s,
                 a.coverage ? fmt::format(", coverage of its own path {:.2f} %", 100.0 * *a.coverage) : "");
  } else {
    fmt::print(
        "{} trajectory through {} waypoints{}: {:.1f} m in {:.1f} s (mean {:.2f} m/s, max {:.2f} m/s), {} sharp turns; "
        "{:.2f} s to plan\n",
        r.method, r.count, r.periodic ? " (periodic loop)" : " (closed, from rest to rest)", r.length_m, r.time_s,
        r.mean_speed_mps, r.max_speed_mps, r.sharp_turns, r.seconds);
    if (r.fleet == "spaced")
      fmt::print("  {} UAVs on this loop, {:.1f} s apart\n", r.uavs, r.uavs > 0 ? r.time_s / double(r.uavs) : 0.0);
  }
  const bool capped = r.min_clearance_m >= std::max(tj::kClearanceSearchRadiusM, 2.0 * r.clearance_m) - 1e-9;
  fmt::print("clearance: {} {:.2f} m along the whole curve (required {:g} m){}\n", capped ? "at least" : "least",
             r.min_clearance_m, r.clearance_m, r.vias > 0 ? fmt::format(", {} via point(s) inserted", r.vias) : "");
  for (const auto& v : r.clearance_violations)
    warn(fmt::format("curve {} {} at ({:.1f}, {:.1f}, {:.1f}), closer than --clearance {:g}{}", v.curve + 1,
                     v.intersects ? "passes through a surface" : fmt::format("passes {:.2f} m from a surface", v.min_clearance_m),
                     v.at.x(), v.at.y(), v.at.z(), r.clearance_m,
                     v.waypoint_too_close ? " (a waypoint at its end is itself that close: move it)" : ""));
  if (r.coverage)
    fmt::print("coverage of {}: {:.2f} % ({} of {}), {} cameras every {:g} m\n", r.coverage_of, 100.0 * *r.coverage,
               report::area_text(*r.covered_area_m2), report::area_text(*r.target_area_m2), r.cameras, *r.along_track_m);
  if (!r.comparison.empty()) fmt::print("\n{}\n", report::trajectory_comparison_markdown(r.comparison));
  std::string plans = o.out_plan;
  if (o.uavs > 1 && !o.out_plan.empty())
    plans = report::aircraft_plan_path(o.out_plan, 1, std::size_t(o.uavs)) + " … " +
            report::aircraft_plan_path(o.out_plan, std::size_t(o.uavs), std::size_t(o.uavs));
  fmt::print("wrote {}/trajectory.json, trajectory.csv, trajectory.png{}{}{}{}\n", o.run.out,
             r.comparison.empty() ? "" : ", compare.csv, compare.md", view3d_listed(o.run.out), plans.empty() ? "" : ", ", plans);
}

// Options checked against each other before anything is loaded.
void validate(TrajectoryOptions& o) {
  o.fleet.validate(o.uavs);
  o.sight.validate();
  const fleet::FleetMode mode = o.fleet.mode();
  if (o.uavs > 1 && mode == fleet::FleetMode::kPartition && o.params.method == "tos")
    throw_usage_error("--fleet partition needs a method through the given waypoints (som, 3daa, ea), not tos");
  // Aircraft spaced on one loop never stop: the periodic profile of --loop.
  if (o.uavs > 1 && mode == fleet::FleetMode::kSpaced) o.params.periodic = true;
  if (o.paper_limits) o.params.limits = tj::VehicleLimits::paper();
  o.params.fov_deg = o.visibility.cone.fov_deg;
  o.params.validate();
  o.plan.validate();
  o.visibility.validate();
  if (!(o.along_track_m > 0.0) || !std::isfinite(o.along_track_m))
    throw_usage_error("--along-track must be a positive number of metres");
  if (!(o.plan_step_m > 0.0) || !std::isfinite(o.plan_step_m))
    throw_usage_error("--plan-step must be a positive number of metres");
}

// The chosen method's trajectory and its audit (a camera every --along-track metres of the
// flown curve) and, with --compare or auto, every method's row. Auto runs the methods in
// auto_method_order until the --max-seconds budget is spent and keeps choose_fastest's.
struct PlannedMethods {
  tj::Trajectory chosen;
  coverage::Audit audit;
  std::vector<report::TrajectoryComparisonRow> comparison;
  std::string auto_summary;
};

std::string auto_summary(const std::vector<report::TrajectoryComparisonRow>& rows, const tj::AutoChoice& c) {
  const auto& w = rows[c.winner];
  std::string s = fmt::format("auto: {} won, {:.1f} s", w.method, w.time_s);
  if (c.runner_up) {
    const auto& r = rows[*c.runner_up];
    s += fmt::format(", {:.1f} s ({:.1f} %) faster than {}, the next fastest", r.time_s - w.time_s,
                     100.0 * (r.time_s - w.time_s) / r.time_s, r.method);
  } else {
    s += rows.size() > 1 ? ", the only method with its coverage and clearance" : ", the only method run";
  }
  for (std::size_t k : c.excluded) s += fmt::format("; {} ({:.1f} s) left out: {}", rows[k].method, rows[k].time_s, rows[k].note);
  return s;
}

// The planning problem of every method: the site, the waypoints and the trajectory options.
plan::PlannerProblem trajectory_problem(const TrajectoryOptions& o, const site::Site& site, const std::vector<Vec3>& waypoints) {
  plan::PlannerProblem problem;
  problem.site = &site;
  problem.waypoints = waypoints;
  problem.trajectory_options = o.params;
  problem.along_track_m = o.along_track_m;
  return problem;
}

// The aircraft's trajectories and the waypoints each visits, of a fleet result.
fleet::FleetTrajectories trajectories_of(const plan::FleetResult& f) {
  fleet::FleetTrajectories out;
  for (const auto& a : f.aircraft) out.aircraft.push_back(*a.trajectory);
  out.orders = f.orders;
  return out;
}

PlannedMethods plan_methods(const TrajectoryOptions& o, const site::Site& site, const coverage::Target& target,
                            const std::vector<Vec3>& waypoints, const coverage::AuditSettings& settings) {
  PlannedMethods out;
  const bool automatic = o.params.method == "auto";
  std::vector<std::string> methods{o.params.method};
  if (automatic) methods = tj::auto_method_order();
  // Separate loops through shares of the given waypoints: tos flies its own lattice instead.
  if (automatic && o.uavs > 1 && o.fleet.mode() == fleet::FleetMode::kPartition)
    methods.erase(std::remove(methods.begin(), methods.end(), "tos"), methods.end());
  if (o.compare) methods = tj::trajectory_method_names();
  std::vector<tj::Trajectory> planned;
  std::vector<coverage::Audit> audits;
  plan::CompareOptions each;
  each.stop_when_spent = automatic;  // --max-seconds: auto keeps what it has planned (at least one method)
  each.on_result = [&](const plan::FleetResult& f) {
    planned.push_back(*f.aircraft[0].trajectory);
    audits.push_back(
        coverage::audit_plan(site.scene, target, report::sampled_positions(planned.back().profile, o.along_track_m), settings));
    out.comparison.push_back(report::trajectory_comparison_row(planned.back(), &audits.back()));
    if ((o.compare || automatic) && !o.run.quiet)
      fmt::print("{}: {:.1f} s in {:.2f} s\n", f.method, planned.back().profile.time_s, planned.back().seconds);
  };
  const std::vector<std::string> skipped =
      plan::compare(trajectory_problem(o, site, waypoints), methods, o.params.budget, each).skipped;
  methods.erase(std::remove_if(methods.begin(), methods.end(),
                               [&](const std::string& m) { return std::count(skipped.begin(), skipped.end(), m) > 0; }),
                methods.end());
  std::size_t chosen = 0;
  if (automatic) {
    std::vector<tj::MethodOutcome> outcomes;
    for (const auto& r : out.comparison) outcomes.push_back({r.method, r.time_s, r.coverage, r.clearance_violations});
    const tj::AutoChoice c = tj::choose_fastest(outcomes);
    chosen = c.winner;
    for (std::size_t k : c.excluded) {
      const auto& r = out.comparison[k];
      const auto& w = out.comparison[c.winner];
      if (r.clearance_violations > w.clearance_violations)
        out.comparison[k].note =
            fmt::format("{} clearance violation(s), {} has {}", r.clearance_violations, w.method, w.clearance_violations);
      else
        out.comparison[k].note = fmt::format("coverage {:.2f} %, below the {:.2f} % flown through the given waypoints",
                                             100.0 * r.coverage.value_or(0.0), 100.0 * w.coverage.value_or(0.0));
    }
    out.auto_summary = auto_summary(out.comparison, c);
    if (!skipped.empty()) {
      std::string list;
      for (const auto& m : skipped) list += (list.empty() ? "" : ", ") + m;
      out.auto_summary += "; not run (--max-seconds spent): " + list;
    }
  } else {
    for (std::size_t k = 0; k < methods.size(); ++k)
      if (methods[k] == o.params.method) chosen = k;
  }
  for (auto& r : out.comparison) {
    r.chosen = &r == &out.comparison[chosen];
    r.behind_s = r.time_s - out.comparison[chosen].time_s;
  }
  if (!o.compare && !automatic) out.comparison.clear();  // one method: no comparison
  out.chosen = std::move(planned[chosen]);
  out.audit = std::move(audits[chosen]);
  return out;
}

// Persistent surveillance of the fleet's loops: fleet.json, revisit.png and revisit.tif.
report::FleetRecord trajectory_fleet(const TrajectoryOptions& o, Run& run, const site::Site& site, const coverage::Target& target,
                                     const std::vector<Vec3>& waypoints, const fleet::FleetTrajectories& planned,
                                     coverage::RevisitResult* revisit) {
  std::vector<double> lengths;
  plan::PlannerStatus status = plan::PlannerStatus::kComplete;
  for (const auto& t : planned.aircraft) lengths.push_back(t.profile.length_m), status = plan::worse(status, t.status);
  const auto routes = fleet::trajectory_fleet_routes(planned.aircraft, o.along_track_m, o.fleet.mode());
  return write_fleet_evaluation(
      run.out, site, target, o.visibility, o.fleet, routes, planned.orders, lengths,
      [&](int k, fleet::FleetMode m) -> std::optional<std::vector<coverage::TimedRoute>> {
        if (m == fleet::FleetMode::kPartition && (o.params.method == "tos" || std::size_t(2 * k) > waypoints.size()))
          return std::nullopt;
        plan::PlannerProblem problem = trajectory_problem(o, site, waypoints);
        if (m == fleet::FleetMode::kSpaced && k > 1) problem.trajectory_options.periodic = true;
        const plan::FleetResult f = plan::solve_fleet(problem, o.params.method, {k, m}, o.params.budget);
        return fleet::trajectory_fleet_routes(trajectories_of(f).aircraft, o.along_track_m, m);
      },
      status, revisit);
}

// Each aircraft's own coverage; several loops: `audit` becomes that of what the whole fleet flies (the union).
std::vector<std::optional<double>> fleet_coverage(const TrajectoryOptions& o, const site::Site& site,
                                                  const coverage::Target& target, const fleet::FleetTrajectories& planned,
                                                  const coverage::AuditSettings& settings, fleet::FleetMode mode,
                                                  coverage::Audit& audit) {
  if (!(o.uavs > 1 && mode == fleet::FleetMode::kPartition))
    return std::vector<std::optional<double>>(std::size_t(o.uavs), audit.metrics.coverage);
  std::vector<std::optional<double>> own;
  std::vector<std::vector<Vec3>> flown;
  for (const auto& t : planned.aircraft) {
    flown.push_back(report::sampled_positions(t.profile, o.along_track_m));
    own.push_back(coverage::audit_plan(site.scene, target, flown.back(), settings).metrics.coverage);
  }
  audit = coverage::audit_routes(site.scene, target, flown, settings);
  return own;
}

// The run's files: the first aircraft's trajectory files with the fleet's rows, then the other
// aircraft's plans (NAME-uav2.EXT …, as plan tour names them).
report::TrajectoryRecord write_trajectory_run(const TrajectoryOptions& o, Run& run, const site::Site& site,
                                              const coverage::Target& target, PlannedMethods& chosen,
                                              const fleet::FleetTrajectories& planned, fleet::FleetMode mode,
                                              const std::optional<io::PlanFormat>& format, const std::string& requested,
                                              const std::vector<std::optional<double>>& own_coverage, const SightResults& sight,
                                              const std::vector<coverage::FlownPath>& flown,
                                              const coverage::RevisitResult* revisit) {
  const std::string first_plan = report::aircraft_plan_path(o.out_plan, 1, std::size_t(o.uavs));
  std::vector<const tj::Trajectory*> others;  // partition: the other loops, drawn with the first
  if (mode == fleet::FleetMode::kPartition)
    for (std::size_t k = 1; k < planned.aircraft.size(); ++k) others.push_back(&planned.aircraft[k]);
  report::TrajectoryFiles files{&site,
                                &target,
                                &o.params,
                                &chosen.chosen,
                                others,
                                &chosen.audit,
                                o.along_track_m,
                                chosen.comparison,
                                first_plan,
                                format,
                                o.plan_step_m,
                                run.started,
                                1,
                                false,
                                {},
                                {},
                                {},
                                {},
                                &o.visibility};
  files.uavs = std::size_t(o.uavs);
  files.spaced = mode == fleet::FleetMode::kSpaced;
  files.orders = planned.orders;
  files.aircraft_coverage = own_coverage;
  files.requested_method = requested;
  files.auto_summary = chosen.auto_summary;
  files.line_of_sight = sight.los ? &*sight.los : nullptr;
  files.rth = sight.rth ? &*sight.rth : nullptr;
  files.flown_paths = flown.empty() ? nullptr : &flown;
  files.view3d = o.run.write_view3d();
  files.revisit = revisit;
  const auto record = report::write_trajectory_files(run.out, files);
  if (format)
    for (std::size_t k = 1; k < planned.aircraft.size(); ++k)
      site::write_plan_staged(run.out, report::aircraft_plan_path(o.out_plan, k + 1, planned.aircraft.size()), *format,
                              site::waypoints_at(report::sampled_positions(planned.aircraft[k].profile, o.plan_step_m)), nullptr,
                              site);
  return record;
}

// Line of sight and return to home along the curves flown (spaced aircraft fly one loop).
SightResults trajectory_sight(const TrajectoryOptions& o, const site::Site& site, const site::LoadedPlan& plan,
                              const fleet::FleetTrajectories& planned, fleet::FleetMode mode, const coverage::Target& target,
                              std::vector<coverage::FlownPath>& flown) {
  if (!o.sight.any_observer() && !o.sight.rth_altitude_m) return {};
  for (const auto& t : planned.aircraft) {
    if (mode == fleet::FleetMode::kSpaced && !flown.empty()) break;
    flown.push_back(plan::trajectory_flown_path(t));
  }
  return run_path_sight(o.sight, site, plan, o.plan.home, flown, o.params.clearance_m, o.run.quiet, "trajectory.json", &target);
}

void run_trajectory(const TrajectoryOptions& in) {
  TrajectoryOptions o = in;
  validate(o);
  const fleet::FleetMode mode = o.fleet.mode();
  Run run(o.run);
  o.site.budget = o.visibility.budget = o.params.budget = run.budget;
  const site::Site site = site::load_site(o.site);
  const auto format = site::out_plan_format(o.out_plan, o.plan_format, site, site::input_plan_format(o.plan));
  print_site(site, o.run.quiet);
  const site::LoadedPlan plan = site::load_plan(o.plan, site);
  const std::vector<Vec3> waypoints = plan.positions();
  if (o.uavs > 1 && mode == fleet::FleetMode::kPartition && std::size_t(o.uavs) * 2 > waypoints.size())
    throw_usage_error(fmt::format("--uavs {} with --fleet partition needs at least {} waypoints (the plan has {})", o.uavs,
                                  2 * o.uavs, waypoints.size()));
  const coverage::Target target = coverage::build_site_target(site);
  print_target(target, site, o.run.quiet);
  coverage::AuditSettings settings;
  settings.visibility = o.visibility;
  settings.clearance_m = o.params.clearance_m;
  PlannedMethods chosen = plan_methods(o, site, target, waypoints, settings);
  const std::string requested = o.params.method;
  o.params.method = chosen.chosen.method;  // auto: the fleet flies the winner's method
  const plan::FleetResult solved =
      plan::solve_fleet(trajectory_problem(o, site, waypoints), o.params.method, {o.uavs, mode}, o.params.budget, &chosen.chosen);
  const std::vector<std::string>& fleet_notes = solved.notes;
  const fleet::FleetTrajectories planned = trajectories_of(solved);
  chosen.chosen = planned.aircraft[0];
  const std::vector<std::optional<double>> own_coverage = fleet_coverage(o, site, target, planned, settings, mode, chosen.audit);
  std::vector<coverage::FlownPath> flown;
  const SightResults sight = trajectory_sight(o, site, plan, planned, mode, target, flown);
  coverage::RevisitResult revisit;
  const report::FleetRecord fleet_rec = trajectory_fleet(o, run, site, target, waypoints, planned, &revisit);
  const report::TrajectoryRecord record =
      write_trajectory_run(o, run, site, target, chosen, planned, mode, format, requested, own_coverage, sight, flown, &revisit);
  run.commit();
  for (const auto& n : fleet_notes) warn(n);
  print_trajectory(record, o);
  print_fleet(fleet_rec, o.run.out);
}

}  // namespace

void setup_trajectory(CLI::App& plan) {
  auto o = std::make_shared<TrajectoryOptions>();
  auto* sub =
      plan.add_subcommand("trajectory", "Plan the smooth timed 3D trajectory a multirotor flies through a plan's waypoints");
  add_site_options(sub, o->site);
  add_plan_options(sub, o->plan);
  add_camera_options(sub, o->visibility);
  auto& p = o->params;
  sub->add_option("--method", p.method,
                  "auto (default: every method, the fastest whose coverage is not lower), som (Algorithm 2: SOM order, "
                  "Bezier curves, LIO), tos (one altitude, occlusion-unaware), 3daa (3D alternating), ea (evolutionary)");
  sub->add_flag("--compare", o->compare, "Run every method on the same waypoints and write compare.csv / compare.md");
  sub->add_option("--delta", p.delta_m, "som: pass each waypoint (but the first) within this many metres (default 0)");
  sub->add_option("--seed", p.seed, "Seed of the SOM and the EA (default 1)");
  sub->add_option("--v-hor", p.limits.v_hor, "Largest horizontal speed, m/s (default 10)");
  sub->add_option("--v-ver", p.limits.v_ver, "Largest vertical speed, m/s (default 3)");
  sub->add_option("--a-hor", p.limits.a_hor, "Largest horizontal acceleration, m/s2 (default 3)");
  sub->add_option("--a-ver", p.limits.a_ver, "Largest vertical acceleration, m/s2 (default 2)");
  sub->add_flag("--paper-limits", o->paper_limits, "The paper's Table 4 limits (1.2 m/s, 0.5 m/s, 1.2 m/s2, 0.5 m/s2)");
  sub->add_flag("--loop", p.periodic, "Persistent surveillance: fly the loop without stopping at the first waypoint");
  sub->add_option("--clearance", p.clearance_m, "Least distance to any surface along the whole curve, metres (default 5)");
  sub->add_option("--ds", p.ds_m, "Arc-length step of the speed profile, metres (default 0.25)");
  sub->add_option("--lio-sweeps", p.lio.sweeps, "som, tos: LIO passes over the joints (default 3)");
  sub->add_option("--tos-altitude", p.tos_altitude_m, "tos: its one altitude, metres (default: the waypoints' mean z)");
  sub->add_option("--ea-population", p.ea_population, "ea: population (default 40)");
  sub->add_option("--ea-generations", p.ea_generations, "ea: generations (default 80)");
  sub->add_option("--uavs", o->uavs,
                  "Aircraft (default 1): --fleet partition (default) splits the waypoints into K loops balanced by time; "
                  "--fleet spaced flies K on one periodic loop, period/K apart");
  add_fleet_options(sub, o->fleet);
  sub->add_option("--along-track", o->along_track_m, "Coverage of the flown path: a camera every STEP metres (default 5)");
  add_sight_options(sub, o->sight);
  add_run_options(sub, o->run, "Output directory (trajectory.json, trajectory.csv, trajectory.png)");
  add_out_plan_options(sub, o->out_plan, o->plan_format, "Also write the curve as a plan: a waypoint every --plan-step metres");
  sub->add_option("--plan-step", o->plan_step_m, "--out-plan: a waypoint every this many metres of the curve (default 5)");
  sub->callback([o] { run_trajectory(*o); });
}

}  // namespace vantage::cli
