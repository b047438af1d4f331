#include "vantage/report/tour_files.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <ostream>

#include "padded_map.hpp"
#include "report/sight_map.hpp"
#include "vantage/core/clock.hpp"
#include "vantage/io/atomic_file.hpp"
#include "vantage/report/geopackage.hpp"
#include "vantage/report/georaster.hpp"
#include "vantage/report/heatmap.hpp"
#include "vantage/report/profile_plot.hpp"
#include "vantage/report/text.hpp"
#include "vantage/report/view3d.hpp"
#include "vantage/site/plan_source.hpp"

namespace vantage::report {

namespace {

namespace tour = plan::tour;

// The pieces of one aircraft's path; the first one marks its start.
void add_track_pieces(const std::vector<tour::PathPoint>& path, std::vector<MapTrackPiece>& out) {
  std::vector<MapTrackPiece> pieces;
  for (std::size_t k = 0; k < path.size(); ++k) {
    const auto& p = path[k];
    const bool arc = p.on_arc;
    if (pieces.empty() || pieces.back().arc != arc) {
      MapTrackPiece piece;
      piece.arc = arc;
      if (k > 0) piece.points.emplace_back(path[k - 1].position.x(), path[k - 1].position.y());
      pieces.push_back(std::move(piece));
    }
    pieces.back().points.emplace_back(p.position.x(), p.position.y());
  }
  pieces.erase(std::remove_if(pieces.begin(), pieces.end(), [](const MapTrackPiece& m) { return m.points.size() < 2; }),
               pieces.end());
  if (!pieces.empty()) pieces.front().start = true;
  out.insert(out.end(), pieces.begin(), pieces.end());
}

// The side view: every aircraft's path one after the other, at most ~2000 points, the surface
// under each point from the scene (none without a surface: the site has no scene to query).
ProfileInput side_view(const site::Site& site, const std::vector<std::vector<tour::PathPoint>>& paths,
                       const std::vector<tour::PlannedTour>& aircraft, bool surface) {
  ProfileInput p;
  std::size_t total = 0;
  for (const auto& path : paths) total += path.size();
  const std::size_t stride = std::max<std::size_t>(1, total / 2000);
  double s0 = 0.0;
  for (std::size_t u = 0; u < paths.size(); ++u) {
    const auto& path = paths[u];
    for (std::size_t k = 0; k < path.size(); ++k) {
      if (k % stride != 0 && k + 1 != path.size()) continue;
      const auto& q = path[k];
      p.distance_m.push_back(s0 + q.s);
      p.altitude_m.push_back(q.position.z());
      const auto top = surface ? site.scene.top_surface(q.position.x(), q.position.y()) : std::nullopt;
      p.ground_m.push_back(top ? top->position.z() : std::numeric_limits<double>::quiet_NaN());
    }
    double s = s0;
    for (const auto& leg : aircraft[u].tour.legs) {
      p.waypoint_m.push_back(s);
      s += leg.length();
    }
    s0 += path.empty() ? 0.0 : path.back().s;
  }
  p.title = paths.size() > 1 ? "side view: altitude over distance, the aircraft one after the other"
                             : "side view: altitude over distance";
  return p;
}

// Without a surface: a raster of outside cells only, about 400 across the paths' extent, that
// pad_to_path grows around them.
coverage::Target blank_raster(const std::vector<Vec2>& xy) {
  coverage::Target t;
  Vec2 lo = xy.empty() ? Vec2::Zero() : xy.front(), hi = lo;
  for (const Vec2& p : xy) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  t.resolution_m = std::max(0.01, (hi - lo).maxCoeff() / 400.0);
  t.x0 = lo.x(), t.y0 = lo.y();
  t.nx = std::max(1, int(std::ceil((hi.x() - lo.x()) / t.resolution_m)));
  t.ny = std::max(1, int(std::ceil((hi.y() - lo.y()) / t.resolution_m)));
  t.cell_state.assign(std::size_t(t.nx) * std::size_t(t.ny), coverage::CellState::kOutside);
  t.cell_sample.assign(t.cell_state.size(), -1);
  return t;
}

void write_tour_png(const std::string& path, const std::string& map_json, const TourFiles& f, const TourRecord& r) {
  std::vector<Vec2> xy;
  for (const auto& flown : *f.paths)
    for (const auto& p : flown) xy.emplace_back(p.position.x(), p.position.y());
  const coverage::Target blank = f.target ? coverage::Target() : blank_raster(xy);
  const coverage::Target& target = f.target ? *f.target : blank;
  const std::vector<float> shade = f.site->terrain ? hillshade(target) : std::vector<float>{};
  const detail::PaddedMap padded = detail::pad_to_path(target, xy, &shade);
  const coverage::Target& g = padded.target;
  HeatmapInput hm;
  hm.hillshade = padded.shade;
  hm.target = &g;
  hm.count = f.audit ? plain_copy(f.audit->result.count) : std::vector<std::uint32_t>(g.size(), 0);
  if (f.audit) hm.gsd_cm = plain_copy(f.audit->result.best_gsd_cm);
  for (const auto& a : *f.aircraft)
    for (std::size_t k : a.tour.order) hm.waypoints.push_back((*f.waypoints)[k]);
  for (const auto& flown : *f.paths) add_track_pieces(flown, hm.track);
  if (f.flown_paths) detail::add_path_sight(hm, *f.flown_paths, f.line_of_sight, f.rth);
  std::string cov = r.coverage ? fmt::format(", coverage of the flown path {:.2f} %", 100.0 * *r.coverage) : "";
  const std::string fleet = r.uavs > 1 ? fmt::format(" by {} UAVs", r.uavs) : "";
  hm.title =
      fmt::format("{} - {} tour{}: {} waypoints, {:.0f} m, {:.0f} s at {:g} m/s, rho {:g} m, {} sharp turns{}", f.site->label,
                  r.method, fleet, r.count, r.length_m, r.flight_time_s, r.speed_mps, r.turn_radius_m, r.sharp_turns, cov);
  write_map_with_profile(path, hm, side_view(*f.site, *f.paths, *f.aircraft, f.target != nullptr), map_json);
}

void write_tour_csv(const std::string& path, const std::vector<std::vector<tour::PathPoint>>& paths) {
  io::write_file_atomically(path, [&](std::ostream& out) {
    out << "uav,s,x,y,z,heading_deg,segment,leg\n";
    for (std::size_t u = 0; u < paths.size(); ++u)
      for (const auto& p : paths[u])
        out << fmt::format("{},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{},{}\n", u + 1, p.s, p.position.x(), p.position.y(),
                           p.position.z(), tour::compass_deg(p.theta), p.on_arc ? "arc" : "straight", p.leg);
  });
}

void write_comparison(io::StagedDirectory& out, const std::vector<TourComparisonRow>& rows) {
  io::write_file_atomically(out.path("compare.csv"), [&](std::ostream& o) {
    o << "method,flight_time_s,length_m,straight_m,arc_m,turns,sharp_turns,seconds\n";
    for (const auto& c : rows)
      o << fmt::format("{},{:.1f},{:.1f},{:.1f},{:.1f},{},{},{:.3f}\n", c.method, c.flight_time_s, c.length_m, c.straight_m,
                       c.arc_m, c.turns, c.sharp_turns, c.seconds);
  });
  io::write_file_atomically(out.path("compare.md"), [&](std::ostream& o) { o << comparison_markdown(rows); });
}

TourAircraftRow aircraft_row(const tour::PlannedTour& p, std::size_t uav, double speed) {
  const tour::Tour& t = p.tour;
  const tour::TourMetrics m = tour::tour_metrics(t, speed);
  TourAircraftRow a;
  a.uav = uav;
  a.count = t.order.size();
  a.length_m = m.length_m;
  a.straight_m = m.straight_m;
  a.arc_m = m.arc_m;
  a.turns = std::size_t(m.turns);
  a.sharp_turns = std::size_t(m.sharp_turns);
  a.flight_time_s = m.flight_time_s;
  a.order = t.order;
  for (const auto& q : t.poses) {
    a.headings_deg.push_back(tour::compass_deg(q.theta));
    a.passes.emplace_back(q.x, q.y);
  }
  for (const auto& leg : t.legs) a.legs.push_back({tour::to_string(leg.word), leg.length()});
  return a;
}

TourRecord tour_record(const TourFiles& f) {
  const auto& aircraft = *f.aircraft;
  TourRecord r;
  r.method = aircraft.front().tour.method;
  plan::PlannerStatus status = plan::PlannerStatus::kComplete;
  for (const auto& a : aircraft) status = plan::worse(status, a.status);
  r.status = plan::planner_status_name(status);
  r.closed = aircraft.front().tour.closed;
  r.uavs = aircraft.size();
  r.turn_radius_m = f.params->turn_radius_m;
  r.speed_mps = f.speed_mps;
  r.delta_m = f.params->delta_m;
  r.headings = std::size_t(f.params->headings);
  r.seed = std::size_t(f.params->seed);
  double bound = 0.0;
  bool bounded = true;
  for (std::size_t u = 0; u < aircraft.size(); ++u) {
    const TourAircraftRow a = aircraft_row(aircraft[u], u + 1, f.speed_mps);
    r.count += a.count;
    r.length_m += a.length_m;
    r.straight_m += a.straight_m;
    r.arc_m += a.arc_m;
    r.turns += a.turns;
    r.sharp_turns += a.sharp_turns;
    r.flight_time_s = std::max(r.flight_time_s, a.flight_time_s);
    r.seconds += aircraft[u].seconds;
    r.etsp_length_m += aircraft[u].etsp_length_m;
    bound += aircraft[u].lower_bound_m;
    bounded = bounded && aircraft[u].lower_bound_m >= 0.0;
    r.path_points += (*f.paths)[u].size();
    r.aircraft.push_back(a);
    if (u < f.aircraft_coverage.size()) r.aircraft.back().coverage = f.aircraft_coverage[u];
  }
  if (bounded) r.lower_bound_m = bound;
  if (f.audit) {
    r.coverage = f.audit->metrics.coverage;
    r.covered_area_m2 = f.audit->metrics.covered_area_m2;
    r.target_area_m2 = f.audit->metrics.target_area_m2;
    r.cameras = f.audit->cameras.size();
    r.along_track_m = f.along_track_m;
    r.unsafe_legs = f.audit->unsafe_legs(f.clearance_m).size();
    r.coverage_of = aircraft.size() > 1 ? fmt::format("the union of the {} aircraft's paths", aircraft.size()) : "the flown path";
  }
  r.step_m = f.step_m;
  r.comparison = f.comparison;
  r.inputs = f.site->inputs;
  r.warnings = f.site->warnings;
  r.warnings.insert(r.warnings.end(), f.warnings.begin(), f.warnings.end());
  r.note = f.note;
  return r;
}

}  // namespace

TourComparisonRow comparison_row(const std::vector<tour::PlannedTour>& aircraft, double speed) {
  TourComparisonRow c;
  c.method = aircraft.front().tour.method;
  for (const auto& p : aircraft) {
    const tour::TourMetrics m = tour::tour_metrics(p.tour, speed);
    c.length_m += m.length_m;
    c.straight_m += m.straight_m;
    c.arc_m += m.arc_m;
    c.flight_time_s = std::max(c.flight_time_s, m.flight_time_s);
    c.seconds += p.seconds;
    c.turns += std::size_t(m.turns);
    c.sharp_turns += std::size_t(m.sharp_turns);
  }
  return c;
}

std::string aircraft_plan_path(const std::string& out_plan, std::size_t uav, std::size_t uavs) {
  if (uavs <= 1) return out_plan;
  const std::filesystem::path p(out_plan);
  return (p.parent_path() / (p.stem().string() + "-uav" + std::to_string(uav) + p.extension().string())).string();
}

std::string comparison_markdown(const std::vector<TourComparisonRow>& rows) {
  std::string s = "| method | flight time (s) | length (m) | straight (m) | arcs (m) | turns | sharp turns | compute (s) |\n";
  s += "|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& c : rows)
    s += fmt::format("| {} | {:.1f} | {:.1f} | {:.1f} | {:.1f} | {} | {} | {:.3f} |\n", c.method, c.flight_time_s, c.length_m,
                     c.straight_m, c.arc_m, c.turns, c.sharp_turns, c.seconds);
  return s;
}

namespace {

// coverage.gpkg: the input waypoints with their visit and aircraft, each aircraft's path (M =
// seconds at the constant --speed), and the audit's cameras and holes when the paths were audited.
void write_tour_gpkg(io::StagedDirectory& out, const TourFiles& f) {
  if (!f.site->georef || !f.visibility) return;
  GpkgContent c = flight_gpkg(*f.site, *f.visibility, *f.waypoints);
  for (std::size_t u = 0; u < f.aircraft->size(); ++u) add_visits(c, (*f.aircraft)[u].tour.order, u + 1);
  for (std::size_t u = 0; u < f.paths->size(); ++u) {
    GpkgPath p;
    p.uav = u + 1;
    for (const auto& q : (*f.paths)[u]) {
      p.points.push_back(q.position);
      p.t_s.push_back(f.speed_mps > 0 ? q.s / f.speed_mps : 0.0);
    }
    p.length_m = (*f.paths)[u].empty() ? 0.0 : (*f.paths)[u].back().s;
    c.paths.push_back(std::move(p));
  }
  if (f.audit) set_audit(c, *f.audit, f.target);
  c.line_of_sight = f.line_of_sight;
  c.flown_paths = f.flown_paths;
  write_coverage_gpkg(out.path("coverage.gpkg"), c);
}

// view3d.html of an audited tour: the flown paths and the cameras along them.
void write_tour_view3d(io::StagedDirectory& out, const TourFiles& f, TourRecord& r) {
  if (!f.audit || !f.target || !f.visibility || !f.view3d) return;
  View3dInput v;
  v.site = f.site, v.target = f.target, v.result = &f.audit->result, v.visibility = f.visibility;
  v.cameras = view3d_cameras(*f.audit, "along-track");
  v.waypoints = *f.waypoints;
  for (const auto& path : *f.paths) {
    std::vector<Vec3> line;
    for (const auto& q : path) line.push_back(q.position);
    v.paths.push_back(std::move(line));
    if (f.paths->size() > 1) v.path_aircraft.push_back(v.paths.size());  // one path per aircraft, in order
  }
  v.revisit = f.revisit;
  v.title = fmt::format("{} - tour: coverage {} along the flown path, {} cameras", f.site->label,
                        percent_text(f.audit->metrics.coverage), f.audit->cameras.size());
  if (std::string note = write_view3d_html(out.path("view3d.html"), v); !note.empty()) r.warnings.push_back(note);
}

}  // namespace

TourRecord write_tour_files(io::StagedDirectory& out, const TourFiles& f) {
  TourRecord r = tour_record(f);
  write_tour_csv(out.path("tour.csv"), *f.paths);
  write_tour_png(out.path("tour.png"), out.path("tour.map.json"), f, r);
  if (!f.comparison.empty()) write_comparison(out, f.comparison);
  if (f.plan_format) {
    std::vector<double> z;
    for (const Vec3& w : *f.waypoints) z.push_back(w.z());
    for (std::size_t u = 0; u < f.aircraft->size(); ++u) {
      std::vector<Vec3> pos;
      for (const auto& p : tour::flyable_points((*f.aircraft)[u].tour, z)) pos.push_back(p.position);
      site::write_plan_staged(out, aircraft_plan_path(f.out_plan, u + 1, f.aircraft->size()), *f.plan_format,
                              site::waypoints_at(pos), nullptr, *f.site);
    }
  }
  write_tour_gpkg(out, f);
  write_tour_view3d(out, f, r);
  r.total_seconds = seconds_since(f.started);
  write_tour_json(out.path("tour.json"), r, f.line_of_sight, f.rth);
  return r;
}

}  // namespace vantage::report
