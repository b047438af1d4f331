#pragma once
/// Summary metrics of a coverage result: fraction, areas, multiplicity histogram, GSD
/// statistics and the largest uncovered regions.
#include <span>
#include <vector>

#include "vantage/coverage/result.hpp"
#include "vantage/coverage/target.hpp"

namespace vantage::coverage {

/// A connected uncovered region of a raster target (8-connected cells).
struct Hole {
  double area_m2 = 0.0;
  Vec2 centroid = Vec2::Zero();  ///< area-weighted, input coordinates
  std::size_t cells = 0;
};

struct CoverageMetrics {
  double coverage = 0.0;  ///< area-weighted fraction of target samples seen at least once, 0..1
  double covered_area_m2 = 0.0;
  double target_area_m2 = 0.0;
  double uncovered_area_m2 = 0.0;
  std::vector<double> multiplicity_histogram_m2;  ///< [k] = area seen exactly k times
  std::size_t samples = 0;
  std::size_t covered_samples = 0;
  // Best GSD over seen samples (cm); 0 when nothing is seen.
  double gsd_min_cm = 0.0, gsd_mean_cm = 0.0, gsd_median_cm = 0.0, gsd_p95_cm = 0.0, gsd_max_cm = 0.0;
  std::vector<Hole> holes;     ///< largest first, at most max_holes
  std::size_t hole_count = 0;  ///< all uncovered regions
};

/// O(samples). Holes only for raster targets.
CoverageMetrics compute_metrics(const Target& target, const CoverageResult& result, std::size_t max_holes = 10);

/// Sets the gsd_* fields of `m` from the best GSD of every seen sample (reorders `gsd`).
/// O(n); nothing when `gsd` is empty.
void set_gsd_statistics(std::vector<float>& gsd, CoverageMetrics& m);

/// All uncovered connected regions of a raster target, largest first, with per-cell labels
/// (label[cell] = hole index or -1) when `labels` is not null.
std::vector<Hole> find_holes(const Target& target, std::span<const std::uint32_t> count,
                             std::vector<std::int32_t>* labels = nullptr);

}  // namespace vantage::coverage
