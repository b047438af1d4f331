// optimize --objective recon-p05's refinement (issue 27 item 6): on a scene built so that one
// height change helps (two cameras with too little parallax), and on the box city (never worse).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "support/kernel_world.hpp"
#include "support/scenes.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/parallel.hpp"
#include "vantage/coverage/sampling.hpp"
#include "vantage/optimize/altitude_study.hpp"
#include "vantage/optimize/recon_refine.hpp"

using namespace vantage;
using optimize::AltitudeConstraints;
using optimize::AltitudeParams;

namespace {

using World = vantage::testing::KernelWorld;

std::unique_ptr<World> make_world(geometry::TriangleMesh mesh, double resolution_m, double fov_deg = 90.0) {
  return vantage::testing::make_kernel_world(std::move(mesh), resolution_m, fov_deg);
}

double sigmoid(double x, double x0, double k) { return 1.0 / (1.0 + std::exp(-k * (x - x0))); }

// Smith et al.'s pair term of two cameras over an upward-facing sample p (closed form).
double pair_q(const Vec3& p, const Vec3& a, const Vec3& b, double dmax) {
  const Vec3 da = (a - p).normalized(), db = (b - p).normalized();
  const double alpha = std::acos(da.dot(db));
  return sigmoid(alpha, M_PI / 16, 32) * std::min(1 - (a - p).norm() / dmax, 1 - (b - p).norm() / dmax) *
         (1 - sigmoid(alpha, M_PI / 4, 8)) * std::min(da.z(), db.z());
}

// The p05 of a plan by a fresh trace of every camera and a fresh accumulator.
double fresh_p05(const World& w, const AltitudeConstraints& c, const std::vector<double>& z, double dmax) {
  std::vector<camera::Pose> poses;
  for (std::size_t i = 0; i < c.size(); ++i) poses.push_back({Vec3(c.xy(i).x(), c.xy(i).y(), z[i]), camera::Attitude{}});
  coverage::ReconstructionOptions o;
  o.dmax_m = dmax;
  coverage::ReconstructionAccumulator acc(poses, w.kernel->options(), o);
  acc.add(w.target, w.kernel->visible_sets(poses));
  return acc.finish().p05;
}

}  // namespace

// Two cameras 20 m apart over a 30 m plane, one at 100 m, one at 40 m. The pair term takes the
// smaller range term (the high camera's: 0.33 at d_max 150 m), and beside the low camera, on
// the side away from the high one, the two views nearly line up (at (−4.5, −0.5): 6° and 14°
// off the vertical, same azimuth, 7° of parallax, q = 0.03). Lowering the high camera (visited
// first) to ~40 m brings both terms up (p05 0.54 at 40/40). Raising the low one instead also
// lifts p05 (to 0.145 at 100/100): a coordinate search takes the first rise it finds, so the
// high camera comes first here.
TEST(ReconRefine, LowersTheCameraThatIsTooHigh) {
  const auto w = make_world(vantage::testing::plane_mesh(-5, -15, 30, 2), 1.0);
  AltitudeParams p;
  p.zmin_m = 10, p.zmax_m = 100, p.recon_dmax_m = 150, p.coverage_tolerance = 0.0;
  const AltitudeConstraints c(w->scene, {Vec2(0, 0), Vec2(20, 0)}, p);
  const std::vector<double> z0 = {100.0, 40.0};
  const auto r = optimize::refine_recon_p05(*w->kernel, c, z0);
  std::printf("p05 %.4f -> %.4f, coverage %.4f -> %.4f, z %.3f %.3f, %d sweeps, %llu evaluations\n", r.before.p05, r.after.p05,
              r.before.coverage, r.after.coverage, r.z[0], r.z[1], r.sweeps, static_cast<unsigned long long>(r.evaluations));
  // Every sample seen: the p05 of the seen samples is the target's, as a fresh audit gives it.
  EXPECT_NEAR(r.before.p05, fresh_p05(*w, c, z0, 150), 1e-6);
  EXPECT_NEAR(r.after.p05, fresh_p05(*w, c, r.z, 150), 1e-6);  // the incremental sets are the plan's
  EXPECT_EQ(r.after.p05, r.after.target_p05);
  EXPECT_GT(r.after.p05, r.before.p05 + 0.1);
  EXPECT_GE(r.after.coverage, r.before.coverage);  // tolerance 0: every sample still seen
  EXPECT_EQ(r.before.coverage, 1.0);
  EXPECT_TRUE(c.check(r.z).empty());
  EXPECT_GE(r.moves, 1u);
  EXPECT_LT(r.z[0], 60.0);
  EXPECT_GT(r.after.p05, 0.4);
  // The mechanism, in closed form: the pair term at the plane's centre rises with the move.
  const Vec3 centre(10, 0, 0);
  EXPECT_GT(pair_q(centre, Vec3(0, 0, r.z[0]), Vec3(20, 0, r.z[1]), 150), pair_q(centre, Vec3(0, 0, 100), Vec3(20, 0, 40), 150));
  // Deterministic on 1 and N threads.
  ThreadLimit one(1);
  const auto r1 = optimize::refine_recon_p05(*w->kernel, c, z0);
  EXPECT_EQ(r1.z, r.z);
  EXPECT_EQ(r1.after.p05, r.after.p05);
}

// A coverage tolerance forbids the moves that would lose the plane's edges.
TEST(ReconRefine, KeepsTheCoverageFloorAndConstraintsOnTheBoxCity) {
  auto m = vantage::testing::plane_mesh(0, 0, 120, 6);
  vantage::testing::add_box(m, Vec3(30, 30, 0), Vec3(50, 70, 25));
  vantage::testing::add_box(m, Vec3(70, 20, 0), Vec3(95, 45, 15));
  vantage::testing::add_box(m, Vec3(75, 70, 0), Vec3(90, 100, 40));
  const auto w = make_world(std::move(m), 3.0);
  AltitudeParams p;
  p.zmin_m = 15, p.zmax_m = 120, p.clearance_m = 5, p.separation_m = 5, p.coverage_tolerance = 0.002, p.max_sweeps = 2;
  std::vector<Vec2> xy;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) xy.emplace_back(20 + 40 * i, 20 + 40 * j);
  const AltitudeConstraints c(w->scene, xy, p);
  std::vector<double> z0(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) z0[i] = c.surface_z(i) + 60.0;
  const auto r = optimize::refine_recon_p05(*w->kernel, c, z0);
  std::printf("box city: p05 %.4f -> %.4f, mean %.4f -> %.4f, coverage %.4f -> %.4f, %d sweeps, %llu evaluations\n", r.before.p05,
              r.after.p05, r.before.mean, r.after.mean, r.before.coverage, r.after.coverage, r.sweeps,
              static_cast<unsigned long long>(r.evaluations));
  EXPECT_GT(r.dmax_m, 0.0);
  EXPECT_GE(r.after.p05, r.before.p05);
  EXPECT_GE(r.after.coverage, r.before.coverage - p.coverage_tolerance - 1e-12);
  EXPECT_TRUE(c.check(r.z).empty());
  EXPECT_NEAR(r.after.target_p05, fresh_p05(*w, c, r.z, r.dmax_m), 1e-6);
  EXPECT_GE(r.after.p05, r.after.target_p05);  // the unseen samples (q = 0) left out
}

// The study runs the refinement after the coverage-first optimizer for recon-p05 only.
TEST(ReconRefine, StudyRefinesForReconP05) {
  const auto w = make_world(vantage::testing::plane_mesh(-5, -15, 30, 2), 1.0);
  AltitudeParams p;
  p.zmin_m = 10, p.zmax_m = 100, p.recon_dmax_m = 150, p.objective = optimize::Objective::kReconP05;
  const AltitudeConstraints c(w->scene, {Vec2(0, 0), Vec2(20, 0)}, p);
  const auto s = optimize::study_altitudes(*w->kernel, c, {100.0, 40.0});
  ASSERT_TRUE(s.recon.has_value());
  EXPECT_EQ(s.result.z, s.recon->z);
  EXPECT_GE(s.recon->after.p05, s.recon->before.p05);
  EXPECT_GE(s.after.coverage, s.recon->before.coverage - p.coverage_tolerance);
  EXPECT_TRUE(c.check(s.result.z).empty());
  p.objective = optimize::Objective::kGsdMean;
  const AltitudeConstraints c2(w->scene, {Vec2(0, 0), Vec2(20, 0)}, p);
  EXPECT_FALSE(optimize::study_altitudes(*w->kernel, c2, {100.0, 40.0}).recon.has_value());
}

TEST(ReconRefine, ObjectiveNamesRoundTripAndABadOneListsThem) {
  EXPECT_EQ(optimize::parse_objective("recon-p05"), optimize::Objective::kReconP05);
  EXPECT_EQ(optimize::objective_name(optimize::Objective::kReconP05), "recon-p05");
  try {
    optimize::parse_objective("recon-p5");
    FAIL() << "no throw";
  } catch (const Error& e) {
    const std::string m = e.what();
    for (const char* name : {"gsd-mean", "gsd-p95", "height-mean", "recon-p05", "recon-p5"})
      EXPECT_NE(m.find(name), std::string::npos) << m;
  }
}
