#include "vantage/plan/flight_order.hpp"

#include <algorithm>

#include "canonical_order.hpp"
#include "vantage/plan/tour/etsp.hpp"

namespace vantage::plan {

std::vector<std::size_t> flight_order(const std::vector<Vec3>& points, const Budget& budget) {
  const std::vector<std::size_t> perm = detail::canonical_order(points);
  std::vector<Vec2> xy;
  for (const std::size_t k : perm) xy.emplace_back(points[k].x(), points[k].y());
  tour::EtspOptions eo;
  eo.closed = false;
  eo.budget = budget;
  std::vector<std::size_t> order = tour::etsp_tour(xy, eo).order;
  detail::map_back(order, perm);
  if (order.size() < 2) return order;
  // The operator starts at the south-west end (the convention of the first flight orders);
  // an exact tie keeps the path as found.
  Vec2 lo = points[0].head<2>();
  for (const Vec3& p : points) lo = lo.cwiseMin(p.head<2>());
  const double first = (points[order.front()].head<2>() - lo).squaredNorm();
  const double last = (points[order.back()].head<2>() - lo).squaredNorm();
  if (last < first) std::reverse(order.begin(), order.end());
  return order;
}

}  // namespace vantage::plan
