// vantage.methods, plan_waypoints, plan_tour, plan_trajectory (the planner registry,
// plan/planner.hpp: one solve() per method, a status on every result), optimize (the altitude
// optimizer), and the TSPLIB reader the tour benchmarks use.
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>

#include "api.hpp"
#include "arrays.hpp"
#include "paths.hpp"
#include "vantage/core/error.hpp"
#include "vantage/coverage/sampling.hpp"
#include "vantage/io/tsplib.hpp"
#include "vantage/optimize/altitude_constraints.hpp"
#include "vantage/optimize/altitude_optimizer.hpp"
#include "vantage/plan/planner.hpp"
#include "vantage/plan/tour/tour.hpp"

namespace vantage::python {

namespace {

/// A planner's result as Python sees it, with what its path was drawn from.
struct Planned {
  plan::PlannerResult result;
  std::vector<Vec3> path;  // tour: the densified path; trajectory: the speed profile's samples
  double speed_mps = 0.0;  // tour: the airspeed of flight_time_s
};
using PlannedPtr = std::shared_ptr<Planned>;

// A method of `family` by name; a usage error (vantage.Error) for another family's or an unknown one.
void check_family(const std::string& method, plan::PlannerFamily family) {
  const auto names = plan::planner_method_names(family);
  if (std::find(names.begin(), names.end(), method) != names.end()) return;
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  throw_usage_error("unknown " + plan::family_name(family) + " method '" + method + "' (one of " + list + ")");
}

py::dict metrics_of(const plan::PlannerResult& r) {
  py::dict d;
  for (const auto& [k, v] : r.metrics) d[py::str(k)] = v;
  return d;
}

PlannedPtr tour(py::handle points, double turn_radius, double speed, const std::string& method, bool closed, int headings,
                double delta, int delta_samples, int clusters, std::uint64_t seed, double step, std::optional<int> threads,
                std::optional<double> max_seconds, const py::object& max_memory) {
  const auto a = checked_matrix(points, "points", 2, 3, 2);
  const auto r = a.unchecked<2>();
  plan::PlannerProblem problem;
  std::vector<double> z;
  for (py::ssize_t i = 0; i < r.shape(0); ++i) {
    z.push_back(r.shape(1) == 3 ? r(i, 2) : 0.0);
    problem.waypoints.emplace_back(r(i, 0), r(i, 1), z.back());
  }
  if (!(speed > 0.0) || !std::isfinite(speed)) throw py::value_error("speed must be a positive number of m/s");
  if (!(step > 0.0) || !std::isfinite(step)) throw py::value_error("step must be a positive number of metres");
  check_family(method, plan::PlannerFamily::kTour);
  auto& p = problem.tour_options;
  p.turn_radius_m = turn_radius, p.closed = closed, p.headings = headings, p.delta_m = delta;
  p.delta_samples = delta_samples, p.clusters = clusters, p.seed = seed;
  const Budget budget = call_budget(max_seconds, max_memory);
  auto out = std::make_shared<Planned>();
  out->speed_mps = speed;
  run_released(threads, [&] {
    out->result = plan::solve(method, problem, budget);
    for (const auto& q : plan::tour::densify(out->result.tour->tour, z, step)) out->path.push_back(q.position);
    return 0;
  });
  return out;
}

PlannedPtr trajectory(const SitePtr& s, py::handle waypoints, const std::string& method, double v_hor, double v_ver, double a_hor,
                      double a_ver, bool loop, double clearance, double delta, std::uint64_t seed, double along_track,
                      std::optional<int> threads, std::optional<double> max_seconds, const py::object& max_memory) {
  if (!s) throw py::type_error("site: expected a vantage.Site, got None");
  plan::PlannerProblem problem;
  problem.site = s.get();
  problem.waypoints = points3(waypoints, "waypoints");
  check_family(method, plan::PlannerFamily::kTrajectory);
  auto& p = problem.trajectory_options;
  p.limits.v_hor = v_hor, p.limits.v_ver = v_ver, p.limits.a_hor = a_hor, p.limits.a_ver = a_ver;
  p.periodic = loop, p.clearance_m = clearance, p.delta_m = delta, p.seed = seed;
  problem.along_track_m = along_track;
  const Budget budget = call_budget(max_seconds, max_memory);
  auto out = std::make_shared<Planned>();
  run_released(threads, [&] {
    // auto decides between its methods by the coverage of their flown paths (as the CLI does).
    std::optional<coverage::Target> target;
    std::optional<coverage::VisibilityKernel> kernel;
    if (method == "auto") {
      coverage::SamplingOptions sampling = coverage::site_sampling(*s);
      sampling.budget = budget;
      target.emplace(coverage::build_raster_target(s->scene, sampling));
      coverage::VisibilityOptions vis;
      vis.budget = budget;
      kernel.emplace(s->scene, *target, vis);
      problem.kernel = &*kernel;
    }
    out->result = plan::solve(method, problem, budget);
    for (const auto& q : out->result.trajectory->profile.samples) out->path.push_back(q.p);
    return 0;
  });
  return out;
}

PlannedPtr waypoints(const SitePtr& s, const std::string& method, double fov_deg, double zmin, double zmax,
                     double target_coverage, std::optional<double> altitude, std::uint64_t seed, bool optimize_altitudes,
                     std::optional<double> resolution, std::optional<int> threads, std::optional<double> max_seconds,
                     const py::object& max_memory) {
  if (!s) throw py::type_error("site: expected a vantage.Site, got None");
  check_family(method, plan::PlannerFamily::kWaypoints);
  plan::PlannerProblem problem;
  problem.site = s.get();
  auto& p = problem.waypoint_options;
  p.candidates.zmin_m = zmin, p.candidates.zmax_m = zmax, p.candidates.target_coverage = target_coverage;
  p.altitude_m = altitude, p.seed = seed, p.optimize_altitudes = optimize_altitudes;
  if (resolution && (!(*resolution > 0.0) || !std::isfinite(*resolution)))
    throw py::value_error("resolution must be a positive number of metres");
  coverage::VisibilityOptions vis;
  vis.cone.fov_deg = fov_deg;
  vis.validate();
  const Budget budget = call_budget(max_seconds, max_memory);
  vis.budget = budget;
  auto out = std::make_shared<Planned>();
  run_released(threads, [&] {
    coverage::SamplingOptions sampling = coverage::site_sampling(*s);
    sampling.budget = budget;
    if (resolution) sampling.frame.reset(), sampling.resolution_m = *resolution;
    const coverage::Target target = coverage::build_raster_target(s->scene, sampling);
    const coverage::VisibilityKernel kernel(s->scene, target, vis);
    problem.kernel = &kernel;
    out->result = plan::solve(method, problem, budget);
    out->path = out->result.waypoints->positions;
    return 0;
  });
  return out;
}

py::dict optimize(const SitePtr& s, py::handle waypoints, double zmin, double zmax, bool absolute, double clearance,
                  double separation, std::optional<double> target_coverage, double fov_deg, std::uint64_t seed,
                  std::optional<double> resolution, std::optional<int> threads, std::optional<double> max_seconds,
                  const py::object& max_memory) {
  if (!s) throw py::type_error("site: expected a vantage.Site, got None");
  const std::vector<Vec3> w = points3(waypoints, "waypoints");
  optimize::AltitudeParams p;
  p.zmin_m = zmin, p.zmax_m = zmax, p.absolute = absolute, p.clearance_m = clearance, p.separation_m = separation;
  p.target_coverage = target_coverage, p.seed = seed;
  p.budget = call_budget(max_seconds, max_memory);
  p.validate();
  if (resolution && (!(*resolution > 0.0) || !std::isfinite(*resolution)))
    throw py::value_error("resolution must be a positive number of metres");
  coverage::VisibilityOptions vis;
  vis.cone.fov_deg = fov_deg;
  vis.budget = p.budget;
  vis.validate();
  std::vector<Vec2> xy;
  std::vector<double> z;
  for (const Vec3& q : w) xy.emplace_back(q.x(), q.y()), z.push_back(q.z());
  const optimize::OptimizeResult r = run_released(threads, [&] {
    coverage::SamplingOptions sampling = coverage::site_sampling(*s);
    sampling.budget = p.budget;
    if (resolution) sampling.frame.reset(), sampling.resolution_m = *resolution;
    const coverage::Target target = coverage::build_raster_target(s->scene, sampling);
    const coverage::VisibilityKernel kernel(s->scene, target, vis);
    const optimize::AltitudeConstraints constraints(s->scene, xy, p);
    return optimize::optimize_altitudes(kernel, constraints, z);
  });
  std::vector<Vec3> out = w;
  for (std::size_t k = 0; k < out.size(); ++k) out[k].z() = r.z[k];
  py::dict d;
  d["waypoints"] = matrix_of(out);
  d["status"] = std::string(optimize::status_name(r.status));
  d["coverage"] = r.coverage;
  d["mean_height_above_surface_m"] = r.mean_height_above_surface_m;
  d["evaluations"] = r.evaluations;
  d["seconds"] = r.seconds;
  return d;
}

py::tuple read_tsplib(py::handle path) {
  const io::TsplibInstance inst = io::read_tsplib(path_of(path, "path"));
  py::array_t<double> a({static_cast<py::ssize_t>(inst.points.size()), py::ssize_t{2}});
  auto w = a.mutable_unchecked<2>();
  for (std::size_t k = 0; k < inst.points.size(); ++k)
    w(static_cast<py::ssize_t>(k), 0) = inst.points[k].x(), w(static_cast<py::ssize_t>(k), 1) = inst.points[k].y();
  return py::make_tuple(inst.name, a);
}

// One field of every speed-profile sample of a trajectory (None for the other families).
py::object profile_column(const Planned& p, double plan::trajectory::ProfileSample::*field) {
  if (!p.result.trajectory) return py::none();
  const auto& s = p.result.trajectory->profile.samples;
  py::array_t<double> a(static_cast<py::ssize_t>(s.size()));
  for (std::size_t k = 0; k < s.size(); ++k) a.mutable_data()[k] = s[k].*field;
  return a;
}

py::array_t<std::int64_t> order_of(const std::vector<std::size_t>& order) {
  py::array_t<std::int64_t> a(static_cast<py::ssize_t>(order.size()));
  std::copy(order.begin(), order.end(), a.mutable_data());
  return a;
}

}  // namespace

void bind_planners(py::module_& m) {
  m.def(
      "methods",
      [](std::optional<std::string> family) {
        py::list out;
        for (const auto& info : plan::planner_methods()) {
          if (family && plan::family_name(info.family) != *family) continue;
          py::dict d;
          d["name"] = info.name, d["family"] = plan::family_name(info.family), d["description"] = info.description;
          out.append(d);
        }
        return out;
      },
      py::arg("family") = py::none(),
      "The planner registry (`vantage plan methods`): dicts name, family (waypoints, tour, trajectory), description.");

  py::class_<Planned, PlannedPtr>(m, "Planned", "A planner's result: its status, metrics and path.")
      .def_property_readonly("method", [](const Planned& p) { return p.result.method; })
      .def_property_readonly("family", [](const Planned& p) { return plan::family_name(p.result.family); })
      .def_property_readonly(
          "status", [](const Planned& p) { return plan::planner_status_name(p.result.status); },
          "complete, stopped_at_budget (the best result so far) or infeasible (see reason).")
      .def_property_readonly("reason", [](const Planned& p) { return p.result.reason; })
      .def_property_readonly("metrics", [](const Planned& p) { return metrics_of(p.result); })
      .def_property_readonly("log", [](const Planned& p) { return p.result.log; })
      .def_property_readonly(
          "path", [](const Planned& p) { return matrix_of(p.path); },
          "(M, 3) float64: the tour's path every `step` metres, the trajectory's speed-profile samples, "
          "or the planned waypoints in flight order.")
      .def_property_readonly(
          "order",
          [](const Planned& p) -> py::object {
            if (p.result.tour) return order_of(p.result.tour->tour.order);
            if (p.result.trajectory) return order_of(p.result.trajectory->order);
            return py::none();
          },
          "Tour, trajectory: 0-based input indices in flight order (int64).")
      .def_property_readonly("length_m",
                             [](const Planned& p) -> std::optional<double> {
                               if (p.result.tour) return p.result.tour->tour.length_m();
                               if (p.result.trajectory) return p.result.trajectory->profile.length_m;
                               return std::nullopt;
                             })
      .def_property_readonly(
          "time_s",
          [](const Planned& p) -> std::optional<double> {
            if (p.result.tour) return p.result.tour->tour.length_m() / p.speed_mps;
            if (p.result.trajectory) return p.result.trajectory->profile.time_s;
            return std::nullopt;
          },
          "Flight time: a tour's length over its speed; a trajectory's E(Γ).")
      .def_property_readonly("etsp_length_m",
                             [](const Planned& p) -> std::optional<double> {
                               if (p.result.tour) return p.result.tour->etsp_length_m;
                               return std::nullopt;
                             })
      .def_property_readonly("lower_bound_m",
                             [](const Planned& p) -> std::optional<double> {
                               if (p.result.tour && p.result.tour->lower_bound_m >= 0.0) return p.result.tour->lower_bound_m;
                               return std::nullopt;
                             })
      .def_property_readonly(
          "speed", [](const Planned& p) { return profile_column(p, &plan::trajectory::ProfileSample::speed); },
          "Trajectory: speed at each path sample, m/s.")
      .def_property_readonly(
          "t", [](const Planned& p) { return profile_column(p, &plan::trajectory::ProfileSample::t); },
          "Trajectory: time of each path sample from the start, s.")
      .def_property_readonly("clearance_violations",
                             [](const Planned& p) -> std::optional<std::size_t> {
                               if (p.result.trajectory) return p.result.trajectory->violations();
                               return std::nullopt;
                             })
      .def_property_readonly(
          "coverage",
          [](const Planned& p) -> std::optional<double> {
            if (p.result.waypoints) return p.result.waypoints->metrics.coverage;
            return std::nullopt;
          },
          "Waypoints: the coverage of the planned waypoints (the audit's kernel).")
      .def("__repr__", [](const Planned& p) {
        return "<vantage.Planned " + p.result.method + " (" + plan::family_name(p.result.family) +
               "): " + plan::planner_status_name(p.result.status) + ">";
      });

  m.def("plan_tour", &tour, py::arg("points"), py::kw_only(), py::arg("turn_radius") = 50.0, py::arg("speed") = 20.0,
        py::arg("method") = "csa", py::arg("closed") = true, py::arg("headings") = 16, py::arg("delta") = 0.0,
        py::arg("delta_samples") = 8, py::arg("clusters") = 0, py::arg("seed") = 1, py::arg("step") = 5.0,
        py::arg("threads") = py::none(), py::arg("max_seconds") = py::none(), py::arg("max_memory") = py::none(),
        "A fixed-wing tour (Dubins legs of radius turn_radius, m) through points ((N, 2) or (N, 3)), as `vantage plan "
        "tour`: method csa, dp, alternating, spiral, ga or gwo. Returns a Planned (order, length_m, time_s at speed, "
        "path every `step` m, status). Releases the GIL.");
  m.def("plan_trajectory", &trajectory, py::arg("site"), py::arg("waypoints"), py::kw_only(), py::arg("method") = "auto",
        py::arg("v_hor") = 10.0, py::arg("v_ver") = 3.0, py::arg("a_hor") = 3.0, py::arg("a_ver") = 2.0, py::arg("loop") = false,
        py::arg("clearance") = 5.0, py::arg("delta") = 0.0, py::arg("seed") = 1, py::arg("along_track") = 5.0,
        py::arg("threads") = py::none(), py::arg("max_seconds") = py::none(), py::arg("max_memory") = py::none(),
        "A timed multirotor trajectory through waypoints (N, 3) over the site, as `vantage plan trajectory`: method "
        "som, tos, 3daa, ea or auto. Returns a Planned (order, length_m, time_s, path, t, speed, status). Releases the GIL.");
  m.def("plan_waypoints", &waypoints, py::arg("site"), py::kw_only(), py::arg("method") = "greedy", py::arg("fov_deg") = 90.0,
        py::arg("zmin") = 4.0, py::arg("zmax") = 120.0, py::arg("target_coverage") = 0.99, py::arg("altitude") = py::none(),
        py::arg("seed") = 1, py::arg("optimize_altitudes") = false, py::arg("resolution") = py::none(),
        py::arg("threads") = py::none(), py::arg("max_seconds") = py::none(), py::arg("max_memory") = py::none(),
        "Waypoints over the site by method lattice, art-gallery or greedy, as `vantage plan waypoints`. Returns a "
        "Planned (path = the waypoints in flight order, coverage, status). Releases the GIL.");
  m.def("optimize", &optimize, py::arg("site"), py::arg("waypoints"), py::kw_only(), py::arg("zmin") = 10.0,
        py::arg("zmax") = 120.0, py::arg("absolute") = false, py::arg("clearance") = 5.0, py::arg("separation") = 5.0,
        py::arg("target_coverage") = py::none(), py::arg("fov_deg") = 90.0, py::arg("seed") = 1,
        py::arg("resolution") = py::none(), py::arg("threads") = py::none(), py::arg("max_seconds") = py::none(),
        py::arg("max_memory") = py::none(),
        "Refines the altitudes of waypoints (N, 3) against measured coverage (the optimizer of `vantage optimize`): "
        "dict waypoints (N, 3), status, coverage, mean_height_above_surface_m, evaluations, seconds. Releases the GIL.");
  m.def("read_tsplib", &read_tsplib, py::arg("path"), "A TSPLIB EUC_2D .tsp file: (name, points (N, 2) float64).");
  m.def(
      "tsplib_length",
      [](py::handle points, std::vector<std::size_t> order) { return io::tsplib_length(points2(points, "points"), order); },
      py::arg("points"), py::arg("order"), "The closed tour's TSPLIB length (each leg rounded to the nearest integer).");
}

}  // namespace vantage::python
