#include "vantage/coverage/reachability.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "support/scenes.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/parallel.hpp"
#include "vantage/core/rng.hpp"
#include "vantage/coverage/metrics.hpp"
#include "vantage/coverage/sampling.hpp"
#include "vantage/coverage/surface_target.hpp"
#include "vantage/coverage/visibility.hpp"
#include "vantage/geometry/procedural.hpp"

using namespace vantage;
using namespace vantage::coverage;
using vantage::testing::add_box;
using vantage::testing::plane_mesh;
using vantage::testing::segment_hits_box;

namespace {

// A 200 m plane with a 60 × 60 m slab floating 5–6 m over its middle (a bridge deck, a canopy).
const Vec3 kSlabLo(-30, -30, 5), kSlabHi(30, 30, 6);

geometry::TriangleMesh slab_mesh() {
  geometry::TriangleMesh m = plane_mesh(-100, -100, 200, 8);
  add_box(m, kSlabLo, kSlabHi);
  return m;
}

ReachabilityOptions slab_options() {
  ReachabilityOptions o;
  o.dmax_m = 60;  // every ray end is ≥ 60·cos 75° = 15.5 m up: over the slab's top too, above zmin
  o.zmin_m = 4;
  return o;
}

std::vector<std::uint8_t> none_seen(const Target& t) { return std::vector<std::uint8_t>(t.size(), 0); }

std::vector<camera::Pose> poses(const std::vector<Vec3>& p) {
  std::vector<camera::Pose> out;
  for (const auto& v : p) out.push_back({v, {}});
  return out;
}

}  // namespace

// The directions: as many as asked, unit, within the incidence limit of the normal, spread over
// the whole cone, the same for a key and turned for another.
TEST(Reachability, DirectionsAreStratifiedInTheConeAndTurnedPerSample) {
  ReachabilityOptions o = slab_options();
  const Vec3 n = Vec3(1, 0.5, 0.2).normalized();
  const auto a = reach_directions(n, 7, o), b = reach_directions(n, 7, o), c = reach_directions(n, 8, o);
  ASSERT_EQ(a.size(), 64u);
  double lo = 1, hi = -1;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_NEAR(a[k].norm(), 1.0, 1e-12);
    const double cos_theta = a[k].dot(n);
    EXPECT_GE(cos_theta, std::cos(75.0 * M_PI / 180) - 1e-12);
    lo = std::min(lo, cos_theta), hi = std::max(hi, cos_theta);
    EXPECT_EQ(a[k], b[k]);
  }
  EXPECT_NEAR(hi, 1.0, 1e-12);                          // the normal itself
  EXPECT_NEAR(lo, std::cos(75.0 * M_PI / 180), 1e-12);  // out to the limit
  EXPECT_GT((a[1] - c[1]).norm(), 1e-6);                // another sample, another turn
  EXPECT_NEAR(a[1].dot(n), c[1].dot(n), 1e-12);         // of the same rings
  Vec3 mean = Vec3::Zero();
  for (const auto& d : a) mean += d - d.dot(n) * n;  // the tangent parts cancel: no side favoured
  EXPECT_LT(mean.norm() / 64, 0.05);
}

// Ground under the slab's middle is unreachable, ground near its edge and in the open is missed;
// every sample's class is the one a closed-form segment–box test over the same directions gives.
TEST(Reachability, FloatingSlabHidesTheGroundUnderItsMiddle) {
  scene::Scene scene;
  scene.add_mesh(slab_mesh());
  scene.commit();
  Target t;
  for (int k = 0; k <= 40; ++k) t.add_sample(Vec3(k, 0.3 * k, 0), Vec3::UnitZ(), 1.0);  // centre to 40 m out
  t.add_sample(Vec3(0, 0, 6), Vec3::UnitZ(), 1.0);                                      // the slab's top
  t.add_sample(Vec3(0, 0, 5), -Vec3::UnitZ(), 1.0);                                     // its underside
  const ReachabilityOptions o = slab_options();
  ReachabilityAccumulator acc(o);
  const std::vector<Reach> r = acc.add(scene, t, none_seen(t));
  std::size_t unreachable = 0;
  for (std::size_t s = 0; s + 2 < t.size(); ++s) {
    const Vec3 p = Vec3(t.x[s], t.y[s], t.z[s]) + 0.01 * Vec3::UnitZ();
    bool counts = false;
    for (const Vec3& d : reach_directions(Vec3::UnitZ(), reach_key(t, s), o))
      counts = counts || !segment_hits_box(p, p + o.dmax_m * d, kSlabLo, kSlabHi);
    EXPECT_EQ(r[s], counts ? Reach::kMissed : Reach::kUnreachable) << "sample at x = " << t.x[s];
    unreachable += r[s] == Reach::kUnreachable ? 1 : 0;
  }
  EXPECT_EQ(r[0], Reach::kUnreachable);  // 30 m from every edge, beyond 5 m · tan 75° = 18.7 m
  EXPECT_EQ(r[40], Reach::kMissed);      // in the open
  EXPECT_EQ(r[25], Reach::kMissed);      // 5 m in from the edge: low rays leave under it
  EXPECT_GE(unreachable, 8u);            // ground within ~11 m of the middle at least
  EXPECT_EQ(r[t.size() - 2], Reach::kMissed);
  EXPECT_EQ(r[t.size() - 1], Reach::kUnreachable);  // faces the ground 5 m below
  const Reachability total = acc.result();
  EXPECT_EQ(total.unseen_samples, t.size());
  EXPECT_DOUBLE_EQ(total.unreachable_area_m2, double(unreachable + 1));
  EXPECT_DOUBLE_EQ(total.missed_area_m2, double(t.size() - unreachable - 1));
}

// The surface target of the slab scene, a plan over one corner: the ground under the slab's
// middle is unreachable, open ground the plan left out is missed, the seen area is neither, and
// the two classes add up to the audit's unseen area.
TEST(Reachability, SurfaceTargetClassesSumToTheUnseenArea) {
  scene::Scene scene;
  const geometry::TriangleMesh mesh = slab_mesh();
  scene.add_mesh(mesh);
  scene.commit();
  SurfaceSamplingOptions so;
  so.resolution_m = 2.0;
  const Target t = build_surface_target(scene, mesh, so);
  VisibilityOptions vis;
  const VisibilityKernel kernel(scene, t, vis);
  const CoverageResult cov = kernel.accumulate(poses({Vec3(-70, -70, 40), Vec3(-50, -70, 40)}));
  const CoverageMetrics m = compute_metrics(t, cov);
  ASSERT_GT(m.coverage, 0.01);
  ASSERT_LT(m.coverage, 0.5);
  ReachabilityAccumulator acc(slab_options());
  const std::vector<Reach> r = acc.add(scene, t, cov.count);
  double under_middle = 0, under_middle_unreachable = 0, far_open = 0, far_open_missed = 0;
  for (std::size_t s = 0; s < t.size(); ++s) {
    EXPECT_EQ(r[s] == Reach::kSeen, cov.count[s] > 0);
    const bool ground = t.z[s] < 0.5 && t.nz_[s] > 0.9;
    if (ground && std::hypot(t.x[s], t.y[s]) < 10) under_middle += 1, under_middle_unreachable += r[s] == Reach::kUnreachable;
    if (ground && t.x[s] > 50 && t.y[s] > 50) far_open += 1, far_open_missed += r[s] == Reach::kMissed;
  }
  ASSERT_GT(under_middle, 10);
  ASSERT_GT(far_open, 100);
  EXPECT_EQ(under_middle_unreachable, under_middle);
  EXPECT_EQ(far_open_missed, far_open);
  const Reachability total = acc.result();
  EXPECT_GT(total.unreachable_area_m2, 3600.0 * 0.3);  // the shade under the slab (and its underside)
  EXPECT_NEAR(total.unreachable_area_m2 + total.missed_area_m2, m.uncovered_area_m2, 1e-6 * m.uncovered_area_m2);
  EXPECT_NEAR(total.unseen_area_m2, m.uncovered_area_m2, 1e-6 * m.uncovered_area_m2);
}

// Open ground with no occluders has no unreachable area: every unseen cell is missed.
TEST(Reachability, PlaneWithoutOccludersHasNoUnreachableArea) {
  scene::Scene scene;
  scene.add_mesh(plane_mesh(0, 0, 100, 4));
  scene.commit();
  SamplingOptions so;
  so.resolution_m = 1.0;
  const Target t = build_raster_target(scene, so);
  const VisibilityKernel kernel(scene, t, VisibilityOptions{});
  const CoverageResult cov = kernel.accumulate(std::vector<Vec3>{Vec3(20, 20, 30)});
  const CoverageMetrics m = compute_metrics(t, cov);
  ASSERT_GT(m.uncovered_area_m2, 5000.0);
  ReachabilityOptions o = slab_options();
  o.dmax_m = 20;  // rays at 75° end 5.2 m up: above zmin
  ReachabilityAccumulator acc(o);
  acc.add(scene, t, cov.count);
  const Reachability total = acc.result();
  EXPECT_EQ(total.unreachable_area_m2, 0.0);
  EXPECT_EQ(total.unreachable_samples, 0u);
  EXPECT_NEAR(total.missed_area_m2, m.uncovered_area_m2, 1e-9 * m.uncovered_area_m2);
  // Asking for viewpoints higher than any ray can reach within dmax makes all of it unreachable.
  o.zmin_m = 25;
  ReachabilityAccumulator high(o);
  high.add(scene, t, cov.count);
  EXPECT_NEAR(high.result().unreachable_area_m2, m.uncovered_area_m2, 1e-9 * m.uncovered_area_m2);
}

// The same classes on 1 thread and on all, and over the raster whole or in bands of rows added
// in reverse order.
TEST(Reachability, IdenticalOnOneAndNThreadsAndTiled) {
  geometry::CityParams p;
  p.size_x_m = 160, p.size_y_m = 120, p.triangles = 10'000, p.seed = 5;
  scene::Scene scene;
  scene.add_mesh(geometry::make_city(p));
  scene.commit();
  SamplingOptions so;
  so.resolution_m = 1.0;
  const Target whole = build_raster_target(scene, so);
  const VisibilityKernel kernel(scene, whole, VisibilityOptions{});
  const CoverageResult cov = kernel.accumulate(std::vector<Vec3>{Vec3(40, 60, 60), Vec3(100, 40, 60)});
  // Viewpoints 25 m over the surface within 20 m: the ground and the middles of roofs are
  // unreachable, roof edges (over the street below) are missed — both classes, for the check.
  ReachabilityOptions o;
  o.dmax_m = 20, o.zmin_m = 25, o.seed = 9;
  std::vector<Reach> ref;
  Reachability ref_total;
  {
    ThreadLimit one(1);
    ReachabilityAccumulator acc(o);
    ref = acc.add(scene, whole, cov.count);
    ref_total = acc.result();
  }
  EXPECT_GT(ref_total.unreachable_samples, 100u);
  EXPECT_GT(ref_total.missed_area_m2, 100.0);
  ReachabilityAccumulator par(o);
  EXPECT_EQ(par.add(scene, whole, cov.count), ref);
  const Reachability pr = par.result();
  EXPECT_EQ(pr.unreachable_area_m2, ref_total.unreachable_area_m2);
  EXPECT_EQ(pr.missed_area_m2, ref_total.missed_area_m2);
  EXPECT_EQ(pr.rays_traced, ref_total.rays_traced);
  const RasterPlan plan = plan_raster(scene, so);
  ReachabilityAccumulator tiled(o);
  const int rows = 28, tiles = (plan.frame.ny + rows - 1) / rows;
  for (int k = tiles - 1; k >= 0; --k) {
    const Target band = build_raster_band(scene, plan, k * rows, rows);
    std::vector<std::uint32_t> count(band.size());
    for (std::size_t s = 0; s < band.size(); ++s)
      count[s] =
          cov.count[static_cast<std::size_t>(whole.cell_sample[band.cell[s] + static_cast<std::size_t>(band.row0) * band.nx])];
    const std::vector<Reach> b = tiled.add(scene, band, count);
    for (std::size_t s = 0; s < band.size(); ++s) {
      const std::size_t cell = static_cast<std::size_t>(band.cell[s]) + static_cast<std::size_t>(band.row0) * band.nx;
      ASSERT_EQ(b[s], ref[static_cast<std::size_t>(whole.cell_sample[cell])]) << cell;
    }
  }
  const Reachability tr = tiled.result();
  EXPECT_EQ(tr.unreachable_area_m2, ref_total.unreachable_area_m2);
  EXPECT_EQ(tr.missed_area_m2, ref_total.missed_area_m2);
  EXPECT_EQ(tr.unseen_samples, ref_total.unseen_samples);
}

TEST(Reachability, BadOptionsAreUsageErrors) {
  for (int k = 0; k < 4; ++k) {
    ReachabilityOptions o = slab_options();
    const char* name = k == 0 ? "reach_rays" : k == 1 ? "reach_zmin" : k == 2 ? "reach_incidence" : "recon_dmax";
    if (k == 0) o.rays = 0;
    if (k == 1) o.zmin_m = -1;
    if (k == 2) o.max_incidence_deg = 95;
    if (k == 3) o.dmax_m = 0;
    try {
      o.validate();
      ADD_FAILURE() << name;
    } catch (const Error& e) {
      EXPECT_EQ(e.category(), ErrorCategory::kUsage);
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
}
