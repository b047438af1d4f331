#pragma once
/// Occlusion-aware vantage sets on any mesh (what the paper's Algorithm 1 cannot do): candidate
/// viewpoints, their visible sets by ray tracing, then lazy-greedy set cover to a target
/// coverage. Also the set cover behind fill-gaps, which starts from an existing plan's cover.
#include <cstdint>
#include <vector>

#include "vantage/coverage/visibility.hpp"
#include "vantage/plan/candidates.hpp"
#include "vantage/plan/set_cover.hpp"

namespace vantage::plan {

struct VantageSetParams {
  CandidateParams candidates;
  SetCoverParams cover;  ///< min_separation_m is C1 (Table 4: c1 = 1 m)
  VantageSetParams() { cover.min_separation_m = 1.0; }
  void validate() const {
    candidates.validate();
    cover.validate();
  }
};

struct VantageSetResult {
  std::vector<Vec3> waypoints;  ///< in the order the greedy chose them
  CandidateSet candidates;
  SetCoverResult cover;               ///< coverage fractions of the target's area
  std::size_t visible_set_bytes = 0;  ///< memory of the compact (run) visible sets
  std::uint64_t visible_ids = 0;      ///< total visible (candidate, sample) pairs
  std::uint64_t rays_cast = 0;
  double trace_seconds = 0.0, cover_seconds = 0.0;
};

/// Visible sets of `cameras` as runs, traced in chunks so that the uncompressed ids of only one
/// chunk exist at a time. Parallel inside each chunk.
RunSets trace_run_sets(const coverage::VisibilityKernel& kernel, const std::vector<Vec3>& cameras,
                       std::uint64_t* rays_cast = nullptr);

/// Candidates over `area`, traced by `kernel` (whose scene and target are those of the problem),
/// greedily covered to params.cover.target_fraction. `initially_covered` (one flag per target
/// sample, or empty) counts as covered before the first choice. An unreachable target is a
/// status in the result, not an error.
VantageSetResult plan_vantage_sets(const coverage::VisibilityKernel& kernel, const scene::Scene& scene,
                                   const geometry::MultiPolygon& area, const VantageSetParams& params,
                                   const std::vector<std::uint8_t>& initially_covered = {});

}  // namespace vantage::plan
