// The kernel's per-sample result arrays are not zeroed before it writes them (PerSample): every
// sample must still be written, seen or not, whichever way the kernel chooses to write the
// unseen ones (block by block where cameras are dense, a fill first where they are sparse).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "support/scenes.hpp"
#include "vantage/coverage/sampling.hpp"
#include "vantage/coverage/visibility.hpp"

using namespace vantage;
using namespace vantage::coverage;

namespace {

// Checks r against visible sets traced independently: the counts, the first camera (the lowest
// index whose set holds the sample) and, for unseen samples, every default.
void expect_matches_visible_sets(const VisibilityKernel& k, const std::vector<Vec3>& cams, const CoverageResult& r) {
  const std::size_t n = k.target().size();
  ASSERT_EQ(r.count.size(), n);
  const VisibleSets vs = k.visible_sets(cams);
  std::vector<std::uint32_t> count(n, 0), first(n, kNoCamera);
  for (std::size_t c = 0; c < cams.size(); ++c)
    for (auto s = vs.offsets[c]; s < vs.offsets[c + 1]; ++s) {
      ++count[vs.ids[s]];
      first[vs.ids[s]] = std::min(first[vs.ids[s]], static_cast<std::uint32_t>(c));
    }
  std::size_t wrong = 0, unseen = 0;
  for (std::size_t s = 0; s < n; ++s) {
    bool ok = r.count[s] == count[s] && r.first_camera[s] == first[s];
    if (count[s] == 0) {
      ++unseen;
      ok = ok && std::isinf(r.best_range_m[s]) && std::isinf(r.best_gsd_cm[s]);
    } else {
      ok = ok && std::isfinite(r.best_range_m[s]) && r.best_range_m[s] > 0;
    }
    wrong += ok ? 0 : 1;
  }
  EXPECT_EQ(wrong, 0u);
  EXPECT_GT(unseen, n / 10);  // the case has unseen samples to write
  EXPECT_LT(unseen, n);
}

}  // namespace

TEST(UnfilledResults, EverySampleIsWrittenWhereCamerasAreDenseOrSparse) {
  auto mesh = vantage::testing::plane_mesh(0, 0, 200, 4);
  vantage::testing::add_box(mesh, Vec3(120, 40, 0), Vec3(140, 60, 15));
  scene::Scene sc;
  sc.add_mesh(std::move(mesh));
  sc.commit();
  SamplingOptions so;
  so.resolution_m = 0.5;
  const Target t = build_raster_target(sc, so);
  const VisibilityKernel k(sc, t, VisibilityOptions{});
  // Everything seen several times first, so that the memory the next results reuse holds
  // counts, cameras and ranges that are not the defaults.
  std::vector<Vec3> everywhere, dense_left, sparse;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j) everywhere.emplace_back(12.5 + 25 * i, 12.5 + 25 * j, 45);
  // Dense over the left half (footprint bounds hold several samples per sample: written block by
  // block, the right half's blocks without a camera); two cameras (sparse: a fill first).
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 20; ++j) dense_left.emplace_back(5 + 10 * i, 5 + 10 * j, 40);
  sparse = {{50, 50, 30}, {150, 150, 40}};
  for (const auto* cams : {&dense_left, &sparse, &dense_left}) {
    { const CoverageResult before = k.accumulate(everywhere); }
    expect_matches_visible_sets(k, *cams, k.accumulate(*cams));
  }
}
