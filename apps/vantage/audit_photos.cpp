#include "audit_photos.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "vantage/core/error.hpp"
#include "vantage/coverage/plan_cameras.hpp"
#include "vantage/plan/waypoint_planning.hpp"
#include "vantage/report/text.hpp"

namespace vantage::cli {

void add_photo_options(CLI::App* sub, site::PhotoInputs& photos, double& match_distance_m) {
  sub->add_option(
      "--photos", photos.path,
      "Audit what was flown: a folder of photos (JPEG/TIFF/DNG, recursive; EXIF GPS and DJI XMP gimbal angles), an "
      "OpenDroneMap geo.txt, a CSV image,lat,lon,alt[,yaw,pitch,roll], or a flight log's camera events (ArduPilot DataFlash "
      ".bin/.log CAM/TRIG, PX4 .ulg camera_capture, DJI .MRK); with --plan/--waypoints: planned vs flown");
  sub->add_option(
      "--photos-glob", photos.globs,
      "File name patterns of the photos in the --photos folder, case-insensitive (default *.jpg *.jpeg *.tif *.tiff *.dng)");
  sub->add_option(
         "--photo-altitude", photos.altitude,
         "Which altitude places a photo: gps (EXIF GPSAltitude above sea level, default), relative (DJI RelativeAltitude "
         "above the takeoff; a DataFlash log's RelAlt; needs --home LAT,LON[,ALT]) or absolute (DJI AbsoluteAltitude; a "
         "DataFlash "
         "log's GPSAlt)")
      ->check(CLI::IsMember({"gps", "relative", "absolute"}));
  sub->add_option(
      "--match-distance", match_distance_m,
      fmt::format("Planned vs flown: a photo within this distance of a planned camera is its photo, metres (default {:g})",
                  coverage::kDefaultMatchDistance_m));
}

void check_photo_options(CameraChoice& camera, bool camera_given, bool tiled, bool cameras_given, bool out_plan_without_plan,
                         double match_distance_m) {
  if (!(match_distance_m > 0.0 && std::isfinite(match_distance_m)))
    throw_usage_error("--match-distance must be a positive number of metres");
  if (tiled) throw_usage_error("--photos is not traced in tiles (--tiled, --tile-rows)");
  if (cameras_given) throw_usage_error("--cameras places the plan's cameras; with --photos the photos are the cameras");
  if (out_plan_without_plan)
    throw_usage_error("--out-plan with --photos writes the re-fly plan of a plan: give the plan too (--plan or --waypoints)");
  if (!camera_given && camera.preset.empty()) camera.model = "frustum";
}

void apply_photo_camera(const site::LoadedPhotos& photos, const CameraChoice& camera, coverage::VisibilityOptions& vis,
                        bool quiet) {
  if (!vis.frustum) return;
  const auto& in = photos.intrinsics;
  const bool preset = !camera.preset.empty();
  const bool focal_given = preset || (camera.focal && camera.focal->count() > 0);
  const bool pitch_given = camera.pitch && camera.pitch->count() > 0;
  const bool sensor_given = preset || !camera.sensor.empty() || pitch_given;
  const bool image_given = preset || !camera.image.empty();
  const camera::FrustumCamera f =
      site::photo_frustum(in, *vis.frustum, focal_given, sensor_given, image_given, !camera.orientation.empty());
  coverage::use_frustum(vis, f);
  const bool states_any = in.focal_mm || in.sensor_mm || in.image_px;
  if (!quiet)
    fmt::print("camera: {}; traced as {:.2f} x {:.2f} mm, {:g} mm, {} x {} px {}\n",
               states_any
                   ? fmt::format("{} ({} photos)", in.description, in.photos)
                   : (photos.kind == "photos" ? std::string("the photos state none") : "the " + photos.kind + " states none"),
               f.sensor_width_mm, f.sensor_height_mm, f.focal_mm, f.image_width_px, f.image_height_px,
               f.portrait ? "portrait" : "landscape");
  if (in.other_camera_photos > 0)
    warn(fmt::format("{} photo(s) were taken with another camera; they are traced with this one", in.other_camera_photos));
  if (!states_any && !(focal_given && sensor_given && image_given)) {
    warn(
        "the photos state no camera (EXIF FocalLength, FocalLengthIn35mmFilm, image size; a camera list has none): the frustum "
        "is "
        "--focal/--sensor/--image's or their defaults");
    return;
  }
  if (!focal_given && !in.focal_mm) warn("the photos state no focal length (EXIF FocalLength): --focal or the default is used");
  if (!sensor_given && !in.sensor_mm)
    warn(
        "the photos state no 35 mm focal length (EXIF FocalLengthIn35mmFilm): the sensor size is --sensor's default; give "
        "--sensor");
}

void print_photos(const site::LoadedPhotos& photos, bool quiet) {
  if (!quiet) fmt::print("photos: {} used, {} skipped, from {}\n", photos.used.size(), photos.skipped.size(), photos.source);
  if (!quiet)
    for (const auto& n : photos.notes) fmt::print("  {}\n", n);
  for (const auto& [kind, n] : photos.skip_counts) {
    std::string names;
    std::size_t shown = 0;
    for (const auto& s : photos.skipped)
      if (s.kind == kind && shown++ < 3) names += (names.empty() ? "" : "; ") + s.file + ": " + s.why;
    warn(fmt::format("{} photo(s) skipped ({}): {}{}", n, kind, names, n > 3 ? "; …" : ""));
  }
}

void print_flown(const coverage::FlownComparison& c) {
  fmt::print("planned vs flown: coverage {:.2f} % planned, {:.2f} % flown; {} lost, {} gained\n", 100.0 * c.coverage_planned,
             100.0 * c.coverage_flown, report::area_text(c.lost_area_m2), report::area_text(c.gained_area_m2));
  double worst = 0.0;
  for (const auto& m : c.matches) worst = std::max(worst, m.offset_m);
  fmt::print("photos: {} of {} planned cameras matched within {:g} m (largest offset {:.2f} m), {} missing, {} extra\n",
             c.matches.size(), c.planned_cameras.size(), c.match_distance_m, worst, c.missing_photos.size(),
             c.extra_photos.size());
  if (!c.missing_photos.empty())
    warn(fmt::format("{} planned photo(s) missing; see \"flown\" in coverage.json", c.missing_photos.size()));
}

namespace {

// The planned cameras with the attitudes the plan's audit gave them: the waypoints' own for
// photos at the waypoints, the posed triggers' otherwise.
std::vector<Waypoint> planned_poses(const site::LoadedPlan& plan, const coverage::PlanCameras& planned) {
  return planned.model == "waypoints" ? plan.waypoints : planned.posed_cameras();
}

// Re-fly candidates fly where the plan flew: at its cameras' median height above the surface.
plan::VantageSetParams refly_params(const site::Site& site, const std::vector<Waypoint>& cameras, double fov_deg) {
  plan::CandidateOptions c;
  const io::SurfaceQuery surface = site.surface_query();
  std::vector<double> heights;
  for (const auto& w : cameras)
    if (const auto z = surface ? surface(w.position.x(), w.position.y()) : std::nullopt) heights.push_back(w.position.z() - *z);
  if (!heights.empty()) {
    std::nth_element(heights.begin(), heights.begin() + static_cast<std::ptrdiff_t>(heights.size() / 2), heights.end());
    const double h = std::clamp(heights[heights.size() / 2], c.zmin_m, c.zmax_m);
    c.heights_m = {h};
  }
  return c.vantage_set_params(fov_deg);
}

}  // namespace

plan::ReflyResult stage_refly(io::StagedDirectory& out, const std::string& out_plan, io::PlanFormat format,
                              const site::Site& site, const site::LoadedPlan& plan, const coverage::PlanCameras& planned,
                              const coverage::Target& target, const coverage::AuditSettings& settings,
                              const coverage::FlownComparison& flown) {
  const std::vector<Waypoint> cameras = planned_poses(plan, planned);
  const plan::ReflyResult r = plan::plan_refly(site.scene, target, site.area, settings, cameras, flown,
                                               refly_params(site, cameras, settings.visibility.cone.fov_deg));
  if (!r.waypoints.empty()) site::write_refly_plan_staged(out, out_plan, format, r.waypoints, plan, site);
  return r;
}

void print_refly(const plan::ReflyResult& r, const std::string& out_plan, std::optional<double> speed_mps) {
  if (r.waypoints.empty()) {
    fmt::print("re-fly: nothing to fly again (the photos see all the plan sees); {} not written\n", out_plan);
    return;
  }
  const std::string time = speed_mps && *speed_mps > 0 ? fmt::format(", about {:.1f} min at {:g} m/s plus the photos' stops",
                                                                     r.length_m / *speed_mps / 60.0, *speed_mps)
                                                       : std::string(" (the plan states no speed: --speed for the time)");
  fmt::print(
      "re-fly: {} waypoints ({} planned photos missing, {} added for what the photos taken off their pose miss), {:.0f} m{}; "
      "with the photos they see {:.2f} % of what the plan sees ({} of {} lost brought back); wrote {}\n",
      r.waypoints.size(), r.from_missing, r.added, r.length_m, time, 100.0 * r.share_of_planned(),
      report::area_text(r.recovered_area_m2), report::area_text(r.lost_area_m2), out_plan);
}

}  // namespace vantage::cli
