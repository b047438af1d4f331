#include "vantage/report/plan_files.hpp"

#include <fmt/format.h>

#include <filesystem>

#include "vantage/core/clock.hpp"
#include "vantage/io/waypoints_csv.hpp"
#include "vantage/report/geopackage.hpp"
#include "vantage/report/georaster.hpp"
#include "vantage/report/heatmap.hpp"
#include "vantage/report/view3d.hpp"

namespace vantage::report {

namespace fs = std::filesystem;

namespace {

void write_plan_heatmap(const std::string& path, const std::string& map_json, const site::Site& site,
                        const coverage::Target& target, const coverage::CoverageResult& result,
                        const std::vector<Vec3>& positions, const std::string& title, std::vector<char> added = {}) {
  HeatmapInput hm;
  if (site.terrain) hm.hillshade = hillshade(target);
  hm.target = &target;
  hm.count = plain_copy(result.count);
  hm.gsd_cm = plain_copy(result.best_gsd_cm);
  hm.waypoints = positions;
  hm.waypoint_added = std::move(added);
  hm.draw_path = true;
  hm.title = title;
  write_coverage_heatmap(path, hm, map_json);
}

// view3d.html of a planned route: its waypoints as nadir cameras, the path through them.
std::string write_route_view3d(io::StagedDirectory& out, const site::Site& site, const coverage::Target& target,
                               const coverage::CoverageResult& result, const coverage::VisibilityOptions& visibility,
                               const std::vector<Vec3>& route, const std::string& title) {
  View3dInput v;
  v.site = &site, v.target = &target, v.result = &result, v.visibility = &visibility;
  v.cameras = view3d_cameras(route, "waypoint");
  v.waypoints = route;
  v.paths = {route};
  v.title = title;
  return write_view3d_html(out.path("view3d.html"), v);
}

WaypointsRecord waypoints_record(const WaypointsFiles& f) {
  const auto& g = f.planned->generated;
  const auto& m = f.planned->metrics;
  const auto& pos = f.planned->positions;
  WaypointsRecord r;
  r.count = pos.size();
  r.method = f.params->method;
  r.bound = g.bound;
  r.bound_kind = g.bound_kind;
  r.coverage = m.coverage;
  r.covered_area_m2 = m.covered_area_m2;
  r.target_area_m2 = m.target_area_m2;
  r.uncovered_area_m2 = m.uncovered_area_m2;
  r.hole_count = m.hole_count;
  r.route_length_m = plan::route_length(pos, false);
  r.status = plan::planner_status_name(f.planned->status);
  r.status_message = g.status_message;
  r.planning_seconds = f.planned->planning_seconds;
  r.samples = f.target->size();
  r.resolution_m = f.target->resolution_m;
  r.camera = camera_record(*f.visibility);
  r.zmin_m = f.params->candidates.zmin_m;
  r.zmax_m = f.params->candidates.zmax_m;
  r.seed = f.params->seed;
  r.inputs = f.site->inputs;
  r.obstacles = f.site->obstacles.size();
  r.waypoints_below_surface = f.planned->result.cameras_below_surface;
  r.altitude_optimizer = f.planned->refinement;
  r.detail_numbers = g.numbers;
  r.detail_texts = g.texts;
  r.detail_lists = g.lists;
  r.warnings = f.site->warnings;
  r.warnings.insert(r.warnings.end(), g.warnings.begin(), g.warnings.end());
  for (std::size_t k = 0; k < pos.size(); ++k)
    r.waypoints.push_back({pos[k], f.planned->result.camera_seen_area_m2[k], f.planned->result.camera_unique_area_m2[k]});
  return r;
}

// New waypoints keep the yaw and altitude reference of nothing: they are local positions.
std::vector<Waypoint> route_waypoints(const plan::FillGapsResult& r, const std::vector<Waypoint>& original) {
  std::vector<Waypoint> route(r.route.size());
  for (std::size_t k = 0; k < r.route.size(); ++k) {
    if (r.origin[k] >= 0) route[k] = original[static_cast<std::size_t>(r.origin[k])];
    const auto j = static_cast<std::size_t>(-r.origin[k] - 1);
    if (r.origin[k] < 0 && j < r.added_attitudes.size()) {
      route[k].yaw_deg = r.added_attitudes[j].yaw_deg, route[k].pitch_deg = r.added_attitudes[j].pitch_deg;
      route[k].yaw_source = route[k].pitch_source = "fill-gaps";
    }
    route[k].position = r.route[k];
  }
  return route;
}

FillGapsRecord fill_gaps_record(const FillGapsFiles& f) {
  const auto& r = *f.result;
  FillGapsRecord j;
  j.count_before = f.plan->waypoints.size();
  j.added = r.added;
  j.count = r.route.size();
  j.coverage_before = r.coverage_before;
  j.coverage = f.audited_coverage;
  j.target_coverage = f.target_coverage;
  j.status = r.added == 0 && r.coverage_before >= f.target_coverage ? "already_met"
                                                                    : plan::set_cover_status_name(r.vantage.cover.status);
  j.reachable_coverage = r.vantage.cover.reachable_fraction;
  if (r.reachability) {
    const auto& q = *r.reachability;
    j.unreachable_area_m2 = q.unreachable_area_m2, j.missed_area_m2 = q.missed_area_m2;
    j.reach_dmax_m = q.options.dmax_m, j.reach_zmin_m = q.options.zmin_m, j.reach_incidence_deg = q.options.max_incidence_deg;
    j.reach_rays = static_cast<std::size_t>(q.options.rays);
  }
  j.route_length_before_m = r.length_before_m;
  j.route_length_m = r.length_after_m;
  j.closed = f.closed;
  j.candidates = r.vantage.candidates.positions.size();
  for (std::size_t k = 0; k < r.origin.size(); ++k)
    if (r.origin[k] < 0) j.inserted_at.push_back(k);
  j.camera = camera_record(*f.visibility);
  j.inputs = f.site->inputs;
  return j;
}

}  // namespace

WaypointsRecord write_waypoints_files(io::StagedDirectory& out, const WaypointsFiles& f) {
  const auto& pos = f.planned->positions;
  io::write_waypoints_csv(out.path("waypoints.csv"), site::waypoints_at(pos));
  const std::string title = fmt::format("{} - {}: {} waypoints, coverage {:.2f} %", f.site->label, f.params->method, pos.size(),
                                        100.0 * f.planned->metrics.coverage);
  write_plan_heatmap(out.path("coverage.png"), out.path("coverage.map.json"), *f.site, *f.target, f.planned->result, pos, title);
  if (f.plan_format) site::write_plan_staged(out, f.out_plan, *f.plan_format, site::waypoints_at(pos), nullptr, *f.site);
  write_route_gpkg(out, *f.site, *f.visibility, *f.target, f.planned->result, site::waypoints_at(pos));
  WaypointsRecord r = waypoints_record(f);
  if (f.view3d)
    if (std::string note = write_route_view3d(out, *f.site, *f.target, f.planned->result, *f.visibility, pos, title);
        !note.empty())
      r.warnings.push_back(note);
  r.seconds = seconds_since(f.started);
  write_waypoints_json(out.path("waypoints.json"), r);
  return r;
}

FillGapsRecord write_fill_gaps_files(io::StagedDirectory& out, const FillGapsFiles& f, const FillGapsRecon* recon) {
  const auto& r = *f.result;
  const std::vector<Waypoint> route = route_waypoints(r, f.plan->waypoints);
  io::write_waypoints_csv(out.path("waypoints.csv"), route);
  if (f.plan->plan)
    site::write_plan(out.path(fs::path(f.plan->source).filename().string()), f.plan->format(), route, f.plan, *f.site);
  const std::string title = fmt::format("{} - fill-gaps: {} + {} waypoints, coverage {:.2f} % (was {:.2f} %)", f.site->label,
                                        f.plan->waypoints.size(), r.added, 100.0 * f.audited_coverage, 100.0 * r.coverage_before);
  std::vector<char> added(r.route.size(), 0);
  for (std::size_t k = 0; k < r.route.size(); ++k) added[k] = r.origin[k] < 0 ? 1 : 0;
  write_plan_heatmap(out.path("coverage.png"), out.path("coverage.map.json"), *f.site, *f.target, *f.audit, r.route, title,
                     std::move(added));
  write_route_gpkg(out, *f.site, *f.visibility, *f.target, *f.audit, route);
  // Without three.js the page is left out; fill_gaps.json has no warnings to say so (the audit's coverage.json does).
  if (f.view3d) write_route_view3d(out, *f.site, *f.target, *f.audit, *f.visibility, r.route, title);
  FillGapsRecord j = fill_gaps_record(f);
  if (recon) {
    j.objective = "reconstructability", j.status = recon->status;
    j.recon_target = recon->target, j.recon_dmax_m = recon->dmax_m;
    j.recon_share_before = recon->share_before, j.recon_share = recon->share, j.recon_status = recon->status;
  }
  j.seconds = seconds_since(f.started);
  write_fill_gaps_json(out.path("fill_gaps.json"), j);
  return j;
}

}  // namespace vantage::report
