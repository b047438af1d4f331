#include "vantage/report/coverage_json.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <iterator>

#include <cmath>
#include <cstdio>
#include <ostream>

#include "area_histogram.hpp"
#include "json_file.hpp"
#include "json_stream.hpp"
#include "photos_json.hpp"
#include "sight_json.hpp"
#include "vantage/coverage/surface_target.hpp"
#include "vantage/io/atomic_file.hpp"

namespace vantage::report {

using nlohmann::ordered_json;
using detail::JsonObjectStream;

namespace {
// JSON has no infinity: limits that are off are written as null.
ordered_json limit(double v, double off) { return (std::isfinite(v) && v != off && v > 0) ? ordered_json(v) : ordered_json(); }
}  // namespace

namespace {

ordered_json pose_json(const camera::PoseRecord& p) {
  return ordered_json{{"yaw_deg", p.attitude.yaw_deg},   {"pitch_deg", p.attitude.pitch_deg}, {"roll_deg", p.attitude.roll_deg},
                      {"yaw_source", p.yaw_source},      {"pitch_source", p.pitch_source},    {"roll_source", p.roll_source}};
}

ordered_json camera_json(const AuditContext& ctx) {
  if (ctx.frustum) {
    const auto& f = *ctx.frustum;
    return {{"model", "frustum"},
            {"preset", ctx.camera_preset.empty() ? ordered_json() : ordered_json(ctx.camera_preset)},
            {"sensor_mm", {f.sensor_width_mm, f.sensor_height_mm}},
            {"image_px", {f.image_width_px, f.image_height_px}},
            {"focal_mm", f.focal_mm},
            {"pixel_pitch_um", f.pixel_pitch_um()},
            {"orientation", f.portrait ? "portrait" : "landscape"},
            {"hfov_deg", 2.0 * std::atan(f.tan_half_right()) * 180.0 / M_PI},
            {"vfov_deg", 2.0 * std::atan(f.tan_half_up()) * 180.0 / M_PI},
            {"max_range_m", limit(ctx.max_range_m, 0)},
            {"max_gsd_cm", limit(ctx.max_gsd_cm, 0)},
            {"max_incidence_deg", limit(ctx.max_incidence_deg, 90)}};
  }
  return {{"model", "cone"},
          {"fov_deg", ctx.fov_deg},
          {"pixel_pitch_um", ctx.pixel_pitch_um},
          {"focal_mm", ctx.focal_mm},
          {"max_range_m", limit(ctx.max_range_m, 0)},
          {"max_gsd_cm", limit(ctx.max_gsd_cm, 0)},
          {"max_incidence_deg", limit(ctx.max_incidence_deg, 90)}};
}

ordered_json classes_json(const coverage::SurfaceMetrics& surface) {
  ordered_json classes;
  for (const auto& c : surface.classes)
    classes[coverage::surface_class_name(c.surface_class)] = {
        {"coverage", c.coverage},
        {"area_m2", c.area_m2},
        {"covered_area_m2", c.covered_area_m2},
        {"samples", c.samples},
        {"multiplicity_histogram", c.multiplicity_histogram_m2},
        {"gsd_cm", {{"median", c.gsd_median_cm}, {"p95", c.gsd_p95_cm}}},
        {"incidence_deg", {{"median", c.incidence_median_deg}, {"mean", c.incidence_mean_deg}}},
        {"multi_view_area_m2", c.multi_view_area_m2},
        {"multi_view_share", c.multi_view_share}};
  return classes;
}

// The per-camera, per-waypoint and per-leg records are written one by one as they are made
// (JsonObjectStream): a plan of a million waypoints never has its document in memory.
void camera_positions_json(JsonObjectStream& out, const coverage::CoverageResult& result, const AuditContext& ctx) {
  out.begin_array("camera_positions");
  for (std::size_t k = 0; k < ctx.camera_positions.size(); ++k) {
    const Vec3& p = ctx.camera_positions[k];
    ordered_json o = {{"x", p.x()}, {"y", p.y()}, {"z", p.z()}};
    o["source"] = k < ctx.camera_sources.size()                           ? ordered_json(ctx.camera_sources[k])
                  : ctx.camera_sources.empty() && !ctx.camera_source_fallback.empty() ? ordered_json(ctx.camera_source_fallback)
                                                                                       : ordered_json();
    if (k < ctx.camera_items.size() && !ctx.camera_items[k].empty()) o["item"] = ctx.camera_items[k];
    if (k < result.camera_seen_area_m2.size()) {
      o["seen_area_m2"] = result.camera_seen_area_m2[k];
      o["unique_area_m2"] = result.camera_unique_area_m2[k];
    }
    out.element(o);
  }
  out.end_array();
}

void waypoints_json(JsonObjectStream& out, const coverage::CoverageResult& result, const AuditContext& ctx) {
  const bool photo = ctx.mode == "photo";
  out.begin_array("waypoints");
  for (std::size_t k = 0; k < ctx.waypoints.size(); ++k) {
    const auto& w = ctx.waypoints[k];
    ordered_json o;
    o["index"] = k;
    o["x"] = w.position.x();
    o["y"] = w.position.y();
    o["z"] = w.position.z();
    // In video mode cameras sit between waypoints too, so per-waypoint areas are per photo only.
    if (k < ctx.altitudes.size()) o["altitude_reference"] = ctx.altitudes[k].description;
    if (photo && ctx.frustum && k < ctx.poses.size()) o["pose"] = pose_json(ctx.poses[k]);
    if (photo && k < result.camera_seen_area_m2.size()) {
      o["seen_area_m2"] = result.camera_seen_area_m2[k];
      o["unique_area_m2"] = result.camera_unique_area_m2[k];
    }
    out.element(o);
  }
  out.end_array();
  if (!photo && ctx.frustum) {
    out.begin_array("camera_poses");
    for (const auto& p : ctx.poses) out.element(pose_json(p));
    out.end_array();
  }
}

// Returns the number of unsafe legs.
std::size_t legs_json(JsonObjectStream& out, const AuditContext& ctx) {
  out.begin_array("legs");
  std::size_t unsafe = 0, written = 0;
  const auto* los = ctx.line_of_sight;
  for (const auto& l : ctx.legs) {
    const bool bad = l.intersects || l.min_clearance_m < ctx.clearance_m;
    unsafe += bad ? 1 : 0;
    ordered_json leg = {{"from", l.from},
                        {"to", l.to},
                        {"length_m", l.length_m},
                        {"min_clearance_m", l.min_clearance_m},
                        {"clearance_is_lower_bound", l.capped},
                        {"at", {l.at.x(), l.at.y(), l.at.z()}},
                        {"intersects", l.intersects},
                        {"unsafe", bad}};
    if (los && written < los->legs.size()) detail::add_leg_sight(leg, los->legs[written], !los->pilots.empty(), !los->radios.empty());
    out.element(leg);
    ++written;
  }
  out.end_array();
  return unsafe;
}

}  // namespace

void write_coverage_json(const std::string& path, const coverage::Target& target, const coverage::CoverageResult& result,
                         const coverage::CoverageMetrics& m, const AuditContext& ctx) {
  io::write_file_atomically(path, [&](std::ostream& os) {
    JsonObjectStream j(os);
    j.put("coverage", m.coverage);
    j.put("covered_area_m2", m.covered_area_m2);
    j.put("target_area_m2", m.target_area_m2);
    j.put("uncovered_area_m2", m.uncovered_area_m2);
    j.put("samples", m.samples);
    j.put("covered_samples", m.covered_samples);
    j.put("resolution_m", target.resolution_m);
    j.put("grid", {{"x0", target.x0}, {"y0", target.y0}, {"nx", target.nx}, {"ny", target.ny}});
    j.put("cameras", ctx.cameras);
    j.put("mode", ctx.mode);
    if (ctx.mode == "video") {
      j.put("along_track_step_m", ctx.along_track_step_m);
      if (!ctx.along_track_source.empty()) j.put("along_track_source", ctx.along_track_source);
    }
    if (ctx.video_step_m) {
      j.put("video_step_m", *ctx.video_step_m);
      j.put("video_step_source", ctx.video_step_source);
    }
    if (!ctx.camera_model_reason.empty()) j.put("camera_model_reason", ctx.camera_model_reason);
    ordered_json events = ordered_json::object();
    for (const auto& [rule, n] : ctx.camera_events) events[rule] = n;
    j.put("camera_events", events);
    camera_positions_json(j, result, ctx);
    j.put("rays_cast", result.rays_cast);
    j.put("footprint_pairs", result.footprint_pairs);
    j.put("cameras_below_surface", result.cameras_below_surface);
    j.put("multiplicity_histogram", m.multiplicity_histogram_m2);
    j.put("gsd_cm", {{"min", m.gsd_min_cm}, {"mean", m.gsd_mean_cm}, {"median", m.gsd_median_cm}, {"p95", m.gsd_p95_cm}, {"max", m.gsd_max_cm}});
    // The best-GSD distribution (area per bin) for the report's plot.
    j.put("gsd_histogram_cm",
          ctx.seen_gsd_cm
              ? detail::area_histogram(*ctx.seen_gsd_cm, std::vector<float>(ctx.seen_gsd_cm->size(), ctx.seen_sample_area_m2), 12)
              : detail::area_histogram(result.best_gsd_cm, target.area_m2, 12));
    j.put("camera", camera_json(ctx));
    waypoints_json(j, result, ctx);
    j.put("target", target.is_surface() ? "surface" : "raster");
    if (ctx.surface) {
      j.put("classes", classes_json(*ctx.surface));
      j.put("multi_view_min_separation_deg", ctx.surface->min_separation_deg);
    }
    ordered_json holes = ordered_json::array();
    for (const auto& h : m.holes)
      holes.push_back({{"area_m2", h.area_m2}, {"centroid", {h.centroid.x(), h.centroid.y()}}, {"cells", h.cells}});
    j.put("holes", holes);
    j.put("hole_count", m.hole_count);
    const std::size_t unsafe = legs_json(j, ctx);
    j.put("clearance_m", ctx.clearance_m);
    j.put("unsafe_legs", unsafe);
    if (ctx.line_of_sight) j.put("line_of_sight", detail::line_of_sight_json(*ctx.line_of_sight));
    if (ctx.rth) j.put("rth", detail::rth_json(*ctx.rth));
    j.put("crs", ctx.crs.empty() ? ordered_json() : ordered_json(ctx.crs));
    if (ctx.geographic_bounds) {
      const auto& g = *ctx.geographic_bounds;
      j.put("geographic_bounds", {{"lat_min", g[0]}, {"lon_min", g[1]}, {"lat_max", g[2]}, {"lon_max", g[3]}});
    } else {
      j.put("geographic_bounds", nullptr);
    }
    j.put("triangles", ctx.triangles);
    j.put("inputs", ctx.inputs);
    j.put("warnings", ctx.warnings);
    j.put("threads", ctx.threads);
    j.put("seconds", ctx.seconds);
    j.put("trace_seconds", ctx.trace_seconds);
    if (ctx.photos) j.put("photos", detail::photos_json(*ctx.photos, ctx.poses));
    if (ctx.flown && ctx.photos) j.put("flown", detail::flown_json(*ctx.flown, *ctx.photos));
    j.finish();
  });
}

void write_samples_csv(const std::string& path, const coverage::Target& t, const coverage::CoverageResult& r) {
  io::write_file_atomically(path, [&](std::ostream& out) {
    out << "i,j,x,y,z,count\n";
    fmt::memory_buffer buf;
    for (std::size_t s = 0; s < t.size(); ++s) {
      const int c = t.cell[s];
      const int i = c >= 0 ? c % t.nx : -1, jj = c >= 0 ? c / t.nx : -1;
      buf.clear();
      fmt::format_to(std::back_inserter(buf), "{},{},{:.3f},{:.3f},{:.3f},{}\n", i, jj, t.x[s], t.y[s], t.z[s], r.count[s]);
      out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
    }
  });
}

namespace {
using A = AuditSummary;
const std::vector<detail::Key<A>> kSummaryKeys = {
    {"coverage", &A::coverage},       {"covered_area_m2", &A::covered_area_m2},
    {"target_area_m2", &A::target_area_m2}, {"cameras", &A::cameras},
    {"mode", &A::mode},               {"samples", &A::samples},
    {"resolution_m", &A::resolution_m}, {"hole_count", &A::hole_count},
    {"unsafe_legs", &A::unsafe_legs}, {"rays_cast", &A::rays_cast},
    {"seconds", &A::seconds},
};
}  // namespace

AuditSummary read_coverage_json(const std::string& path) {
  const nlohmann::json j = detail::read_json_file(path);
  AuditSummary a;
  detail::get_keys(j, a, kSummaryKeys, path);
  if (j.contains("gsd_cm")) {
    a.gsd_median_cm = detail::field(j["gsd_cm"], "median", a.gsd_median_cm, path);
    a.gsd_p95_cm = detail::field(j["gsd_cm"], "p95", a.gsd_p95_cm, path);
  }
  if (j.contains("legs") && j["legs"].is_array()) a.legs = j["legs"].size();
  if (j.contains("line_of_sight")) {
    const auto& l = j["line_of_sight"];
    a.line_of_sight = true;
    a.legs_with_loss = detail::field(l, "legs_with_loss", a.legs_with_loss, path);
    a.lost_length_m = detail::field(l, "lost_length_m", a.lost_length_m, path);
    a.los_max_distance_m = detail::field(l, "max_distance_m", a.los_max_distance_m, path);
    if (l.contains("radio")) a.fresnel_share = detail::field(l["radio"], "fresnel_share", a.fresnel_share, path);
  }
  if (j.contains("rth")) {
    const auto& r = j["rth"];
    a.rth = true;
    a.rth_altitude_m = detail::field(r, "altitude_m", a.rth_altitude_m, path);
    a.rth_unsafe_share = detail::field(r, "unsafe_share", a.rth_unsafe_share, path);
    a.min_safe_rth_altitude_m = detail::field(r, "min_safe_rth_altitude_m", a.min_safe_rth_altitude_m, path);
  }
  return a;
}

}  // namespace vantage::report
