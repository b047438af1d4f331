// vantage.load_site and vantage.Site: the surface every call stands on, loaded by the library's
// one loader (site::load_site) exactly as the CLI's --mesh/--dem/--obstacles/--area options do.
#include <pybind11/stl.h>

#include <cmath>
#include <limits>

#include "api.hpp"
#include "arrays.hpp"
#include "paths.hpp"

namespace vantage::python {

namespace {

SitePtr load(py::object mesh, py::object dem, py::object obstacles, std::optional<std::string> crs,
             std::optional<std::vector<double>> origin, py::object area, std::optional<std::string> area_crs,
             const std::string& up, double scale, std::optional<double> resolution, std::optional<double> level_height,
             std::optional<double> max_seconds, const py::object& max_memory) {
  site::SiteInputs in;
  in.meshes = paths_of(mesh, "mesh");
  if (!dem.is_none()) in.dem = path_of(dem, "dem");
  if (!obstacles.is_none()) in.obstacles = path_of(obstacles, "obstacles");
  if (!area.is_none()) in.area = path_of(area, "area");
  if (crs) in.crs = *crs;
  if (area_crs) in.area_crs = *area_crs;
  if (origin) {
    if (origin->size() < 2 || origin->size() > 3) throw py::value_error("origin: expected (E, N) or (E, N, U)");
    in.origin = *origin;
  }
  if (up != "z" && up != "y") throw py::value_error("up: expected \"z\" or \"y\", got \"" + up + "\"");
  in.up = up;
  in.scale = scale;
  in.resolution_m = resolution;
  if (level_height) in.level_height_m = *level_height;
  in.budget = call_budget(max_seconds, max_memory);
  in.validate();
  auto s = run_released(std::nullopt, [&] { return std::make_shared<site::Site>(site::load_site(in)); });
  // The loading budget governs the loading alone: later calls on the site take their own.
  s->budget = Budget{};
  return s;
}

py::array_t<double> surface_z(const site::Site& s, py::handle xy) {
  const std::vector<Vec2> points = points2(xy, "xy");
  py::array_t<double> z(static_cast<py::ssize_t>(points.size()));
  double* out = z.mutable_data();
  run_released(std::nullopt, [&] {
    const io::SurfaceQuery q = s.surface_query();
    for (std::size_t k = 0; k < points.size(); ++k) {
      const std::optional<double> h = q ? q(points[k].x(), points[k].y()) : std::nullopt;
      out[k] = h ? *h : std::numeric_limits<double>::quiet_NaN();
    }
    return 0;
  });
  return z;
}

}  // namespace

void bind_site(py::module_& m) {
  py::class_<site::Site, std::shared_ptr<site::Site>>(
      m, "Site",
      "A loaded site: the surface (meshes, DEM, obstacles or the flat ground), its "
      "georeference and area of interest, in the local metric frame (x east, y north, z up).")
      .def_property_readonly(
          "bounds",
          [](const site::Site& s) {
            const Aabb3& b = s.scene.bounds();
            return matrix_of({b.min, b.max});
          },
          "(2, 3) float64: the surface's bounding box, rows min and max, local frame (m).")
      .def_property_readonly(
          "area_bounds",
          [](const site::Site& s) {
            const auto [lo, hi] = s.area.bounds();
            py::array_t<double> a({py::ssize_t{2}, py::ssize_t{2}});
            auto w = a.mutable_unchecked<2>();
            w(0, 0) = lo.x(), w(0, 1) = lo.y(), w(1, 0) = hi.x(), w(1, 1) = hi.y();
            return a;
          },
          "(2, 2) float64: the XY bounds of the area of interest, rows min and max (m).")
      .def_property_readonly(
          "crs",
          [](const site::Site& s) -> std::optional<std::string> {
            if (!s.georef) return std::nullopt;
            return s.georef->crs_name();
          },
          "Name of the CRS of the local coordinates, or None without a georeference.")
      .def_property_readonly(
          "origin",
          [](const site::Site& s) -> std::optional<std::vector<double>> {
            if (!s.georef) return std::nullopt;
            const Vec3& o = s.georef->origin();
            return std::vector<double>{o.x(), o.y(), o.z()};
          },
          "Where local (0, 0, 0) lies in the CRS, [E, N, U] (m), or None.")
      .def_property_readonly(
          "triangles", [](const site::Site& s) { return s.triangles; },
          "Triangles of the meshes, prisms and flat ground (a DEM's cells are not counted).")
      .def_property_readonly(
          "resolution", [](const site::Site& s) { return s.resolution_m; },
          "The target sample spacing given (m), or None (the DEM's cells, else a default).")
      .def_property_readonly("label", [](const site::Site& s) { return s.label; })
      .def_property_readonly(
          "inputs", [](const site::Site& s) { return s.inputs; }, "Every surface file, in load order.")
      .def_property_readonly(
          "terrain", [](const site::Site& s) { return s.terrain; }, "A DEM or prisms were loaded.")
      .def_property_readonly("flat_ground", [](const site::Site& s) { return s.flat_ground; })
      .def_property_readonly(
          "log", [](const site::Site& s) { return s.log; }, "What was loaded and assumed, one line each.")
      .def_property_readonly("warnings", [](const site::Site& s) { return s.warnings; })
      .def("surface_z", &surface_z, py::arg("xy"),
           "Height of the top surface under each (x, y) row of `xy` ((N, 2) or (N, 3); z ignored), local frame: "
           "(N,) float64, NaN where there is no surface. Releases the GIL.")
      .def("__repr__", [](const site::Site& s) {
        return "<vantage.Site " + s.label + ": " + std::to_string(s.triangles) + " triangles" +
               (s.georef ? ", " + s.georef->crs_name() : std::string()) + ">";
      });

  m.def("load_site", &load, py::kw_only(), py::arg("mesh") = py::none(), py::arg("dem") = py::none(),
        py::arg("obstacles") = py::none(), py::arg("crs") = py::none(), py::arg("origin") = py::none(),
        py::arg("area") = py::none(), py::arg("area_crs") = py::none(), py::arg("up") = "z", py::arg("scale") = 1.0,
        py::arg("resolution") = py::none(), py::arg("level_height") = py::none(), py::arg("max_seconds") = py::none(),
        py::arg("max_memory") = py::none(),
        "Loads a site as `vantage audit --mesh/--dem/--obstacles/--area …` does. mesh: a path or a list of paths; "
        "dem, obstacles (GeoJSON prisms), area (GeoJSON polygon): paths; crs/origin: the CRS of the local "
        "coordinates and where their (0,0,0) lies in it; up: \"z\" or \"y\" (glTF); resolution: target sample "
        "spacing, m. Raises vantage.Error naming the file for a missing or malformed input. Releases the GIL.");
}

}  // namespace vantage::python
