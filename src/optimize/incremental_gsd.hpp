#pragma once
// Per-sample best and second-best GSD of a plan, with the cameras they come from, so that a
// probe of one camera at another height gives the plan's mean (and 95th percentile) GSD exactly
// without touching the state, and an accepted move updates it in O(its footprints). Private to
// optimize.
#include <cstdint>
#include <limits>
#include <vector>

#include "incremental_coverage.hpp"
#include "vantage/core/types.hpp"
#include "vantage/coverage/visibility.hpp"

namespace vantage::optimize::detail {

class IncrementalGsd {
 public:
  /// Fixed-point GSD: 10^6 quanta per cm (0.1 µm), so that Σ area units × GSD is an exact
  /// integer sum that no order of updates changes (the kernel's float ranges are coarser).
  static constexpr double kQuantaPerCm = 1e6;
  static constexpr std::int64_t kNone = std::numeric_limits<std::int64_t>::max();
  static constexpr std::uint32_t kNoCamera = std::numeric_limits<std::uint32_t>::max();

  /// `xy` are the cameras' fixed horizontal positions; `percentile` keeps the histogram the
  /// 95th percentile needs (log bins of 1e-4 relative width). `cov` must outlive the object.
  IncrementalGsd(const coverage::VisibilityKernel& kernel, const IncrementalCoverage& cov, std::vector<Vec2> xy, bool percentile);

  /// Quantised GSD of sample s from camera c at local z. Deterministic (double arithmetic).
  std::int64_t gsd_q(std::size_t camera, double z, std::uint32_t s) const;

  /// Rebuilds every sample's best two from the coverage's visible sets at heights `z`.
  void rebuild(const std::vector<double>& z);
  /// Mean GSD (cm) of the covered samples, area-weighted; 0 when none.
  double mean_cm() const { return mean_of(sum_, units_); }
  /// Area-weighted 95th percentile (cm): the upper edge of the bin where the cumulative area
  /// reaches 95 %; 0 when none. Needs `percentile`.
  double p95_cm() const;

  /// Whether camera i, at squared slant range d2 (m², the kernel's single precision) from
  /// sample s, can change s's best GSD: nobody else sees s, or i would be at least as close
  /// as the other cameras' best. The samples a probe must trace; the rest keep the others'
  /// value whatever i sees. Conservative by 1e-4 on d2 (float vs double ranges). Thread-safe.
  bool could_improve(std::uint32_t i, std::uint32_t s, float d2) const {
    const std::int64_t others = o1_[s] == i ? q2_[s] : q1_[s];
    if (others == kNone) return true;
    const double reach = (static_cast<double>(others) + 0.5) / quanta_per_m_;
    return static_cast<double>(d2) < reach * reach * (1.0 + 1e-4);
  }

  /// could_improve for a whole bucket of the kernel's sample index: false only when camera i,
  /// at squared slant range at least min_d2 (m²) from every sample of bucket b, can change none
  /// of their best GSDs (could_improve would reject each). The bound is the bucket's largest
  /// "others' best" (the second best where i may hold the first). O(1), thread-safe.
  bool could_improve_bucket(std::uint32_t i, std::uint32_t b, float min_d2) const {
    const std::int64_t others = (bucket_owner_lo_[b] <= i && i <= bucket_owner_hi_[b]) ? bucket_q2_[b] : bucket_q1_[b];
    if (others == kNone) return true;
    const double reach = (static_cast<double>(others) + 0.5) / quanta_per_m_;
    return static_cast<double>(min_d2) < reach * reach * (1.0 + 1e-4);
  }

  /// The samples of camera i's current set (`old_ids`) whose best GSD comes from i: the only
  /// ones a probe of i at another height can make worse. O(|old_ids|), once per visit.
  std::vector<std::uint32_t> owned(std::size_t i, const std::vector<std::uint32_t>& old_ids) const;

  /// The plan's objective with camera i at height z seeing `ids` (any order; at least every
  /// sample could_improve accepts) instead of its current set, given by `owned_ids`
  /// (owned()); the state is unchanged. O(|owned_ids| + |ids|) (+ log bins each for p95,
  /// which edits the histogram and restores it: not concurrent then). Visits of cameras whose
  /// footprints are disjoint may run concurrently: they touch disjoint bytes of the scratch mark.
  double mean_with(std::size_t i, double z, const std::vector<std::uint32_t>& owned_ids,
                   const std::vector<std::uint32_t>& ids) const;
  double p95_with(std::size_t i, double z, const std::vector<std::uint32_t>& owned_ids, const std::vector<std::uint32_t>& ids);

  /// Camera i moved to z and sees `ids` (already in the coverage) instead of `old_ids`. Samples
  /// whose best two held i are recomputed from the cameras in `neighbours` (every camera that
  /// can share a sample with i). O(Σ footprints of the neighbours).
  void move(std::size_t i, double z, const std::vector<std::uint32_t>& old_ids, const std::vector<std::uint32_t>& ids,
            const std::vector<double>& z_all, const std::vector<std::uint32_t>& neighbours);

 private:
  double mean_of(__int128 sum, std::int64_t units) const {
    return units > 0 ? static_cast<double>(sum) / static_cast<double>(units) / kQuantaPerCm : 0.0;
  }
  int bin(std::int64_t q) const;
  double reach(double z) const;  // footprint radius bound of a camera at height z (m)
  void fenwick_add(int b, std::int64_t w);
  double fenwick_quantile(std::int64_t total_units, double fraction) const;
  void push(std::uint32_t s, std::uint32_t camera, std::int64_t q);
  // Recomputes the bounds of bucket b from its samples' best two. O(samples of b).
  void refresh_bucket(std::uint32_t b);
  // Applies f(s) to every id of the union of two ascending lists, once each.
  template <class F>
  static void for_union(const std::vector<std::uint32_t>& a, const std::vector<std::uint32_t>& b, F&& f);
  // f(s, best GSD of s with the probe) for every s of owned_ids ∪ ids whose best GSD changes.
  template <class F>
  void for_changes(std::size_t i, double z, const std::vector<std::uint32_t>& owned_ids, const std::vector<std::uint32_t>& ids,
                   F&& f) const;

  const coverage::VisibilityKernel* kernel_;  // pointers, not references: the state is copyable (snapshots)
  const IncrementalCoverage* cov_;
  std::vector<Vec2> xy_;
  std::vector<std::int64_t> q1_, q2_;
  std::vector<std::uint32_t> o1_, o2_;
  __int128 sum_ = 0;        // Σ units × q1 over covered samples
  std::int64_t units_ = 0;  // Σ units over covered samples
  bool percentile_ = false;
  std::vector<std::int64_t> tree_;  // Fenwick tree of area units per log bin
  // Per bucket of the kernel's index (its samples in CSR): the largest best and second-best
  // GSD of its samples and the range of cameras that hold a best, for could_improve_bucket.
  std::vector<std::uint32_t> sample_bucket_, bucket_start_, bucket_samples_;
  std::vector<std::int64_t> bucket_q1_, bucket_q2_;
  std::vector<std::uint32_t> bucket_owner_lo_, bucket_owner_hi_;
  std::vector<char> bucket_flag_;                          // scratch of move
  mutable std::vector<std::uint8_t> mark_;                 // 2: seen by the probe (scratch of for_changes)
  double quanta_per_m_ = 0.0;                              // GSD quanta per metre of slant range
  double zmin_ = std::numeric_limits<double>::infinity();  // lowest target sample
  double range_cap_m_ = std::numeric_limits<double>::infinity();
  double reach_margin_m_ = 0.0;
};

}  // namespace vantage::optimize::detail
