// --compare and fleets written once on the planner interface (issue 26): plan::compare runs
// each method as plan::solve would, in order; plan::solve_fleet splits the waypoints between
// aircraft (each visited once), flies spaced aircraft on one loop, and refuses what no family
// can plan.
#include "vantage/plan/compare.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "../support/scenes.hpp"
#include "vantage/core/error.hpp"
#include "vantage/io/obj_writer.hpp"
#include "vantage/plan/fleet/fleet_plans.hpp"

namespace vantage {
namespace {

using plan::FleetResult;
using plan::PlannerStatus;
using plan::fleet::FleetMode;

// 24 waypoints on a 6 × 4 grid, 40 m apart, 30 m up; a 10 m turning radius.
plan::PlannerProblem grid_problem() {
  plan::PlannerProblem p;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 4; ++j) p.waypoints.emplace_back(20.0 + 40.0 * i, 20.0 + 40.0 * j, 30.0);
  p.tour_options.turn_radius_m = 10.0;
  p.tour_options.ga_generations = 20;
  p.tour_options.gwo_iterations = 20;
  return p;
}

// Every input index exactly once over all aircraft.
bool visits_each_once(const FleetResult& f, std::size_t n) {
  std::vector<std::size_t> all;
  for (const auto& o : f.orders) all.insert(all.end(), o.begin(), o.end());
  std::sort(all.begin(), all.end());
  std::vector<std::size_t> want(n);
  std::iota(want.begin(), want.end(), 0);
  return all == want;
}

TEST(Compare, RunsEveryTourMethodAsItsOwnSolveInOrder) {
  const plan::PlannerProblem p = grid_problem();
  const std::vector<std::string> methods = plan::planner_method_names(plan::PlannerFamily::kTour);
  std::vector<std::string> seen;
  plan::CompareOptions o;
  o.on_result = [&](const FleetResult& f) { seen.push_back(f.method); };
  const plan::Comparison c = plan::compare(p, methods, Budget{}, o);
  EXPECT_EQ(seen, methods);
  ASSERT_EQ(c.results.size(), methods.size());
  EXPECT_TRUE(c.skipped.empty());
  EXPECT_EQ(c.status(), PlannerStatus::kComplete);
  for (const FleetResult& f : c.results) {
    ASSERT_EQ(f.aircraft.size(), 1u) << f.method;
    EXPECT_TRUE(visits_each_once(f, p.waypoints.size())) << f.method;
    // The same tour as the method alone (every method is deterministic for its seed).
    const plan::PlannerResult alone = plan::solve(f.method, p, Budget{});
    EXPECT_DOUBLE_EQ(*f.aircraft[0].metric("length_m"), *alone.metric("length_m")) << f.method;
    EXPECT_EQ(f.orders[0], alone.tour->tour.order) << f.method;
    EXPECT_DOUBLE_EQ(f.makespan(), *alone.metric("length_m")) << f.method;
  }
}

TEST(Compare, StopWhenSpentRunsOnlyTheFirstMethod) {
  const Budget spent = Budget::cancellable();
  spent.cancel();
  plan::CompareOptions o;
  o.stop_when_spent = true;
  const plan::Comparison c = plan::compare(grid_problem(), {"alternating", "dp", "csa"}, spent, o);
  ASSERT_EQ(c.results.size(), 1u);
  EXPECT_EQ(c.results[0].method, "alternating");
  EXPECT_EQ(c.skipped, (std::vector<std::string>{"dp", "csa"}));
  EXPECT_TRUE(visits_each_once(c.results[0], 24)) << "a cut-short tour is still a tour";
}

TEST(SolveFleet, PartitionVisitsEveryWaypointOnceAndMatchesTheFleetPlanner) {
  const plan::PlannerProblem p = grid_problem();
  const FleetResult f = plan::solve_fleet(p, "csa", {3, FleetMode::kPartition}, Budget{});
  ASSERT_EQ(f.aircraft.size(), 3u);
  EXPECT_TRUE(visits_each_once(f, 24));
  EXPECT_EQ(f.status, PlannerStatus::kComplete);
  // Independently: the family's fleet planner on the same XY and options.
  std::vector<Vec2> xy;
  for (const Vec3& w : p.waypoints) xy.emplace_back(w.x(), w.y());
  plan::tour::TourParams tp = p.tour_options;
  tp.method = "csa";
  const auto direct = plan::fleet::plan_fleet_tours(xy, tp, 3, FleetMode::kPartition);
  double longest = 0.0;
  for (std::size_t k = 0; k < direct.size(); ++k) {
    EXPECT_EQ(f.orders[k], direct[k].tour.order);
    longest = std::max(longest, direct[k].tour.length_m());
  }
  EXPECT_DOUBLE_EQ(f.makespan(), longest);
  // One aircraft flies everything: no faster than three.
  EXPECT_GE(plan::solve_fleet(p, "csa", {1, FleetMode::kPartition}, Budget{}).makespan(), f.makespan());
}

TEST(SolveFleet, SpacedAircraftFlyOneLoop) {
  const plan::PlannerProblem p = grid_problem();
  const FleetResult f = plan::solve_fleet(p, "dp", {3, FleetMode::kSpaced}, Budget{});
  const plan::PlannerResult one = plan::solve("dp", p, Budget{});
  ASSERT_EQ(f.aircraft.size(), 3u);
  for (const auto& o : f.orders) EXPECT_EQ(o, one.tour->tour.order);
  EXPECT_DOUBLE_EQ(f.makespan(), *one.metric("length_m"));
}

TEST(SolveFleet, SplitsATrajectoryBetweenTwoMultirotors) {
  const std::string dir = vantage::testing::temp_dir("compare_scene");
  io::write_obj(dir + "/plane.obj", vantage::testing::plane_mesh(0, 0, 260));
  site::SiteInputs in;
  in.meshes = {dir + "/plane.obj"};
  in.resolution_m = 5.0;
  const site::Site site = site::load_site(in);
  plan::PlannerProblem p = grid_problem();
  p.site = &site;
  const FleetResult one = plan::solve_fleet(p, "som", {1, FleetMode::kPartition}, Budget{});
  const FleetResult two = plan::solve_fleet(p, "som", {2, FleetMode::kPartition}, Budget{});
  ASSERT_EQ(two.aircraft.size(), 2u);
  EXPECT_TRUE(visits_each_once(one, 24));
  EXPECT_TRUE(visits_each_once(two, 24));
  for (const auto& o : two.orders) EXPECT_GE(o.size(), 2u);
  double slowest = 0.0;
  for (const auto& a : two.aircraft) slowest = std::max(slowest, *a.metric("time_s"));
  EXPECT_DOUBLE_EQ(two.makespan(), slowest);
  EXPECT_LE(two.makespan(), one.makespan()) << "two multirotors are not slower than one";
}

TEST(SolveFleet, RefusesWhatNoFamilyPlans) {
  const plan::PlannerProblem p = grid_problem();
  try {
    plan::solve_fleet(p, "csa", {0, FleetMode::kPartition}, Budget{});
    ADD_FAILURE() << "0 aircraft accepted";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "`uavs` must be at least 1") << "the parameter, not the CLI's flag";
  }
  EXPECT_THROW(plan::solve_fleet(p, "lattice", {2, FleetMode::kPartition}, Budget{}), Error);
  EXPECT_THROW(plan::solve_fleet(p, "no-such-method", {1, FleetMode::kPartition}, Budget{}), Error);
  EXPECT_THROW(plan::compare(p, {}, Budget{}), Error);
}

}  // namespace
}  // namespace vantage
