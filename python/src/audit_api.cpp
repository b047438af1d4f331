// vantage.audit and vantage.Audit: the library's audit of a plan's cameras (coverage::audit_plan
// / audit_cameras over the site's target), its numbers, its per-sample arrays as numpy views, its
// coverage.json record, and write() of the files `vantage audit` writes (report::write_audit_files).
#include <pybind11/stl.h>

#include <unistd.h>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "api.hpp"
#include "arrays.hpp"
#include "paths.hpp"
#include "vantage/camera/frustum.hpp"
#include "vantage/core/error.hpp"
#include "vantage/coverage/audit.hpp"
#include "vantage/coverage/plan_cameras.hpp"
#include "vantage/coverage/sampling.hpp"
#include "vantage/coverage/surface_target.hpp"
#include "vantage/io/staged_directory.hpp"
#include "vantage/report/audit_files.hpp"
#include "vantage/report/html_report.hpp"

namespace vantage::python {

namespace {

/// One audit as Python sees it: what write_audit_files needs, owned.
struct AuditRun {
  SitePtr site;
  PlanPtr plan;               // audit(plan=...)
  site::LoadedPlan own_plan;  // audit(waypoints=...)
  coverage::Target target;
  coverage::Audit audit;
  coverage::AuditSettings settings;  // as recorded (along_track_m set in video mode)
  coverage::PlanCameras cams;        // the cameras traced and why (coverage::plan_cameras)
  std::string camera_preset, along_track_source, video_step_source;
  int threads = 0;
  double seconds = 0.0;  // wall time of the audit call

  const site::LoadedPlan& loaded() const { return plan ? plan->loaded : own_plan; }

  report::AuditFiles files() const {
    report::AuditFiles f;
    f.site = site.get(), f.plan = &loaded(), f.target = &target, f.audit = &audit;
    f.settings = settings;
    f.threads = threads;
    // coverage.json's `seconds` is the audit's own wall time, however much later it is written.
    f.started = std::chrono::steady_clock::now() -
                std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(seconds));
    f.camera_preset = camera_preset;
    f.camera_model = cams.model, f.camera_model_reason = cams.reason;
    f.camera_sources = cams.sources, f.camera_items = cams.items, f.camera_counts = cams.counts, f.camera_notes = cams.notes;
    f.along_track_source = along_track_source;
    f.video_step_m = cams.video_step_m, f.video_step_source = video_step_source;
    return f;
  }
};
using AuditPtr = std::shared_ptr<AuditRun>;

/// The keyword options of audit(): the camera, the quality limits, the route and the target.
struct AuditOptions {
  coverage::AuditSettings settings;
  std::string cameras;  // "", "waypoints", "events"
  std::optional<double> speed_mps;
  std::optional<double> video_step_m;
  std::string target = "raster";
  std::uint64_t seed = 1;
  std::optional<bool> portrait;
  std::optional<std::pair<double, double>> sensor_mm, image_px;
  std::optional<double> focal_mm;
};

double positive(py::handle v, const std::string& name) {
  const double x = v.cast<double>();
  if (!(x > 0.0) || !std::isfinite(x))
    throw py::value_error(name + " must be a positive number, got " + py::repr(v).cast<std::string>());
  return x;
}

std::pair<double, double> pair_of(py::handle v, const std::string& name) {
  const auto p = v.cast<std::vector<double>>();
  if (p.size() != 2) throw py::value_error(name + ": expected (width, height)");
  return {positive(py::float_(p[0]), name), positive(py::float_(p[1]), name)};
}

// The options every audit keyword sets; an unknown keyword is a TypeError, as Python's own.
AuditOptions audit_options(const py::kwargs& kw) {
  AuditOptions o;
  auto& vis = o.settings.visibility;
  for (const auto& [key, value] : kw) {
    const std::string k = key.cast<std::string>();
    if (k == "fov_deg") vis.cone.fov_deg = value.cast<double>();
    else if (k == "max_range_m") vis.max_range_m = positive(value, k);
    else if (k == "max_gsd_cm") vis.max_gsd_cm = positive(value, k);
    else if (k == "max_incidence_deg") vis.max_incidence_deg = value.cast<double>();
    else if (k == "pixel_pitch_um") vis.optics.pixel_pitch_um = positive(value, k);
    else if (k == "focal_mm") o.focal_mm = vis.optics.focal_mm = positive(value, k);
    else if (k == "sensor_mm") o.sensor_mm = pair_of(value, k);
    else if (k == "image_px") o.image_px = pair_of(value, k);
    else if (k == "portrait") o.portrait = value.cast<bool>();
    else if (k == "heading") {
      if (py::isinstance<py::str>(value)) {
        o.settings.attitude.heading = value.cast<std::string>();
        if (o.settings.attitude.heading != "plan" && o.settings.attitude.heading != "along-track")
          throw py::value_error("heading: expected \"plan\", \"along-track\" or a fixed heading in degrees");
      } else {
        o.settings.attitude.heading = "fixed";
        o.settings.attitude.fixed_heading_deg = value.cast<double>();
      }
    } else if (k == "gimbal_pitch_deg") o.settings.attitude.gimbal_pitch_deg = value.cast<double>();
    else if (k == "closed") o.settings.closed = value.cast<bool>();
    else if (k == "clearance_m") o.settings.clearance_m = value.cast<double>();
    else if (k == "along_track_m") o.settings.along_track_m = positive(value, k);
    else if (k == "cameras") o.cameras = value.cast<std::string>();
    else if (k == "speed_mps") o.speed_mps = positive(value, k);
    else if (k == "video_step_m") o.video_step_m = positive(value, k);
    else if (k == "target") o.target = value.cast<std::string>();
    else if (k == "seed") o.seed = value.cast<std::uint64_t>();
    else throw py::type_error("audit() got an unexpected keyword argument '" + k + "'");
  }
  if (o.cameras != "" && o.cameras != "waypoints" && o.cameras != "events")
    throw py::value_error("cameras: expected \"waypoints\" or \"events\" (along-track: along_track_m=STEP), got \"" + o.cameras +
                          "\"");
  if (o.settings.along_track_m && !o.cameras.empty())
    throw py::value_error("along_track_m places the cameras along the legs; it contradicts cameras=\"" + o.cameras + "\"");
  if (o.target != "raster" && o.target != "surface") throw py::value_error("target: expected \"raster\" or \"surface\"");
  return o;
}

// camera="cone", "frustum" or a preset name: the frustum and its optics in the visibility options.
std::string apply_camera(const std::string& camera, AuditOptions& o, const site::LoadedPlan& plan) {
  auto& vis = o.settings.visibility;
  if (camera == "cone") {
    if (o.sensor_mm || o.image_px || o.portrait) throw py::value_error("sensor_mm, image_px and portrait need a frustum camera");
    return "";
  }
  camera::FrustumCamera f = camera == "frustum" ? camera::FrustumCamera{} : camera::camera_preset(camera);
  if (o.sensor_mm) std::tie(f.sensor_width_mm, f.sensor_height_mm) = *o.sensor_mm;
  if (o.image_px)
    f.image_width_px = static_cast<int>(std::lround(o.image_px->first)),
    f.image_height_px = static_cast<int>(std::lround(o.image_px->second));
  if (o.focal_mm) f.focal_mm = *o.focal_mm;
  f.portrait = o.portrait.value_or(false);
  f.validate();
  coverage::use_frustum(vis, f);
  // As the CLI: a survey's CameraCalc says which side runs across the track unless told.
  if (!o.portrait) (void)coverage::adopt_plan_orientation(vis, plan);
  return camera == "frustum" ? "" : camera;
}

// The cameras (coverage::plan_cameras: a photo at each waypoint, the plan's trigger events, or
// frames along the legs) and their audit, as `vantage audit` places and traces them.
void trace(AuditRun& r, const AuditOptions& o, bool from_plan) {
  const site::LoadedPlan& plan = r.loaded();
  coverage::CameraChoice choice;
  choice.model = o.settings.along_track_m ? "along-track" : o.cameras;
  choice.along_track_m = o.settings.along_track_m;
  choice.speed_mps = o.speed_mps, choice.video_step_m = o.video_step_m, choice.closed = o.settings.closed;
  r.cams = coverage::plan_cameras(plan, choice);
  if (!from_plan) r.cams.reason = "a photo at each waypoint (vantage.audit(waypoints=...))";
  r.audit = coverage::audit_plan_cameras(r.site->scene, r.target, plan, r.cams, o.settings);
  if (r.cams.video()) r.along_track_source = "along_track_m";
  if (r.cams.video_step_m) r.video_step_source = o.video_step_m ? "video_step_m" : "default (--video-step to change)";
}

AuditPtr run_audit(const SitePtr& s, py::object waypoints, const PlanPtr& plan, const std::string& camera,
                   std::optional<double> resolution, std::optional<int> threads, std::optional<double> max_seconds,
                   const py::object& max_memory, const py::kwargs& kw) {
  if (!s) throw py::type_error("site: expected a vantage.Site, got None");
  if (waypoints.is_none() == !plan) throw py::value_error("audit: give exactly one of waypoints= and plan=");
  if (plan && plan->site != s) throw py::value_error("plan: it was loaded against another site (load_plan(path, site))");
  auto r = std::make_shared<AuditRun>();
  r->site = s;
  r->plan = plan;
  if (!plan) r->own_plan.waypoints = site::waypoints_at(points3(waypoints, "waypoints"));
  AuditOptions o = audit_options(kw);
  if (resolution && (!(*resolution > 0.0) || !std::isfinite(*resolution)))
    throw py::value_error("resolution must be a positive number of metres");
  if (resolution && o.target == "surface")
    throw py::value_error("resolution: a surface target takes the site's (load_site(resolution=...))");
  r->camera_preset = apply_camera(camera, o, r->loaded());
  const Budget budget = call_budget(max_seconds, max_memory);
  o.settings.visibility.budget = budget;
  o.settings.validate();
  o.settings.visibility.validate();
  run_released(threads, [&] {
    const auto started = std::chrono::steady_clock::now();
    r->threads = max_threads();
    if (o.target == "surface") {
      r->target = coverage::build_site_surface_target(*s, o.seed);
    } else {
      coverage::SamplingOptions sampling = coverage::site_sampling(*s);
      sampling.budget = budget;
      if (resolution) sampling.frame.reset(), sampling.resolution_m = *resolution;
      r->target = coverage::build_raster_target(s->scene, sampling);
    }
    trace(*r, o, plan != nullptr);
    r->settings = o.settings;
    r->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    return 0;
  });
  return r;
}

// The coverage.json record as a dict: written by the library's writer, read by Python's json.
py::object summary(const AuditRun& r) {
  static std::atomic<unsigned> serial{0};
  const std::filesystem::path path = std::filesystem::temp_directory_path() /
                                     ("vantage-summary-" + std::to_string(::getpid()) + "-" + std::to_string(serial++) + ".json");
  run_released(std::nullopt, [&] {
    report::write_audit_json(path.string(), r.files());
    return 0;
  });
  py::object record;
  try {
    const py::object f = py::module_::import("builtins").attr("open")(path.string(), "r", py::arg("encoding") = "utf-8");
    record = py::module_::import("json").attr("load")(f);
    f.attr("close")();
  } catch (...) {
    std::filesystem::remove(path);
    throw;
  }
  std::filesystem::remove(path);
  return record;
}

void write(const AuditRun& r, py::handle out_dir, bool samples_csv, const std::string& hillshade) {
  const std::string dir = path_of(out_dir, "out_dir");
  if (hillshade != "auto" && hillshade != "on" && hillshade != "off")
    throw py::value_error("hillshade: expected \"auto\", \"on\" or \"off\"");
  if (samples_csv && !r.target.is_raster()) throw py::value_error("samples_csv: a surface target has no raster samples");
  run_released(std::nullopt, [&] {
    io::StagedDirectory out(dir);
    report::AuditFiles f = r.files();
    f.samples_csv = samples_csv;
    f.hillshade = hillshade == "on" || (hillshade == "auto" && r.site->terrain);
    report::write_audit_files(out, f);
    report::HtmlReportOptions page;  // the page every command writes over its folder (the CLI's Run::commit)
    page.out = out.path("report.html");
    report::write_html_report(out.staged_out(), page);
    out.commit();
    return 0;
  });
}

py::dict samples(const py::object& self) {
  const AuditRun& r = self.cast<const AuditRun&>();
  const coverage::Target& t = r.target;
  const coverage::CoverageResult& c = r.audit.result;
  py::dict d;
  d["x"] = view_of(t.x, self), d["y"] = view_of(t.y, self), d["z"] = view_of(t.z, self);
  d["count"] = view_of(c.count, self);
  d["gsd_cm"] = view_of(c.best_gsd_cm, self);
  d["range_m"] = view_of(c.best_range_m, self);
  d["first_camera"] = view_of(c.first_camera, self);
  d["area_m2"] = view_of(t.area_m2, self);
  d["nx"] = view_of(t.nx_, self), d["ny"] = view_of(t.ny_, self), d["nz"] = view_of(t.nz_, self);
  if (t.is_raster()) {
    // Raster column i and row j of each sample (cell = j·nx + i): small copies.
    py::array_t<std::int32_t> i(static_cast<py::ssize_t>(t.size())), j(static_cast<py::ssize_t>(t.size()));
    for (std::size_t k = 0; k < t.size(); ++k) i.mutable_data()[k] = t.cell[k] % t.nx, j.mutable_data()[k] = t.cell[k] / t.nx;
    d["i"] = i, d["j"] = j;
  }
  if (t.is_surface()) {
    d["face"] = view_of(t.face, self);
    py::array_t<std::uint8_t> cls(static_cast<py::ssize_t>(t.size()));
    for (std::size_t k = 0; k < t.size(); ++k) cls.mutable_data()[k] = static_cast<std::uint8_t>(t.surface_class[k]);
    d["surface_class"] = cls;
  }
  return d;
}

py::list legs(const AuditRun& r) {
  py::list out;
  for (const auto& l : r.audit.legs) {
    py::dict d;
    d["from"] = l.from, d["to"] = l.to, d["length_m"] = l.length_m, d["min_clearance_m"] = l.min_clearance_m;
    d["at"] = std::vector<double>{l.at.x(), l.at.y(), l.at.z()};
    d["intersects"] = l.intersects, d["capped"] = l.capped;
    d["unsafe"] = l.intersects || l.min_clearance_m < r.settings.clearance_m;
    out.append(d);
  }
  return out;
}

py::list holes(const AuditRun& r) {
  py::list out;
  for (const auto& h : r.audit.metrics.holes) {
    py::dict d;
    d["area_m2"] = h.area_m2, d["centroid"] = std::vector<double>{h.centroid.x(), h.centroid.y()}, d["cells"] = h.cells;
    out.append(d);
  }
  return out;
}

}  // namespace

void bind_audit(py::module_& m) {
  py::class_<AuditRun, AuditPtr>(m, "Audit", "The coverage a plan's cameras really have, ray-traced against the site.")
      .def_property_readonly(
          "coverage", [](const AuditRun& r) { return r.audit.metrics.coverage; },
          "Area-weighted share of the target seen at least once, 0..1.")
      .def_property_readonly("covered_area_m2", [](const AuditRun& r) { return r.audit.metrics.covered_area_m2; })
      .def_property_readonly("target_area_m2", [](const AuditRun& r) { return r.audit.metrics.target_area_m2; })
      .def_property_readonly("gsd_median_cm", [](const AuditRun& r) { return r.audit.metrics.gsd_median_cm; })
      .def_property_readonly("gsd_p95_cm", [](const AuditRun& r) { return r.audit.metrics.gsd_p95_cm; })
      .def_property_readonly("hole_count", [](const AuditRun& r) { return r.audit.metrics.hole_count; })
      .def_property_readonly("rays_cast", [](const AuditRun& r) { return r.audit.result.rays_cast; })
      .def_property_readonly("trace_seconds", [](const AuditRun& r) { return r.audit.trace_seconds; })
      .def_property_readonly(
          "seconds", [](const AuditRun& r) { return r.seconds; }, "Wall time of the audit call.")
      .def_property_readonly("below_surface", [](const AuditRun& r) { return r.audit.below_surface; })
      .def_property_readonly("warnings", [](const AuditRun& r) { return r.audit.warnings; })
      .def_property_readonly(
          "camera_model", [](const AuditRun& r) { return r.cams.model; },
          "waypoints, events or along-track: where the cameras were placed.")
      .def_property_readonly(
          "cameras", [](const AuditRun& r) { return matrix_of(r.audit.cameras); }, "(M, 3) float64: the traced camera positions.")
      .def_property_readonly("waypoints", [](const AuditRun& r) { return matrix_of(r.audit.waypoints); })
      .def_property_readonly(
          "camera_seen",
          [](const py::object& self) { return view_of(self.cast<const AuditRun&>().audit.result.camera_seen, self); },
          "(M,) uint64: samples each camera sees.")
      .def_property_readonly("samples", &samples,
                             "dict of numpy arrays, one entry per target sample (views, not copies): x, y, z (m), count "
                             "(cameras that see it), gsd_cm (finest GSD, inf unseen), range_m, first_camera, area_m2, "
                             "normal nx/ny/nz, raster i/j (raster target) or face/surface_class (surface target).")
      .def_property_readonly("holes", &holes, "The largest uncovered regions: dicts area_m2, centroid (x, y), cells.")
      .def_property_readonly("legs", &legs, "Per leg: dict from, to, length_m, min_clearance_m, at, intersects, capped, unsafe.")
      .def_property_readonly("summary", &summary, "The coverage.json record of this audit as a dict (the same keys and values).")
      .def("write", &write, py::arg("out_dir"), py::kw_only(), py::arg("samples_csv") = false, py::arg("hillshade") = "auto",
           "Writes the files `vantage audit` writes into out_dir (coverage.json, coverage.png, coverage.tif, "
           "holes.geojson, report.html; samples.csv on request), staged and committed as one set. Releases the GIL.")
      .def("__repr__", [](const AuditRun& r) {
        char text[160];
        std::snprintf(text, sizeof text, "<vantage.Audit coverage %.2f %%, %zu cameras (%s)>", 100.0 * r.audit.metrics.coverage,
                      r.audit.cameras.size(), r.cams.model.c_str());
        return std::string(text);
      });

  m.def("audit", &run_audit, py::arg("site"), py::arg("waypoints") = py::none(), py::arg("plan") = PlanPtr(), py::kw_only(),
        py::arg("camera") = "cone", py::arg("resolution") = py::none(), py::arg("threads") = py::none(),
        py::arg("max_seconds") = py::none(), py::arg("max_memory") = py::none(),
        "Audits a plan (plan=vantage.Plan) or bare camera positions (waypoints=(N, 3) array) over the site, as "
        "`vantage audit`. camera: \"cone\" (fov_deg=90), \"frustum\" or a preset name (sensor_mm, image_px, focal_mm, "
        "portrait); options: max_range_m, max_gsd_cm, max_incidence_deg, pixel_pitch_um, heading, gimbal_pitch_deg, "
        "closed, clearance_m, along_track_m (video), cameras (\"waypoints\"/\"events\"), speed_mps, video_step_m, "
        "target (\"raster\"/\"surface\"), seed. max_seconds: the call's budget (vantage.Error past it). "
        "Releases the GIL.");
}

}  // namespace vantage::python
