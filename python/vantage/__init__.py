"""vantage: ray-traced coverage audits and planning of drone flight plans.

The Python face of the C++ library (docs/python.md): sites, plans, audits and planners with numpy
arrays in and out; every long call releases the GIL and takes its own budget (max_seconds).
"""

from ._errors import Error
from ._vantage import (
    Audit,
    Plan,
    Planned,
    Site,
    audit,
    load_plan,
    load_site,
    methods,
    optimize,
    plan_tour,
    plan_trajectory,
    plan_waypoints,
    read_tsplib,
    tsplib_length,
    write_plan,
)

__all__ = [
    "Audit",
    "Error",
    "Plan",
    "Planned",
    "Site",
    "audit",
    "load_plan",
    "load_site",
    "methods",
    "optimize",
    "plan_tour",
    "plan_trajectory",
    "plan_waypoints",
    "read_tsplib",
    "tsplib_length",
    "write_plan",
]
