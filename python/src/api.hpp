#pragma once
// What the binding files share: the Python-side objects that own library values (a Site is
// move-only and owns the Embree scene, so Python holds it by shared_ptr; a Plan and an Audit
// keep the site they were made on alive), the per-call budget, and the bind_* entry points
// that module.cpp calls in order.
#include <pybind11/pybind11.h>

#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "vantage/core/budget.hpp"
#include "vantage/core/parallel.hpp"
#include "vantage/site/plan_source.hpp"
#include "vantage/site/site.hpp"

namespace vantage::python {

namespace py = pybind11;

using SitePtr = std::shared_ptr<const site::Site>;

/// A plan read against a site (vantage.Plan): the waypoints in the site's frame and, for a
/// flight plan, the plan itself (written back with write_plan, its camera events).
struct Plan {
  SitePtr site;
  site::LoadedPlan loaded;
};
using PlanPtr = std::shared_ptr<Plan>;

/// The Budget of one call: `max_seconds` from now (None or 0: unlimited). A negative or
/// non-finite value is a ValueError naming max_seconds.
Budget call_budget(const std::optional<double>& max_seconds, const py::object& max_memory);

/// Runs `work` with the GIL released and, when `threads` is given (> 0), at most that many
/// worker threads (a ThreadLimit for the call: TBB's limit is process-wide, so calls running at
/// the same time share the smallest). threads < 0 is a ValueError.
template <class Work>
auto run_released(const std::optional<int>& threads, Work&& work) {
  if (threads && *threads < 0) throw py::value_error("threads must be None, 0 (all cores) or positive");
  py::gil_scoped_release released;
  std::optional<ThreadLimit> limit;
  if (threads && *threads > 0) limit.emplace(*threads);
  return work();
}

void bind_errors(py::module_& m);
void bind_site(py::module_& m);
void bind_plan(py::module_& m);
void bind_audit(py::module_& m);
void bind_planners(py::module_& m);

}  // namespace vantage::python
