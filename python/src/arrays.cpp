#include "arrays.hpp"

#include <cmath>
#include <string>

namespace vantage::python {

namespace {
std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t k = 0; k < a.ndim(); ++k) s += (k ? ", " : "") + std::to_string(a.shape(k));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

std::string wanted_shape(int min_cols, int max_cols) {
  return min_cols == max_cols ? "(N, " + std::to_string(min_cols) + ")"
                              : "(N, " + std::to_string(min_cols) + ") or (N, " + std::to_string(max_cols) + ")";
}
}  // namespace

py::array_t<double> checked_matrix(py::handle obj, const char* name, int min_cols, int max_cols, std::size_t min_rows) {
  if (obj.is_none())
    throw py::type_error(std::string(name) + ": expected an array of shape " + wanted_shape(min_cols, max_cols) + ", got None");
  py::array any;
  try {
    any = py::module_::import("numpy").attr("asarray")(obj);
  } catch (py::error_already_set& e) {
    throw py::value_error(std::string(name) + ": not an array (" + e.what() + ")");
  }
  const char kind = any.dtype().kind();
  if (kind != 'i' && kind != 'u' && kind != 'f')
    throw py::type_error(std::string(name) + ": expected a float or integer array, got dtype " +
                         py::str(any.dtype()).cast<std::string>());
  if (any.ndim() != 2 || any.shape(1) < min_cols || any.shape(1) > max_cols)
    throw py::value_error(std::string(name) + ": expected shape " + wanted_shape(min_cols, max_cols) + ", got " +
                          shape_text(any));
  if (static_cast<std::size_t>(any.shape(0)) < min_rows)
    throw py::value_error(std::string(name) + ": expected at least " + std::to_string(min_rows) + " rows, got " +
                          std::to_string(any.shape(0)));
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(any);
  const auto r = a.unchecked<2>();
  for (py::ssize_t i = 0; i < r.shape(0); ++i)
    for (py::ssize_t j = 0; j < r.shape(1); ++j)
      if (!std::isfinite(r(i, j)))
        throw py::value_error(std::string(name) + ": row " + std::to_string(i) + " holds a non-finite value (" +
                              std::to_string(r(i, j)) + ")");
  return a;
}

std::vector<Vec3> points3(py::handle obj, const char* name, bool allow_xy, double z) {
  const auto a = checked_matrix(obj, name, allow_xy ? 2 : 3, 3);
  const auto r = a.unchecked<2>();
  std::vector<Vec3> out;
  out.reserve(static_cast<std::size_t>(r.shape(0)));
  for (py::ssize_t i = 0; i < r.shape(0); ++i) out.emplace_back(r(i, 0), r(i, 1), r.shape(1) == 3 ? r(i, 2) : z);
  return out;
}

std::vector<Vec2> points2(py::handle obj, const char* name) {
  const auto a = checked_matrix(obj, name, 2, 3);
  const auto r = a.unchecked<2>();
  std::vector<Vec2> out;
  out.reserve(static_cast<std::size_t>(r.shape(0)));
  for (py::ssize_t i = 0; i < r.shape(0); ++i) out.emplace_back(r(i, 0), r(i, 1));
  return out;
}

py::array_t<double> matrix_of(const std::vector<Vec3>& points) {
  py::array_t<double> a({static_cast<py::ssize_t>(points.size()), py::ssize_t{3}});
  auto w = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < points.size(); ++i)
    for (int j = 0; j < 3; ++j) w(static_cast<py::ssize_t>(i), j) = points[i][j];
  return a;
}

}  // namespace vantage::python
