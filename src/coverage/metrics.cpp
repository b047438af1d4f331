#include "vantage/coverage/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "vantage/core/exact_sum.hpp"
#include "vantage/core/quantile.hpp"

namespace vantage::coverage {

std::vector<Hole> find_holes(const Target& t, std::span<const std::uint32_t> count, std::vector<std::int32_t>* labels) {
  std::vector<Hole> holes;
  if (!t.is_raster()) return holes;
  const std::size_t cells = static_cast<std::size_t>(t.nx) * t.ny;
  std::vector<std::int32_t> label(cells, -1);
  auto uncovered = [&](std::size_t c) {
    const std::int32_t s = t.cell_sample[c];
    return s >= 0 && count[static_cast<std::size_t>(s)] == 0;
  };
  std::vector<std::size_t> stack;
  std::vector<std::int32_t> raw_index;  // region id in discovery order
  for (std::size_t c0 = 0; c0 < cells; ++c0) {
    if (label[c0] >= 0 || !uncovered(c0)) continue;
    const auto id = static_cast<std::int32_t>(holes.size());
    Hole h;
    ExactSum area, sx, sy;  // exact: a region's totals do not depend on the order its cells are visited in
    stack.assign(1, c0);
    label[c0] = id;
    while (!stack.empty()) {
      const std::size_t c = stack.back();
      stack.pop_back();
      const auto s = static_cast<std::size_t>(t.cell_sample[c]);
      const double a = t.area_m2[s];
      area += a;
      sx += a * t.x[s];
      sy += a * t.y[s];
      ++h.cells;
      const int i = static_cast<int>(c % t.nx), j = static_cast<int>(c / t.nx);
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const int ii = i + di, jj = j + dj;
          if (ii < 0 || jj < 0 || ii >= t.nx || jj >= t.ny) continue;
          const std::size_t n = static_cast<std::size_t>(jj) * t.nx + ii;
          if (label[n] < 0 && uncovered(n)) {
            label[n] = id;
            stack.push_back(n);
          }
        }
    }
    h.area_m2 = area.value();
    h.centroid = Vec2(sx.value() / h.area_m2, sy.value() / h.area_m2);
    holes.push_back(h);
  }
  // Largest first; ties by discovery order (raster order) for determinism.
  std::vector<std::int32_t> order(holes.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return holes[a].area_m2 > holes[b].area_m2; });
  std::vector<Hole> sorted;
  std::vector<std::int32_t> rank(holes.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    sorted.push_back(holes[order[k]]);
    rank[order[k]] = static_cast<std::int32_t>(k);
  }
  if (labels) {
    for (auto& l : label)
      if (l >= 0) l = rank[l];
    *labels = std::move(label);
  }
  return sorted;
}

void set_gsd_statistics(std::vector<float>& gsd, CoverageMetrics& m) {
  if (gsd.empty()) return;
  // Order statistics by selection, not a full sort: the same elements as gsd[k] of the sorted
  // vector (a 36M-sample audit spent 3 s sorting). The p95 selection runs on the part above
  // the median, which the first one leaves there.
  const auto [lo, hi] = std::minmax_element(gsd.begin(), gsd.end());
  m.gsd_min_cm = *lo;
  m.gsd_max_cm = *hi;
  const std::size_t med = median_index(gsd.size());
  const std::size_t p95 = nearest_rank_index(gsd.size(), 0.95);
  std::nth_element(gsd.begin(), gsd.begin() + static_cast<std::ptrdiff_t>(med), gsd.end());
  m.gsd_median_cm = gsd[med];
  if (p95 > med)
    std::nth_element(gsd.begin() + static_cast<std::ptrdiff_t>(med) + 1, gsd.begin() + static_cast<std::ptrdiff_t>(p95),
                     gsd.end());
  m.gsd_p95_cm = gsd[p95];
  ExactSum sum;
  for (float g : gsd) sum += g;
  m.gsd_mean_cm = sum.value() / static_cast<double>(gsd.size());
}

CoverageMetrics compute_metrics(const Target& t, const CoverageResult& r, std::size_t max_holes) {
  CoverageMetrics m;
  m.samples = t.size();
  std::uint32_t kmax = 0;
  for (auto c : r.count) kmax = std::max(kmax, c);
  // Exact sums: the same totals for a target traced whole or in tiles.
  std::vector<ExactSum> histogram(kmax + 1);
  ExactSum target_area, covered_area;
  std::vector<float> gsd;
  for (std::size_t s = 0; s < t.size(); ++s) {
    const double a = t.area_m2[s];
    target_area += a;
    histogram[r.count[s]] += a;
    if (r.count[s] > 0) {
      covered_area += a;
      ++m.covered_samples;
      gsd.push_back(r.best_gsd_cm[s]);
    }
  }
  for (const auto& h : histogram) m.multiplicity_histogram_m2.push_back(h.value());
  m.target_area_m2 = target_area.value();
  m.covered_area_m2 = covered_area.value();
  m.uncovered_area_m2 = m.target_area_m2 - m.covered_area_m2;
  m.coverage = m.target_area_m2 > 0 ? m.covered_area_m2 / m.target_area_m2 : 0.0;
  set_gsd_statistics(gsd, m);
  auto holes = find_holes(t, r.count);
  m.hole_count = holes.size();
  if (holes.size() > max_holes) holes.resize(max_holes);
  m.holes = std::move(holes);
  return m;
}

}  // namespace vantage::coverage
