#include "vantage/coverage/hole_remedy.hpp"

#include <cmath>

namespace vantage::coverage {

std::optional<NearestPoint> nearest_in_xy(const std::vector<Vec3>& points, const Vec2& at) {
  std::optional<NearestPoint> best;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double d = std::hypot(points[i].x() - at.x(), points[i].y() - at.y());
    if (!best ? d < INFINITY : d < best->distance_m) best = NearestPoint{i, d};
  }
  return best;
}

HoleRemedy hole_remedy(const Vec2& centroid, const std::vector<Vec3>& waypoints, const std::vector<Vec3>& added) {
  HoleRemedy r;
  r.waypoint = nearest_in_xy(waypoints, centroid);
  r.added = nearest_in_xy(added, centroid);
  r.aimed = r.added && (waypoints.empty() || !r.waypoint || r.added->distance_m < r.waypoint->distance_m);
  return r;
}

}  // namespace vantage::coverage
