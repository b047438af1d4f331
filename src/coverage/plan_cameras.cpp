#include "vantage/coverage/plan_cameras.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "vantage/core/error.hpp"
#include "vantage/coverage/trajectory.hpp"
#include "vantage/io/camera_events.hpp"

namespace vantage::coverage {

namespace {
bool positive(const std::optional<double>& v) { return !v || (*v > 0.0 && std::isfinite(*v)); }

// The plan item a camera's rule came from, as the plan file names it.
std::string item_label(const site::LoadedPlan& plan, std::size_t item) {
  return plan.plan && item < plan.plan->items.size() ? plan.plan->items[item].source_location : std::string();
}

// Where the plan's triggers fire, each with the attitude in force there.
void place_events(const site::LoadedPlan& plan, const CameraChoice& choice, PlanCameras& c) {
  io::CameraEventOptions eo;
  eo.speed_mps = choice.speed_mps;
  if (choice.video_step_m) eo.video_step_m = *choice.video_step_m;
  const io::CameraEvents ev = io::plan_camera_events(*plan.plan, plan.waypoints, plan.report, eo);
  for (const auto& e : ev.events) {
    c.positions.push_back(e.position);
    Waypoint w;
    w.position = e.position;
    w.yaw_deg = e.yaw_deg, w.pitch_deg = e.pitch_deg, w.roll_deg = e.roll_deg;
    w.yaw_source = e.yaw_source, w.pitch_source = e.pitch_source, w.roll_source = e.roll_source;
    c.posed.push_back(std::move(w));
    c.sources.emplace_back(io::camera_rule_name(e.rule));
    c.items.push_back(item_label(plan, e.item_index));
  }
  c.counts = ev.counts;
  c.notes = ev.notes;
  // Video stretches have no frame spacing in any plan format: the one used is part of the result.
  if (const auto v = c.counts.find("video"); v != c.counts.end() && v->second > 0) c.video_step_m = eo.video_step_m;
}
}  // namespace

void CameraChoice::validate() const {
  if (!positive(speed_mps)) throw_usage_error("`speed_mps` must be a positive number of m/s");
  if (!positive(video_step_m)) throw_usage_error("`video_step_m` must be a positive number of metres");
  if (model == "along-track") {
    if (!along_track_m || !positive(along_track_m))
      throw_usage_error("`cameras` along-track STEP must be a positive number of metres");
  } else if (model.empty() || model == "waypoints" || model == "events") {
    if (along_track_m) throw_usage_error("`along_track_m` contradicts `cameras` " + model);
  } else {
    throw_usage_error("`cameras` must be waypoints, events or along-track STEP");
  }
}

std::vector<Waypoint> PlanCameras::posed_cameras() const {
  if (!posed.empty() || positions.empty()) return posed;
  std::vector<Waypoint> w(positions.size());
  for (std::size_t k = 0; k < w.size(); ++k) w[k].position = positions[k];
  return w;
}

PlanCameras plan_cameras(const site::LoadedPlan& plan, const CameraChoice& choice) {
  choice.validate();
  PlanCameras c;
  const bool has_rules = plan.plan && io::plan_has_camera_rules(*plan.plan);
  c.model = choice.model;
  if (c.model.empty()) {
    c.model = has_rules ? "events" : "waypoints";
    c.reason =
        has_rules
            ? "the plan's camera triggers (the default when a plan has any; --cameras waypoints for photos at the waypoints)"
            : "a photo at each waypoint (the plan has no camera trigger; the default then)";
  } else {
    c.reason = "--cameras " + c.model;
  }
  if (c.model == "events") {
    if (!has_rules)
      throw_input_error(plan.source, 0,
                        "`cameras` events: the plan has no camera trigger or action (206, 214, 2000, 203, Litchi, WPML)");
    place_events(plan, choice, c);
    return c;
  }
  const auto positions = plan.positions();
  if (c.model == "along-track") {
    c.positions = along_track_positions(positions, *choice.along_track_m, choice.closed, choice.budget);
    c.sources.assign(c.positions.size(), "along_track");
    c.items.assign(c.positions.size(), "");
  } else {
    c.positions = positions;
    c.sources.assign(c.positions.size(), "waypoint");
    for (std::size_t k = 0; k < positions.size(); ++k)
      c.items.push_back(k < plan.report.waypoints.size() ? item_label(plan, plan.report.waypoints[k].item_index) : "");
  }
  c.counts[c.sources.empty() ? "waypoint" : c.sources.front()] = c.positions.size();
  return c;
}

PlanCameras photo_cameras(const site::LoadedPhotos& photos) {
  PlanCameras c;
  c.model = "photos";
  c.reason = "the photos of " + photos.source + " (--photos)";
  c.posed = photos.cameras();
  for (const auto& p : photos.used) {
    c.positions.push_back(p.pose.position);
    c.sources.emplace_back("photo");
    c.items.push_back(p.file);
  }
  c.counts["photo"] = c.positions.size();
  return c;
}

std::string camera_counts_text(const std::map<std::string, std::size_t>& counts) {
  std::string s;
  for (const auto& [rule, n] : counts) s += (s.empty() ? "" : ", ") + fmt::format("{} {}", rule, n);
  return s;
}

std::optional<std::string> adopt_plan_orientation(VisibilityOptions& vis, const site::LoadedPlan& plan) {
  if (!vis.frustum || !plan.plan || !plan.plan->camera_portrait) return std::nullopt;
  vis.frustum->portrait = *plan.plan->camera_portrait;
  return fmt::format("camera: {} (CameraCalc.Landscape of {})", *plan.plan->camera_portrait ? "portrait" : "landscape",
                     plan.plan->camera_portrait_source);
}

void use_frustum(VisibilityOptions& vis, const camera::FrustumCamera& f) {
  vis.frustum = f;
  vis.optics.focal_mm = f.focal_mm;
  vis.optics.pixel_pitch_um = f.pixel_pitch_um();
}

std::optional<std::string> cameras_off_area(const geometry::MultiPolygon& area, const std::vector<Vec3>& positions) {
  if (positions.empty()) return std::nullopt;
  const auto [lo, hi] = area.bounds();
  // Beyond the area's own size (at least 100 m) no camera of a plan for this area stands.
  const double reach_m = std::max(100.0, std::max(hi.x() - lo.x(), hi.y() - lo.y()));
  for (const Vec3& p : positions)
    if (p.x() > lo.x() - reach_m && p.x() < hi.x() + reach_m && p.y() > lo.y() - reach_m && p.y() < hi.y() + reach_m)
      return std::nullopt;
  const Vec3& p = positions.front();
  return fmt::format(
      "all {} cameras lie far off the area of interest (x {:.2f}..{:.2f}, y {:.2f}..{:.2f}; the first at {:.2f}, {:.2f}): "
      "is the plan in the surface's coordinates? (--crs/--origin, or a plan in lon/lat)",
      positions.size(), lo.x(), hi.x(), lo.y(), hi.y(), p.x(), p.y());
}

Audit audit_plan_cameras(const scene::Scene& scene, const Target& target, const site::LoadedPlan& plan,
                         const PlanCameras& cameras, AuditSettings settings, const std::function<void(double)>& progress) {
  settings.along_track_m.reset();
  // Cameras at the waypoints take the plan's own yaw, pitch and roll (frustum cameras); trigger
  // positions and photos take the attitude stated where they fire, looking along the leg when
  // none is; along-track frames look along the track.
  // The posed cameras by reference (not posed_cameras()' copy: a long plan's events are most of its memory).
  Audit a = cameras.model == "waypoints" ? audit_plan(scene, target, plan.waypoints, settings, progress)
            : cameras.posed.empty()      ? audit_cameras(scene, target, plan.positions(), cameras.positions, settings, progress)
                                         : audit_cameras(scene, target, plan.positions(), cameras.posed, settings, progress);
  a.video = cameras.video();
  return a;
}

Audit audit_plan_cameras_tiled(const scene::Scene& scene, const SamplingOptions& sampling, const site::LoadedPlan& plan,
                               const PlanCameras& cameras, AuditSettings settings, int rows_per_tile, const TileSink& sink,
                               const std::function<void(double)>& progress, BandExchange* exchange) {
  settings.along_track_m.reset();
  Audit a = cameras.model == "waypoints"
                ? audit_plan_tiled(scene, sampling, plan.waypoints, settings, rows_per_tile, sink, progress, exchange)
                : audit_cameras_tiled(scene, sampling, plan.positions(), cameras.posed_cameras(), settings, rows_per_tile, sink,
                                      progress, exchange);
  a.video = cameras.video();
  return a;
}

PlanAudit audit_plan_as_flown(const site::Site& site, const Target& target, const site::LoadedPlan& plan,
                              const CameraChoice& choice, AuditSettings settings, bool keep_orientation,
                              const std::function<void(double)>& progress) {
  if (!keep_orientation) (void)adopt_plan_orientation(settings.visibility, plan);
  PlanAudit out;
  out.cameras = plan_cameras(plan, choice);
  out.audit = audit_plan_cameras(site.scene, target, plan, out.cameras, settings, progress);
  return out;
}

FlownAudit audit_photos_flown(const scene::Scene& scene, const Target& target, const site::LoadedPlan& plan,
                              const PlanCameras& photos, const PlanCameras* planned, const AuditSettings& settings,
                              double match_distance_m, const std::function<void(double)>& progress) {
  FlownAudit out;
  out.audit = audit_plan_cameras(scene, target, plan, photos, settings, progress);
  // The resolver names the waypoint's angles "plan:"; these came from the photos' tags.
  for (std::size_t k = 0; k < std::min(photos.posed.size(), out.audit.poses.size()); ++k)
    for (std::string* s : {&out.audit.poses[k].yaw_source, &out.audit.poses[k].pitch_source, &out.audit.poses[k].roll_source})
      if (s->rfind("plan:", 0) == 0) *s = "photo:" + s->substr(5);
  if (planned) {
    const Audit plan_audit = audit_plan_cameras(scene, target, plan, *planned, settings);
    out.flown = compare_flown(target, plan_audit.result, out.audit.result, plan_audit.cameras, plan_audit.poses,
                              out.audit.cameras, out.audit.poses, match_distance_m);
  }
  return out;
}

}  // namespace vantage::coverage
