// Fill-gaps for reconstructability (plan/recon_fill.hpp).
#include "vantage/plan/recon_fill.hpp"

#include <gtest/gtest.h>

#include <string>

#include "support/scenes.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/parallel.hpp"
#include "vantage/coverage/sampling.hpp"
#include "vantage/geometry/extrude.hpp"

using namespace vantage;

namespace {

// A 60 m square with one 10 m block in it, sampled at 2 m.
struct Scene {
  scene::Scene scene;
  geometry::MultiPolygon area = geometry::rectangle({0, 0}, {60, 60});
  std::unique_ptr<coverage::Target> target;
  std::unique_ptr<coverage::VisibilityKernel> kernel;
  explicit Scene(bool frustum) {
    geometry::Prism block;
    block.footprint.outer = {{25, 25}, {35, 25}, {35, 35}, {25, 35}};
    block.height_m = 10.0;
    block.source = "test";
    scene.add_mesh(geometry::extrude_scene({block}, {-5, -5}, {65, 65}));
    scene.commit();
    coverage::SamplingOptions so;
    so.area = area;
    so.resolution_m = 2.0;
    target = std::make_unique<coverage::Target>(coverage::build_raster_target(scene, so));
    coverage::VisibilityOptions vo;
    if (frustum) vo.frustum = camera::FrustumCamera{};
    kernel = std::make_unique<coverage::VisibilityKernel>(scene, *target, vo);
  }
  // The share at q ≥ target of `poses`, as `vantage audit --reconstructability` measures it.
  double audited(const std::vector<camera::Pose>& poses, const coverage::ReconstructionOptions& ro) const {
    coverage::ReconstructionAccumulator acc(poses, kernel->options(), ro);
    acc.add(scene, *target);
    return acc.finish().share_at_target;
  }
};

plan::ReconFillParams params(double share) {
  plan::ReconFillParams p;
  p.candidates.heights_m = {25.0, 35.0};
  p.candidates.spacing_factor = 0.4;
  p.recon.dmax_m = 80.0;
  p.target_share = share;
  return p;
}

std::vector<camera::Pose> with(std::vector<camera::Pose> plan, const std::vector<camera::Pose>& added) {
  plan.insert(plan.end(), added.begin(), added.end());
  return plan;
}

}  // namespace

TEST(ReconFill, RaisesTheShareAtTargetToTheAimAndNeverLowersIt) {
  const Scene s(false);
  const std::vector<camera::Pose> plan{{{15, 15, 40}, {}}, {{45, 45, 40}, {}}};
  const auto p = params(0.9);
  const plan::ReconFillResult r = plan::plan_recon_fill(*s.kernel, s.scene, s.area, plan, p);
  ASSERT_EQ(r.status, plan::ReconFillStatus::kReached)
      << plan::recon_fill_status_name(r.status) << " " << r.share_before << " -> " << r.share_after << " with " << r.added.size()
      << " of " << r.candidates;
  EXPECT_GT(r.added.size(), 0u);
  EXPECT_LT(r.share_before, 0.9);
  EXPECT_GE(r.share_after, 0.9);
  // The audit's figures (tabulated angle term, 24-view bound) agree with the greedy's count.
  const double before = s.audited(plan, p.recon), after = s.audited(with(plan, r.added), p.recon);
  EXPECT_NEAR(before, r.share_before, 0.01);
  EXPECT_NEAR(after, r.share_after, 0.01);
  EXPECT_GT(after, before);
  // Every prefix of the additions keeps the share at least where it was (a view only adds pairs).
  double last = before;
  for (std::size_t k = 1; k <= r.added.size(); ++k) {
    const std::vector<camera::Pose> some(r.added.begin(), r.added.begin() + static_cast<std::ptrdiff_t>(k));
    const double share = s.audited(with(plan, some), p.recon);
    EXPECT_GE(share, last - 1e-12) << k;
    last = share;
  }
  // The filled plan is at the aim: filling it again adds nothing.
  const auto none = plan::plan_recon_fill(*s.kernel, s.scene, s.area, with(plan, r.added), p);
  EXPECT_TRUE(none.added.empty());
  EXPECT_EQ(none.status, plan::ReconFillStatus::kReached);
}

TEST(ReconFill, SaysWhyItStoppedShort) {
  const Scene s(false);
  const std::vector<camera::Pose> plan{{{15, 15, 40}, {}}};
  auto p = params(1.0);
  p.recon.target = 1e6;  // no sample can reach it: every candidate only makes progress
  p.max_added = 3;
  const auto capped = plan::plan_recon_fill(*s.kernel, s.scene, s.area, plan, p);
  EXPECT_EQ(capped.status, plan::ReconFillStatus::kMaxAdded);
  EXPECT_EQ(capped.added.size(), 3u);
  p.max_added = 0;
  const auto all = plan::plan_recon_fill(*s.kernel, s.scene, s.area, plan, p);
  EXPECT_EQ(all.status, plan::ReconFillStatus::kCandidatesExhausted);
  EXPECT_EQ(all.share_after, 0.0);
  EXPECT_GT(all.added.size(), 3u);
  EXPECT_LE(all.added.size(), all.candidates);
}

TEST(ReconFill, PitchCandidatesAreObliqueFrusta) {
  const Scene s(true);
  const std::vector<camera::Pose> plan{{{30, 30, 40}, {}}};
  auto p = params(0.9);
  p.pitch_candidates_deg = {30.0};
  const auto r = plan::plan_recon_fill(*s.kernel, s.scene, s.area, plan, p);
  ASSERT_GT(r.added.size(), 0u);
  EXPECT_EQ(r.candidates % 4, 0u);  // four headings per position
  for (const auto& pose : r.added) {
    EXPECT_DOUBLE_EQ(pose.attitude.pitch_deg, -60.0);
    const double y = pose.attitude.yaw_deg;
    EXPECT_TRUE(y == 0.0 || y == 90.0 || y == 180.0 || y == 270.0) << y;
  }
  // Tilted 30° towards the east, the frustum sees ground east of the camera: the centre of what
  // it sees lies about h·tan 30° east (at 30 m over open ground 17 m; the block shifts it a little).
  const camera::Pose east{{10, 50, 30}, {90.0, -60.0, 0.0}};
  std::vector<std::uint32_t> ids;
  s.kernel->visible_samples(east, ids);
  ASSERT_GT(ids.size(), 10u);
  double mx = 0.0, my = 0.0;
  for (const std::uint32_t id : ids) mx += s.target->x[id], my += s.target->y[id];
  mx /= static_cast<double>(ids.size()), my /= static_cast<double>(ids.size());
  EXPECT_GT(mx - 10.0, 10.0);
  EXPECT_LT(std::abs(my - 50.0), 8.0);
}

TEST(ReconFill, BadPitchOrObliqueConeIsAUsageError) {
  for (const double bad : {90.0, -5.0, 120.0}) {
    auto p = params(0.9);
    p.pitch_candidates_deg = {0.0, bad};
    try {
      p.validate(true);
      ADD_FAILURE() << bad;
    } catch (const Error& e) {
      EXPECT_EQ(e.category(), ErrorCategory::kUsage);
      EXPECT_NE(std::string(e.what()).find("`pitch_candidates`"), std::string::npos) << e.what();
    }
  }
  auto p = params(0.9);
  p.pitch_candidates_deg = {30.0};
  EXPECT_THROW(p.validate(false), Error);
  EXPECT_NO_THROW(p.validate(true));
}

TEST(ReconFill, SameCamerasOnOneAndManyThreads) {
  const Scene s(true);
  const std::vector<camera::Pose> plan{{{15, 15, 40}, {}}, {{45, 45, 40}, {}}};
  auto p = params(0.9);
  p.pitch_candidates_deg = {0.0, 45.0};
  const auto many = plan::plan_recon_fill(*s.kernel, s.scene, s.area, plan, p);
  plan::ReconFillResult one;
  {
    const ThreadLimit limit(1);
    one = plan::plan_recon_fill(*s.kernel, s.scene, s.area, plan, p);
  }
  ASSERT_EQ(one.added.size(), many.added.size());
  for (std::size_t k = 0; k < one.added.size(); ++k) {
    EXPECT_EQ(one.added[k].position, many.added[k].position) << k;
    EXPECT_EQ(one.added[k].attitude.yaw_deg, many.added[k].attitude.yaw_deg) << k;
    EXPECT_EQ(one.added[k].attitude.pitch_deg, many.added[k].attitude.pitch_deg) << k;
  }
  EXPECT_EQ(one.share_after, many.share_after);
}
