// The one planner interface: every registered method runs through it on a small scene; the
// budget passed in stops a call (stopped_at_budget, with a valid result), two calls in two
// threads stop independently, and complete results say so.
#include "vantage/plan/planner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <numeric>
#include <set>
#include <thread>

#include "../support/scenes.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/rng.hpp"
#include "vantage/coverage/sampling.hpp"
#include "vantage/io/obj_writer.hpp"
#include "vantage/io/tsplib.hpp"
#include "vantage/plan/lattice.hpp"
#include "vantage/plan/waypoint_generator.hpp"

namespace vantage {
namespace {

using plan::PlannerFamily;
using plan::PlannerStatus;

bool is_permutation_of_n(std::vector<std::size_t> order, std::size_t n) {
  std::sort(order.begin(), order.end());
  std::vector<std::size_t> all(n);
  std::iota(all.begin(), all.end(), 0);
  return order == all;
}

// A 100 m square plane sampled every 2 m, a 90° cone, and 8 waypoints 30 m above it.
struct SmallScene {
  site::Site site;
  coverage::Target target;
  std::unique_ptr<coverage::VisibilityKernel> kernel;
  std::vector<Vec3> waypoints;

  SmallScene() {
    const std::string dir = vantage::testing::temp_dir("planner_scene");
    io::write_obj(dir + "/plane.obj", vantage::testing::plane_mesh(0, 0, 100));
    site::SiteInputs in;
    in.meshes = {dir + "/plane.obj"};
    in.resolution_m = 2.0;
    site = site::load_site(in);
    target = coverage::build_site_target(site);
    kernel = std::make_unique<coverage::VisibilityKernel>(site.scene, target, coverage::VisibilityOptions{});
    for (int k = 0; k < 8; ++k) {
      const double a = 2.0 * M_PI * k / 8.0;
      waypoints.emplace_back(50.0 + 35.0 * std::cos(a), 50.0 + 30.0 * std::sin(a), 30.0 + 2.0 * (k % 3));
    }
  }

  plan::PlannerProblem problem() const {
    plan::PlannerProblem p;
    p.site = &site;
    p.kernel = kernel.get();
    p.waypoints = waypoints;
    p.waypoint_options.candidates.zmax_m = 40.0;
    p.waypoint_options.lattice_trials = 8;
    p.tour_options.turn_radius_m = 10.0;
    p.trajectory_options.ea_generations = 10;
    return p;
  }
};

const SmallScene& scene() {
  static const SmallScene s;
  return s;
}

TEST(PlannerRegistry, ListsEveryMethodOnceWithItsFamily) {
  const auto& methods = plan::planner_methods();
  std::set<std::string> names;
  for (const auto& m : methods) {
    EXPECT_TRUE(names.insert(m.name).second) << m.name << " registered twice";
    EXPECT_FALSE(m.description.empty()) << m.name;
    const auto planner = plan::make_planner(m.name);
    ASSERT_TRUE(planner) << m.name;
    EXPECT_EQ(planner->name(), m.name);
    EXPECT_EQ(planner->family(), m.family);
  }
  // Every method each family's own code knows, in its --compare order, and trajectory's auto.
  EXPECT_EQ(plan::planner_method_names(PlannerFamily::kWaypoints), plan::waypoint_generator_names());
  EXPECT_EQ(plan::planner_method_names(PlannerFamily::kTour), plan::tour::tour_method_names());
  std::vector<std::string> trajectory = plan::trajectory::trajectory_method_names();
  trajectory.push_back("auto");
  EXPECT_EQ(plan::planner_method_names(PlannerFamily::kTrajectory), trajectory);
  EXPECT_EQ(methods.size(), names.size());
  EXPECT_EQ(plan::make_planner("no-such-method"), nullptr);
  EXPECT_THROW(plan::solve("no-such-method", scene().problem(), {}), Error);
}

class EveryMethod : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryMethod, SolvesASmallSceneThroughTheInterface) {
  const std::string name = GetParam();
  const SmallScene& s = scene();
  const plan::PlannerResult r = plan::solve(name, s.problem(), Budget::cancellable());
  EXPECT_EQ(r.method, name);
  EXPECT_EQ(r.status, PlannerStatus::kComplete) << r.reason;
  EXPECT_TRUE(r.reason.empty()) << r.reason;
  EXPECT_FALSE(r.log.empty());
  ASSERT_TRUE(r.metric("seconds"));
  switch (r.family) {
    case PlannerFamily::kWaypoints: {
      ASSERT_TRUE(r.waypoints);
      EXPECT_FALSE(r.tour || r.trajectory);
      EXPECT_FALSE(r.waypoints->positions.empty());
      EXPECT_EQ(*r.metric("count"), double(r.waypoints->positions.size()));
      // The lattice covers the open plane by construction, greedy up to its 99 % target; the
      // art-gallery guards stand at the polygon's corners within Zmax and see a part of it.
      EXPECT_GE(r.waypoints->metrics.coverage, name == "art-gallery" ? 0.05 : 0.98) << name;
      EXPECT_EQ(*r.metric("coverage"), r.waypoints->metrics.coverage);
      break;
    }
    case PlannerFamily::kTour: {
      ASSERT_TRUE(r.tour);
      EXPECT_FALSE(r.waypoints || r.trajectory);
      EXPECT_TRUE(is_permutation_of_n(r.tour->tour.order, s.waypoints.size())) << name;
      EXPECT_GE(r.tour->tour.length_m() + 1e-9, r.tour->lower_bound_m) << name;
      EXPECT_GE(r.tour->tour.length_m() + 1e-9, r.tour->etsp_length_m) << name << ": a Dubins tour is never shorter";
      EXPECT_EQ(*r.metric("length_m"), r.tour->tour.length_m());
      break;
    }
    case PlannerFamily::kTrajectory: {
      ASSERT_TRUE(r.trajectory);
      EXPECT_FALSE(r.waypoints || r.tour);
      const auto& t = *r.trajectory;
      EXPECT_TRUE(is_permutation_of_n(t.order, t.waypoints.size())) << name;
      if (t.method != "tos") {
        EXPECT_EQ(t.waypoints.size(), s.waypoints.size());
      }
      EXPECT_GT(t.profile.time_s, 0.0);
      EXPECT_EQ(*r.metric("time_s"), t.profile.time_s);
      if (name == "auto") {
        const auto order = plan::trajectory::auto_method_order();
        EXPECT_NE(std::find(order.begin(), order.end(), t.method), order.end());
      } else {
        EXPECT_EQ(t.method, name);
      }
      break;
    }
  }
}

std::vector<std::string> all_names() {
  std::vector<std::string> out;
  for (const auto& m : plan::planner_methods()) out.push_back(m.name);
  return out;
}

INSTANTIATE_TEST_SUITE_P(Planner, EveryMethod, ::testing::ValuesIn(all_names()),
                         [](const ::testing::TestParamInfo<std::string>& param) {
                           std::string n = param.param;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

const std::string kRat783 = std::string(VANTAGE_SHARED_DATA) + "/tsplib/rat783.tsp";

plan::PlannerProblem rat783_problem() {
  plan::PlannerProblem p;
  for (const Vec2& q : io::read_tsplib(kRat783).points) p.waypoints.emplace_back(q.x(), q.y(), 0.0);
  p.tour_options.turn_radius_m = 5.0;
  return p;
}

// 783 waypoints and 0.05 s: the ETSP search stops at the budget, the tour (csa, the default) is
// built on the order it had, and says so.
TEST(PlannerBudget, Rat783TourStopsAtItsBudgetWithAValidTour) {
  if (!std::filesystem::exists(kRat783)) GTEST_SKIP() << "shared data absent";
  const plan::PlannerProblem p = rat783_problem();
  const plan::PlannerResult r = plan::solve("csa", p, Budget(0.05));
  EXPECT_EQ(r.status, PlannerStatus::kStoppedAtBudget);
  EXPECT_FALSE(r.reason.empty());
  ASSERT_TRUE(r.tour);
  EXPECT_TRUE(is_permutation_of_n(r.tour->tour.order, p.waypoints.size()));
  EXPECT_EQ(r.tour->tour.legs.size(), p.waypoints.size());  // closed: one leg per waypoint
  EXPECT_GE(r.tour->tour.length_m(), r.tour->lower_bound_m);
}

// The lattice of a 24-waypoint area and the tour through it run to their ends under a budget
// they do not need.
TEST(PlannerBudget, LatticeAndItsTourComplete) {
  plan::PlannerProblem p;
  plan::LatticeParams lp;
  lp.height_m = 50.0;
  lp.fov_deg = 90.0;
  lp.trials = 1;
  // 4 × 6 footprints of side √3·50 m: a rectangle of 4·86.6 by 6·86.6 m holds 24 or a few more.
  const geometry::MultiPolygon area = geometry::rectangle({0, 0}, {346.0, 519.0});
  const plan::LatticeResult lattice = plan::plan_lattice(area, lp);
  ASSERT_GE(lattice.xy.size(), 24u);
  for (std::size_t k = 0; k < 24; ++k) p.waypoints.emplace_back(lattice.xy[k].x(), lattice.xy[k].y(), 50.0);
  p.tour_options.turn_radius_m = 20.0;
  const Budget budget(60.0);
  for (const std::string& m : plan::planner_method_names(PlannerFamily::kTour)) {
    const plan::PlannerResult r = plan::solve(m, p, budget);
    EXPECT_EQ(r.status, PlannerStatus::kComplete) << m;
    EXPECT_TRUE(is_permutation_of_n(r.tour->tour.order, 24)) << m;
  }
  const SmallScene& s = scene();
  const plan::PlannerResult w = plan::solve("lattice", s.problem(), budget);
  EXPECT_EQ(w.status, PlannerStatus::kComplete);
  EXPECT_FALSE(budget.stopped());
}

// Two calls in two threads, two budgets: the cancelled one returns its best tour so far with
// stopped_at_budget; the other, under its own budget, finishes as if alone.
TEST(PlannerBudget, TwoThreadsStopIndependently) {
  plan::PlannerProblem p;
  Rng rng(7);
  for (int k = 0; k < 300; ++k) p.waypoints.emplace_back(1000.0 * rng.uniform01(), 1000.0 * rng.uniform01(), 0.0);
  p.tour_options.turn_radius_m = 10.0;
  p.tour_options.ga_generations = 100000;  // far more than the call may take: the cancel stops it
  const Budget cancelled = Budget::cancellable(), other = Budget::cancellable();
  const plan::PlannerResult alone = plan::solve("alternating", p, {});
  plan::PlannerResult a, b;
  std::thread ta([&] { a = plan::solve("ga", p, cancelled); });
  std::thread tb([&] { b = plan::solve("alternating", p, other); });
  cancelled.cancel();
  ta.join();
  tb.join();
  EXPECT_EQ(a.status, PlannerStatus::kStoppedAtBudget);
  ASSERT_TRUE(a.tour);
  EXPECT_TRUE(is_permutation_of_n(a.tour->tour.order, p.waypoints.size()));
  EXPECT_TRUE(cancelled.stopped());
  EXPECT_EQ(b.status, PlannerStatus::kComplete);
  EXPECT_FALSE(other.stopped());
  ASSERT_TRUE(b.tour);
  EXPECT_EQ(b.tour->tour.order, alone.tour->tour.order);  // deterministic, untouched by the other call
  EXPECT_DOUBLE_EQ(b.tour->tour.length_m(), alone.tour->tour.length_m());
}

TEST(PlannerStatus, NamesAndOrder) {
  EXPECT_EQ(plan::planner_status_name(PlannerStatus::kComplete), "complete");
  EXPECT_EQ(plan::planner_status_name(PlannerStatus::kStoppedAtBudget), "stopped_at_budget");
  EXPECT_EQ(plan::planner_status_name(PlannerStatus::kInfeasible), "infeasible");
  EXPECT_EQ(plan::worse(PlannerStatus::kComplete, PlannerStatus::kStoppedAtBudget), PlannerStatus::kStoppedAtBudget);
  EXPECT_EQ(plan::worse(PlannerStatus::kInfeasible, PlannerStatus::kStoppedAtBudget), PlannerStatus::kInfeasible);
  EXPECT_EQ(plan::worse(PlannerStatus::kComplete, PlannerStatus::kComplete), PlannerStatus::kComplete);
}

}  // namespace
}  // namespace vantage
