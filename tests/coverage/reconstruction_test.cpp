#include "vantage/coverage/reconstruction.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "support/scenes.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/parallel.hpp"
#include "vantage/core/rng.hpp"
#include "vantage/coverage/sampling.hpp"
#include "vantage/geometry/procedural.hpp"

using namespace vantage;
using namespace vantage::coverage;
using vantage::testing::plane_mesh;

namespace {

scene::Scene plane_scene(double x0, double y0, double size) {
  scene::Scene s;
  s.add_mesh(plane_mesh(x0, y0, size, 8));
  s.commit();
  return s;
}

std::vector<camera::Pose> poses(const std::vector<Vec3>& p) {
  std::vector<camera::Pose> out;
  for (const auto& v : p) out.push_back({v, {}});
  return out;
}

double sigmoid(double x, double x0, double k) { return 1.0 / (1.0 + std::exp(-k * (x - x0))); }

// The pair term of Smith et al. 2018, written out from the formula for a sample at s (normal up)
// and cameras a, b, with GSD g(range).
struct PairClosedForm {
  double q, alpha_deg, tri_cm;
};
template <class Gsd>
PairClosedForm closed_form(const Vec3& s, const Vec3& a, const Vec3& b, double dmax, const Gsd& gsd) {
  const double la = (a - s).norm(), lb = (b - s).norm();
  const double ca = (a - s).z() / la, cb = (b - s).z() / lb;  // cos θ with the normal +z
  const double alpha = std::acos((a - s).dot(b - s) / (la * lb));
  const double q = sigmoid(alpha, M_PI / 16, 32) * std::min(1 - la / dmax, 1 - lb / dmax) * (1 - sigmoid(alpha, M_PI / 4, 8)) *
                   std::min(ca, cb);
  return {q, alpha * 180 / M_PI, std::max(gsd(la, a), gsd(lb, b)) / std::sin(alpha)};
}

// Free samples on the plane z = 0, normal up.
Target samples_at(const std::vector<Vec3>& points) {
  Target t;
  for (const auto& p : points) t.add_sample(p, Vec3::UnitZ(), 0.25);
  return t;
}

}  // namespace

// Two cone cameras 20 m apart at 40 m over a plane: q, the parallax and tri_error of a sample
// seen by both are the closed form's; a sample only one camera sees scores 0.
TEST(Reconstruction, TwoConeCamerasMatchTheClosedForm) {
  const auto scene = plane_scene(-100, -100, 200);
  const Vec3 a(-10, 0, 40), b(10, 0, 40);
  const Target t = samples_at({Vec3(1, 2, 0), Vec3(45, 0, 0), Vec3(-3, -7, 0)});
  VisibilityOptions vis;
  vis.cone.fov_deg = 90;  // footprint radius 40 m: (45, 0) is seen from b alone
  ReconstructionOptions ro;
  ro.dmax_m = 100;
  ReconstructionAccumulator acc(poses({a, b}), vis, ro);
  const SampleReconstruction r = acc.add(scene, t);
  const auto gsd = [&](double l, const Vec3&) { return vis.optics.gsd_cm(l); };
  for (std::size_t s : {0u, 2u}) {
    const Vec3 p(t.x[s], t.y[s], t.z[s]);
    const PairClosedForm want = closed_form(p, a, b, ro.dmax_m, gsd);
    EXPECT_EQ(r.views[s], 2u);
    EXPECT_NEAR(r.recon[s], want.q, 1e-6 * want.q) << s;
    EXPECT_NEAR(r.parallax_deg[s], want.alpha_deg, 1e-5) << s;
    EXPECT_NEAR(r.tri_error_cm[s], want.tri_cm, 1e-6 * want.tri_cm) << s;
    EXPECT_GT(want.q, 0.05);  // a real score, not a near-zero that any bug would match
  }
  EXPECT_EQ(r.views[1], 1u);
  EXPECT_EQ(r.recon[1], 0.0f);
  EXPECT_EQ(r.parallax_deg[1], 0.0f);
  EXPECT_TRUE(std::isnan(r.tri_error_cm[1]));
  const Reconstruction whole = acc.finish();
  EXPECT_NEAR(whole.views_histogram[2], 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(whole.views_histogram[1], 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(whole.mean, (r.recon[0] + r.recon[2]) / 3.0, 1e-6);
}

// Frustum cameras at nadir: the GSD of each view is (pitch/f)·h on a plane, so tri_error is
// (pitch/f)·h / sin α; views at d_max or beyond do not count.
TEST(Reconstruction, TwoFrustumCamerasMatchTheClosedFormAndDmaxCuts) {
  const auto scene = plane_scene(-100, -100, 200);
  const Vec3 a(-8, 0, 50), b(8, 3, 50);
  const Target t = samples_at({Vec3(2, 1, 0)});
  VisibilityOptions vis;
  vis.frustum = camera::FrustumCamera{};
  const double k = vis.frustum->pixel_pitch_um() * 1e-6 / (vis.frustum->focal_mm * 1e-3);
  ReconstructionOptions ro;
  ro.dmax_m = 80;
  ReconstructionAccumulator acc(poses({a, b}), vis, ro);
  const SampleReconstruction r = acc.add(scene, t);
  const PairClosedForm want = closed_form(Vec3(2, 1, 0), a, b, ro.dmax_m, [&](double, const Vec3&) { return k * 50 * 100; });
  EXPECT_NEAR(r.recon[0], want.q, 1e-6 * want.q);
  EXPECT_NEAR(r.parallax_deg[0], want.alpha_deg, 1e-5);
  EXPECT_NEAR(r.tri_error_cm[0], want.tri_cm, 1e-6 * want.tri_cm);
  // d_max between the two ranges: one view left, nothing to pair.
  ro.dmax_m = 0.5 * ((a - Vec3(2, 1, 0)).norm() + (b - Vec3(2, 1, 0)).norm());
  ReconstructionAccumulator near(poses({a, b}), vis, ro);
  const SampleReconstruction one = near.add(scene, t);
  EXPECT_EQ(one.views[0], 1u);
  EXPECT_EQ(one.recon[0], 0.0f);
}

// Ten cameras on a ring: exact (the sum over all 45 pairs) when the bound allows 10 views; with
// a bound of 4 the sample keeps 4 views (6 pairs) and says it was bounded.
TEST(Reconstruction, BoundKeepsMaxViewsAndIsExactBelowIt) {
  const auto scene = plane_scene(-100, -100, 200);
  std::vector<Vec3> ring;
  for (int k = 0; k < 10; ++k) ring.emplace_back(15 * std::cos(k * 0.628), 15 * std::sin(k * 0.628), 40 + k);
  const Vec3 s(0.5, -0.5, 0);
  const Target t = samples_at({s});
  VisibilityOptions vis;
  vis.cone.fov_deg = 90;
  ReconstructionOptions ro;
  ro.dmax_m = 120;
  ro.max_views = 10;
  double exact = 0, alpha_max = 0;
  const auto gsd = [&](double l, const Vec3&) { return vis.optics.gsd_cm(l); };
  for (int i = 0; i < 10; ++i)
    for (int j = i + 1; j < 10; ++j) {
      const PairClosedForm p = closed_form(s, ring[i], ring[j], ro.dmax_m, gsd);
      exact += p.q, alpha_max = std::max(alpha_max, p.alpha_deg);
    }
  ReconstructionAccumulator all(poses(ring), vis, ro);
  const SampleReconstruction r = all.add(scene, t);
  EXPECT_NEAR(r.recon[0], exact, 1e-6 * exact);
  EXPECT_NEAR(r.parallax_deg[0], alpha_max, 1e-5);
  EXPECT_EQ(all.finish().samples_over_bound, 0u);
  ro.max_views = 4;
  ReconstructionAccumulator bounded(poses(ring), vis, ro);
  const SampleReconstruction rb = bounded.add(scene, t);
  EXPECT_EQ(rb.views[0], 10u);  // the views are counted before the bound
  EXPECT_LT(rb.recon[0], exact);
  EXPECT_GT(rb.recon[0], 0.0f);
  EXPECT_EQ(bounded.finish().samples_over_bound, 1u);
}

// d_max must be positive; the message names the option.
TEST(Reconstruction, NonPositiveDmaxIsAUsageError) {
  ReconstructionOptions ro;
  for (double d : {0.0, -5.0, static_cast<double>(NAN)}) {
    ro.dmax_m = d;
    try {
      ro.validate();
      FAIL() << "accepted " << d;
    } catch (const Error& e) {
      EXPECT_EQ(e.category(), ErrorCategory::kUsage);
      EXPECT_NE(std::string(e.what()).find("`recon_dmax`"), std::string::npos) << e.what();
    }
  }
}

// The default d_max: twice the median height over the surface (cameras at 30, 40 and 60 m: 80 m).
TEST(Reconstruction, DefaultDmaxIsTwiceTheMedianHeight) {
  const auto scene = plane_scene(-100, -100, 200);
  EXPECT_NEAR(default_reconstruction_dmax(scene, poses({{0, 0, 30}, {10, 0, 60}, {20, 0, 40}}), {}), 80.0, 1e-9);
  EXPECT_EQ(default_reconstruction_dmax(scene, poses({{500, 0, 30}}), {}), 0.0);  // no surface under it
}

namespace {

// Cone cameras at 60 m (fov 60°: footprints of radius 34.6 m) over a 400 × 100 m plane: group A
// (a 30 m square at x 40–70), group B (the same at x 330–360), and optionally a chain at y 55
// every 35 m from x 105 to 315; last, a camera beyond the plane.
std::vector<camera::Pose> two_groups(bool chain, std::vector<std::uint32_t>* chain_cameras = nullptr) {
  std::vector<Vec3> p = {{40, 40, 60},  {70, 40, 60},  {40, 70, 60},  {70, 70, 60},
                         {330, 40, 60}, {360, 40, 60}, {330, 70, 60}, {360, 70, 60}};
  if (chain)
    for (double x = 105; x <= 315; x += 35) {
      if (chain_cameras) chain_cameras->push_back(static_cast<std::uint32_t>(p.size()));
      p.emplace_back(x, 55, 60);
    }
  p.emplace_back(1000, 50, 60);  // over nothing: sees no sample
  return poses(p);
}

Reconstruction blocks_of(const scene::Scene& scene, const Target& t, const std::vector<camera::Pose>& cams) {
  VisibilityOptions vis;
  vis.cone.fov_deg = 60;
  ReconstructionOptions ro;
  ro.dmax_m = 200;
  ReconstructionAccumulator acc(cams, vis, ro);
  acc.add(scene, t);
  return acc.finish();
}

}  // namespace

// Two camera groups that co-see nothing are two blocks; the chain makes one block, and its
// links are the weak links (bridges).
TEST(Reconstruction, TwoGroupsAreTwoBlocksAndAChainJoinsThem) {
  scene::Scene scene;
  scene.add_mesh(plane_mesh(0, 0, 400, 8));
  scene.commit();
  SamplingOptions so;
  so.resolution_m = 1.0;
  const Target t = build_raster_target(scene, so);
  const Reconstruction apart = blocks_of(scene, t, two_groups(false));
  ASSERT_EQ(apart.graph.blocks.size(), 2u);
  EXPECT_EQ(apart.graph.blocks[0], (std::vector<std::uint32_t>{0, 1, 2, 3}));
  EXPECT_EQ(apart.graph.blocks[1], (std::vector<std::uint32_t>{4, 5, 6, 7}));
  EXPECT_TRUE(apart.graph.weak_links.empty());
  EXPECT_EQ(apart.graph.unlinked, (std::vector<std::uint32_t>{8}));
  EXPECT_EQ(apart.blind_cameras, 1u);
  std::vector<std::uint32_t> chain;
  const Reconstruction joined = blocks_of(scene, t, two_groups(true, &chain));
  ASSERT_EQ(joined.graph.blocks.size(), 1u);
  EXPECT_EQ(joined.graph.blocks[0].size(), 8 + chain.size());
  std::vector<std::pair<std::uint32_t, std::uint32_t>> want;
  for (std::size_t k = 0; k + 1 < chain.size(); ++k) want.emplace_back(chain[k], chain[k + 1]);
  EXPECT_EQ(joined.graph.weak_links, want);
  EXPECT_EQ(joined.graph.unlinked, (std::vector<std::uint32_t>{static_cast<std::uint32_t>(8 + chain.size())}));
}

namespace {

struct City {
  scene::Scene scene;
  SamplingOptions sampling;
  std::vector<camera::Pose> cameras;
};

// A 240 × 200 m procedural city at 1 m, 60 cameras at 50–80 m, every fourth one oblique.
City make_city() {
  City c;
  geometry::CityParams p;
  p.size_x_m = 240, p.size_y_m = 200, p.triangles = 12'000, p.seed = 5;
  c.scene.add_mesh(geometry::make_city(p));
  c.scene.commit();
  c.sampling.resolution_m = 1.0;
  Rng rng(3);
  for (int k = 0; k < 60; ++k) {
    camera::Pose pose;
    pose.position = Vec3(rng.uniform(0, 240), rng.uniform(0, 200), rng.uniform(50, 80));
    if (k % 4 == 0) pose.attitude = camera::Attitude{rng.uniform(0, 360), -55.0, 0.0};
    c.cameras.push_back(pose);
  }
  return c;
}

void expect_same(const Reconstruction& a, const Reconstruction& b) {
  EXPECT_EQ(a.mean, b.mean);
  EXPECT_EQ(a.p05, b.p05);
  EXPECT_EQ(a.share_at_target, b.share_at_target);
  EXPECT_EQ(a.views_histogram, b.views_histogram);
  EXPECT_EQ(a.parallax_p50_deg, b.parallax_p50_deg);
  EXPECT_EQ(a.links, b.links);
  EXPECT_EQ(a.graph.blocks, b.graph.blocks);
  EXPECT_EQ(a.graph.weak_links, b.graph.weak_links);
  EXPECT_EQ(a.samples_over_bound, b.samples_over_bound);
}

VisibilityOptions city_visibility() {
  VisibilityOptions vis;
  vis.frustum = camera::FrustumCamera{};
  return vis;
}

ReconstructionOptions city_options() {
  ReconstructionOptions ro;
  ro.dmax_m = 150;
  ro.max_views = 6;  // small, so that the bound is exercised too
  return ro;
}

}  // namespace

// The same numbers on 1 thread and on all of them, and traced whole or in bands of rows.
TEST(Reconstruction, IdenticalOnOneAndNThreadsAndTiled) {
  const City c = make_city();
  const Target whole = build_raster_target(c.scene, c.sampling);
  SampleReconstruction ref;
  Reconstruction ref_total;
  {
    ThreadLimit one(1);
    ReconstructionAccumulator acc(c.cameras, city_visibility(), city_options());
    ref = acc.add(c.scene, whole);
    ref_total = acc.finish();
  }
  EXPECT_GT(ref_total.samples_over_bound, 0u);
  EXPECT_GT(ref_total.mean, 0.0);
  ReconstructionAccumulator par(c.cameras, city_visibility(), city_options());
  const SampleReconstruction r = par.add(c.scene, whole);
  EXPECT_EQ(r.recon, ref.recon);
  EXPECT_EQ(r.parallax_deg, ref.parallax_deg);
  EXPECT_EQ(r.views, ref.views);
  for (std::size_t s = 0; s < whole.size(); ++s)
    ASSERT_TRUE(r.tri_error_cm[s] == ref.tri_error_cm[s] || (std::isnan(r.tri_error_cm[s]) && std::isnan(ref.tri_error_cm[s])));
  expect_same(par.finish(), ref_total);
  // Bands of 36 rows, added in reverse order: every sample's values are the whole target's.
  const RasterPlan plan = plan_raster(c.scene, c.sampling);
  ReconstructionAccumulator tiled(c.cameras, city_visibility(), city_options());
  const int rows = 36, tiles = (plan.frame.ny + rows - 1) / rows;
  for (int k = tiles - 1; k >= 0; --k) {
    const Target band = build_raster_band(c.scene, plan, k * rows, rows);
    const SampleReconstruction b = tiled.add(c.scene, band);
    for (std::size_t s = 0; s < band.size(); ++s) {
      const std::size_t cell = static_cast<std::size_t>(band.cell[s]) + static_cast<std::size_t>(band.row0) * band.nx;
      const auto w = static_cast<std::size_t>(whole.cell_sample[cell]);
      ASSERT_EQ(b.recon[s], ref.recon[w]) << cell;
      ASSERT_EQ(b.views[s], ref.views[w]) << cell;
    }
  }
  expect_same(tiled.finish(), ref_total);
}
