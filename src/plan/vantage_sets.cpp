#include "vantage/plan/vantage_sets.hpp"

#include <algorithm>
#include <chrono>

#include "vantage/core/clock.hpp"

namespace vantage::plan {

namespace {
// Cameras traced per chunk: enough to keep every thread busy, few enough that one chunk's
// uncompressed ids (a few hundred thousand per camera at most) stay small.
constexpr std::size_t kTraceChunk = 128;

}  // namespace

RunSets trace_run_sets(const coverage::VisibilityKernel& kernel, const std::vector<Vec3>& cameras, std::uint64_t* rays_cast) {
  RunSets sets;
  for (std::size_t b = 0; b < cameras.size(); b += kTraceChunk) {
    const std::vector<Vec3> chunk(cameras.begin() + static_cast<std::ptrdiff_t>(b),
                                  cameras.begin() + static_cast<std::ptrdiff_t>(std::min(cameras.size(), b + kTraceChunk)));
    const auto vs = kernel.visible_sets(chunk);
    if (rays_cast) *rays_cast += vs.rays_cast;
    for (std::size_t c = 0; c < vs.cameras(); ++c)
      sets.add_set(vs.ids.data() + vs.offsets[c], static_cast<std::size_t>(vs.offsets[c + 1] - vs.offsets[c]));
  }
  return sets;
}

VantageSetResult plan_vantage_sets(const coverage::VisibilityKernel& kernel, const scene::Scene& scene,
                                   const geometry::MultiPolygon& area, const VantageSetParams& params,
                                   const std::vector<std::uint8_t>& initially_covered) {
  params.validate();
  VantageSetResult r;
  const auto t0 = std::chrono::steady_clock::now();
  r.candidates = make_candidates(scene, area, params.candidates);
  const RunSets sets = trace_run_sets(kernel, r.candidates.positions, &r.rays_cast);
  r.trace_seconds = seconds_since(t0);
  r.visible_set_bytes = sets.bytes();
  r.visible_ids = sets.elements();
  const auto t1 = std::chrono::steady_clock::now();
  r.cover = greedy_set_cover(sets, kernel.target().area_m2, params.cover, initially_covered, r.candidates.positions);
  r.cover_seconds = seconds_since(t1);
  for (std::uint32_t s : r.cover.chosen) r.waypoints.push_back(r.candidates.positions[s]);
  return r;
}

}  // namespace vantage::plan
