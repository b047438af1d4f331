// vantage::Error → vantage.Error (python/vantage/_errors.py): the CLI's one-line message, its
// category and exit-code class (1 usage, 2 everything else), and the file/line it names.
#include <cmath>
#include <optional>

#include "api.hpp"
#include "vantage/core/error.hpp"

namespace vantage::python {

namespace {
const char* category_name(ErrorCategory c) {
  switch (c) {
    case ErrorCategory::kUsage: return "usage";
    case ErrorCategory::kInput: return "input";
    case ErrorCategory::kIo: return "io";
    case ErrorCategory::kInternal: return "internal";
  }
  return "internal";
}
}  // namespace

Budget call_budget(const std::optional<double>& max_seconds) {
  if (!max_seconds || *max_seconds == 0.0) return Budget{};
  if (!(*max_seconds > 0.0) || !std::isfinite(*max_seconds))
    throw py::value_error("max_seconds must be None, 0 (no limit) or a positive number of seconds");
  return Budget(*max_seconds);
}

void bind_errors(py::module_& m) {
  // The class lives in Python (a plain Exception subclass with attributes); looked up when a
  // library error arrives, so the translator holds no reference across interpreter shutdown.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      const py::object error_type = py::module_::import("vantage._errors").attr("Error");
      const py::object file = e.file().empty() ? py::object(py::none()) : py::object(py::str(e.file()));
      const py::object line = e.line() > 0 ? py::object(py::int_(e.line())) : py::object(py::none());
      const py::object value = error_type(e.what(), category_name(e.category()), e.exit_code(), file, line);
      PyErr_SetObject(error_type.ptr(), value.ptr());
    }
  });
  (void)m;
}

}  // namespace vantage::python
