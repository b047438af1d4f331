#include "vantage/plan/refly.hpp"

#include <algorithm>
#include <span>

#include "vantage/coverage/visibility.hpp"
#include "vantage/plan/fill_gaps.hpp"

namespace vantage::plan {

namespace {

std::vector<Vec3> positions_of(const std::vector<Waypoint>& w) {
  std::vector<Vec3> p;
  p.reserve(w.size());
  for (const auto& x : w) p.push_back(x.position);
  return p;
}

// Clears `open` where `count` saw the sample; returns the area of `lost` samples seen.
double mark_seen(const coverage::Target& target, const std::vector<std::uint8_t>& lost, std::span<const std::uint32_t> count,
                 std::vector<std::uint8_t>& open) {
  double seen = 0.0;
  for (std::size_t s = 0; s < target.size() && s < count.size(); ++s)
    if (count[s] > 0 && lost[s]) {
      seen += target.area_m2[s];
      open[s] = 0;
    }
  return seen;
}

}  // namespace

ReflyResult plan_refly(const scene::Scene& scene, const coverage::Target& target, const geometry::MultiPolygon& area,
                       const coverage::AuditSettings& in, const std::vector<Waypoint>& planned_cameras,
                       const coverage::FlownComparison& flown, const VantageSetParams& params) {
  params.validate();
  coverage::AuditSettings settings = in;
  settings.along_track_m.reset();
  settings.closed = false;
  ReflyResult r;
  double total = 0.0;
  for (std::size_t s = 0; s < target.size(); ++s) total += target.area_m2[s];
  r.planned_area_m2 = flown.coverage_planned * total;
  r.lost_area_m2 = flown.lost_area_m2;
  if (flown.lost.empty() || r.lost_area_m2 <= 0.0) return r;
  std::vector<std::uint8_t> open = flown.lost;  // lost and not yet seen again
  for (const std::size_t k : flown.missing_photos)
    if (k < planned_cameras.size()) r.waypoints.push_back(planned_cameras[k]);
  r.from_missing = r.waypoints.size();
  if (!r.waypoints.empty()) {
    const auto again = coverage::audit_cameras(scene, target, positions_of(r.waypoints), r.waypoints, settings);
    mark_seen(target, flown.lost, again.result.count, open);
  }
  double still_open = 0.0;
  for (std::size_t s = 0; s < target.size(); ++s) still_open += open[s] ? target.area_m2[s] : 0.0;
  // What the missing cameras do not bring back (photos off their planned pose): fill-gaps' set
  // cover over the open samples only (every other sample counts as covered).
  const double allowed_m2 = (1.0 - kReflyTargetShare) * r.planned_area_m2;
  if (still_open > allowed_m2 && total > 0.0) {
    VantageSetParams p = params;
    p.cover.target_fraction = std::min(1.0, 1.0 - allowed_m2 / total);
    std::vector<std::uint8_t> covered(target.size());
    for (std::size_t s = 0; s < target.size(); ++s) covered[s] = open[s] ? 0 : 1;
    const coverage::VisibilityKernel kernel(scene, target, settings.visibility);
    const VantageSetResult v = plan_vantage_sets(kernel, scene, area, p, covered);
    std::vector<Vec3> route = positions_of(r.waypoints);
    const std::vector<long> origin = insert_cheapest(route, v.waypoints, false);
    std::vector<Waypoint> ordered;
    ordered.reserve(origin.size());
    for (std::size_t k = 0; k < origin.size(); ++k) {
      if (origin[k] >= 0) {
        ordered.push_back(r.waypoints[static_cast<std::size_t>(origin[k])]);
      } else {
        Waypoint w;
        w.position = route[k];
        ordered.push_back(std::move(w));
      }
    }
    r.waypoints = std::move(ordered);
    r.added = v.waypoints.size();
  }
  if (r.waypoints.empty()) return r;
  // The figure the user gets is the audit of the whole re-fly, not the set cover's count.
  std::vector<std::uint8_t> unused = flown.lost;
  const auto all = coverage::audit_cameras(scene, target, positions_of(r.waypoints), r.waypoints, settings);
  r.recovered_area_m2 = mark_seen(target, flown.lost, all.result.count, unused);
  r.length_m = route_length(positions_of(r.waypoints), false);
  return r;
}

}  // namespace vantage::plan
