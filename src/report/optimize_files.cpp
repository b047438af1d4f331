#include "vantage/report/optimize_files.hpp"

#include <fmt/format.h>

#include <filesystem>

#include "vantage/core/clock.hpp"
#include "vantage/io/waypoints_csv.hpp"
#include "vantage/report/geopackage.hpp"
#include "vantage/report/georaster.hpp"
#include "vantage/report/gsd_map.hpp"
#include "vantage/report/heatmap.hpp"
#include "vantage/report/text.hpp"
#include "vantage/report/view3d.hpp"

namespace vantage::report {

namespace fs = std::filesystem;

namespace {

// The plan is written back in its own format, named after its extension; a Litchi .csv gets
// another name than the local optimized.csv.
std::string write_optimized_plan(io::StagedDirectory& out, const OptimizeFiles& f, const std::vector<Waypoint>& optimized) {
  if (f.plan->format() == io::PlanFormat::kLocalCsv) return "";
  const std::string ext = fs::path(f.plan->source).extension().string();
  const std::string name = ext == ".csv" ? "optimized_plan.csv" : "optimized" + ext;
  site::write_plan(out.path(name), f.plan->format(), optimized, f.plan, *f.site);
  return name;
}

void write_heatmap(const std::string& path, const std::string& map_json, const OptimizeFiles& f,
                   const optimize::PlanEvaluation& e, const std::vector<double>& z, const char* label,
                   const std::optional<std::vector<float>>& shading) {
  HeatmapInput hm;
  hm.target = f.target;
  hm.count = plain_copy(e.result.count);
  hm.gsd_cm = plain_copy(e.result.best_gsd_cm);
  hm.waypoints = optimize::plan_positions(*f.constraints, z);
  hm.hillshade = shading;
  hm.title = fmt::format("{} - {}: coverage {}, mean height {:.1f} m above the surface", f.site->label, label,
                         percent_text(e.coverage), e.mean_height_above_surface_m);
  write_coverage_heatmap(path, hm, map_json);
}

// Both GSD maps on one colour scale, so that a cell's colour compares the plans.
void write_gsd_maps(io::StagedDirectory& out, const OptimizeFiles& f, const std::optional<std::vector<float>>& shading) {
  const auto& s = *f.study;
  // Not a structured binding: clang 14 (the fuzz build) cannot capture one in the lambda.
  const auto scale = gsd_scale({s.before.result.best_gsd_cm, s.after.result.best_gsd_cm});
  const double lo = scale.first, hi = scale.second;
  auto one = [&](const char* name, const optimize::PlanEvaluation& e, const std::vector<double>& z, const char* label) {
    GsdMapInput in;
    in.target = f.target;
    in.best_gsd_cm = plain_copy(e.result.best_gsd_cm);
    in.waypoints = optimize::plan_positions(*f.constraints, z);
    in.title = fmt::format("{} - {}: best GSD mean {:.2f} cm, p95 {:.2f} cm, worst/best {:.1f}, coverage {}", f.site->label,
                           label, e.mean_gsd_cm, e.gsd_p95_cm, e.gsd_ratio, percent_text(e.coverage));
    in.scale_lo_cm = lo;
    in.scale_hi_cm = hi;
    in.hillshade = shading;
    write_gsd_map(out.path(std::string(name) + ".png"), in, out.path(std::string(name) + ".map.json"));
  };
  one("gsd_before", s.before, s.z_before, "before");
  one("gsd_after", s.after, s.result.z, "after optimize");
}

}  // namespace

std::string write_optimize_files(io::StagedDirectory& out, const OptimizeFiles& f) {
  const auto& s = *f.study;
  std::vector<Waypoint> optimized = f.plan->waypoints;
  for (std::size_t i = 0; i < optimized.size(); ++i) optimized[i].position.z() = s.result.z[i];
  io::write_waypoints_csv(out.path("optimized.csv"), optimized);
  const std::string plan_name = write_optimized_plan(out, f, optimized);
  std::optional<std::vector<float>> shading;
  if (f.hillshade) shading = hillshade(*f.target);
  write_heatmap(out.path("before.png"), out.path("before.map.json"), f, s.before, s.z_before, "before", shading);
  write_heatmap(out.path("after.png"), out.path("after.map.json"), f, s.after, s.result.z, "after optimize", shading);
  write_gsd_maps(out, f, shading);
  // The optimized plan's layers: what its cameras see after the optimization.
  if (f.visibility) write_route_gpkg(out, *f.site, *f.visibility, *f.target, s.after.result, optimized);
  // The 3D view of the optimized plan (without three.js it is left out: optimize.json has no warnings to say so).
  if (f.visibility && f.view3d) {
    View3dInput v;
    v.site = f.site, v.target = f.target, v.result = &s.after.result, v.visibility = f.visibility;
    const std::vector<Vec3> route = optimize::plan_positions(*f.constraints, s.result.z);
    v.cameras = view3d_cameras(route, "waypoint (optimized altitude)");
    v.waypoints = route;
    v.paths = {route};
    v.title = fmt::format("{} - after optimize: coverage {}", f.site->label, percent_text(s.after.coverage));
    write_view3d_html(out.path("view3d.html"), v);
  }
  OptimizeContext ctx = f.context;
  ctx.total_seconds = seconds_since(f.started);
  write_optimize_json(out.path("optimize.json"), s, *f.constraints, ctx);
  return plan_name;
}

}  // namespace vantage::report
