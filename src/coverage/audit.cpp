#include "vantage/coverage/audit.hpp"

#include "vantage/coverage/band_exchange.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "vantage/core/clock.hpp"
#include "vantage/core/error.hpp"
#include "vantage/coverage/band_exchange.hpp"
#include "vantage/coverage/trajectory.hpp"

namespace vantage::coverage {

void AuditSettings::validate() const {
  visibility.validate();
  if (along_track_m && !(*along_track_m > 0.0 && std::isfinite(*along_track_m)))
    throw_usage_error("`along_track_m` must be a positive number of metres");
  if (!(clearance_m >= 0.0) || !std::isfinite(clearance_m)) throw_usage_error("`clearance_m` must be 0 or more metres");
  attitude.validate();
}

std::vector<const scene::LegClearance*> Audit::unsafe_legs(double clearance_m) const {
  std::vector<const scene::LegClearance*> out;
  for (const auto& l : legs)
    if (l.intersects || l.min_clearance_m < clearance_m) out.push_back(&l);
  return out;
}

namespace {

// The routes of an audit as views of the caller's waypoints: a plan is not copied to be audited
// (a million waypoints are 200 MB as Waypoint).
using RouteViews = std::vector<const std::vector<Waypoint>*>;
// The routes' lengths: their waypoints are Audit::waypoints, concatenated in route order.
using RouteSizes = std::vector<std::size_t>;

Audit audit_route_views(const scene::Scene& scene, const Target& target, const RouteViews& wroutes, const AuditSettings& s,
                        const std::function<void(double)>& progress);
Audit audit_route_views_tiled(const scene::Scene& scene, const SamplingOptions& sampling, const RouteViews& wroutes,
                              const AuditSettings& s, int rows_per_tile, const TileSink& sink,
                              const std::function<void(double)>& progress, BandExchange* exchange);

}  // namespace

std::vector<camera::Pose> posed_cameras(const Audit& a) {
  std::vector<camera::Pose> posed(a.cameras.size());
  for (std::size_t k = 0; k < posed.size(); ++k)
    posed[k] = {a.cameras[k], k < a.poses.size() ? a.poses[k].attitude : camera::Attitude{}};
  return posed;
}

Audit audit_plan(const scene::Scene& scene, const Target& target, const std::vector<Vec3>& waypoints, const AuditSettings& s,
                 const std::function<void(double)>& progress) {
  return audit_routes(scene, target, std::vector<std::vector<Vec3>>{waypoints}, s, progress);
}

Audit audit_plan(const scene::Scene& scene, const Target& target, const std::vector<Waypoint>& waypoints, const AuditSettings& s,
                 const std::function<void(double)>& progress) {
  return audit_route_views(scene, target, {&waypoints}, s, progress);
}

namespace {

std::vector<Waypoint> bare_waypoints(const std::vector<Vec3>& positions) {
  std::vector<Waypoint> w(positions.size());
  for (std::size_t k = 0; k < positions.size(); ++k) w[k].position = positions[k];
  return w;
}

void count_below_surface(Audit& a, const scene::Scene& scene) {
  for (std::size_t k = 0; k < a.waypoints.size(); ++k) {
    const Vec3& p = a.waypoints[k];
    const auto top = scene.top_surface(p.x(), p.y());
    if (top && top->position.z() > p.z()) {
      ++a.below_surface;
      if (a.warnings.size() < 20)
        a.warnings.push_back("waypoint " + std::to_string(k + 1) + " is below the surface; it sees nothing");
    }
  }
}

// Legs at half the sampling resolution: a wall thinner than that between two samples is
// thinner than the coverage raster resolves anyway.
void check_legs(Audit& a, const scene::Scene& scene, double resolution_m, const RouteSizes& routes, const AuditSettings& s) {
  std::size_t offset = 0;  // leg ends index the concatenated waypoints
  const auto legs_of = [&](const std::vector<Vec3>& route) {
    return scene::leg_clearances(scene, route, s.closed, std::clamp(resolution_m / 2, 0.5, 10.0),
                                 std::max(500.0, 10.0 * s.clearance_m));
  };
  if (routes.size() == 1 && routes[0] == a.waypoints.size()) {
    a.legs = legs_of(a.waypoints);  // one route: its waypoints are the audit's, as they are
    return;
  }
  for (const std::size_t n : routes) {
    const auto first = a.waypoints.begin() + static_cast<std::ptrdiff_t>(offset);
    for (auto leg : legs_of(std::vector<Vec3>(first, first + static_cast<std::ptrdiff_t>(n)))) {
      leg.from += offset, leg.to += offset;
      a.legs.push_back(leg);
    }
    offset += n;
  }
}

// The audit with `a.waypoints`, `a.cameras` and `a.poses` already filled.
Audit finish_audit(Audit a, const scene::Scene& scene, const Target& target, const RouteSizes& routes, const AuditSettings& s,
                   const std::function<void(double)>& progress) {
  const std::vector<camera::Pose> posed = posed_cameras(a);
  const VisibilityKernel kernel(scene, target, s.visibility);
  count_below_surface(a, scene);
  const auto t0 = std::chrono::steady_clock::now();
  a.result = kernel.accumulate(posed, progress);
  a.trace_seconds = seconds_since(t0);
  a.metrics = compute_metrics(target, a.result);
  if (target.is_surface()) a.surface = compute_surface_metrics(target, a.result, kernel.visible_sets(posed), posed);
  check_legs(a, scene, target.resolution_m, routes, s);
  return a;
}

// finish_audit traced in tiles over the raster of `sampling`.
Audit finish_tiled(Audit a, const scene::Scene& scene, const SamplingOptions& sampling, const RouteSizes& routes,
                   const AuditSettings& s, int rows_per_tile, const TileSink& sink, const std::function<void(double)>& progress,
                   BandExchange* exchange) {
  count_below_surface(a, scene);
  const auto t0 = std::chrono::steady_clock::now();
  TiledCoverage tc = audit_raster_tiled(scene, sampling, posed_cameras(a), s.visibility, rows_per_tile, sink, progress, exchange);
  a.trace_seconds = seconds_since(t0);
  a.result = std::move(tc.totals);
  a.metrics = std::move(tc.metrics);
  a.tiling = AuditTiling{tc.frame, tc.tiles, tc.rows_per_tile, tc.largest_tile_samples, std::move(tc.seen_gsd_cm)};
  if (exchange && exchange->rank() != 0) return a;  // rank 0 reports the legs
  check_legs(a, scene, tc.frame.resolution_m, routes, s);
  return a;
}

// The waypoints, cameras and poses of routes flown together.
Audit prepare_routes(const RouteViews& wroutes, const AuditSettings& s, RouteSizes& routes) {
  s.validate();
  Audit a;
  a.video = s.along_track_m.has_value();
  for (const auto* wr : wroutes) {
    std::vector<Vec3> route;
    route.reserve(wr->size());
    for (const auto& w : *wr) route.push_back(w.position);
    // Video frames between waypoints carry no plan angles: they look along the track (or as
    // --heading / --gimbal-pitch say).
    std::vector<camera::PoseRecord> poses;
    if (s.along_track_m) {
      const std::vector<Vec3> cams = along_track_positions(route, *s.along_track_m, s.closed, s.visibility.budget);
      a.cameras.insert(a.cameras.end(), cams.begin(), cams.end());
      poses = camera::resolve_attitudes(bare_waypoints(cams), s.attitude, s.closed);
    } else {
      a.cameras.insert(a.cameras.end(), route.begin(), route.end());
      poses = camera::resolve_attitudes(*wr, s.attitude, s.closed);
    }
    if (a.poses.empty()) a.poses = std::move(poses);
    else a.poses.insert(a.poses.end(), std::make_move_iterator(poses.begin()), std::make_move_iterator(poses.end()));
    a.waypoints.insert(a.waypoints.end(), route.begin(), route.end());
    routes.push_back(route.size());
  }
  return a;
}

// The audit of camera positions other than the waypoints (trigger events), each with the
// attitude the plan commands there.
Audit prepare_cameras(const std::vector<Vec3>& waypoints, const std::vector<Waypoint>& cameras, const AuditSettings& s) {
  s.validate();
  if (s.along_track_m)
    throw_usage_error("`along_track_m` and the plan's camera events exclude each other; give `cameras` along-track STEP");
  Audit a;
  a.waypoints = waypoints;
  for (const auto& c : cameras) a.cameras.push_back(c.position);
  a.poses = camera::resolve_attitudes(cameras, s.attitude, s.closed);
  return a;
}

}  // namespace

Audit audit_cameras(const scene::Scene& scene, const Target& target, const std::vector<Vec3>& waypoints,
                    const std::vector<Vec3>& cameras, const AuditSettings& s, const std::function<void(double)>& progress) {
  // Positions without plan angles look along the track (or as --heading / --gimbal-pitch say).
  return audit_cameras(scene, target, waypoints, bare_waypoints(cameras), s, progress);
}

Audit audit_cameras(const scene::Scene& scene, const Target& target, const std::vector<Vec3>& waypoints,
                    const std::vector<Waypoint>& cameras, const AuditSettings& s, const std::function<void(double)>& progress) {
  return finish_audit(prepare_cameras(waypoints, cameras, s), scene, target, {waypoints.size()}, s, progress);
}

Audit audit_cameras_tiled(const scene::Scene& scene, const SamplingOptions& sampling, const std::vector<Vec3>& waypoints,
                          const std::vector<Waypoint>& cameras, const AuditSettings& s, int rows_per_tile, const TileSink& sink,
                          const std::function<void(double)>& progress, BandExchange* exchange) {
  return finish_tiled(prepare_cameras(waypoints, cameras, s), scene, sampling, {waypoints.size()}, s, rows_per_tile, sink,
                      progress, exchange);
}

Audit audit_plan_tiled(const scene::Scene& scene, const SamplingOptions& sampling, const std::vector<Waypoint>& waypoints,
                       const AuditSettings& s, int rows_per_tile, const TileSink& sink,
                       const std::function<void(double)>& progress, BandExchange* exchange) {
  return audit_route_views_tiled(scene, sampling, {&waypoints}, s, rows_per_tile, sink, progress, exchange);
}

Audit audit_routes(const scene::Scene& scene, const Target& target, const std::vector<std::vector<Vec3>>& routes,
                   const AuditSettings& s, const std::function<void(double)>& progress) {
  std::vector<std::vector<Waypoint>> w;
  for (const auto& r : routes) w.push_back(bare_waypoints(r));
  return audit_routes(scene, target, w, s, progress);
}

Audit audit_routes(const scene::Scene& scene, const Target& target, const std::vector<std::vector<Waypoint>>& wroutes,
                   const AuditSettings& s, const std::function<void(double)>& progress) {
  RouteViews views;
  for (const auto& r : wroutes) views.push_back(&r);
  return audit_route_views(scene, target, views, s, progress);
}

namespace {

Audit audit_route_views(const scene::Scene& scene, const Target& target, const RouteViews& wroutes, const AuditSettings& s,
                        const std::function<void(double)>& progress) {
  RouteSizes routes;
  Audit a = prepare_routes(wroutes, s, routes);
  return finish_audit(std::move(a), scene, target, routes, s, progress);
}

Audit audit_route_views_tiled(const scene::Scene& scene, const SamplingOptions& sampling, const RouteViews& wroutes,
                              const AuditSettings& s, int rows_per_tile, const TileSink& sink,
                              const std::function<void(double)>& progress, BandExchange* exchange) {
  RouteSizes routes;
  Audit a = prepare_routes(wroutes, s, routes);
  return finish_tiled(std::move(a), scene, sampling, routes, s, rows_per_tile, sink, progress, exchange);
}

}  // namespace

}  // namespace vantage::coverage
