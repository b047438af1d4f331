#pragma once
// numpy in and out. Inputs are checked here, so that a wrong dtype is a TypeError and a wrong
// shape or a non-finite value a ValueError, each naming the argument, before any library call.
// Outputs are either small copies or views of an object's own vectors (no copy; the array
// keeps that object alive through its base).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <vector>

#include "vantage/core/types.hpp"

namespace vantage::python {

namespace py = pybind11;

/// `obj` (an array or anything numpy.asarray takes) as a C-contiguous float64 array of shape
/// (N, C) with C in [min_cols, max_cols], every value finite. TypeError unless its dtype is
/// integer or floating (bool, complex, strings and objects are refused); ValueError for another
/// shape, fewer than `min_rows` rows, or a NaN/inf (naming its row).
py::array_t<double> checked_matrix(py::handle obj, const char* name, int min_cols, int max_cols, std::size_t min_rows = 0);

/// Rows of an (N, 2) or (N, 3) array as points; a missing z is `z`.
std::vector<Vec3> points3(py::handle obj, const char* name, bool allow_xy = false, double z = 0.0);
/// The XY of an (N, 2) or (N, 3) array.
std::vector<Vec2> points2(py::handle obj, const char* name);

/// An (N, 3) float64 copy.
py::array_t<double> matrix_of(const std::vector<Vec3>& points);

/// A read-only 1-D view of `values` (no copy) whose base is `owner`, which must own `values`.
template <class T, class A>
py::array view_of(const std::vector<T, A>& values, py::handle owner) {
  py::array a(py::dtype::of<T>(), {static_cast<py::ssize_t>(values.size())}, {static_cast<py::ssize_t>(sizeof(T))}, values.data(),
              owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

}  // namespace vantage::python
