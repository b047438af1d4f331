#include "paths.hpp"

namespace vantage::python {

std::string path_of(py::handle obj, const char* name) {
  try {
    const py::object p = py::module_::import("os").attr("fspath")(obj);
    if (py::isinstance<py::str>(p)) return p.cast<std::string>();
  } catch (py::error_already_set&) {
  }
  throw py::type_error(std::string(name) + ": expected a path (str or os.PathLike), got " +
                       py::str(py::type::handle_of(obj).attr("__name__")).cast<std::string>());
}

std::vector<std::string> paths_of(py::handle obj, const char* name) {
  std::vector<std::string> out;
  if (obj.is_none()) return out;
  if (py::isinstance<py::list>(obj) || py::isinstance<py::tuple>(obj)) {
    for (py::handle h : obj) out.push_back(path_of(h, name));
    return out;
  }
  out.push_back(path_of(obj, name));
  return out;
}

}  // namespace vantage::python
