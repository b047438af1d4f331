#pragma once
// File arguments: a str or an os.PathLike (pathlib.Path), or a list of them.
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

namespace vantage::python {

namespace py = pybind11;

/// os.fspath(obj) as a string; TypeError naming `name` for anything else.
std::string path_of(py::handle obj, const char* name);
/// None → {}, one path → {it}, a list or tuple of paths → each.
std::vector<std::string> paths_of(py::handle obj, const char* name);

}  // namespace vantage::python
