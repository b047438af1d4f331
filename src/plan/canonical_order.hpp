#pragma once
// A canonical order of a planner's input: the tour and trajectory methods build their result from
// the sequence they are given (ETSP tie-breaks and kicks, k-means seeds, GA and SOM draws index
// the input), so the same waypoint set in another order gave another tour. Each method runs on
// its input sorted by this key and maps the result back, so that a permutation of the input
// gives the same tour.
#include <algorithm>
#include <cstddef>
#include <numeric>
#include <vector>

namespace vantage::plan::detail {

// The permutation that sorts `points` lexicographically by their coordinates (x, then y, then z
// for a Vec3), the first `fixed` of them left in place (a trajectory's p₁, its start). Points
// with equal coordinates keep their relative order: interchangeable, they give the same result.
// O(n log n).
template <class Point>
std::vector<std::size_t> canonical_order(const std::vector<Point>& points, std::size_t fixed = 0) {
  std::vector<std::size_t> perm(points.size());
  std::iota(perm.begin(), perm.end(), std::size_t{0});
  if (fixed >= points.size()) return perm;
  auto less = [&](std::size_t a, std::size_t b) {
    const Point &p = points[a], &q = points[b];
    for (int d = 0; d < int(p.size()); ++d)
      if (p[d] != q[d]) return p[d] < q[d];
    return false;
  };
  std::stable_sort(perm.begin() + std::ptrdiff_t(fixed), perm.end(), less);
  return perm;
}

// `values` in the order of `perm` (values[perm[0]], values[perm[1]], …).
template <class T>
std::vector<T> permuted(const std::vector<T>& values, const std::vector<std::size_t>& perm) {
  std::vector<T> out;
  out.reserve(perm.size());
  for (const std::size_t k : perm) out.push_back(values[k]);
  return out;
}

// Indices into the permuted input mapped back to indices into the original.
inline void map_back(std::vector<std::size_t>& order, const std::vector<std::size_t>& perm) {
  for (std::size_t& k : order) k = perm[k];
}

}  // namespace vantage::plan::detail
