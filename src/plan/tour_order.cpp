#include "vantage/plan/tour_order.hpp"

#include <algorithm>

#include "vantage/plan/tour/etsp.hpp"

namespace vantage::plan {

// The nearest neighbour + 2-opt order this function computed before issue 26 was 3-12 % longer
// than etsp_tour's open path on every TSPLIB instance and random scene of `vantage bench
// --planners` (docs/benchmarks.md): one ETSP solver, this one.
std::vector<std::size_t> short_tour_order(const std::vector<Vec3>& points, const Budget& budget) {
  if (points.empty()) return {};
  std::vector<Vec2> xy;
  xy.reserve(points.size());
  for (const Vec3& p : points) xy.emplace_back(p.x(), p.y());
  tour::EtspOptions o;
  o.closed = false;
  o.budget = budget;
  std::vector<std::size_t> order = tour::etsp_tour(xy, o).order;
  // Fly it from the end nearer the south-west corner, as the order did before.
  Vec2 lo = xy[0];
  for (const Vec2& p : xy) lo = lo.cwiseMin(p);
  if ((xy[order.back()] - lo).squaredNorm() < (xy[order.front()] - lo).squaredNorm()) std::reverse(order.begin(), order.end());
  return order;
}

}  // namespace vantage::plan
