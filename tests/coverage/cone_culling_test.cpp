// The kernel's culling (blocks, bucket rows and buckets its cone can reach over the lowest
// sample there) against every (sample, camera) pair: the pairs it finds inside the cone
// (CoverageResult::footprint_pairs) are exactly the pairs that pass the cone test, computed here
// pair by pair with the kernel's own float arithmetic. A bucket or row dropped too early would
// lose pairs; on steep relief with cameras low over valleys and high over peaks, wide and narrow
// cones, with and without a range limit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "vantage/core/rng.hpp"
#include "vantage/coverage/sampling.hpp"
#include "vantage/coverage/visibility.hpp"
#include "vantage/geometry/procedural.hpp"
#include "vantage/scene/scene.hpp"

using namespace vantage;

namespace {

struct Pairs {
  std::uint64_t in_cone = 0, in_cone_and_range = 0;
};

Pairs brute_force_pairs(const scene::Scene& s, const coverage::Target& t, const coverage::VisibilityKernel& k,
                        const std::vector<Vec3>& cams, const coverage::VisibilityOptions& vo) {
  const Vec3 o = s.origin();
  const float tan_half = static_cast<float>(vo.cone.tan_half()), tan2 = tan_half * tan_half;
  const float range2 = static_cast<float>(vo.max_range_m * vo.max_range_m);
  Pairs pairs;
  for (const Vec3& c : cams) {
    if (k.below_surface(c)) continue;  // the kernel traces nothing from under the surface
    const float cx = static_cast<float>(c.x() - o.x()), cy = static_cast<float>(c.y() - o.y()), cz = static_cast<float>(c.z() - o.z());
    for (std::size_t i = 0; i < t.size(); ++i) {
      const float dx = cx - static_cast<float>(t.x[i] - o.x()), dy = cy - static_cast<float>(t.y[i] - o.y());
      const float dz = cz - static_cast<float>(t.z[i] - o.z());
      const float rh2 = dx * dx + dy * dy;
      const bool cone = dz > 0.0f && rh2 <= dz * dz * tan2;
      pairs.in_cone += cone ? 1 : 0;
      pairs.in_cone_and_range += (cone && rh2 + dz * dz <= range2) ? 1 : 0;
    }
  }
  return pairs;
}

}  // namespace

TEST(ConeCulling, FindsEveryPairInsideTheConeOnSteepRelief) {
  geometry::MountainParams mp;
  mp.triangles = 60'000;
  mp.relief_m = 900.0;        // steep: the reach over a valley is far larger than over a ridge
  mp.feature_size_m = 400.0;
  scene::Scene s;
  s.add_mesh(geometry::make_mountains(mp));
  s.commit();
  coverage::SamplingOptions so;
  so.resolution_m = 8.0;
  const auto target = coverage::build_raster_target(s, so);
  const Aabb3 b = s.bounds();
  Rng rng(11);
  std::vector<Vec3> cams;
  for (int n = 0; n < 40; ++n) {
    const double x = rng.uniform(b.min.x(), b.max.x()), y = rng.uniform(b.min.y(), b.max.y());
    const auto top = s.top_surface(x, y);
    if (!top) continue;
    // From 20 m over the ground to far above the highest peak.
    cams.emplace_back(x, y, top->position.z() + (n % 4 == 0 ? 20.0 : rng.uniform(50.0, 1200.0)));
  }
  ASSERT_GE(cams.size(), 35u);
  for (double fov : {40.0, 90.0, 150.0})
    for (double range : {static_cast<double>(INFINITY), 400.0}) {
      SCOPED_TRACE(testing::Message() << "fov " << fov << " range " << range);
      coverage::VisibilityOptions vo;
      vo.cone.fov_deg = fov;
      vo.max_range_m = range;
      const coverage::VisibilityKernel k(s, target, vo);
      const auto r = k.accumulate(cams);
      const Pairs p = brute_force_pairs(s, target, k, cams, vo);
      if (!std::isfinite(range)) {
        EXPECT_EQ(r.footprint_pairs, p.in_cone);
      } else {
        // With a range limit the kernel also skips buckets wholly out of range: pairs in the cone
        // but out of range may go uncounted, never a pair within range.
        EXPECT_LE(r.footprint_pairs, p.in_cone);
        EXPECT_GE(r.footprint_pairs, p.in_cone_and_range);
        EXPECT_LT(p.in_cone_and_range, p.in_cone);  // the limit really cuts
      }
      EXPECT_GT(p.in_cone_and_range, 1'000u);
    }
}
