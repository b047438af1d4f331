#include "vantage/plan/flown_path.hpp"

#include <algorithm>

namespace vantage::plan {

coverage::FlownPath tour_flown_path(const tour::Tour& tour, const std::vector<tour::PathPoint>& path) {
  coverage::FlownPath f;
  const std::size_t n = tour.order.size();
  for (std::size_t l = 0; l < tour.legs.size(); ++l) f.leg_ends.emplace_back(tour.order[l], tour.order[(l + 1) % n]);
  for (std::size_t k = 0; k < path.size(); ++k) {
    f.points.push_back(path[k].position);
    if (k > 0) f.segment_leg.push_back(std::min(path[k].leg, f.leg_ends.empty() ? 0 : f.leg_ends.size() - 1));
  }
  return f;
}

coverage::FlownPath trajectory_flown_path(const trajectory::Trajectory& t) {
  coverage::FlownPath f;
  const std::size_t n = t.order.size();
  for (std::size_t l = 0; l < n; ++l) f.leg_ends.emplace_back(t.order[l], t.order[(l + 1) % n]);
  // Leg of each curve: the position in `order` of the last visit at or before its first joint.
  std::vector<std::size_t> curve_leg(t.joint_visit.size(), 0);
  std::size_t leg = 0;
  for (std::size_t j = 0; j < t.joint_visit.size(); ++j) {
    if (t.joint_visit[j] >= 0) leg = std::max(leg, std::size_t(t.joint_visit[j]));
    curve_leg[j] = std::min(leg, n == 0 ? 0 : n - 1);
  }
  const auto& samples = t.profile.samples;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    f.points.push_back(samples[k].p);
    if (k > 0) {
      const std::size_t c = samples[k - 1].curve;
      const std::size_t l = c < curve_leg.size() ? curve_leg[c] : curve_leg.empty() ? 0 : curve_leg.back();
      f.segment_leg.push_back(f.segment_leg.empty() ? l : std::max(l, f.segment_leg.back()));
    }
  }
  return f;
}

}  // namespace vantage::plan
