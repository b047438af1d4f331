#include "vantage/report/trajectory_files.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <ostream>

#include "padded_map.hpp"
#include "report/sight_map.hpp"
#include "vantage/core/clock.hpp"
#include "vantage/io/atomic_file.hpp"
#include "vantage/plan/tour/tour.hpp"
#include "vantage/report/geopackage.hpp"
#include "vantage/report/georaster.hpp"
#include "vantage/report/heatmap.hpp"
#include "vantage/report/profile_plot.hpp"
#include "vantage/report/text.hpp"
#include "vantage/report/view3d.hpp"
#include "vantage/site/plan_source.hpp"

namespace vantage::report {

namespace {

namespace tj = plan::trajectory;

// Yaw of the horizontal velocity, degrees clockwise from north; the previous one at rest.
double yaw_deg(const Vec3& v, double previous) {
  if (std::hypot(v.x(), v.y()) < 1e-6) return previous;
  return plan::tour::compass_deg(std::atan2(v.y(), v.x()));
}

void write_csv(const std::string& path, const std::vector<FleetSample>& samples) {
  io::write_file_atomically(path, [&](std::ostream& out) {
    out << "uav,t,x,y,z,vx,vy,vz,speed,yaw\n";
    double yaw = 0.0;
    std::size_t uav = 0;
    for (const auto& f : samples) {
      const tj::ProfileSample& s = *f.sample;
      if (f.uav != uav) yaw = 0.0, uav = f.uav;
      yaw = yaw_deg(s.v, yaw);
      // Digits enough to differentiate: at 10 m/s a 0.25 m step is 25 ms, and 4 decimals of t
      // alone moved the differenced acceleration by 0.4 %.
      out << fmt::format("{},{:.6f},{:.4f},{:.4f},{:.4f},{:.6f},{:.6f},{:.6f},{:.6f},{:.2f}\n", f.uav, f.t, s.p.x(), s.p.y(),
                         s.p.z(), s.v.x(), s.v.y(), s.v.z(), s.speed, yaw);
    }
  });
}

// Pieces of about 2 % of the path each, coloured by their mean speed in six bins up to v_hor.
std::vector<MapTrackPiece> speed_pieces(const tj::SpeedProfile& p) {
  std::vector<MapTrackPiece> out;
  const double piece_m = std::max(1.0, p.length_m / 300.0);
  MapTrackPiece cur;
  double sum = 0.0, len = 0.0, start_s = 0.0;
  for (std::size_t k = 0; k < p.samples.size(); ++k) {
    const auto& s = p.samples[k];
    cur.points.emplace_back(s.p.x(), s.p.y());
    if (k > 0) sum += 0.5 * (s.speed + p.samples[k - 1].speed) * (s.s - p.samples[k - 1].s), len += s.s - p.samples[k - 1].s;
    if (s.s - start_s >= piece_m || k + 1 == p.samples.size()) {
      cur.value = len > 0 ? sum / len : s.speed;
      cur.start = out.empty();
      out.push_back(cur);
      cur = MapTrackPiece();
      cur.points.emplace_back(s.p.x(), s.p.y());
      sum = len = 0.0;
      start_s = s.s;
    }
  }
  return out;
}

ProfileInput side_view(const site::Site& site, const tj::Trajectory& t) {
  ProfileInput in;
  const auto& s = t.profile.samples;
  const std::size_t stride = std::max<std::size_t>(1, s.size() / 2000);
  for (std::size_t k = 0; k < s.size(); k += stride) {
    in.distance_m.push_back(s[k].s);
    in.altitude_m.push_back(s[k].p.z());
    in.speed_mps.push_back(s[k].speed);
    const auto top = site.scene.top_surface(s[k].p.x(), s[k].p.y());
    in.ground_m.push_back(top ? top->position.z() : std::numeric_limits<double>::quiet_NaN());
  }
  // Where each visit is passed: the start of the curve leaving its joint.
  double at = 0.0;
  std::vector<double> curve_start(t.chain.curves() + 1, 0.0);
  for (std::size_t k = 0; k < t.chain.curves(); ++k) curve_start[k + 1] = (at += t.chain.length(k));
  for (std::size_t j = 0; j < t.joint_visit.size(); ++j)
    if (t.joint_visit[j] >= 0) in.waypoint_m.push_back(curve_start[j]);
  in.title = "side view: altitude (blue) and speed (orange) over distance";
  return in;
}

void write_png(const std::string& path, const std::string& map_json, const TrajectoryFiles& f, const TrajectoryRecord& r) {
  const tj::Trajectory& t = *f.trajectory;
  std::vector<const tj::Trajectory*> all{&t};
  all.insert(all.end(), f.others.begin(), f.others.end());
  std::vector<Vec2> xy;
  for (const auto* a : all)
    for (const auto& s : a->profile.samples) xy.emplace_back(s.p.x(), s.p.y());
  const std::vector<float> shade = f.site->terrain ? hillshade(*f.target) : std::vector<float>{};
  const detail::PaddedMap padded = detail::pad_to_path(*f.target, xy, &shade);
  HeatmapInput hm;
  hm.hillshade = padded.shade;
  hm.target = &padded.target;
  hm.count = f.audit ? plain_copy(f.audit->result.count) : std::vector<std::uint32_t>(f.target->size(), 0);
  if (f.audit) hm.gsd_cm = plain_copy(f.audit->result.best_gsd_cm);
  for (const auto* a : all) {
    for (std::size_t k : a->order) hm.waypoints.push_back(a->waypoints[k]);
    for (auto& piece : speed_pieces(a->profile)) hm.track.push_back(std::move(piece));  // each start marked
  }
  if (f.flown_paths) detail::add_path_sight(hm, *f.flown_paths, f.line_of_sight, f.rth);
  const double v = f.params->limits.v_hor;
  for (int b = 1; b <= 6; ++b) hm.track_bins.push_back(v * b / 6.0);
  hm.track_value_name = "speed";
  hm.track_value_unit = "m/s";
  for (const auto* a : all)
    for (const auto& c : a->clearance)
      if (c.violated) hm.warnings.push_back({{c.at.x(), c.at.y()}, fmt::format("{:.1f} m", c.min_clearance_m)});
  const std::string cov = r.coverage ? fmt::format(", coverage {:.2f} %", 100.0 * *r.coverage) : "";
  hm.title = all.size() > 1
                 ? fmt::format("{} - {} trajectories of {} UAVs: {} waypoints, {:.0f} m, all done in {:.1f} s (UAV {}){}",
                               f.site->label, r.method, all.size(), r.count, r.length_m, r.time_s, r.slowest_uav, cov)
                 : fmt::format("{} - {} trajectory: {} waypoints, {:.0f} m in {:.1f} s (mean {:.1f} m/s){}", f.site->label,
                               r.method, r.count, r.length_m, r.time_s, r.mean_speed_mps, cov);
  ProfileInput side = side_view(*f.site, t);
  if (all.size() > 1) side.title = "side view of UAV 1: altitude (blue) and speed (orange) over distance";
  write_map_with_profile(path, hm, side, map_json);
}

// The curve as waypoints every plan_step_m, each with the speed to fly to it: the horizontal
// chord from the previous one over the profile's time between them — what a ground station's
// (horizontal) speed means, never above v_hor since the horizontal speed along the curve is not
// — and at least 0.5 m/s (ground stations refuse a speed of 0; a vertical stretch has none).
std::vector<Waypoint> plan_waypoints(const TrajectoryFiles& f) {
  const auto& s = f.trajectory->profile.samples;
  const double floor_mps = std::min(0.5, f.params->limits.v_hor);
  std::vector<Waypoint> out;
  double next = 0.0, last_t = 0.0;
  Vec3 last_p = s.empty() ? Vec3::Zero() : s.front().p;
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (s[k].s < next && s[k].param != 0.0 && k + 1 != s.size()) continue;
    Waypoint w;
    w.position = s[k].p;
    const double dt = s[k].t - last_t;
    const double h = (s[k].p - last_p).head<2>().norm();
    w.speed_mps = std::max(floor_mps, dt > 0.0 ? h / dt : std::hypot(s[k].v.x(), s[k].v.y()));
    out.push_back(w);
    next = s[k].s + f.plan_step_m, last_p = s[k].p, last_t = s[k].t;
  }
  return out;
}

// The fleet's numbers: one row per aircraft, time_s the makespan, lengths and counts summed,
// coverage named as the union.
void add_fleet(const TrajectoryFiles& f, TrajectoryRecord& r) {
  std::vector<const tj::Trajectory*> all{f.trajectory};
  all.insert(all.end(), f.others.begin(), f.others.end());
  plan::PlannerStatus status = plan::PlannerStatus::kComplete;
  for (const auto* t : all) status = plan::worse(status, t->status);
  r.status = plan::planner_status_name(status);
  const std::size_t uavs = std::max<std::size_t>(f.uavs, all.size());
  for (std::size_t k = 0; k < uavs; ++k) {
    const tj::Trajectory& t = f.spaced ? *f.trajectory : *all[std::min(k, all.size() - 1)];
    TrajectoryAircraftRow a;
    a.uav = k + 1;
    a.count = t.order.size();
    a.length_m = t.profile.length_m;
    a.time_s = t.profile.time_s;
    if (f.spaced) a.offset_s = double(k) * t.profile.time_s / double(uavs);
    if (k < f.aircraft_coverage.size()) a.coverage = f.aircraft_coverage[k];
    if (k < f.orders.size()) a.order = f.orders[k];
    r.aircraft.push_back(a);
  }
  if (uavs <= 1) return;
  r.uavs = uavs;
  r.fleet = f.spaced ? "spaced" : "partition";
  if (!f.orders.empty()) r.order = f.orders[0];
  if (f.spaced) {
    r.coverage_of = fmt::format("the one loop all {} aircraft fly", uavs);
    return;
  }
  r.count = 0;
  r.length_m = r.time_s = r.max_speed_mps = 0.0;
  r.turns = r.sharp_turns = r.vias = 0;
  double total_time = 0.0;
  for (const auto* t : all) {
    const tj::TurnCount turns = tj::count_turns(t->profile);
    r.count += t->order.size();
    r.length_m += t->profile.length_m;
    total_time += t->profile.time_s;
    r.max_speed_mps = std::max(r.max_speed_mps, t->profile.max_speed());
    r.turns += std::size_t(turns.turns);
    r.sharp_turns += std::size_t(turns.sharp);
    r.vias += t->vias;
    r.min_clearance_m = std::min(r.min_clearance_m, t->min_clearance_m());
  }
  for (std::size_t k = 0; k < all.size(); ++k)
    if (all[k]->profile.time_s > r.time_s) r.time_s = all[k]->profile.time_s, r.slowest_uav = k + 1;
  r.mean_speed_mps = total_time > 0.0 ? r.length_m / total_time : 0.0;
  for (std::size_t k = 1; k < all.size(); ++k)
    for (const auto& c : all[k]->clearance)
      if (c.violated) r.clearance_violations.push_back({c.curve, c.min_clearance_m, c.at, c.intersects, c.waypoint_too_close});
  r.coverage_of = fmt::format("the union of the {} aircraft's paths", uavs);
}

}  // namespace

std::vector<Vec3> sampled_positions(const tj::SpeedProfile& profile, double step) {
  std::vector<Vec3> out;
  double next = 0.0;
  // Every joint too (a sample at the start of a curve): the waypoints were chosen to be seen from.
  for (const auto& s : profile.samples)
    if (s.s >= next || s.param == 0.0) out.push_back(s.p), next = s.s + step;
  if (!profile.samples.empty() && (out.empty() || out.back() != profile.samples.back().p))
    out.push_back(profile.samples.back().p);
  return out;
}

std::vector<FleetSample> fleet_samples(const TrajectoryFiles& f) {
  std::vector<FleetSample> out;
  const tj::SpeedProfile& loop = f.trajectory->profile;
  if (f.spaced && f.uavs > 1) {
    // Aircraft k is where the loop is at time u = t + offset_k (fleet::spaced_routes): from the
    // first sample at or after its offset round to it again, one period in all.
    const double period = loop.time_s;
    const auto& s = loop.samples;
    for (std::size_t k = 0; k < f.uavs; ++k) {
      const double offset = double(k) * period / double(f.uavs);
      const std::size_t first = std::size_t(
          std::lower_bound(s.begin(), s.end(), offset, [](const tj::ProfileSample& a, double t) { return a.t < t; }) - s.begin());
      for (std::size_t i = first; i < s.size(); ++i) out.push_back({k + 1, &s[i], s[i].t - offset});
      // The closing sample is the first again: the second lap starts after it.
      for (std::size_t i = 1; i <= first && i < s.size(); ++i) out.push_back({k + 1, &s[i], s[i].t + period - offset});
    }
    return out;
  }
  std::vector<const tj::Trajectory*> all{f.trajectory};
  all.insert(all.end(), f.others.begin(), f.others.end());
  for (std::size_t k = 0; k < all.size(); ++k)
    for (const auto& s : all[k]->profile.samples) out.push_back({k + 1, &s, s.t});
  return out;
}

TrajectoryComparisonRow trajectory_comparison_row(const tj::Trajectory& t, const coverage::Audit* audit) {
  TrajectoryComparisonRow c;
  c.method = t.method;
  c.time_s = t.profile.time_s;
  c.length_m = t.profile.length_m;
  c.mean_speed_mps = c.time_s > 0 ? c.length_m / c.time_s : 0.0;
  c.max_speed_mps = t.profile.max_speed();
  c.seconds = t.seconds;
  c.waypoints = t.order.size();
  c.sharp_turns = std::size_t(tj::count_turns(t.profile).sharp);
  c.clearance_violations = t.violations();
  if (audit) c.coverage = audit->metrics.coverage;
  return c;
}

std::string trajectory_comparison_markdown(const std::vector<TrajectoryComparisonRow>& rows) {
  std::string s =
      "| method | time (s) | length (m) | mean speed (m/s) | max speed (m/s) | waypoints | sharp turns | coverage | clearance "
      "violations | compute (s) |\n";
  s += "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& c : rows)
    s += fmt::format("| {} | {:.1f} | {:.1f} | {:.2f} | {:.2f} | {} | {} | {} | {} | {:.2f} |\n", c.method, c.time_s, c.length_m,
                     c.mean_speed_mps, c.max_speed_mps, c.waypoints, c.sharp_turns,
                     c.coverage ? fmt::format("{:.2f} %", 100.0 * *c.coverage) : "-", c.clearance_violations, c.seconds);
  return s;
}

TrajectoryRecord trajectory_record(const TrajectoryFiles& f) {
  const tj::Trajectory& t = *f.trajectory;
  const tj::TrajectoryParams& p = *f.params;
  TrajectoryRecord r;
  r.method = t.method;
  r.status = plan::planner_status_name(t.status);
  r.requested_method = f.requested_method.empty() ? t.method : f.requested_method;
  r.auto_summary = f.auto_summary;
  r.periodic = p.periodic;
  r.count = t.order.size();
  r.v_hor = p.limits.v_hor, r.v_ver = p.limits.v_ver, r.a_hor = p.limits.a_hor, r.a_ver = p.limits.a_ver;
  r.delta_m = p.delta_m;
  r.seed = std::size_t(p.seed);
  r.length_m = t.profile.length_m;
  r.time_s = t.profile.time_s;
  r.mean_speed_mps = r.time_s > 0 ? r.length_m / r.time_s : 0.0;
  r.max_speed_mps = t.profile.max_speed();
  const tj::TurnCount turns = tj::count_turns(t.profile);
  r.turns = std::size_t(turns.turns);
  r.sharp_turns = std::size_t(turns.sharp);
  r.clearance_m = p.clearance_m;
  r.min_clearance_m = t.min_clearance_m();
  r.vias = t.vias;
  for (const auto& c : t.clearance)
    if (c.violated) r.clearance_violations.push_back({c.curve, c.min_clearance_m, c.at, c.intersects, c.waypoint_too_close});
  if (f.audit) {
    r.coverage = f.audit->metrics.coverage;
    r.covered_area_m2 = f.audit->metrics.covered_area_m2;
    r.target_area_m2 = f.audit->metrics.target_area_m2;
    r.along_track_m = f.along_track_m;
    r.cameras = f.audit->cameras.size();
  }
  r.seconds = t.seconds;
  r.clearance_seconds = t.clearance_seconds;
  r.curve_time_s = t.profile.curve_time_s;
  r.order = t.order;
  for (std::size_t j = 0; j < t.chain.joints.size(); ++j)
    if (t.joint_visit[j] >= 0) r.visits.push_back(t.chain.joints[j].p);
  r.comparison = f.comparison;
  r.inputs = f.site->inputs;
  r.warnings = f.site->warnings;
  add_fleet(f, r);
  return r;
}

namespace {

// coverage.gpkg: the waypoints the trajectory visits (visit = place in its order, uav), each
// aircraft's loop (M = seconds, with its top speed), and the audit's cameras and holes.
void write_trajectory_gpkg(io::StagedDirectory& out, const TrajectoryFiles& f) {
  if (!f.site->georef || !f.visibility) return;
  const auto& first = *f.trajectory;
  GpkgContent c = flight_gpkg(*f.site, *f.visibility, first.waypoints);
  std::vector<const plan::trajectory::Trajectory*> all = {&first};
  all.insert(all.end(), f.others.begin(), f.others.end());
  for (std::size_t u = 0; u < all.size(); ++u) {
    const auto& t = *all[u];
    if (t.waypoints == first.waypoints) add_visits(c, t.order, u + 1);  // tos plans its own waypoints per aircraft
    GpkgPath p;
    p.uav = u + 1;
    for (const auto& q : t.profile.samples) p.points.push_back(q.p), p.t_s.push_back(q.t);
    p.length_m = t.profile.length_m;
    p.max_speed_mps = t.profile.max_speed();
    c.paths.push_back(std::move(p));
  }
  if (f.audit) set_audit(c, *f.audit, f.target);
  c.line_of_sight = f.line_of_sight;
  c.flown_paths = f.flown_paths;
  write_coverage_gpkg(out.path("coverage.gpkg"), c);
}

// view3d.html of an audited trajectory: the curve (its profile's samples) and the cameras along it.
void write_trajectory_view3d(io::StagedDirectory& out, const TrajectoryFiles& f, TrajectoryRecord& r) {
  if (!f.audit || !f.target || !f.visibility || !f.view3d) return;
  View3dInput v;
  v.site = f.site, v.target = f.target, v.result = &f.audit->result, v.visibility = f.visibility;
  v.cameras = view3d_cameras(*f.audit, "along-track");
  for (std::size_t k : f.trajectory->order)
    if (k < f.trajectory->waypoints.size()) v.waypoints.push_back(f.trajectory->waypoints[k]);
  // A partition fleet: each aircraft's own loop (the first is `trajectory`); spaced aircraft share one.
  std::vector<const plan::trajectory::Trajectory*> loops{f.trajectory};
  loops.insert(loops.end(), f.others.begin(), f.others.end());
  for (const auto* t : loops) {
    std::vector<Vec3> line;
    for (const auto& q : t->profile.samples) line.push_back(q.p);
    v.paths.push_back(std::move(line));
    if (loops.size() > 1) v.path_aircraft.push_back(v.paths.size());
  }
  v.revisit = f.revisit;
  v.title = fmt::format("{} - trajectory {}: coverage {} along the curve, {} cameras", f.site->label, f.trajectory->method,
                        percent_text(f.audit->metrics.coverage), f.audit->cameras.size());
  if (std::string note = write_view3d_html(out.path("view3d.html"), v); !note.empty()) r.warnings.push_back(note);
}

}  // namespace

TrajectoryRecord write_trajectory_files(io::StagedDirectory& out, const TrajectoryFiles& f) {
  TrajectoryRecord r = trajectory_record(f);
  write_csv(out.path("trajectory.csv"), fleet_samples(f));
  write_png(out.path("trajectory.png"), out.path("trajectory.map.json"), f, r);
  if (!f.comparison.empty()) {
    io::write_file_atomically(out.path("compare.md"),
                              [&](std::ostream& o) { o << trajectory_comparison_markdown(f.comparison); });
    io::write_file_atomically(out.path("compare.csv"), [&](std::ostream& o) {
      o << "method,time_s,length_m,mean_speed_mps,max_speed_mps,waypoints,sharp_turns,coverage,clearance_violations,seconds\n";
      for (const auto& c : f.comparison)
        o << fmt::format("{},{:.2f},{:.2f},{:.3f},{:.3f},{},{},{},{},{:.3f}\n", c.method, c.time_s, c.length_m, c.mean_speed_mps,
                         c.max_speed_mps, c.waypoints, c.sharp_turns, c.coverage ? fmt::format("{:.5f}", *c.coverage) : "",
                         c.clearance_violations, c.seconds);
    });
  }
  if (f.plan_format) site::write_plan_staged(out, f.out_plan, *f.plan_format, plan_waypoints(f), nullptr, *f.site);
  write_trajectory_gpkg(out, f);
  write_trajectory_view3d(out, f, r);
  r.total_seconds = seconds_since(f.started);
  write_trajectory_json(out.path("trajectory.json"), r, f.line_of_sight, f.rth);
  return r;
}

}  // namespace vantage::report
