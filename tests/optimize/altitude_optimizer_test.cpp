// The altitude optimizer and its baselines on scenes with known answers, a box city built in
// code and the sample meshes (skipped when absent).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>

#include "support/kernel_world.hpp"
#include "support/scenes.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/parallel.hpp"
#include "vantage/coverage/sampling.hpp"
#include "vantage/io/mesh.hpp"
#include "vantage/optimize/altitude_optimizer.hpp"
#include "vantage/optimize/altitude_study.hpp"
#include "vantage/optimize/baselines.hpp"
#include "vantage/optimize/plan_evaluation.hpp"

using namespace vantage;
using optimize::AltitudeConstraints;
using optimize::AltitudeParams;

namespace {

using World = vantage::testing::KernelWorld;

std::unique_ptr<World> make_world(geometry::TriangleMesh mesh, double resolution_m, double fov_deg = 90.0) {
  return vantage::testing::make_kernel_world(std::move(mesh), resolution_m, fov_deg);
}

geometry::TriangleMesh box_city() {
  auto m = vantage::testing::plane_mesh(0, 0, 120, 6);
  vantage::testing::add_box(m, Vec3(30, 30, 0), Vec3(50, 70, 25));
  vantage::testing::add_box(m, Vec3(70, 20, 0), Vec3(95, 45, 15));
  vantage::testing::add_box(m, Vec3(75, 70, 0), Vec3(90, 100, 40));
  vantage::testing::add_box(m, Vec3(20, 85, 0), Vec3(35, 105, 10));
  return m;
}

std::vector<Vec2> lattice(double x0, double step, int side) {
  std::vector<Vec2> xy;
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i) xy.emplace_back(x0 + i * step, x0 + j * step);
  return xy;
}

// The centres of the quadrants of the 100 m plane.
std::vector<Vec2> quadrant_centres() { return {Vec2(25, 25), Vec2(75, 25), Vec2(25, 75), Vec2(75, 75)}; }

// Input heights: `h` above the ground level of the scene, at least 15 m above the surface below.
std::vector<double> input_heights(const AltitudeConstraints& c, double h) {
  std::vector<double> z(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) z[i] = std::max(h, c.surface_z(i) + 15.0);
  return z;
}

// The constraints, checked without the optimizer's own code: fresh scene queries and distances.
void expect_constraints_hold(const scene::Scene& scene, const AltitudeConstraints& c, const std::vector<double>& z) {
  const auto& p = c.params();
  ASSERT_EQ(z.size(), c.size());
  for (std::size_t i = 0; i < z.size(); ++i) {
    const auto top = scene.top_surface(c.xy(i).x(), c.xy(i).y());
    ASSERT_TRUE(top.has_value());
    const double h = z[i] - top->position.z();
    EXPECT_GE(h, p.zmin_m - 1e-9) << "waypoint " << i;
    EXPECT_LE(h, p.zmax_m + 1e-9) << "waypoint " << i;
    if (p.clearance_m > 0) {
      EXPECT_GE(scene.clearance(Vec3(c.xy(i).x(), c.xy(i).y(), z[i]), 2 * p.clearance_m), p.clearance_m) << "waypoint " << i;
    }
    for (std::size_t j = i + 1; j < z.size(); ++j) {
      const double d = (Vec3(c.xy(i).x(), c.xy(i).y(), z[i]) - Vec3(c.xy(j).x(), c.xy(j).y(), z[j])).norm();
      EXPECT_GE(d, p.separation_m) << "waypoints " << i << ", " << j;
    }
  }
}

// The must-show comparisons on one scene; returns the optimizer's result.
optimize::OptimizeResult expect_must_shows(const World& w, const AltitudeConstraints& c, const std::vector<double>& z0,
                                           const char* name) {
  const auto before = optimize::evaluate_plan(*w.kernel, c, z0);
  const auto paper = optimize::paper_rule_baseline(w.target, c, w.kernel->options().cone);
  const auto pe = optimize::evaluate_plan(*w.kernel, c, paper.z);
  const auto res = optimize::optimize_altitudes(*w.kernel, c, z0, {paper.z});
  const auto after = optimize::evaluate_plan(*w.kernel, c, res.z);
  const auto uni = optimize::uniform_baseline(*w.kernel, c, after.coverage, optimize::Objective::kHeightMean);
  const auto ue = optimize::evaluate_plan(*w.kernel, c, uni.z);
  std::printf("%s: before %.4f (%.1f m), after %.4f (%.1f m), paper %.4f (%.1f m), uniform %.4f (%.1f m); %llu evals\n", name,
              before.coverage, before.mean_height_above_surface_m, after.coverage, after.mean_height_above_surface_m, pe.coverage,
              pe.mean_height_above_surface_m, ue.coverage, ue.mean_height_above_surface_m,
              static_cast<unsigned long long>(res.evaluations));
  EXPECT_EQ(res.status, optimize::OptimizeStatus::kConverged);
  EXPECT_NEAR(res.coverage, after.coverage, 1e-9);  // incremental counts agree with a full trace
  EXPECT_GE(after.coverage, before.coverage);
  EXPECT_GE(after.coverage, pe.coverage);
  // The uniform baseline is defined to reach the optimum's coverage; it overshoots by at most one
  // step of its coverage curve, far less than the tolerance.
  EXPECT_TRUE(uni.reached);
  EXPECT_GE(ue.coverage, after.coverage - 1e-12);
  EXPECT_LT(ue.coverage - after.coverage, c.params().coverage_tolerance);
  EXPECT_LT(after.mean_height_above_surface_m, ue.mean_height_above_surface_m);
  EXPECT_EQ(after.violations, 0u);
  expect_constraints_hold(w.scene, c, res.z);
  return res;
}

}  // namespace

TEST(OptimizePlane, SquareLatticeReachesFullCoverageAtTheEq3Height) {
  // 4 waypoints at the centres of the quadrants of a 100 m plane, fov 90°: each must reach the
  // far corner cell of its quadrant, whose centre is 24.5·√2 m away, so by eq. 3 (R = z·tan 45°)
  // the lowest common altitude that covers the plane is 34.648 m. Every sample's GSD grows with
  // the height of the waypoint that sees it, so the mean GSD at full coverage is least there too.
  const auto w = make_world(vantage::testing::plane_mesh(0, 0, 100, 4), 1.0);
  const double h_star = 24.5 * std::sqrt(2.0);
  for (auto objective : {optimize::Objective::kHeightMean, optimize::Objective::kGsdMean}) {
    AltitudeParams p;
    p.target_coverage = 1.0;
    p.objective = objective;
    const AltitudeConstraints c(w->scene, quadrant_centres(), p);
    const auto res = optimize::optimize_altitudes(*w->kernel, c, {60.0, 60.0, 60.0, 60.0});
    EXPECT_EQ(res.status, optimize::OptimizeStatus::kConverged);
    const auto e = optimize::evaluate_plan(*w->kernel, c, res.z);
    EXPECT_DOUBLE_EQ(e.coverage, 1.0);
    for (double z : res.z) {
      EXPECT_GE(z, h_star - 1e-3);
      EXPECT_LE(z, h_star + p.height_tolerance_m);
    }
    // The uniform baseline finds the same height: by bisection, and for the GSD as the least
    // mean GSD of the heights that keep full coverage.
    const auto uni = optimize::uniform_baseline(*w->kernel, c, 1.0, objective);
    EXPECT_TRUE(uni.reached);
    EXPECT_NEAR(uni.height_m, h_star, 0.1 + 1e-3);
  }
  // Default objective: coverage within τ = 0.1 % of the best, then lower; never lower than
  // what loses more than τ.
  AltitudeParams q;
  const AltitudeConstraints c2(w->scene, quadrant_centres(), q);
  const auto res2 = optimize::optimize_altitudes(*w->kernel, c2, {60.0, 60.0, 60.0, 60.0});
  const auto e2 = optimize::evaluate_plan(*w->kernel, c2, res2.z);
  EXPECT_GE(e2.coverage, 1.0 - q.coverage_tolerance);
  EXPECT_LE(e2.mean_height_above_surface_m, h_star + q.height_tolerance_m);
  EXPECT_GE(e2.mean_height_above_surface_m, 0.95 * h_star);
}

TEST(OptimizePlane, PaperRuleOnAnEvenPlaneIsCPlusDlOverTan) {
  // Triangular lattice of side 20 m on z = 0: every Delaunay edge is 20 m, the even ground is at
  // 0 and c = --relief-c = 0.2 m, so line 11 gives z = max(Zmin, 0.2 + 20 / tan 45°) = 20.2 m.
  const auto w = make_world(vantage::testing::plane_mesh(0, 0, 100, 4), 2.0);
  std::vector<Vec2> xy;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) xy.emplace_back(15.0 + 20.0 * i + (j % 2) * 10.0, 15.0 + j * 20.0 * std::sqrt(3.0) / 2.0);
  AltitudeParams p;
  const AltitudeConstraints c(w->scene, xy, p);
  const auto rule = optimize::paper_rule_baseline(w->target, c, w->kernel->options().cone);
  for (std::size_t i = 0; i < xy.size(); ++i) {
    EXPECT_EQ(rule.waypoints[i].line, 11);
    EXPECT_NEAR(rule.waypoints[i].c_m, 0.0, 1e-9);
    EXPECT_NEAR(rule.z[i], std::max(10.0, 0.2 + rule.waypoints[i].d_l_m), 1e-3);
  }
  // Interior points have only lattice sides; the hull's zigzag adds 20·√3 m edges.
  for (std::size_t i : {5u, 6u, 9u, 10u}) {
    EXPECT_NEAR(rule.waypoints[i].d_l_m, 20.0, 1e-9);
    EXPECT_NEAR(rule.z[i], 20.2, 1e-3);
  }
}

TEST(OptimizePlane, PaperRuleBesideAnObstacleUsesItsTopAndFarthestVertex) {
  // A 15 m box over [50, 60]²; the waypoint at (40, 55) has the box within d_l, so line 13:
  // z = b + c2 + d̂ / tan(α/2) with b = 15, d̂ = max(d_e, d_l), d_e = distance to (60, 50) or (60, 60).
  auto mesh = vantage::testing::plane_mesh(0, 0, 100, 4);
  vantage::testing::add_box(mesh, Vec3(50, 50, 0), Vec3(60, 60, 15));
  const auto w = make_world(std::move(mesh), 1.0);
  AltitudeParams p;
  p.clearance_m = 2.0;
  const AltitudeConstraints c(w->scene, {Vec2(40, 55), Vec2(40, 30), Vec2(20, 55), Vec2(55, 55)}, p);
  const auto rule = optimize::paper_rule_baseline(w->target, c, w->kernel->options().cone);
  const double d_e = std::hypot(20.0, 5.0);
  EXPECT_EQ(rule.waypoints[0].line, 13);
  EXPECT_NEAR(rule.waypoints[0].b_m, 15.0, 1e-6);
  const double d_hat = std::max(d_e, rule.waypoints[0].d_l_m);
  EXPECT_NEAR(rule.z[0], 15.0 + 2.0 + d_hat, 0.75);  // cell corners within a 1 m raster
  // The waypoint over the box top is line 15 with a = its top.
  EXPECT_EQ(rule.waypoints[3].line, 15);
}

TEST(OptimizeBoxCity, MeetsTheMustShowsAndKeepsEveryConstraint) {
  const auto w = make_world(box_city(), 1.0);
  AltitudeParams p;
  const AltitudeConstraints c(w->scene, lattice(12, 30, 4), p);
  const auto z0 = input_heights(c, 55.0);
  for (const auto& v : c.check(z0)) ADD_FAILURE() << v.message();
  const auto res = expect_must_shows(*w, c, z0, "box city");
  EXPECT_GT(res.evaluations, 16u);
  EXPECT_GT(res.camera_traces, 16u);
}

TEST(OptimizeBoxCity, SameSeedSameResultOnOneOrTwoThreads) {
  const auto w = make_world(box_city(), 1.0);
  AltitudeParams p;
  p.seed = 7;
  const AltitudeConstraints c(w->scene, lattice(12, 30, 4), p);
  const auto z0 = input_heights(c, 55.0);
  optimize::OptimizeResult r1, r2, r3;
  {
    ThreadLimit one(1);
    r1 = optimize::optimize_altitudes(*w->kernel, c, z0);
  }
  {
    ThreadLimit two(2);
    r2 = optimize::optimize_altitudes(*w->kernel, c, z0);
    r3 = optimize::optimize_altitudes(*w->kernel, c, z0);
  }
  EXPECT_EQ(r1.z, r2.z);
  EXPECT_EQ(r2.z, r3.z);
  EXPECT_EQ(r1.evaluations, r2.evaluations);
  EXPECT_DOUBLE_EQ(r1.coverage, r2.coverage);
  for (double z : r1.z) EXPECT_DOUBLE_EQ(z, std::round(z * 1000.0) / 1000.0);  // whole millimetres
}

TEST(OptimizeBoxCity, TargetCoverageLowersTheMeanHeight) {
  const auto w = make_world(box_city(), 1.0);
  AltitudeParams p;
  p.objective = optimize::Objective::kHeightMean;
  const AltitudeConstraints c_max(w->scene, lattice(12, 30, 4), p);
  const auto z0 = input_heights(c_max, 55.0);
  const auto best = optimize::evaluate_plan(*w->kernel, c_max, optimize::optimize_altitudes(*w->kernel, c_max, z0).z);
  p.target_coverage = 0.9;
  const AltitudeConstraints c(w->scene, lattice(12, 30, 4), p);
  const auto res = optimize::optimize_altitudes(*w->kernel, c, z0);
  const auto e = optimize::evaluate_plan(*w->kernel, c, res.z);
  EXPECT_EQ(res.status, optimize::OptimizeStatus::kConverged);
  EXPECT_GE(e.coverage, 0.9);
  EXPECT_LT(e.coverage, 0.9 + 0.01);
  EXPECT_LT(e.mean_height_above_surface_m, best.mean_height_above_surface_m - 3.0);
  expect_constraints_hold(w->scene, c, res.z);
  // A target above what any allowed height reaches is an outcome, not an error.
  p.target_coverage = 1.0;
  p.zmax_m = 25.0;
  p.clearance_m = 1.5;
  const AltitudeConstraints c_low(w->scene, lattice(12, 30, 4), p);
  const auto low = optimize::optimize_altitudes(*w->kernel, c_low, input_heights(c_low, 0.0));
  EXPECT_EQ(low.status, optimize::OptimizeStatus::kTargetNotReached);
  EXPECT_LT(low.coverage, 1.0);
  EXPECT_NEAR(low.coverage, low.max_coverage, 1e-12);
}

TEST(OptimizeBoxCity, EvaluationBudgetReturnsTheBestPlanSoFar) {
  const auto w = make_world(box_city(), 1.0);
  AltitudeParams p;
  p.max_evaluations = 25;
  const AltitudeConstraints c(w->scene, lattice(12, 30, 4), p);
  const auto z0 = input_heights(c, 55.0);
  const auto res = optimize::optimize_altitudes(*w->kernel, c, z0);
  EXPECT_EQ(res.status, optimize::OptimizeStatus::kEvaluationBudget);
  // One group of waypoints may run past the budget, never a whole round (16 waypoints × ~12).
  EXPECT_LT(res.evaluations, 25u + 60u);
  const auto before = optimize::evaluate_plan(*w->kernel, c, z0);
  const auto e = optimize::evaluate_plan(*w->kernel, c, res.z);
  EXPECT_GE(e.coverage, before.coverage);
  EXPECT_NEAR(res.coverage, e.coverage, 1e-9);
  expect_constraints_hold(w->scene, c, res.z);
}

TEST(OptimizePlane, GsdRatioLimitKeepsWorstOverBestBelowK) {
  // On a plane a camera at height h sees its nadir at range h and its Voronoi corner d = 24.5·√2
  // away at √(h² + d²): the ratio √(1 + d²/h²) ≤ 1.2 needs h ≥ d / √0.44 ≈ 52.2 m, above the
  // 34.6 m that coverage alone needs.
  const auto w = make_world(vantage::testing::plane_mesh(0, 0, 100, 4), 2.0);
  AltitudeParams p;
  p.max_gsd_ratio = 1.2;
  const AltitudeConstraints c(w->scene, quadrant_centres(), p);
  const auto res = optimize::optimize_altitudes(*w->kernel, c, {60.0, 60.0, 60.0, 60.0});
  const auto e = optimize::evaluate_plan(*w->kernel, c, res.z);
  EXPECT_EQ(res.status, optimize::OptimizeStatus::kConverged);
  EXPECT_LE(e.gsd_ratio, 1.2 + 1e-6);
  EXPECT_GE(e.coverage, 1.0 - p.coverage_tolerance);
  for (double z : res.z) EXPECT_GT(z, 45.0);
}

TEST(OptimizeSampleMeshes, CityAndMountainsMeetTheMustShows) {
  const std::filesystem::path dir = std::filesystem::path(VANTAGE_SOURCE_DIR) / "meshes";
  int ran = 0;
  // Lattices dense enough that full coverage is within reach of the ceiling (mountain terrain
  // gets a 300 m ceiling: 500 m of relief).
  for (const auto& [file, resolution, spacing, height, zmax] :
       {std::tuple{"city_small.obj", 4.0, 50.0, 50.0, 120.0}, std::tuple{"mountains_small.obj", 20.0, 250.0, 100.0, 300.0}}) {
    const auto path = dir / file;
    if (!std::filesystem::exists(path)) continue;
    ++ran;
    auto mesh = io::load_mesh(path.string()).mesh;
    const Aabb3 b = mesh.bounds();
    const auto w = make_world(std::move(mesh), resolution);
    AltitudeParams p;
    p.zmax_m = zmax;
    std::vector<Vec2> xy;
    // Lattice points hugging a tower wall taller than the ceiling can keep the clearance
    // nowhere (an input error, tested above); a planner would not place them: leave them out.
    for (double y = b.min.y() + 0.5 * spacing; y < b.max.y(); y += spacing)
      for (double x = b.min.x() + 0.5 * spacing; x < b.max.x(); x += spacing) try {
          AltitudeConstraints one(w->scene, {Vec2(x, y)}, p);
          xy.emplace_back(x, y);
        } catch (const Error&) {
        }
    const AltitudeConstraints c(w->scene, xy, p);
    std::vector<double> z0(xy.size());
    for (std::size_t i = 0; i < xy.size(); ++i) z0[i] = c.surface_z(i) + height;
    expect_must_shows(*w, c, z0, file);
  }
  if (ran == 0) GTEST_SKIP() << "sample meshes absent";
}

// ---- issue 10: the GSD objectives

TEST(OptimizeGsd, IncrementalMeanEqualsAFullRetraceAfterEveryMove) {
  const auto w = make_world(box_city(), 1.0);
  for (auto objective : {optimize::Objective::kGsdMean, optimize::Objective::kGsdP95}) {
    AltitudeParams p;
    p.zmin_m = 15.0;
    p.zmax_m = 80.0;
    p.target_coverage = 0.95;
    p.objective = objective;
    p.verify_incremental = true;
    const AltitudeConstraints c(w->scene, lattice(15.0, 30.0, 4), p);
    const auto res = optimize::optimize_altitudes(*w->kernel, c, input_heights(c, 60.0));
    EXPECT_GT(res.incremental_checks, 0u);
    EXPECT_LE(res.incremental_max_rel_error, 1e-9);
    // The optimizer's fixed-point mean from double ranges against the kernel's float ranges.
    const auto e = optimize::evaluate_plan(*w->kernel, c, res.z);
    EXPECT_GE(e.coverage, 0.95 - 1e-12);
    if (objective == optimize::Objective::kGsdMean) {
      EXPECT_NEAR(res.objective_value, e.mean_gsd_cm, 1e-5 * e.mean_gsd_cm);
    }
    // The p95 bins are 1e-4 wide: the optimizer's percentile is the upper edge of the audit's bin.
    if (objective == optimize::Objective::kGsdP95) {
      EXPECT_NEAR(res.objective_value, e.gsd_p95_cm, 2e-4 * e.gsd_p95_cm);
    }
    // The study (what the CLI runs) also holds the result to the uniform baseline's objective.
    const auto s = optimize::study_altitudes(*w->kernel, c, input_heights(c, 60.0));
    std::printf(
        "box city %s: %llu moves checked, max rel error %.2e; study after %.4f cm, uniform %.4f cm (h %.1f m, %zu "
        "violations)\n",
        std::string(optimize::objective_name(objective)).c_str(), static_cast<unsigned long long>(res.incremental_checks),
        res.incremental_max_rel_error, optimize::objective_value(s.after, objective), s.uniform.objective, s.uniform.height_m,
        s.uniform_eval.violations);
    // (One common height may break the clearance beside the towers: then it is no plan to reach.)
    if (s.uniform_eval.violations == 0) {
      EXPECT_LE(optimize::objective_value(s.after, objective), optimize::objective_value(s.uniform_eval, objective) + 1e-9);
    }
    EXPECT_LE(optimize::objective_value(s.after, objective), optimize::objective_value(s.before, objective) + 1e-9);
    EXPECT_LE(s.result.incremental_max_rel_error, 1e-9);
    expect_constraints_hold(w->scene, c, res.z);
  }
}

TEST(OptimizeGsd, ObjectiveNamesRoundTripAndUnknownNamesAreUsageErrors) {
  for (auto o : {optimize::Objective::kGsdMean, optimize::Objective::kGsdP95, optimize::Objective::kHeightMean})
    EXPECT_EQ(optimize::parse_objective(optimize::objective_name(o)), o);
  EXPECT_THROW(optimize::parse_objective("gsd"), Error);
  AltitudeParams p;
  p.relief_c_m = -0.1;
  EXPECT_THROW(p.validate(), Error);
}
