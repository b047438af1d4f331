// vantage.load_plan, vantage.write_plan and vantage.Plan: a flight plan in any format the CLI
// reads (or the local waypoint CSV), resolved against a site (site::load_plan), and written
// back in any format (site::write_plan), its other items passed through.
#include <pybind11/stl.h>

#include <cmath>
#include <limits>

#include "api.hpp"
#include "arrays.hpp"
#include "paths.hpp"
#include "vantage/core/error.hpp"
#include "vantage/io/camera_events.hpp"

namespace vantage::python {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

PlanPtr load(py::handle path, const SitePtr& s, std::optional<std::string> home, std::optional<std::string> format,
             const std::string& kml_relative, std::optional<double> altitude_default) {
  if (!s) throw py::type_error("site: expected a vantage.Site, got None");
  const std::string file = path_of(path, "path");
  site::PlanInputs in;
  if (format && *format != "csv" && !io::plan_format_from_name(*format))
    throw py::value_error("format: expected one of qgc, wpl, kml, kmz, litchi, wpml, csv; got \"" + *format + "\"");
  // The local waypoint CSV (x,y,z[,yaw]) is the CLI's --waypoints; every other format its --plan.
  const bool local = format ? *format == "csv" : io::detect_plan_format(file) == io::PlanFormat::kLocalCsv;
  (local ? in.waypoints : in.plan) = file;
  if (home) in.home = *home;
  in.kml_relative = kml_relative;
  in.altitude_default_m = altitude_default;
  in.validate();
  auto plan = std::make_shared<Plan>();
  plan->site = s;
  plan->loaded = run_released(std::nullopt, [&] { return site::load_plan(in, *s); });
  return plan;
}

// An angle per waypoint, NaN where the plan states none.
py::array_t<double> angles(const std::vector<Waypoint>& w, std::optional<double> Waypoint::*field) {
  py::array_t<double> a(static_cast<py::ssize_t>(w.size()));
  double* out = a.mutable_data();
  for (std::size_t k = 0; k < w.size(); ++k) out[k] = (w[k].*field).value_or(kNaN);
  return a;
}

py::dict camera_events(const Plan& p, std::optional<double> speed, double video_step) {
  io::CameraEvents ev;
  const site::LoadedPlan& l = p.loaded;
  if (l.plan && io::plan_has_camera_rules(*l.plan)) {
    io::CameraEventOptions o;
    o.speed_mps = speed;
    o.video_step_m = video_step;
    ev = io::plan_camera_events(*l.plan, l.waypoints, l.report, o);
  }
  std::vector<Vec3> pos;
  std::vector<std::string> rules;
  std::vector<Waypoint> posed;
  std::vector<std::size_t> items;
  for (const auto& e : ev.events) {
    pos.push_back(e.position);
    rules.emplace_back(io::camera_rule_name(e.rule));
    items.push_back(e.item_index);
    Waypoint w;
    w.yaw_deg = e.yaw_deg, w.pitch_deg = e.pitch_deg, w.roll_deg = e.roll_deg;
    posed.push_back(w);
  }
  py::dict d;
  d["position"] = matrix_of(pos);
  d["rule"] = rules;
  d["item"] = py::array_t<std::size_t>(static_cast<py::ssize_t>(items.size()), items.data());
  d["yaw_deg"] = angles(posed, &Waypoint::yaw_deg);
  d["pitch_deg"] = angles(posed, &Waypoint::pitch_deg);
  d["roll_deg"] = angles(posed, &Waypoint::roll_deg);
  d["counts"] = ev.counts;
  d["notes"] = ev.notes;
  return d;
}

void write(const Plan& p, py::handle path, std::optional<std::string> format, py::object waypoints) {
  const std::string file = path_of(path, "path");
  const site::Site& s = *p.site;
  std::vector<Waypoint> w = p.loaded.waypoints;
  if (!waypoints.is_none()) {
    const std::vector<Vec3> moved = points3(waypoints, "waypoints");
    if (moved.size() == w.size()) {
      for (std::size_t k = 0; k < w.size(); ++k) w[k].position = moved[k];  // attitudes kept
    } else {
      w = site::waypoints_at(moved);
    }
  }
  run_released(std::nullopt, [&] {
    const io::PlanFormat f = *site::out_plan_format(file, format.value_or(""), s, p.loaded.format());
    // A template plan is kept item for item only when the waypoints still match its positions.
    const bool keep = p.loaded.plan && w.size() == p.loaded.waypoints.size();
    site::write_plan(file, f, w, keep ? &p.loaded : nullptr, s);
    return 0;
  });
}

}  // namespace

void bind_plan(py::module_& m) {
  py::class_<Plan, PlanPtr>(m, "Plan",
                            "A flight plan read against a site: waypoints in the site's local frame, altitudes resolved.")
      .def_property_readonly(
          "waypoints", [](const Plan& p) { return matrix_of(p.loaded.positions()); },
          "(N, 3) float64: the waypoints, local frame (m), altitudes resolved.")
      .def_property_readonly(
          "attitudes",
          [](const Plan& p) {
            py::dict d;
            d["yaw_deg"] = angles(p.loaded.waypoints, &Waypoint::yaw_deg);
            d["pitch_deg"] = angles(p.loaded.waypoints, &Waypoint::pitch_deg);
            d["roll_deg"] = angles(p.loaded.waypoints, &Waypoint::roll_deg);
            return d;
          },
          "dict of (N,) float64 arrays yaw_deg (clockwise from north), pitch_deg (-90 nadir), roll_deg; NaN where "
          "the plan states none.")
      .def_property_readonly(
          "altitude_references",
          [](const Plan& p) {
            std::vector<std::string> r;
            for (const auto& a : p.loaded.report.waypoints) r.push_back(a.description);
            return r;
          },
          "Per waypoint: how its z was obtained (AMSL, relative to home, above terrain …).")
      .def_property_readonly(
          "format", [](const Plan& p) { return std::string(io::plan_format_name(p.loaded.format())); },
          "qgc, wpl, kml, kmz, litchi, wpml or csv (the local waypoint CSV).")
      .def_property_readonly("source", [](const Plan& p) { return p.loaded.source; })
      .def_property_readonly(
          "notes", [](const Plan& p) { return p.loaded.report.notes; }, "The reader's assumptions.")
      .def_property_readonly("site", [](const Plan& p) { return std::const_pointer_cast<site::Site>(p.site); })
      .def("camera_events", &camera_events, py::kw_only(), py::arg("speed") = py::none(), py::arg("video_step") = 2.0,
           "Where the plan's camera triggers fire (QGC 206/214/2000/203, Litchi and WPML actions): dict with "
           "position (M, 3), rule, item, yaw_deg/pitch_deg/roll_deg (M,), counts and notes; empty arrays for a "
           "plan without triggers. speed: m/s for time triggers when the plan states none.")
      .def("__len__", [](const Plan& p) { return p.loaded.waypoints.size(); })
      .def("__repr__", [](const Plan& p) {
        return "<vantage.Plan " + p.loaded.source + ": " + std::to_string(p.loaded.waypoints.size()) + " waypoints, " +
               std::string(io::plan_format_name(p.loaded.format())) + ">";
      });

  m.def("load_plan", &load, py::arg("path"), py::arg("site"), py::kw_only(), py::arg("home") = py::none(),
        py::arg("format") = py::none(), py::arg("kml_relative") = "auto", py::arg("altitude_default") = py::none(),
        "Reads a flight plan (QGC .plan, MAVLink WPL, KML/KMZ, Litchi CSV, DJI WPML) or the local waypoint CSV "
        "x,y,z[,yaw] (format=\"csv\", or detected) and resolves its altitudes against `site`, as the CLI's --plan / "
        "--waypoints. home: \"LAT,LON[,ALT]\", \"first-waypoint\" or \"surface\" (the CLI's --home). Raises "
        "vantage.Error naming the file and item. Releases the GIL.");
  m.def("write_plan", &write, py::arg("plan"), py::arg("path"), py::kw_only(), py::arg("format") = py::none(),
        py::arg("waypoints") = py::none(),
        "Writes the plan to `path` atomically, in `format` (qgc, wpl, kml, kmz, litchi, wpml, csv; default: from "
        "the extension, keeping the plan's own where it is ambiguous). waypoints: (N, 3) positions to write instead "
        "(the same count keeps every other item and attitude of the plan). Releases the GIL.");
}

}  // namespace vantage::python
