// vantage plan tour: the tour a fixed-wing aircraft flies through a plan's waypoints (Dubins
// legs at its turning radius, paper Sec. 2.2.2), by one method or all of them (--compare), and
// the coverage of the path it really flies.
#include <fmt/core.h>

#include <memory>

#include "commands.hpp"
#include "options.hpp"
#include "sight_options.hpp"
#include "vantage/core/error.hpp"
#include "vantage/coverage/audit.hpp"
#include "vantage/coverage/sampling.hpp"
#include "vantage/io/georeference.hpp"
#include "vantage/plan/compare.hpp"
#include "vantage/plan/fleet/fleet_plans.hpp"
#include "vantage/plan/flown_path.hpp"
#include "vantage/plan/tour/plan_tour.hpp"
#include "vantage/report/fleet_files.hpp"
#include "vantage/report/text.hpp"
#include "vantage/report/tour_files.hpp"

namespace vantage::cli {
namespace {

namespace tour = plan::tour;
namespace fleet = plan::fleet;

struct TourOptions {
  site::SiteInputs site;
  site::PlanInputs plan;
  coverage::VisibilityOptions visibility;
  tour::TourParams params;
  RunOptions run;
  std::string vehicle = "fixed-wing";
  double speed_mps = 20.0;
  double step_m = 5.0;
  double along_track_m = 10.0;
  double clearance_m = 5.0;
  int uavs = 1;
  FleetOptions fleet;
  bool open = false;
  bool compare = false;
  std::string out_plan;
  std::string plan_format;
  SightOptions sight;  ///< --pilot, --gcs, --rth-altitude … along the flown path

  void validate() const {
    params.validate();
    sight.validate();
    if (uavs < 1) throw_usage_error("--uavs must be at least 1");
    if (uavs > 1 && open) throw_usage_error("--uavs with --open: several aircraft fly closed loops");
    fleet.validate(uavs);
    if (open && fleet.any()) throw_usage_error("--horizon, --revisit and --max-uavs need a closed loop (not --open)");
    if (!(speed_mps > 0.0) || !std::isfinite(speed_mps)) throw_usage_error("--speed must be a positive number of m/s");
    if (!(step_m > 0.0) || !std::isfinite(step_m)) throw_usage_error("--step must be a positive number of metres");
    coverage::AuditSettings a;
    a.along_track_m = along_track_m;
    a.clearance_m = clearance_m;
    a.validate();
  }
};

std::vector<std::string> delta_warnings(const TourOptions& o) {
  if (o.params.delta_m <= 0.0) return {};
  std::vector<std::string> w;
  auto note = [&](const std::string& m) {
    if (m != "dp" && m != "csa" && (o.compare || m == o.params.method))
      w.push_back("--delta applies to the dp and csa methods; " + m + " passes each waypoint exactly");
  };
  for (const auto& m : tour::tour_method_names()) note(m);
  return w;
}

void print_tour(const report::TourRecord& r, const TourOptions& o) {
  const std::string fleet = r.uavs > 1 ? fmt::format(" by {} UAVs", r.uavs) : "";
  fmt::print(
      "{} tour{} through {} waypoints ({}): {:.1f} m, {:.1f} s at {:g} m/s; {:.1f} m straight, {:.1f} m of turns, "
      "{} sharp turns; ETSP {:.1f} m; {:.3f} s to plan\n",
      r.method, fleet, r.count, r.closed ? "closed" : "open", r.length_m, r.flight_time_s, r.speed_mps, r.straight_m, r.arc_m,
      r.sharp_turns, r.etsp_length_m, r.seconds);
  if (r.uavs > 1)
    for (const auto& a : r.aircraft)
      fmt::print("  UAV {}: {} waypoints, {:.1f} m, {:.1f} s, {} sharp turns{}{}\n", a.uav, a.count, a.length_m, a.flight_time_s,
                 a.sharp_turns, a.flight_time_s == r.flight_time_s ? " (the slowest: the fleet's time)" : "",
                 a.coverage && o.fleet.mode() != fleet::FleetMode::kSpaced
                     ? fmt::format(", coverage of its own path {:.2f} %", 100.0 * *a.coverage)
                     : "");
  if (r.coverage)
    fmt::print("coverage of {}: {:.2f} % ({} of {}), {} cameras every {:g} m\n", r.coverage_of, 100.0 * *r.coverage,
               report::area_text(*r.covered_area_m2), report::area_text(*r.target_area_m2), r.cameras, *r.along_track_m);
  if (r.unsafe_legs > 0)
    warn(
        fmt::format("{} piece(s) of the flown path closer than {:g} m to a surface or through it", r.unsafe_legs, o.clearance_m));
  if (!r.comparison.empty()) fmt::print("\n{}\n", report::comparison_markdown(r.comparison));
  std::string plans = o.out_plan;
  if (r.uavs > 1 && !o.out_plan.empty())
    plans = report::aircraft_plan_path(o.out_plan, 1, r.uavs) + " … " + report::aircraft_plan_path(o.out_plan, r.uavs, r.uavs);
  fmt::print("wrote {}/tour.json, tour.csv, tour.png{}{}{}{}\n", o.run.out,
             r.comparison.empty() ? "" : ", compare.csv, compare.md", view3d_listed(o.run.out), plans.empty() ? "" : ", ", plans);
}

// The clusters of csa and of a fleet: the area's disjoint polygons, when it has several.
std::vector<int> polygon_clusters(const site::Site& site, const std::vector<Vec2>& xy) {
  std::vector<int> labels;
  if (site.area.polygons.size() < 2) return labels;
  for (const Vec2& p : xy) labels.push_back(site.area.polygon_of(p));
  return labels;
}

// The planning problem of every method: the waypoints and the tour options.
plan::PlannerProblem tour_problem(const TourOptions& o, const std::vector<Vec3>& waypoints) {
  plan::PlannerProblem problem;
  problem.waypoints = waypoints;
  problem.tour_options = o.params;
  return problem;
}

// The aircraft's tours of a fleet result.
std::vector<tour::PlannedTour> tours_of(const plan::FleetResult& f) {
  std::vector<tour::PlannedTour> tours;
  for (const auto& a : f.aircraft) tours.push_back(*a.tour);
  return tours;
}

// The chosen method's aircraft and, with --compare, every method's row (each planned the same way).
struct PlannedMethods {
  std::vector<tour::PlannedTour> aircraft;
  std::vector<report::TourComparisonRow> comparison;
};

PlannedMethods plan_methods(const TourOptions& o, const plan::PlannerProblem& problem) {
  PlannedMethods out;
  plan::CompareOptions c;
  c.fleet = {o.uavs, o.fleet.mode()};
  c.on_result = [&](const plan::FleetResult& f) {
    std::vector<tour::PlannedTour> tours = tours_of(f);
    if (o.compare) {
      out.comparison.push_back(report::comparison_row(tours, o.speed_mps));
      if (!o.run.quiet)
        fmt::print("{}: {:.1f} m in {:.3f} s\n", f.method, out.comparison.back().length_m, out.comparison.back().seconds);
    }
    if (f.method == o.params.method) out.aircraft = std::move(tours);
  };
  plan::compare(problem, o.compare ? tour::tour_method_names() : std::vector<std::string>{o.params.method}, o.params.budget, c);
  return out;
}

// The coverage of the paths the aircraft fly (spaced ones fly one path: audited once). The
// audit follows the arcs by 15° chords (at most 0.9 % of ρ off the path): cameras every
// --along-track metres along them, and a few long legs for the clearance check instead of one
// per --step.
coverage::Audit audit_flown(const TourOptions& o, const site::Site& site, const coverage::Target& target,
                            const std::vector<tour::PlannedTour>& aircraft, const std::vector<double>& z) {
  std::vector<std::vector<Vec3>> flown;
  for (const auto& a : aircraft) {
    if (o.fleet.mode() == fleet::FleetMode::kSpaced && !flown.empty()) break;
    flown.emplace_back();
    for (const auto& p : tour::flyable_points(a.tour, z)) flown.back().push_back(p.position);
  }
  coverage::AuditSettings settings;
  settings.visibility = o.visibility;
  settings.along_track_m = o.along_track_m;
  settings.clearance_m = o.clearance_m;
  std::atomic<int> shown{-1};
  const auto progress = progress_printer(o.run.quiet, shown);
  coverage::Audit audit = coverage::audit_routes(site.scene, target, flown, settings, progress);
  end_progress(progress);
  return audit;
}

// Persistent surveillance: the loops flown again and again, cameras every --along-track metres;
// fleet.json, revisit.png and revisit.tif.
report::FleetRecord tour_fleet(const TourOptions& o, Run& run, const site::Site& site, const coverage::Target& target,
                               const std::vector<tour::PlannedTour>& aircraft, const plan::PlannerProblem& problem,
                               const std::vector<double>& z, coverage::RevisitResult* revisit) {
  std::vector<std::vector<std::size_t>> orders;
  std::vector<double> lengths;
  plan::PlannerStatus status = plan::PlannerStatus::kComplete;
  for (const auto& a : aircraft)
    orders.push_back(a.tour.order), lengths.push_back(a.tour.length_m()), status = plan::worse(status, a.status);
  const auto routes = fleet::tour_fleet_routes(aircraft, z, o.along_track_m, o.speed_mps, o.fleet.mode());
  return write_fleet_evaluation(
      run.out, site, target, o.visibility, o.fleet, routes, orders, lengths,
      [&](int k, fleet::FleetMode mode) -> std::optional<std::vector<coverage::TimedRoute>> {
        if (mode == fleet::FleetMode::kPartition && std::size_t(k) > problem.waypoints.size()) return std::nullopt;
        const plan::FleetResult f = plan::solve_fleet(problem, o.params.method, {k, mode}, o.params.budget);
        return fleet::tour_fleet_routes(tours_of(f), z, o.along_track_m, o.speed_mps, mode);
      },
      status, revisit);
}

// No surface and no area: nothing to audit. The tour needs only the waypoints; the site holds
// no scene (an empty one cannot be committed: nothing may query it) and the georeference of
// --crs/--origin, if any.
bool has_surface(const site::SiteInputs& in) {
  return !in.meshes.empty() || !in.dem.empty() || !in.obstacles.empty() || !in.area.empty();
}

site::Site site_for(const site::SiteInputs& in) {
  if (has_surface(in)) return site::load_site(in);
  site::Site site;
  if (!in.crs.empty()) {
    Vec3 origin = Vec3::Zero();
    for (std::size_t k = 0; k < in.origin.size() && k < 3; ++k) origin[int(k)] = in.origin[k];
    site.georef = io::Georeference(in.crs, origin);
  }
  site.label = "waypoints only";
  return site;
}

// Line of sight and return to home along the paths flown (spaced aircraft fly one path).
SightResults tour_sight(const TourOptions& o, const site::Site& site, const site::LoadedPlan& plan,
                        const std::vector<tour::PlannedTour>& aircraft, const std::vector<std::vector<tour::PathPoint>>& paths,
                        const coverage::Target* target, std::vector<coverage::FlownPath>& flown) {
  if (!o.sight.any_observer() && !o.sight.rth_altitude_m) return {};
  for (std::size_t u = 0; u < aircraft.size(); ++u) {
    if (o.fleet.mode() == fleet::FleetMode::kSpaced && !flown.empty()) break;
    flown.push_back(plan::tour_flown_path(aircraft[u].tour, paths[u]));
  }
  return run_path_sight(o.sight, site, plan, o.plan.home, flown, o.clearance_m, o.run.quiet, "tour.json", target);
}

constexpr const char* kNoAuditNote =
    "no surface given (--mesh, --dem, --obstacles or --area): the tour is planned, its coverage is not audited";

// The waypoints' horizontal positions (the tour's) and their heights (the audit's).
std::pair<std::vector<Vec2>, std::vector<double>> split_xy_z(const std::vector<Vec3>& waypoints) {
  std::pair<std::vector<Vec2>, std::vector<double>> out;
  for (const Vec3& w : waypoints) out.first.emplace_back(w.x(), w.y()), out.second.push_back(w.z());
  return out;
}

// Options that trace the surface, refused before anything is read when there is none.
void check_surface_options(const TourOptions& o, bool audited) {
  if (!audited && o.fleet.any())
    throw_usage_error(
        "--horizon, --revisit and --max-uavs evaluate coverage: they need a surface (--mesh, --dem, --obstacles or --area)");
  if (!audited && (o.sight.any_observer() || o.sight.rth_altitude_m))
    throw_usage_error(
        "--pilot, --gcs and --rth-altitude trace the surface: they need one (--mesh, --dem, --obstacles or --area)");
}

// Several loops: each aircraft's own coverage beside the union's (spaced ones fly one path).
std::vector<std::optional<double>> own_coverages(const TourOptions& o, const site::Site& site,
                                                 const std::optional<coverage::Target>& target,
                                                 const std::optional<coverage::Audit>& audit,
                                                 const std::vector<tour::PlannedTour>& aircraft, const std::vector<double>& z) {
  std::vector<std::optional<double>> own;
  for (std::size_t u = 0; audit && u < aircraft.size(); ++u)
    own.push_back(o.fleet.mode() == fleet::FleetMode::kSpaced || aircraft.size() == 1
                      ? audit->metrics.coverage
                      : audit_flown(o, site, *target, {aircraft[u]}, z).metrics.coverage);
  return own;
}

void print_results(const TourOptions& o, const report::TourRecord& record, const std::optional<report::FleetRecord>& fleet_rec,
                   const std::vector<std::string>& warnings, bool audited) {
  for (const auto& w : warnings) warn(w);
  if (!audited && !o.run.quiet) fmt::print("note: {}\n", kNoAuditNote);
  print_tour(record, o);
  if (fleet_rec) print_fleet(*fleet_rec, o.run.out);
}

// Each aircraft's tour as flown, sampled every `step_m`.
std::vector<std::vector<tour::PathPoint>> densified(const std::vector<tour::PlannedTour>& aircraft, const std::vector<double>& z,
                                                    double step_m) {
  std::vector<std::vector<tour::PathPoint>> paths;
  for (const auto& a : aircraft) paths.push_back(tour::densify(a.tour, z, step_m));
  return paths;
}

// The options checked, with what they imply set (a tour is closed unless --open).
TourOptions checked(const TourOptions& in) {
  TourOptions o = in;
  o.params.closed = !o.open;
  o.validate();
  o.plan.validate();
  o.visibility.validate();
  return o;
}

void run_tour(const TourOptions& in) {
  TourOptions o = checked(in);
  const bool audited = has_surface(o.site);
  check_surface_options(o, audited);
  Run run(o.run);
  o.site.budget = o.visibility.budget = o.params.budget = run.budget;
  const site::Site site = site_for(o.site);
  const auto format = site::out_plan_format(o.out_plan, o.plan_format, site, site::input_plan_format(o.plan));
  print_site(site, o.run.quiet);
  const site::LoadedPlan plan = site::load_plan(o.plan, site);
  const std::vector<Vec3> waypoints = plan.positions();
  const auto [xy, z] = split_xy_z(waypoints);
  if (o.params.clusters == 0) o.params.cluster_of = polygon_clusters(site, xy);
  const plan::PlannerProblem problem = tour_problem(o, waypoints);
  const PlannedMethods planned = plan_methods(o, problem);
  std::optional<coverage::Target> target;
  std::optional<coverage::Audit> audit;
  if (audited) {
    target = coverage::build_site_target(site);
    print_target(*target, site, o.run.quiet);
    audit = audit_flown(o, site, *target, planned.aircraft, z);
  }
  const std::vector<std::optional<double>> own = own_coverages(o, site, target, audit, planned.aircraft, z);
  const auto paths = densified(planned.aircraft, z, o.step_m);
  std::vector<coverage::FlownPath> flown;
  const SightResults sight = tour_sight(o, site, plan, planned.aircraft, paths, target ? &*target : nullptr, flown);
  std::optional<report::FleetRecord> fleet_rec;
  coverage::RevisitResult revisit;
  if (!o.open && audited) fleet_rec = tour_fleet(o, run, site, *target, planned.aircraft, problem, z, &revisit);
  const auto warnings = delta_warnings(o);
  const auto record = report::write_tour_files(run.out, {&site,
                                                         target ? &*target : nullptr,
                                                         &o.params,
                                                         o.speed_mps,
                                                         o.step_m,
                                                         &waypoints,
                                                         &planned.aircraft,
                                                         &paths,
                                                         audit ? &*audit : nullptr,
                                                         o.along_track_m,
                                                         o.clearance_m,
                                                         planned.comparison,
                                                         o.out_plan,
                                                         format,
                                                         warnings,
                                                         run.started,
                                                         audited ? "" : kNoAuditNote,
                                                         own,
                                                         &o.visibility,
                                                         sight.los ? &*sight.los : nullptr,
                                                         sight.rth ? &*sight.rth : nullptr,
                                                         flown.empty() ? nullptr : &flown,
                                                         o.run.write_view3d(),
                                                         fleet_rec ? &revisit : nullptr});
  run.commit();
  print_results(o, record, fleet_rec, warnings, audited);
}

}  // namespace

void setup_tour(CLI::App& plan) {
  auto o = std::make_shared<TourOptions>();
  auto* sub = plan.add_subcommand("tour", "Plan the tour a fixed-wing aircraft flies through a plan's waypoints (Dubins legs)");
  add_site_options(sub, o->site);
  add_plan_options(sub, o->plan);
  add_camera_options(sub, o->visibility);
  auto& p = o->params;
  sub->add_option("--vehicle", o->vehicle, "fixed-wing (Dubins: constant speed, minimum turning radius)")
      ->check(CLI::IsMember({"fixed-wing"}));
  sub->add_option("--turn-radius", p.turn_radius_m, "Minimum turning radius rho, metres (default 50)");
  sub->add_option("--speed", o->speed_mps, "Airspeed, m/s (default 20): the flight time");
  sub->add_option("--method", p.method,
                  "csa (clustered spiral-alternating, default), dp (best headings on the ETSP order), alternating, spiral, ga, "
                  "gwo (grey wolf optimizer)");
  sub->add_option("--headings", p.headings, "dp, csa, ga: headings tried per waypoint (default 16)");
  sub->add_option("--delta", p.delta_m, "dp, csa: pass each waypoint anywhere within this many metres (default 0)");
  sub->add_option("--delta-samples", p.delta_samples, "Candidate points on each --delta circle (default 8, plus the centre)");
  sub->add_option("--clusters", p.clusters, "csa: clusters of waypoints (default 0: chosen automatically)");
  sub->add_option("--ga-population", p.ga_population, "ga: population (default 60)");
  sub->add_option("--ga-generations", p.ga_generations, "ga: generations (default 300)");
  sub->add_option("--gwo-population", p.gwo_population, "gwo: wolves of the grey wolf optimizer (default 30)");
  sub->add_option("--gwo-iterations", p.gwo_iterations, "gwo: iterations (default 200)");
  sub->add_option("--seed", p.seed, "Seed of the ETSP search, k-means, the GA and GWO (default 1)");
  sub->add_option("--uavs", o->uavs,
                  "Aircraft (default 1): --fleet partition (default) gives each its own loop through the area's polygons "
                  "or k-means clusters, longest loop as short as possible; --fleet spaced puts them on one loop, period/K apart");
  add_fleet_options(sub, o->fleet);
  sub->add_flag("--open", o->open, "An open path from the first waypoint of the order (default: a closed loop)");
  sub->add_flag("--compare", o->compare, "Run every method on the same waypoints and write compare.csv / compare.md");
  sub->add_option("--step", o->step_m, "tour.csv: a point every STEP metres along the path (default 5)");
  sub->add_option("--along-track", o->along_track_m, "Coverage of the flown path: a camera every STEP metres (default 10)");
  sub->add_option("--clearance", o->clearance_m, "Flag path pieces closer than this to any surface, metres (default 5)");
  add_sight_options(sub, o->sight);
  add_run_options(sub, o->run, "Output directory (tour.json, tour.csv, tour.png)");
  add_out_plan_options(sub, o->out_plan, o->plan_format,
                       "Also write the flown path as a plan (.plan .waypoints .kml .kmz .csv): turns as waypoints");
  sub->callback([o] { run_tour(*o); });
}

}  // namespace vantage::cli
