// The extension vantage._vantage; the package vantage (python/vantage/__init__.py) re-exports it.
#include "api.hpp"

PYBIND11_MODULE(_vantage, m) {
  m.doc() = "vantage: ray-traced coverage audits and planning of drone flight plans (the C++ library's Python bindings)";
  vantage::python::bind_errors(m);
  vantage::python::bind_site(m);
  vantage::python::bind_plan(m);
  vantage::python::bind_audit(m);
  vantage::python::bind_planners(m);
}
