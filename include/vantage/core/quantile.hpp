#pragma once
// The one definition of a percentile over a set of values (p95 of GSD in coverage.json and
// optimize.json, its surface classes): nearest rank, no interpolation.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace vantage {

/// 0-based index of the q-quantile (0 < q ≤ 1) of n ≥ 1 sorted values by nearest rank: the
/// ⌈q·n⌉-th smallest, so that at least a share q of the values is ≤ it (p95 of 100 values: the
/// 95th). Clamped to [0, n − 1]. O(1).
inline std::size_t nearest_rank_index(std::size_t n, double q) {
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(n)));
  return std::min(n - 1, rank > 0 ? rank - 1 : 0);
}

/// 0-based index of the median of n ≥ 1 sorted values: the upper one of the middle two (n / 2).
inline std::size_t median_index(std::size_t n) { return n / 2; }

/// The value at sorted position `k` of `v` (k < v.size()), reordering `v` (nth_element). O(n).
template <class T>
T select_in_place(std::vector<T>& v, std::size_t k) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

}  // namespace vantage
