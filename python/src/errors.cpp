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

// max_memory as the CLI's --max-memory: None (3/4 of RAM), a number of bytes, or a size text
// such as "500M" or "4G" (parse_size, the CLI's parser).
Budget call_budget(const std::optional<double>& max_seconds, const py::object& max_memory) {
  if (max_seconds && (!(*max_seconds >= 0.0) || !std::isfinite(*max_seconds)))
    throw py::value_error("max_seconds must be None, 0 (no limit) or a positive number of seconds");
  std::size_t memory = 0;
  if (py::isinstance<py::bool_>(max_memory)) {
    throw py::type_error("max_memory must be None, a number of bytes or a size such as \"500M\"");
  } else if (py::isinstance<py::int_>(max_memory)) {
    const long long v = max_memory.cast<long long>();
    if (v < (1ll << 20)) throw py::value_error("max_memory must be at least 1 MiB (1048576 bytes), as --max-memory");
    memory = static_cast<std::size_t>(v);
  } else if (py::isinstance<py::str>(max_memory)) {
    memory = parse_size(max_memory.cast<std::string>(), "max_memory");
  } else if (!max_memory.is_none()) {
    throw py::type_error("max_memory must be None, a number of bytes or a size such as \"500M\"");
  }
  const double seconds = max_seconds ? *max_seconds : 0.0;
  if (seconds == 0.0 && memory == 0) return Budget{};
  return Budget(seconds, 0.0, memory);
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
