// Candidates, greedy vantage sets, fill-gaps and the generator registry.
#include <gtest/gtest.h>

#include <cstdio>

#include "support/scenes.hpp"
#include "vantage/core/error.hpp"
#include "vantage/coverage/metrics.hpp"
#include "vantage/coverage/sampling.hpp"
#include "vantage/geometry/extrude.hpp"
#include "vantage/plan/fill_gaps.hpp"
#include "vantage/plan/waypoint_generator.hpp"

using namespace vantage;

namespace {

struct Problem {
  scene::Scene scene;
  geometry::MultiPolygon area;
  std::vector<geometry::Prism> obstacles;
  std::unique_ptr<coverage::Target> target;
  std::unique_ptr<coverage::VisibilityKernel> kernel;
};

geometry::Prism prism(geometry::Ring ring, double h) {
  geometry::Prism p;
  p.footprint.outer = std::move(ring);
  p.height_m = h;
  p.source = "test";
  return p;
}

std::unique_ptr<Problem> make_problem(std::vector<geometry::Prism> obstacles, const geometry::MultiPolygon& area,
                                      double resolution, double fov = 90.0, double max_range_m = INFINITY) {
  auto p = std::make_unique<Problem>();
  p->area = area;
  p->obstacles = std::move(obstacles);
  const auto [lo, hi] = area.bounds();
  p->scene.add_mesh(geometry::extrude_scene(p->obstacles, lo - Vec2(5, 5), hi + Vec2(5, 5)));
  p->scene.commit();
  coverage::SamplingOptions so;
  so.area = area;
  so.resolution_m = resolution;
  p->target = std::make_unique<coverage::Target>(coverage::build_raster_target(p->scene, so));
  coverage::VisibilityOptions vo;
  vo.cone.fov_deg = fov;
  vo.max_range_m = max_range_m;
  p->kernel = std::make_unique<coverage::VisibilityKernel>(p->scene, *p->target, vo);
  return p;
}

std::vector<geometry::Prism> paper_obstacles() {
  return {prism({{3, 3}, {8, 4}, {5, 8}}, 4.0), prism({{12, 3}, {17, 4}, {16, 9}, {11, 8}}, 6.0),
          prism({{4, 12}, {9, 11}, {10, 16}, {5, 17}}, 3.0)};
}

std::vector<geometry::Prism> block_obstacles() {
  return {prism({{30, 30}, {50, 30}, {50, 70}, {30, 70}}, 25.0), prism({{70, 20}, {95, 20}, {95, 45}, {70, 45}}, 15.0),
          prism({{65, 75}, {80, 75}, {80, 100}, {65, 100}}, 40.0)};
}

double audited(const Problem& p, const std::vector<Vec3>& cams) {
  return coverage::compute_metrics(*p.target, p.kernel->accumulate(cams)).coverage;
}

}  // namespace

TEST(PlanCandidates, KeepClearanceAndFollowTheHeights) {
  const auto p = make_problem(block_obstacles(), geometry::rectangle({0, 0}, {120, 120}), 2.0);
  plan::CandidateParams cp;
  cp.max_height_m = 60.0;
  cp.min_height_m = 10.0;
  cp.levels = 4;
  cp.clearance_m = 8.0;
  EXPECT_EQ(cp.resolved_heights(), (std::vector<double>{15.0, 30.0, 45.0, 60.0}));
  const auto c = plan::make_candidates(p->scene, p->area, cp);
  ASSERT_GT(c.positions.size(), 50u);
  EXPECT_GT(c.rejected_clearance, 0u);  // next to the 40 m tower at 15 and 30 m
  for (std::size_t k = 0; k < c.positions.size(); ++k) {
    EXPECT_GE(p->scene.clearance(c.positions[k], 10.0), cp.clearance_m - 1e-6);
    EXPECT_TRUE(p->area.contains(c.positions[k].head<2>()));
  }
  cp.max_candidates = 40;
  EXPECT_LE(plan::make_candidates(p->scene, p->area, cp).positions.size(), 48u);
}

TEST(PlanVantageSets, ReachTheTargetCoverageOnABlockScene) {
  const auto p = make_problem(block_obstacles(), geometry::rectangle({0, 0}, {120, 120}), 2.0);
  plan::VantageSetParams vp;
  vp.candidates.max_height_m = 80.0;
  vp.cover.target_fraction = 0.99;
  const auto r = plan::plan_vantage_sets(*p->kernel, p->scene, p->area, vp);
  ASSERT_EQ(r.cover.status, plan::SetCoverStatus::kReached);
  const double cov = audited(*p, r.waypoints);
  std::printf("greedy, block scene: %zu candidates, %zu waypoints, planned %.4f, audited %.4f, %.1f kB of sets\n",
              r.candidates.positions.size(), r.waypoints.size(), r.cover.coverage(), cov, r.visible_set_bytes / 1e3);
  // The audit traces the same rays, so it agrees with what the cover counted.
  EXPECT_NEAR(cov, r.cover.coverage(), 1e-9);
  EXPECT_GE(cov, 0.99);
}

TEST(PlanVantageSets, MatchArtGalleryCoverageOnThePapersScene) {
  const auto p = make_problem(paper_obstacles(), geometry::rectangle({0, 0}, {20, 20}), 0.25);
  plan::ArtGalleryParams ap;
  ap.zmax_m = 60.0;
  const auto ag = plan::plan_art_gallery(p->area, p->obstacles, ap);
  std::vector<Vec3> ag_cams;
  for (const auto& w : ag.waypoints) ag_cams.push_back(w.position);
  const double ag_cov = audited(*p, ag_cams);
  plan::VantageSetParams vp;
  vp.candidates.max_height_m = 24.0;
  vp.cover.target_fraction = ag_cov;
  const auto g = plan::plan_vantage_sets(*p->kernel, p->scene, p->area, vp);
  const double g_cov = audited(*p, g.waypoints);
  std::printf("paper scene: art-gallery %zu waypoints at %.4f, greedy %zu waypoints at %.4f (%zu candidates)\n", ag_cams.size(),
              ag_cov, g.waypoints.size(), g_cov, g.candidates.positions.size());
  EXPECT_GE(g_cov, ag_cov - 1e-12);
  EXPECT_LE(g.waypoints.size(), ag_cams.size());
}

TEST(PlanVantageSets, UnreachableTargetSaysWhatWasReached) {
  // A deep courtyard: 4 m wide, 30 m walls. Candidates inside it fail the 2.5 m clearance, and
  // from 10 m above the roof its floor is beyond the 35 m range limit.
  geometry::Prism ring_building = prism({{10, 10}, {40, 10}, {40, 40}, {10, 40}}, 30.0);
  ring_building.footprint.holes = {{{23, 23}, {27, 23}, {27, 27}, {23, 27}}};
  const auto p = make_problem({ring_building}, geometry::rectangle({0, 0}, {50, 50}), 1.0, 40.0, 35.0);
  plan::VantageSetParams vp;
  vp.candidates.fov_deg = 40.0;
  vp.candidates.heights_m = {10.0};
  vp.candidates.clearance_m = 2.5;
  vp.cover.target_fraction = 0.999;
  const auto r = plan::plan_vantage_sets(*p->kernel, p->scene, p->area, vp);
  EXPECT_EQ(r.cover.status, plan::SetCoverStatus::kUnreachable);
  EXPECT_LT(r.cover.reachable_fraction, 0.999);
  EXPECT_NEAR(r.cover.coverage(), r.cover.reachable_fraction, 1e-12);
}

TEST(PlanFillGaps, InsertsWhereTheRouteGrowsLeast) {
  std::vector<Vec3> route{{0, 0, 0}, {10, 0, 0}, {20, 0, 0}};
  const auto origin = plan::insert_cheapest(route, {Vec3(15, 1, 0), Vec3(-5, 0, 0)}, false);
  ASSERT_EQ(route.size(), 5u);
  EXPECT_EQ(route[3], Vec3(15, 1, 0));
  EXPECT_EQ(route[0], Vec3(-5, 0, 0));
  EXPECT_EQ(origin, (std::vector<long>{-2, 0, 1, -1, 2}));
  EXPECT_NEAR(plan::route_length(route, false), 25.0 + 2.0 * std::sqrt(26.0) - 10.0, 1e-9);
}

TEST(PlanFillGaps, BringAPartialPlanToTheTarget) {
  const auto p = make_problem(block_obstacles(), geometry::rectangle({0, 0}, {120, 120}), 2.0);
  const std::vector<Vec3> plan_wps{{20, 20, 60}, {60, 20, 60}, {100, 60, 70}};
  plan::VantageSetParams vp;
  vp.candidates.max_height_m = 80.0;
  vp.cover.target_fraction = 0.98;
  const auto r = plan::plan_fill_gaps(*p->kernel, p->scene, p->area, plan_wps, vp, false);
  EXPECT_LT(r.coverage_before, 0.98);
  EXPECT_GT(r.added, 0u);
  EXPECT_EQ(r.route.size(), plan_wps.size() + r.added);
  const double cov = audited(*p, r.route);
  std::printf("fill-gaps, block scene: %.4f -> %.4f with %zu added\n", r.coverage_before, cov, r.added);
  EXPECT_GE(cov, 0.98);
  // The original waypoints keep their order.
  long last = -1;
  for (long o : r.origin)
    if (o >= 0) {
      EXPECT_GT(o, last);
      last = o;
    }
}

// With the reachability test, fill-gaps aims only at missed samples: on prisms (a raster with
// nothing over any cell) all unseen area is missed and the result is the plain one; with
// viewpoints asked higher than dmax allows, all of it is unreachable and nothing is added.
TEST(PlanFillGaps, AimsOnlyAtMissedSamples) {
  const auto p = make_problem(block_obstacles(), geometry::rectangle({0, 0}, {120, 120}), 2.0);
  const std::vector<Vec3> plan_wps{{20, 20, 60}, {60, 20, 60}, {100, 60, 70}};
  plan::VantageSetParams vp;
  vp.candidates.max_height_m = 80.0;
  vp.cover.target_fraction = 0.98;
  const auto plain = plan::plan_fill_gaps(*p->kernel, p->scene, p->area, plan_wps, vp, false);
  coverage::ReachabilityOptions ro;
  ro.dmax_m = 100;
  const auto r = plan::plan_fill_gaps(*p->kernel, p->scene, p->area, plan_wps, vp, false, &ro);
  ASSERT_TRUE(r.reachability.has_value());
  const double unseen = (1.0 - r.coverage_before) * p->target->total_area_m2();
  EXPECT_GT(unseen, 100.0);
  EXPECT_EQ(r.reachability->unreachable_area_m2, 0.0);
  EXPECT_NEAR(r.reachability->missed_area_m2, unseen, 1e-6 * unseen);
  EXPECT_EQ(r.route, plain.route);
  EXPECT_EQ(r.vantage.cover.reachable_fraction, plain.vantage.cover.reachable_fraction);
  ro.zmin_m = 150;  // no ray end within dmax is that high: nothing is reachable
  const auto none = plan::plan_fill_gaps(*p->kernel, p->scene, p->area, plan_wps, vp, false, &ro);
  EXPECT_NEAR(none.reachability->unreachable_area_m2, unseen, 1e-6 * unseen);
  EXPECT_EQ(none.added, 0u);
  EXPECT_EQ(none.route, plan_wps);
  EXPECT_EQ(none.coverage_before, r.coverage_before);
}

TEST(PlanGenerators, AreLookedUpByName) {
  plan::GeneratorParams gp;
  for (const auto& n : plan::waypoint_generator_names()) {
    const auto g = plan::make_waypoint_generator(n, gp);
    ASSERT_NE(g, nullptr) << n;
    EXPECT_EQ(g->name(), n);
  }
  EXPECT_EQ(plan::make_waypoint_generator("spiral", gp), nullptr);
}

TEST(PlanGenerators, CompareOnOneProblemByTheSameAudit) {
  const auto p = make_problem(paper_obstacles(), geometry::rectangle({0, 0}, {20, 20}), 0.5);
  plan::GeneratorParams gp;
  gp.lattice.height_m = 10.0;
  gp.art_gallery.zmax_m = 60.0;
  gp.greedy.candidates.max_height_m = 24.0;
  const plan::PlanningProblem problem{&p->scene, p->kernel.get(), &p->area, &p->obstacles};
  for (const auto& n : plan::waypoint_generator_names()) {
    const auto g = plan::make_waypoint_generator(n, gp)->generate(problem);
    ASSERT_FALSE(g.positions.empty()) << n;
    std::printf("%-12s %3zu waypoints, bound %s, audited %.4f\n", n.c_str(), g.positions.size(),
                g.bound ? std::to_string(static_cast<int>(*g.bound)).c_str() : "-", audited(*p, g.positions));
  }
}
