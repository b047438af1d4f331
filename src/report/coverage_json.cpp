#include "vantage/report/coverage_json.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <iterator>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>

#include "area_histogram.hpp"
#include "json_file.hpp"
#include "json_stream.hpp"
#include "photos_json.hpp"
#include "reconstruction_json.hpp"
#include "result_readers.hpp"
#include "sight_json.hpp"
#include "vantage/core/error.hpp"
#include "vantage/coverage/surface_target.hpp"
#include "vantage/io/atomic_file.hpp"

namespace vantage::report {

using detail::JsonObjectStream;
using nlohmann::ordered_json;

namespace {
// coverage.json's scalar keys, one table per run of them in the file's order (the objects and
// arrays between them are written by hand): write_coverage_json puts them, read_coverage_json
// gets them.
using A = AuditSummary;
const std::vector<detail::Key<A>> kAreaKeys = {
    {"coverage", &A::coverage},
    {"covered_area_m2", &A::covered_area_m2},
    {"target_area_m2", &A::target_area_m2},
    {"uncovered_area_m2", &A::uncovered_area_m2},
    {"samples", &A::samples},
    {"covered_samples", &A::covered_samples},
    {"resolution_m", &A::resolution_m},
};
const std::vector<detail::Key<A>> kCameraKeys = {{"cameras", &A::cameras}, {"mode", &A::mode}};
const std::vector<detail::Key<A>> kRayKeys = {
    {"rays_cast", &A::rays_cast}, {"footprint_pairs", &A::footprint_pairs}, {"cameras_below_surface", &A::cameras_below_surface}};
const std::vector<detail::Key<A>> kHoleKeys = {{"hole_count", &A::hole_count}};
const std::vector<detail::Key<A>> kLegKeys = {{"clearance_m", &A::clearance_m}, {"unsafe_legs", &A::unsafe_legs}};
const std::vector<detail::Key<A>> kRunKeys = {{"triangles", &A::triangles}, {"inputs", &A::inputs},
                                              {"warnings", &A::warnings},   {"threads", &A::threads},
                                              {"seconds", &A::seconds},     {"trace_seconds", &A::trace_seconds}};

// put_keys into the stream: the keys' values as put_keys makes them, one top-level key each.
template <class R>
void put_keys(JsonObjectStream& out, const R& r, const std::vector<detail::Key<R>>& keys) {
  ordered_json part;
  detail::put_keys(part, r, keys);
  for (auto& [key, value] : part.items()) out.put(key, value);
}

// JSON has no infinity: limits that are off are written as null.
ordered_json limit(double v, double off) { return (std::isfinite(v) && v != off && v > 0) ? ordered_json(v) : ordered_json(); }
}  // namespace

namespace {

ordered_json pose_json(const camera::PoseRecord& p) {
  return ordered_json{{"yaw_deg", p.attitude.yaw_deg}, {"pitch_deg", p.attitude.pitch_deg}, {"roll_deg", p.attitude.roll_deg},
                      {"yaw_source", p.yaw_source},    {"pitch_source", p.pitch_source},    {"roll_source", p.roll_source}};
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
    o["source"] = k < ctx.camera_sources.size()                                       ? ordered_json(ctx.camera_sources[k])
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

// Each control point, the cameras that see it (indices into camera_positions) and whether that is enough.
ordered_json gcps_json(const std::vector<coverage::ControlPointView>& gcps) {
  ordered_json out = ordered_json::array();
  for (const auto& g : gcps)
    out.push_back({{"id", g.id},
                   {"x", g.position.x()},
                   {"y", g.position.y()},
                   {"z", g.position.z()},
                   {"above_surface_m", g.above_surface_m},
                   {"photos", g.photos()},
                   {"ok", g.ok()},
                   {"cameras", g.cameras}});
  return out;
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
    if (los && written < los->legs.size())
      detail::add_leg_sight(leg, los->legs[written], !los->pilots.empty(), !los->radios.empty());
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
    AuditSummary s;
    s.coverage = m.coverage, s.covered_area_m2 = m.covered_area_m2, s.target_area_m2 = m.target_area_m2;
    s.uncovered_area_m2 = m.uncovered_area_m2, s.samples = m.samples, s.covered_samples = m.covered_samples;
    s.resolution_m = target.resolution_m;
    s.cameras = ctx.cameras, s.mode = ctx.mode;
    s.rays_cast = result.rays_cast, s.footprint_pairs = result.footprint_pairs,
    s.cameras_below_surface = result.cameras_below_surface;
    s.hole_count = m.hole_count;
    s.clearance_m = ctx.clearance_m;
    s.triangles = ctx.triangles, s.inputs = ctx.inputs, s.warnings = ctx.warnings;
    s.threads = static_cast<std::size_t>(std::max(ctx.threads, 0));
    s.seconds = ctx.seconds, s.trace_seconds = ctx.trace_seconds;
    JsonObjectStream j(os);
    put_keys(j, s, kAreaKeys);
    j.put("grid", {{"x0", target.x0}, {"y0", target.y0}, {"nx", target.nx}, {"ny", target.ny}});
    put_keys(j, s, kCameraKeys);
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
    put_keys(j, s, kRayKeys);
    j.put("multiplicity_histogram", m.multiplicity_histogram_m2);
    j.put("gsd_cm", {{"min", m.gsd_min_cm},
                     {"mean", m.gsd_mean_cm},
                     {"median", m.gsd_median_cm},
                     {"p95", m.gsd_p95_cm},
                     {"max", m.gsd_max_cm}});
    // The best-GSD distribution (area per bin) for the report's plot.
    j.put("gsd_histogram_cm",
          ctx.seen_gsd_cm
              ? detail::area_histogram(*ctx.seen_gsd_cm, std::vector<float>(ctx.seen_gsd_cm->size(), ctx.seen_sample_area_m2), 12)
              : detail::area_histogram(plain_copy(result.best_gsd_cm), target.area_m2, 12));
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
    put_keys(j, s, kHoleKeys);
    s.unsafe_legs = legs_json(j, ctx);
    put_keys(j, s, kLegKeys);
    if (ctx.line_of_sight) j.put("line_of_sight", detail::line_of_sight_json(*ctx.line_of_sight));
    if (ctx.rth) j.put("rth", detail::rth_json(*ctx.rth));
    if (ctx.gcps) j.put("gcps", gcps_json(*ctx.gcps));
    if (ctx.reconstruction)
      j.put("reconstruction", detail::reconstruction_json(*ctx.reconstruction, ctx.recon_dmax_source, ctx.reachability));
    j.put("crs", ctx.crs.empty() ? ordered_json() : ordered_json(ctx.crs));
    if (ctx.geographic_bounds) {
      const auto& g = *ctx.geographic_bounds;
      j.put("geographic_bounds", {{"lat_min", g[0]}, {"lon_min", g[1]}, {"lat_max", g[2]}, {"lon_max", g[3]}});
    } else {
      j.put("geographic_bounds", nullptr);
    }
    put_keys(j, s, kRunKeys);
    if (ctx.photos) j.put("photos", detail::photos_json(*ctx.photos, ctx.poses));
    if (ctx.flown && ctx.photos) j.put("flown", detail::flown_json(*ctx.flown, *ctx.photos));
    j.finish();
  });
}

void write_samples_csv(const std::string& path, const coverage::Target& t, const coverage::CoverageResult& r,
                       const coverage::SampleReconstruction* recon, const std::vector<coverage::Reach>* reach) {
  if ((recon && recon->recon.size() != t.size()) || (reach && reach->size() != t.size()))
    throw Error(ErrorCategory::kInternal, "samples.csv: reconstructability values of another target");
  io::write_file_atomically(path, [&](std::ostream& out) {
    out << (recon ? "i,j,x,y,z,count,recon,parallax_deg,tri_error_cm" : "i,j,x,y,z,count") << (reach ? ",reach\n" : "\n");
    fmt::memory_buffer buf;
    for (std::size_t s = 0; s < t.size(); ++s) {
      const int c = t.cell[s];
      const int i = c >= 0 ? c % t.nx : -1, jj = c >= 0 ? c / t.nx : -1;
      buf.clear();
      fmt::format_to(std::back_inserter(buf), "{},{},{:.3f},{:.3f},{:.3f},{}", i, jj, t.x[s], t.y[s], t.z[s], r.count[s]);
      if (recon) {
        const float e = recon->tri_error_cm[s];
        fmt::format_to(std::back_inserter(buf), ",{:.4f},{:.2f},", recon->recon[s], recon->parallax_deg[s]);
        if (std::isfinite(e)) fmt::format_to(std::back_inserter(buf), "{:.2f}", e);
      }
      if (reach) fmt::format_to(std::back_inserter(buf), ",{}", coverage::reach_name((*reach)[s]));
      buf.push_back('\n');
      out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
    }
  });
}

AuditSummary audit_summary_from_json(const nlohmann::json& j, const std::string& path) {
  AuditSummary a;
  for (const auto* keys : {&kAreaKeys, &kCameraKeys, &kRayKeys, &kHoleKeys, &kLegKeys, &kRunKeys})
    detail::get_keys(j, a, *keys, path);
  if (j.contains("gsd_cm")) {
    a.gsd_median_cm = detail::field(j["gsd_cm"], "median", a.gsd_median_cm, path);
    a.gsd_p95_cm = detail::field(j["gsd_cm"], "p95", a.gsd_p95_cm, path);
    a.gsd_max_cm = detail::field(j["gsd_cm"], "max", a.gsd_max_cm, path);
  }
  if (j.contains("holes") && j["holes"].is_array())
    for (const auto& h : j["holes"]) {
      HoleRecord hole;
      hole.area_m2 = detail::field(h, "area_m2", hole.area_m2, path);
      const auto c = detail::field(h, "centroid", std::vector<double>{}, path);
      if (c.size() != 2) throw_input_error(path, 0, "key \"centroid\" of a hole is not [x, y]");
      hole.centroid = Vec2(c[0], c[1]);
      hole.cells = detail::field(h, "cells", hole.cells, path);
      a.holes.push_back(hole);
    }
  a.multiplicity_histogram_m2 = detail::field(j, "multiplicity_histogram", a.multiplicity_histogram_m2, path);
  if (j.contains("flown"))
    a.missing_photos = detail::field(j["flown"], "missing_photos", std::vector<nlohmann::json>{}, path).size();
  const auto point = [&](const nlohmann::json& o, const char* key) {
    const auto v = detail::field(o, key, std::vector<double>{}, path);
    if (v.size() != 3) throw_input_error(path, 0, std::string("key \"") + key + "\" is not [x, y, z]");
    return Vec3(v[0], v[1], v[2]);
  };
  if (j.contains("waypoints") && j["waypoints"].is_array())
    for (const auto& w : j["waypoints"]) {
      AuditWaypointRecord row;
      row.index = detail::field(w, "index", a.waypoints.size(), path);
      row.position = Vec3(detail::field(w, "x", 0.0, path), detail::field(w, "y", 0.0, path), detail::field(w, "z", 0.0, path));
      row.altitude_reference = detail::field(w, "altitude_reference", row.altitude_reference, path);
      row.seen_area_m2 = detail::optional_number(w, "seen_area_m2", path);
      row.unique_area_m2 = detail::optional_number(w, "unique_area_m2", path);
      a.waypoints.push_back(std::move(row));
    }
  if (j.contains("legs") && j["legs"].is_array()) {
    a.legs = j["legs"].size();
    for (const auto& l : j["legs"]) {
      AuditLegRecord leg;
      leg.from = detail::field(l, "from", leg.from, path), leg.to = detail::field(l, "to", leg.to, path);
      leg.min_clearance_m = detail::field(l, "min_clearance_m", leg.min_clearance_m, path);
      if (l.contains("at")) leg.at = point(l, "at");
      leg.intersects = detail::field(l, "intersects", false, path), leg.unsafe = detail::field(l, "unsafe", false, path);
      a.leg_records.push_back(leg);
    }
  }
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

AuditSummary read_coverage_json(const std::string& path) { return audit_summary_from_json(detail::read_json_file(path), path); }

}  // namespace vantage::report
