#include "vantage/coverage/flown.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "vantage/core/exact_sum.hpp"

namespace vantage::coverage {

std::vector<FlownMatch> match_photos(const std::vector<Vec3>& planned, const std::vector<Vec3>& photos, double max_distance_m) {
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  for (std::size_t p = 0; p < planned.size(); ++p)
    for (std::size_t f = 0; f < photos.size(); ++f) {
      const double d = (photos[f] - planned[p]).norm();
      if (d <= max_distance_m) pairs.emplace_back(d, p, f);
    }
  std::sort(pairs.begin(), pairs.end());
  std::vector<char> plan_taken(planned.size(), 0), photo_taken(photos.size(), 0);
  std::vector<FlownMatch> out;
  for (const auto& [d, p, f] : pairs) {
    if (plan_taken[p] || photo_taken[f]) continue;
    plan_taken[p] = photo_taken[f] = 1;
    FlownMatch m;
    m.planned = p, m.photo = f, m.offset_m = d;
    const Vec3 delta = photos[f] - planned[p];
    m.horizontal_m = std::hypot(delta.x(), delta.y());
    m.vertical_m = delta.z();
    out.push_back(m);
  }
  std::sort(out.begin(), out.end(), [](const FlownMatch& a, const FlownMatch& b) { return a.planned < b.planned; });
  return out;
}

namespace {
double wrap_deg(double d) {
  d = std::fmod(d, 360.0);
  if (d > 180.0) d -= 360.0;
  if (d <= -180.0) d += 360.0;
  return d;
}

double share(const Target& t, const CoverageResult& r) {
  ExactSum seen, all;
  for (std::size_t i = 0; i < t.size(); ++i) {
    all.add(t.area_m2[i]);
    if (r.count[i] > 0) seen.add(t.area_m2[i]);
  }
  return all.value() > 0 ? seen.value() / all.value() : 0.0;
}
}  // namespace

FlownComparison compare_flown(const Target& target, const CoverageResult& planned, const CoverageResult& flown,
                              const std::vector<Vec3>& planned_cameras, const std::vector<camera::PoseRecord>& planned_poses,
                              const std::vector<Vec3>& photo_cameras, const std::vector<camera::PoseRecord>& photo_poses,
                              double match_distance_m) {
  FlownComparison c;
  c.match_distance_m = match_distance_m;
  c.planned_cameras = planned_cameras;
  c.coverage_planned = share(target, planned);
  c.coverage_flown = share(target, flown);
  ExactSum lost, gained;
  c.lost.assign(target.size(), 0);
  c.planned_count.assign(planned.count.begin(), planned.count.end());
  for (std::size_t i = 0; i < target.size(); ++i) {
    const bool p = planned.count[i] > 0, f = flown.count[i] > 0;
    if (p && !f) lost.add(target.area_m2[i]), c.lost[i] = 1;
    if (f && !p) gained.add(target.area_m2[i]);
  }
  c.lost_area_m2 = lost.value();
  c.gained_area_m2 = gained.value();
  c.matches = match_photos(planned_cameras, photo_cameras, match_distance_m);
  std::vector<char> plan_hit(planned_cameras.size(), 0), photo_hit(photo_cameras.size(), 0);
  for (FlownMatch& m : c.matches) {
    plan_hit[m.planned] = photo_hit[m.photo] = 1;
    if (m.planned < planned_poses.size() && m.photo < photo_poses.size()) {
      m.yaw_deviation_deg = wrap_deg(photo_poses[m.photo].attitude.yaw_deg - planned_poses[m.planned].attitude.yaw_deg);
      m.pitch_deviation_deg = photo_poses[m.photo].attitude.pitch_deg - planned_poses[m.planned].attitude.pitch_deg;
    }
  }
  for (std::size_t p = 0; p < plan_hit.size(); ++p)
    if (!plan_hit[p]) c.missing_photos.push_back(p);
  for (std::size_t f = 0; f < photo_hit.size(); ++f)
    if (!photo_hit[f]) c.extra_photos.push_back(f);
  return c;
}

}  // namespace vantage::coverage
