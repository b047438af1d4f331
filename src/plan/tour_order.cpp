#include "vantage/plan/tour_order.hpp"

#include <algorithm>
#include <limits>

#include "vantage/core/budget.hpp"

namespace vantage::plan {

namespace {
double dist(const Vec3& a, const Vec3& b) { return (a.head<2>() - b.head<2>()).norm(); }
}  // namespace

std::vector<std::size_t> short_tour_order(const std::vector<Vec3>& points, int max_passes, const Budget& budget) {
  const std::size_t n = points.size();
  std::vector<std::size_t> order;
  if (n == 0) return order;
  Vec2 lo = points[0].head<2>();
  for (const auto& p : points) lo = lo.cwiseMin(p.head<2>());
  std::size_t start = 0;
  for (std::size_t i = 1; i < n; ++i)
    if ((points[i].head<2>() - lo).squaredNorm() < (points[start].head<2>() - lo).squaredNorm()) start = i;
  // Nearest neighbour; ties go to the lower index, so the result does not depend on anything else.
  std::vector<char> used(n, 0);
  order.push_back(start);
  used[start] = 1;
  for (std::size_t k = 1; k < n; ++k) {
    const Vec3& cur = points[order.back()];
    std::size_t best = n;
    double best_d = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i)
      if (!used[i] && dist(cur, points[i]) < best_d) best_d = dist(cur, points[i]), best = i;
    order.push_back(best);
    used[best] = 1;
  }
  // 2-opt on the open path: reversing order[i+1..j] replaces edges (i, i+1) and (j, j+1) by
  // (i, j) and (i+1, j+1); with j = n-1 there is no edge after j.
  for (int pass = 0; pass < max_passes; ++pass) {
    bool improved = false;
    // --max-seconds: the order so far (one clock read per O(n) row of moves).
    for (std::size_t i = 0; i + 2 < n && !budget.spent(); ++i)
      for (std::size_t j = i + 2; j < n; ++j) {
        const Vec3 &a = points[order[i]], &b = points[order[i + 1]], &c = points[order[j]];
        double before = dist(a, b), after = dist(a, c);
        if (j + 1 < n) {
          const Vec3& d = points[order[j + 1]];
          before += dist(c, d);
          after += dist(b, d);
        }
        if (after < before - 1e-9) {
          std::reverse(order.begin() + static_cast<std::ptrdiff_t>(i + 1), order.begin() + static_cast<std::ptrdiff_t>(j + 1));
          improved = true;
        }
      }
    if (!improved) break;
  }
  return order;
}

}  // namespace vantage::plan
