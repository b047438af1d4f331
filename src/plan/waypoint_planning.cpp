#include "vantage/plan/waypoint_planning.hpp"

#include <algorithm>
#include <chrono>

#include "vantage/core/clock.hpp"
#include "vantage/core/error.hpp"
#include "vantage/optimize/altitude_optimizer.hpp"
#include "vantage/plan/flight_order.hpp"

namespace vantage::plan {

VantageSetParams CandidateOptions::vantage_set_params(double fov_deg) const {
  VantageSetParams p;
  p.candidates.min_height_m = zmin_m;
  p.candidates.max_height_m = zmax_m;
  p.candidates.heights_m = heights_m;
  p.candidates.levels = levels;
  p.candidates.spacing_factor = spacing;
  p.candidates.max_candidates = max_candidates;
  p.candidates.clearance_m = clearance_m;
  p.candidates.fov_deg = fov_deg;
  p.cover.target_fraction = target_coverage;
  p.cover.min_separation_m = separation_m;
  p.validate();
  return p;
}

GeneratorParams WaypointPlanningParams::generator_params(double fov_deg) const {
  GeneratorParams gp;
  gp.lattice.height_m = altitude_m.value_or(candidates.zmax_m);
  gp.lattice.fov_deg = fov_deg;
  gp.lattice.z_step_m = z_step_m;
  gp.lattice.min_height_m = candidates.zmin_m;
  gp.lattice.trials = lattice_trials;
  gp.lattice.seed = seed;
  gp.art_gallery.fov_deg = fov_deg;
  gp.art_gallery.zmin_m = candidates.zmin_m;
  gp.art_gallery.zmax_m = candidates.zmax_m;
  gp.art_gallery.c2_m = candidates.clearance_m;
  gp.art_gallery.ground_relief_m = relief_c_m;
  gp.greedy = candidates.vantage_set_params(fov_deg);
  gp.lattice.budget = gp.art_gallery.budget = gp.greedy.cover.budget = budget;
  if (method == "lattice") gp.lattice.validate();
  if (method == "art-gallery") gp.art_gallery.validate();
  return gp;
}

namespace {

// The optimizer on the generated XY: keep the coverage the method reached (or the target, if
// lower) and lower the mean height above the surface (the height objective, as documented for
// --optimize-altitudes; `vantage optimize` defaults to the mean GSD).
AltitudeRefinement refine_altitudes(const site::Site& site, const coverage::VisibilityKernel& kernel,
                                    const WaypointPlanningParams& p, std::vector<Vec3>& positions) {
  const auto before = coverage::compute_metrics(kernel.target(), kernel.accumulate(positions));
  optimize::AltitudeParams ap;
  ap.zmin_m = p.candidates.zmin_m;
  ap.zmax_m = p.candidates.zmax_m;
  ap.clearance_m = p.candidates.clearance_m;
  ap.separation_m = p.candidates.separation_m;
  ap.target_coverage = std::min(p.candidates.target_coverage, before.coverage);
  ap.seed = p.seed;
  ap.max_seconds = p.optimize_seconds;
  ap.budget = p.budget;
  ap.objective = optimize::Objective::kHeightMean;
  std::vector<Vec2> xy;
  std::vector<double> z0;
  for (const Vec3& q : positions) xy.push_back(q.head<2>()), z0.push_back(q.z());
  const optimize::AltitudeConstraints constraints(site.scene, xy, ap);
  const auto r = optimize::optimize_altitudes(kernel, constraints, z0);
  AltitudeRefinement a;
  for (std::size_t k = 0; k < positions.size(); ++k) {
    a.mean_height_before_m += constraints.height_above_surface(k, positions[k].z()) / static_cast<double>(positions.size());
    positions[k].z() = r.z[k];
  }
  a.status = std::string(optimize::status_name(r.status));
  a.coverage_before = before.coverage;
  a.target_coverage = *ap.target_coverage;
  a.mean_height_after_m = r.mean_height_above_surface_m;
  a.evaluations = r.evaluations;
  a.seconds = r.seconds;
  return a;
}

}  // namespace

PlannedWaypoints plan_waypoints(const site::Site& site, const coverage::VisibilityKernel& kernel,
                                const WaypointPlanningParams& p) {
  const GeneratorParams gp = p.generator_params(kernel.options().cone.fov_deg);
  const auto generator = make_waypoint_generator(p.method, gp);
  if (!generator) throw_usage_error("`method` must be lattice, art-gallery or greedy (got '" + p.method + "')");
  PlannedWaypoints out;
  const PlanningProblem problem{&site.scene, &kernel, &site.area, &site.obstacles};
  const BudgetWatch watch(p.budget);
  const auto t0 = std::chrono::steady_clock::now();
  out.generated = generator->generate(problem);
  out.planning_seconds = seconds_since(t0);
  if (out.generated.positions.empty()) throw Error(ErrorCategory::kInput, p.method + ": no waypoint was produced");
  // Chosen order is no flight order: fly them as a short open tour instead.
  for (const std::size_t k : flight_order(out.generated.positions, p.budget)) out.positions.push_back(out.generated.positions[k]);
  if (p.optimize_altitudes) out.refinement = refine_altitudes(site, kernel, p, out.positions);
  out.status = out.generated.status == GenerationStatus::kTargetUnreachable ? PlannerStatus::kInfeasible
               : out.generated.status == GenerationStatus::kBudget          ? PlannerStatus::kStoppedAtBudget
                                                                            : watch.status();
  out.result = kernel.accumulate(out.positions);
  out.metrics = coverage::compute_metrics(kernel.target(), out.result);
  return out;
}

}  // namespace vantage::plan
