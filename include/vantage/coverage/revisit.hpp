#pragma once
/// Revisit intervals of persistent surveillance (paper Sec. 2.2.2, 3.3.2): every aircraft flies
/// its loop again and again over a horizon; each camera position along a loop is an observation
/// at a time; per target sample the kernel keeps only accumulators (first and last observation,
/// longest gap, visits) in time order, never the time series itself.
#include <cstdint>
#include <vector>

#include "vantage/core/types.hpp"
#include "vantage/coverage/target.hpp"
#include "vantage/coverage/visibility.hpp"

namespace vantage::coverage {

/// One aircraft's loop as timed camera positions over one period: it is at positions[i] at
/// times times_s[i] − offset_s + k·period_s for every integer k (offset: how far along its
/// loop it starts, seconds). times_s ascending in [0, period_s).
struct TimedRoute {
  std::vector<Vec3> positions;
  std::vector<double> times_s;
  double period_s = 0.0;
  double offset_s = 0.0;
};

struct RevisitSettings {
  double horizon_s = 0.0;  ///< the schedule is observed over [0, horizon) and treated as periodic in it
  /// Two observations closer than this belong to one visit (the sample stays in view between
  /// consecutive cameras); a longer gap ends the visit. Seconds, > 0.
  double continuous_s = 1.0;
  /// Throws a usage error naming --horizon when the horizon is not positive and finite.
  void validate() const;
};

/// Per sample revisit accumulators (indexed like the target's samples) and the summary.
struct RevisitResult {
  double horizon_s = 0.0;
  /// Longest gap between two observations, the wrap-around gap (first + horizon − last)
  /// included: the revisit interval, seconds. +inf when never seen; the horizon when seen once.
  std::vector<float> revisit_s;
  /// Mean time between visits (gaps longer than continuous_s, wrap included), seconds; +inf
  /// when never seen; 0 when never out of view.
  std::vector<float> mean_gap_s;
  std::vector<std::uint32_t> observations;  ///< cameras that saw the sample over the horizon
  std::uint64_t events = 0;                 ///< camera positions over the horizon (all aircraft)
};

/// Area-weighted summary of the revisit interval over the samples seen at least once.
struct RevisitSummary {
  double mean_s = 0.0, p50_s = 0.0, p95_s = 0.0, max_s = 0.0;
  double seen_share = 0.0;  ///< area share seen at least once
  /// Area-weighted mean of the per-sample mean gap over the seen samples, seconds.
  double mean_gap_s = 0.0;
};

/// Revisit over `routes` flown together. Visibility of each distinct camera position is traced
/// once (VisibilityKernel::visible_sets); the observations are then replayed in time order
/// (ties by route, then position) per block of samples, so the result is the same on 1 or N
/// threads. Cost: the kernel over Σ positions, plus O(events · blocks · log) + O(observations).
/// Throws a usage error for a bad horizon, vantage::Error (internal) for a route whose sizes or
/// times are inconsistent.
RevisitResult revisit(const VisibilityKernel& kernel, const std::vector<TimedRoute>& routes, const RevisitSettings& settings);

/// The area-weighted summary of `result` over `target`. O(samples log samples).
RevisitSummary summarize_revisit(const Target& target, const RevisitResult& result);

/// Area share of the whole target whose revisit interval is ≤ within_s seconds. O(samples).
double revisited_within_share(const Target& target, const RevisitResult& result, double within_s);

}  // namespace vantage::coverage
