#include "vantage/coverage/visibility.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "support/scenes.hpp"
#include "vantage/coverage/metrics.hpp"
#include "vantage/coverage/sampling.hpp"

using namespace vantage;
using namespace vantage::coverage;
using vantage::testing::add_box;
using vantage::testing::plane_mesh;
using vantage::testing::segment_hits_box;

namespace {

scene::Scene make_scene(geometry::TriangleMesh m) {
  scene::Scene s;
  s.add_mesh(std::move(m));
  s.commit();
  return s;
}

// A box standing on a square plane (`size` m from the origin, `cells` per side), sampled as a
// raster target. Kept in one object because a VisibilityKernel refers to both.
struct BoxOnPlane {
  scene::Scene scene;
  Target target;
};

BoxOnPlane box_on_plane(double size, int cells, const Vec3& lo, const Vec3& hi, double resolution_m) {
  auto mesh = plane_mesh(0, 0, size, cells);
  add_box(mesh, lo, hi);
  BoxOnPlane w{make_scene(std::move(mesh)), {}};
  SamplingOptions so;
  so.resolution_m = resolution_m;
  w.target = build_raster_target(w.scene, so);
  return w;
}

double covered_area(const Target& t, const CoverageResult& r) {
  double a = 0;
  for (std::size_t s = 0; s < t.size(); ++s)
    if (r.count[s] > 0) a += t.area_m2[s];
  return a;
}

}  // namespace

// The covered area of a cone over a plane is π(h·tan(α/2))². Cells count when their centre is
// inside the disc, so the raster estimate lies between the areas of discs of radius R ∓ r/√2.
TEST(Visibility, ConeOverPlaneMatchesAnalyticArea) {
  const auto scene = make_scene(plane_mesh(0, 0, 200, 8));
  SamplingOptions so;
  so.resolution_m = 0.5;
  const Target t = build_raster_target(scene, so);
  for (double fov : {60.0, 90.0, 120.0}) {
    for (double h : {20.0, 40.0}) {
      VisibilityOptions vo;
      vo.cone.fov_deg = fov;
      VisibilityKernel k(scene, t, vo);
      const auto r = k.accumulate({Vec3(100.3, 99.7, h)});
      const double R = h * std::tan(fov * M_PI / 360.0);
      if (R > 99) continue;  // disc must stay on the plane
      const double exact = M_PI * R * R;
      const double slack = so.resolution_m / std::sqrt(2.0);
      const double got = covered_area(t, r);
      EXPECT_LE(got, M_PI * (R + slack) * (R + slack)) << "fov " << fov << " h " << h;
      EXPECT_GE(got, M_PI * (R - slack) * (R - slack)) << "fov " << fov << " h " << h;
      // In practice the estimate is far tighter than the bound: within 0.5 %.
      EXPECT_NEAR(got / exact, 1.0, 0.005) << "fov " << fov << " h " << h;
      EXPECT_EQ(r.rays_cast, r.camera_seen[0]);  // nothing occludes a plane
    }
  }
}

// Every ground sample whose line of sight passes through a shrunk copy of the box must be
// hidden; every one whose line misses a grown copy must be seen. The margin (5 cm) only
// excuses samples on the shadow's edge.
TEST(Visibility, BoxShadowMatchesAnalyticShadow) {
  auto mesh = plane_mesh(-60, -60, 120, 6);
  const Vec3 lo(8, -6, 0), hi(16, 6, 20);
  add_box(mesh, lo, hi);
  const auto scene = make_scene(mesh);
  SamplingOptions so;
  so.resolution_m = 0.5;
  const Target t = build_raster_target(scene, so);
  const Vec3 cam(0, 0, 50);
  VisibilityKernel k(scene, t, VisibilityOptions{});
  const auto r = k.accumulate({cam});
  const Vec3 m(0.05, 0.05, 0.05);
  int hidden_checked = 0, seen_checked = 0;
  for (std::size_t s = 0; s < t.size(); ++s) {
    const Vec3 p(t.x[s], t.y[s], t.z[s]);
    if (p.z() > 1.0) continue;                                         // box top: checked below
    if ((cam.head<2>() - p.head<2>()).norm() > 50.0 - 0.05) continue;  // cone edge
    if (p.x() > lo.x() - 0.3 && p.x() < hi.x() + 0.3 && p.y() > lo.y() - 0.3 && p.y() < hi.y() + 0.3) continue;
    if (segment_hits_box(p, cam, lo + m, hi - m)) {
      EXPECT_EQ(r.count[s], 0u) << "sample " << p.transpose() << " should be in the shadow";
      ++hidden_checked;
    } else if (!segment_hits_box(p, cam, lo - m, hi + m)) {
      EXPECT_EQ(r.count[s], 1u) << "sample " << p.transpose() << " should be seen";
      ++seen_checked;
    }
  }
  EXPECT_GT(hidden_checked, 800);  // the shadow is a real region (about 240 m² = 950 cells)
  EXPECT_GT(seen_checked, 20000);
  // The box top is in view.
  const int ci = static_cast<int>((12 - t.x0) / t.resolution_m), cj = static_cast<int>((0 - t.y0) / t.resolution_m);
  const auto top = t.cell_sample[static_cast<std::size_t>(cj) * t.nx + ci];
  ASSERT_GE(top, 0);
  EXPECT_NEAR(t.z[top], 20.0, 1e-4);
  EXPECT_EQ(r.count[top], 1u);
}

TEST(Visibility, WallHidesSampleBehindIt) {
  auto ground = plane_mesh(-50, -50, 100, 2, -1.0);
  Target t;
  t.add_sample(Vec3(10, 0, 0), Vec3(0, 0, 1), 1.0);
  const Vec3 cam(-10, 0, 30);  // horizontal distance 20 < 30·tan 45°
  {
    const auto scene = make_scene(ground);
    VisibilityKernel k(scene, t, VisibilityOptions{});
    EXPECT_EQ(k.accumulate({cam}).count[0], 1u) << "without the wall the sample is seen";
  }
  auto walled = ground;
  add_box(walled, Vec3(0, -20, -1), Vec3(1, 20, 25));  // the line of sight crosses x = 0..1 at z ≈ 15
  const auto scene = make_scene(walled);
  VisibilityKernel k(scene, t, VisibilityOptions{});
  EXPECT_EQ(k.accumulate({cam}).count[0], 0u) << "behind the wall the sample is hidden";
}

TEST(Visibility, BackFacingSampleIsUnseen) {
  const auto scene = make_scene(plane_mesh(-50, -50, 100, 2, -5.0));
  Target t;
  t.add_sample(Vec3(5, 0, 0), Vec3(1, 0, 0.2), 1.0);    // faces away from a camera at -x
  t.add_sample(Vec3(-5, 0, 0), Vec3(-1, 0, 0.2), 1.0);  // faces the camera
  VisibilityKernel k(scene, t, VisibilityOptions{});
  const auto r = k.accumulate({Vec3(-2, 0, 20)});
  EXPECT_EQ(r.count[0], 0u);
  EXPECT_EQ(r.count[1], 1u);
}

TEST(Visibility, HistogramSumsToTargetAreaAndUniqueAreasToAtMostCovered) {
  const BoxOnPlane w = box_on_plane(100, 4, Vec3(40, 40, 0), Vec3(55, 60, 30), 1.0);
  const Target& t = w.target;
  VisibilityKernel k(w.scene, t, VisibilityOptions{});
  const std::vector<Vec3> cams = {{20, 20, 35}, {70, 30, 40}, {50, 80, 45}, {30, 70, 25}};
  const auto r = k.accumulate(cams);
  const auto m = compute_metrics(t, r);
  double hist = 0, weighted = 0, seen = 0, unique = 0;
  for (std::size_t c = 0; c < m.multiplicity_histogram_m2.size(); ++c) {
    hist += m.multiplicity_histogram_m2[c];
    weighted += c * m.multiplicity_histogram_m2[c];
  }
  for (std::size_t c = 0; c < cams.size(); ++c) {
    seen += r.camera_seen_area_m2[c];
    unique += r.camera_unique_area_m2[c];
  }
  EXPECT_NEAR(hist, m.target_area_m2, 1e-6);
  EXPECT_NEAR(m.target_area_m2, 100.0 * 100.0, 1e-6);
  EXPECT_NEAR(weighted, seen, 1e-6);  // Σ k·area_k = Σ per-camera seen areas
  EXPECT_LE(unique, m.covered_area_m2 + 1e-9);
  EXPECT_GT(m.coverage, 0.3);
  EXPECT_LT(m.coverage, 1.0);
  EXPECT_NEAR(m.covered_area_m2 + m.uncovered_area_m2, m.target_area_m2, 1e-9);
}

TEST(Visibility, VisibleSetsAgreeWithAccumulate) {
  const BoxOnPlane w = box_on_plane(100, 4, Vec3(30, 30, 0), Vec3(45, 70, 20), 1.0);
  const Target& t = w.target;
  VisibilityKernel k(w.scene, t, VisibilityOptions{});
  const std::vector<Vec3> cams = {{20, 50, 30}, {60, 50, 30}, {50, 10, 50}};
  const auto r = k.accumulate(cams);
  const auto vs = k.visible_sets(cams);
  std::vector<std::uint32_t> count(t.size(), 0);
  for (std::size_t c = 0; c < cams.size(); ++c) {
    EXPECT_EQ(vs.offsets[c + 1] - vs.offsets[c], r.camera_seen[c]);
    for (auto s = vs.offsets[c]; s < vs.offsets[c + 1]; ++s) ++count[vs.ids[s]];
  }
  EXPECT_EQ(count, plain_copy(r.count));
  EXPECT_EQ(vs.rays_cast, r.rays_cast);
}

// The filtered trace is the unfiltered visible set restricted to the samples the filter keeps,
// and it traces rays only for those: here, samples within 38 m of the camera (slant range; it flies 30 m up).
TEST(Visibility, FilteredSamplesAreTheVisibleSetWithinTheFilter) {
  const BoxOnPlane w = box_on_plane(100, 4, Vec3(30, 30, 0), Vec3(45, 70, 20), 1.0);
  const Target& t = w.target;
  VisibilityKernel k(w.scene, t, VisibilityOptions{});
  const Vec3 cam(20, 50, 30);
  std::vector<std::uint32_t> all, kept;
  const auto rays_all = k.visible_samples(cam, all);
  struct Limit {
    double r2;
    static bool keep(const void* c, std::uint32_t, float d2) { return d2 < static_cast<const Limit*>(c)->r2; }
  } limit{38.0 * 38.0};
  const auto rays_kept = k.visible_samples_if(cam, &Limit::keep, &limit, kept);
  std::sort(kept.begin(), kept.end());
  std::vector<std::uint32_t> expected;
  for (std::uint32_t s : all) {
    const double dx = cam.x() - t.x[s], dy = cam.y() - t.y[s], dz = cam.z() - t.z[s];
    const double d2 = dx * dx + dy * dy + dz * dz;
    ASSERT_GT(std::abs(d2 - limit.r2), 1e-3) << "a sample on the limit: float and double may disagree";
    if (d2 < limit.r2) expected.push_back(s);
  }
  ASSERT_GT(expected.size(), 100u);
  ASSERT_LT(expected.size(), all.size());
  EXPECT_EQ(kept, expected);
  EXPECT_LT(rays_kept, rays_all);
  EXPECT_GE(rays_kept, kept.size());
}

// The bucket filter's range bound is below the range of every sample of the bucket (in the
// kernel's own single precision), for cameras inside, beside and above the buckets' boxes.
TEST(Visibility, BucketRangeBoundIsBelowEverySampleOfTheBucket) {
  const BoxOnPlane w = box_on_plane(100, 4, Vec3(30, 30, 0), Vec3(45, 70, 20), 1.0);
  const Target& t = w.target;
  VisibilityKernel k(w.scene, t, VisibilityOptions{});
  const std::vector<std::uint32_t> bucket = k.sample_buckets();
  ASSERT_EQ(bucket.size(), t.size());
  struct Record {
    mutable std::vector<float> min_d2;
    static bool keep(const void*, std::uint32_t, float) { return true; }
    static bool keep_bucket(const void* c, std::uint32_t b, float d2) {
      static_cast<const Record*>(c)->min_d2[b] = d2;
      return d2 >= 0.0f;
    }
  };
  for (const Vec3& cam : {Vec3(20, 50, 30), Vec3(37.3, 50.1, 25), Vec3(60, 12, 80)}) {
    Record rec{std::vector<float>(k.bucket_count(), -1.0f)};
    std::vector<std::uint32_t> ids;
    k.visible_samples_if(cam, &Record::keep, &Record::keep_bucket, &rec, ids);
    std::size_t asked = 0;
    for (std::size_t s = 0; s < t.size(); ++s) {
      const float b = rec.min_d2[bucket[s]];
      if (b < 0.0f) continue;  // bucket outside the footprint bound: never asked
      ++asked;
      const double dx = cam.x() - t.x[s], dy = cam.y() - t.y[s], dz = cam.z() - t.z[s];
      EXPECT_LE(b, dx * dx + dy * dy + dz * dz) << "sample " << s;
    }
    EXPECT_GT(asked, 100u);
  }
}

// The skip mask drops the samples others see before any ray; the per-bucket count of open
// samples drops whole buckets before their cone test: both give the visible set outside the
// mask, here the samples with x ≥ 20 m of a camera at x = 20 m.
TEST(Visibility, SkippedSamplesAndClosedBucketsAreLeftOut) {
  const BoxOnPlane w = box_on_plane(100, 4, Vec3(30, 30, 0), Vec3(45, 70, 20), 1.0);
  const Target& t = w.target;
  VisibilityKernel k(w.scene, t, VisibilityOptions{});
  const Vec3 cam(20, 50, 30);
  std::vector<std::uint32_t> skip(t.size(), 0), open(k.bucket_count(), 0);
  const std::vector<std::uint32_t> bucket = k.sample_buckets();
  for (std::size_t s = 0; s < t.size(); ++s) {
    skip[s] = t.x[s] < 20.0 ? 1u : 0u;
    open[bucket[s]] += 1u - skip[s];
  }
  std::vector<std::uint32_t> all, masked, bucketed;
  k.visible_samples(cam, all);
  const auto rays_masked = k.visible_samples_unless(cam, skip.data(), masked);
  const auto rays_bucketed = k.visible_samples_unless(cam, skip.data(), open.data(), bucketed);
  std::vector<std::uint32_t> expected;
  for (std::uint32_t s : all)
    if (!skip[s]) expected.push_back(s);
  std::sort(masked.begin(), masked.end());
  std::sort(bucketed.begin(), bucketed.end());
  ASSERT_GT(expected.size(), 100u);
  ASSERT_LT(expected.size(), all.size());
  EXPECT_EQ(masked, expected);
  EXPECT_EQ(bucketed, expected);
  EXPECT_EQ(rays_masked, rays_bucketed);
  EXPECT_GE(rays_bucketed, expected.size());
}

// A bucket filter that honours its contract changes nothing but the work: the same samples as
// the sample filter alone, with the sample filter asked fewer times (whole buckets skipped).
TEST(Visibility, BucketFilterSkipsBucketsWithoutChangingTheSet) {
  const BoxOnPlane w = box_on_plane(100, 4, Vec3(30, 30, 0), Vec3(45, 70, 20), 1.0);
  VisibilityKernel k(w.scene, w.target, VisibilityOptions{});
  const Vec3 cam(20, 50, 30);
  struct Limit {
    double r2;
    mutable std::size_t asked = 0;
    static bool keep(const void* c, std::uint32_t, float d2) {
      const auto& l = *static_cast<const Limit*>(c);
      ++l.asked;
      return d2 < l.r2;
    }
    static bool keep_bucket(const void* c, std::uint32_t, float min_d2) { return min_d2 < static_cast<const Limit*>(c)->r2; }
  };
  Limit plain{38.0 * 38.0}, bucketed{38.0 * 38.0};
  std::vector<std::uint32_t> a, b;
  const auto rays_a = k.visible_samples_if(cam, &Limit::keep, &plain, a);
  const auto rays_b = k.visible_samples_if(cam, &Limit::keep, &Limit::keep_bucket, &bucketed, b);
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  ASSERT_GT(a.size(), 100u);
  EXPECT_EQ(a, b);
  EXPECT_EQ(rays_a, rays_b);
  // Within 38 m of a camera 30 m up: a disc of radius 23 m of the 30 m footprint (59 % of its
  // area); the 4 m buckets across the disc's rim are still asked (measured: 80 % of the calls).
  EXPECT_LT(bucketed.asked, plain.asked * 9 / 10);
  EXPECT_GT(bucketed.asked, plain.asked / 2);
}

TEST(Visibility, CameraInsideBoxSeesNothing) {
  const BoxOnPlane w = box_on_plane(100, 2, Vec3(40, 40, 0), Vec3(60, 60, 30), 2.0);
  const Target& t = w.target;
  VisibilityKernel k(w.scene, t, VisibilityOptions{});
  EXPECT_TRUE(k.below_surface(Vec3(50, 50, 10)));
  const auto r = k.accumulate({Vec3(50, 50, 10)});
  EXPECT_EQ(r.cameras_below_surface, 1u);
  EXPECT_EQ(r.rays_cast, 0u);
}

TEST(Visibility, RangeAndGsdLimitsShrinkTheFootprint) {
  const auto scene = make_scene(plane_mesh(0, 0, 200, 4));
  SamplingOptions so;
  so.resolution_m = 0.5;
  const Target t = build_raster_target(scene, so);
  VisibilityOptions vo;
  vo.max_range_m = 50.0;  // camera at 40 m: slant range 50 m ⇒ horizontal radius 30 m
  VisibilityKernel k(scene, t, vo);
  const double got = covered_area(t, k.accumulate({Vec3(100, 100, 40)}));
  EXPECT_NEAR(got / (M_PI * 30.0 * 30.0), 1.0, 0.01);
  VisibilityOptions vg;
  vg.max_gsd_cm = vg.optics.gsd_cm(50.0);  // the same limit expressed as GSD
  VisibilityKernel kg(scene, t, vg);
  EXPECT_NEAR(covered_area(t, kg.accumulate({Vec3(100, 100, 40)})), got, 1e-6);
}

TEST(Visibility, RecordedRaysAreTheKernelsRays) {
  const BoxOnPlane w = box_on_plane(100, 4, Vec3(40, 40, 0), Vec3(55, 60, 30), 1.0);
  const Target& t = w.target;
  VisibilityKernel k(w.scene, t, VisibilityOptions{});
  const std::vector<Vec3> cams = {{20, 20, 35}, {70, 30, 40}};
  const auto r = k.accumulate(cams);
  auto rec = k.record_rays(cams);
  EXPECT_EQ(rec.rays, r.rays_cast);
  std::uint64_t seen = 0;
  for (auto s : r.camera_seen) seen += s;
  EXPECT_EQ(k.trace_recorded(rec), r.rays_cast - seen);  // occluded = cast - seen
}

// A camera's seen and unique areas are summed in doubles over a block whose slot areas make
// that exact, else term by term into an ExactSum; both give the same bits. One sample no camera
// sees is given an area that forces the term-by-term sums (under 2⁻¹⁷ m², or so large that the
// block's total is past the doubles' exact range): the sums of the seen samples must not change.
TEST(Visibility, SeenAreasAreTheSameBitsSummedInDoublesOrTermByTerm) {
  BoxOnPlane w = box_on_plane(64, 4, Vec3(20, 20, 0), Vec3(30, 30, 8), 1.0);
  ASSERT_EQ(w.target.size(), 64u * 64u);  // one block of the kernel (64 x 64 cells)
  for (std::size_t s = 0; s < w.target.size(); ++s) w.target.area_m2[s] = 0.3f + 0.013f * static_cast<float>(s % 11);
  const std::vector<Vec3> cams = {{40, 40, 25}, {45, 30, 20}, {35, 50, 22}, {50, 50, 18}};
  std::size_t corner = 0;  // the sample nearest (0, 0): 50 m and more from every camera, which reach 25 m
  for (std::size_t s = 0; s < w.target.size(); ++s)
    if (w.target.x[s] + w.target.y[s] < w.target.x[corner] + w.target.y[corner]) corner = s;
  Target tiny = w.target, huge = w.target;
  tiny.area_m2[corner] = 1e-6f;
  huge.area_m2[corner] = 1e12f;
  const VisibilityKernel k(w.scene, w.target, VisibilityOptions{});
  const CoverageResult r = k.accumulate(cams);
  EXPECT_EQ(r.count[corner], 0u);
  for (const Target* t : {&tiny, &huge}) {
    const CoverageResult o = VisibilityKernel(w.scene, *t, VisibilityOptions{}).accumulate(cams);
    EXPECT_EQ(o.count, r.count);
    for (std::size_t c = 0; c < cams.size(); ++c) {
      EXPECT_TRUE(o.camera_seen_area_sum[c] == r.camera_seen_area_sum[c]) << "camera " << c;
      EXPECT_TRUE(o.camera_unique_area_sum[c] == r.camera_unique_area_sum[c]) << "camera " << c;
    }
  }
  // And the sums are those of the samples each camera sees (seen), and sees alone (unique).
  for (std::size_t c = 0; c < cams.size(); ++c) {
    std::vector<std::uint32_t> ids;
    k.visible_samples(cams[c], ids);
    ASSERT_GT(ids.size(), 100u);
    double seen = 0, unique = 0;
    for (const std::uint32_t s : ids) {
      seen += w.target.area_m2[s];
      if (r.count[s] == 1) unique += w.target.area_m2[s];
    }
    EXPECT_NEAR(r.camera_seen_area_m2[c], seen, 1e-5 * seen) << "camera " << c;
    EXPECT_NEAR(r.camera_unique_area_m2[c], unique, 1e-5 * seen) << "camera " << c;
    EXPECT_GT(r.camera_unique_area_m2[c], 0.0) << "camera " << c;
  }
}
