// The extension vantage._vantage; the package vantage (python/vantage/__init__.py) re-exports it.
#include <malloc.h>

#include "api.hpp"

PYBIND11_MODULE(_vantage, m) {
  m.doc() = "vantage: ray-traced coverage audits and planning of drone flight plans (the C++ library's Python bindings)";
  // The CLI's malloc policy (apps/vantage/main.cpp): an audit's per-sample arrays (MB each) stay in
  // the heap instead of going back to the OS on free. In Python it matters twice: calls run on
  // threads, whose glibc arenas trim eagerly, and fresh pages fault under the process's one
  // memory-map lock, so two audits on two threads took 3.7x one alone (tests/python/bench_threads.py
  // at 0.5 m) against 1.8x with the memory kept. The policy is the process's (documented in docs/python.md).
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 64 << 20);  // a thread arena grows its heap by 64 MB at a time, not page by page
  vantage::python::bind_errors(m);
  vantage::python::bind_site(m);
  vantage::python::bind_plan(m);
  vantage::python::bind_audit(m);
  vantage::python::bind_planners(m);
}
