# Type stubs of the vantage package (the extension vantage._vantage and vantage.Error).
import os
from typing import Any, Literal, Sequence

import numpy as np
import numpy.typing as npt

_Path = str | os.PathLike[str]
_Points = npt.ArrayLike

class Error(Exception):
    message: str
    category: Literal["usage", "input", "io", "internal"]
    exit_code: int
    file: str | None
    line: int | None
    def __init__(self, message: str, category: str = ..., exit_code: int = ..., file: str | None = ..., line: int | None = ...) -> None: ...

class Site:
    @property
    def bounds(self) -> npt.NDArray[np.float64]: ...
    @property
    def area_bounds(self) -> npt.NDArray[np.float64]: ...
    @property
    def crs(self) -> str | None: ...
    @property
    def origin(self) -> list[float] | None: ...
    @property
    def triangles(self) -> int: ...
    @property
    def resolution(self) -> float | None: ...
    @property
    def label(self) -> str: ...
    @property
    def inputs(self) -> list[str]: ...
    @property
    def terrain(self) -> bool: ...
    @property
    def flat_ground(self) -> bool: ...
    @property
    def log(self) -> list[str]: ...
    @property
    def warnings(self) -> list[str]: ...
    def surface_z(self, xy: _Points) -> npt.NDArray[np.float64]: ...

class Plan:
    @property
    def waypoints(self) -> npt.NDArray[np.float64]: ...
    @property
    def attitudes(self) -> dict[str, npt.NDArray[np.float64]]: ...
    @property
    def altitude_references(self) -> list[str]: ...
    @property
    def format(self) -> str: ...
    @property
    def source(self) -> str: ...
    @property
    def notes(self) -> list[str]: ...
    @property
    def site(self) -> Site: ...
    def camera_events(self, *, speed: float | None = ..., video_step: float = ...) -> dict[str, Any]: ...
    def __len__(self) -> int: ...

class Audit:
    @property
    def coverage(self) -> float: ...
    @property
    def covered_area_m2(self) -> float: ...
    @property
    def target_area_m2(self) -> float: ...
    @property
    def gsd_median_cm(self) -> float: ...
    @property
    def gsd_p95_cm(self) -> float: ...
    @property
    def hole_count(self) -> int: ...
    @property
    def rays_cast(self) -> int: ...
    @property
    def trace_seconds(self) -> float: ...
    @property
    def seconds(self) -> float: ...
    @property
    def below_surface(self) -> int: ...
    @property
    def warnings(self) -> list[str]: ...
    @property
    def camera_model(self) -> str: ...
    @property
    def cameras(self) -> npt.NDArray[np.float64]: ...
    @property
    def waypoints(self) -> npt.NDArray[np.float64]: ...
    @property
    def camera_seen(self) -> npt.NDArray[np.uint64]: ...
    @property
    def samples(self) -> dict[str, npt.NDArray[Any]]: ...
    @property
    def holes(self) -> list[dict[str, Any]]: ...
    @property
    def legs(self) -> list[dict[str, Any]]: ...
    @property
    def summary(self) -> dict[str, Any]: ...
    def write(self, out_dir: _Path, *, samples_csv: bool = ..., hillshade: Literal["auto", "on", "off"] = ...) -> None: ...

class Planned:
    @property
    def method(self) -> str: ...
    @property
    def family(self) -> Literal["waypoints", "tour", "trajectory"]: ...
    @property
    def status(self) -> Literal["complete", "stopped_at_budget", "infeasible"]: ...
    @property
    def reason(self) -> str: ...
    @property
    def metrics(self) -> dict[str, float]: ...
    @property
    def log(self) -> list[str]: ...
    @property
    def path(self) -> npt.NDArray[np.float64]: ...
    @property
    def order(self) -> npt.NDArray[np.int64] | None: ...
    @property
    def length_m(self) -> float | None: ...
    @property
    def time_s(self) -> float | None: ...
    @property
    def etsp_length_m(self) -> float | None: ...
    @property
    def lower_bound_m(self) -> float | None: ...
    @property
    def speed(self) -> npt.NDArray[np.float64] | None: ...
    @property
    def t(self) -> npt.NDArray[np.float64] | None: ...
    @property
    def clearance_violations(self) -> int | None: ...
    @property
    def coverage(self) -> float | None: ...

def load_site(
    *,
    mesh: _Path | Sequence[_Path] | None = ...,
    dem: _Path | None = ...,
    obstacles: _Path | None = ...,
    crs: str | None = ...,
    origin: Sequence[float] | None = ...,
    area: _Path | None = ...,
    area_crs: str | None = ...,
    up: Literal["z", "y"] = ...,
    scale: float = ...,
    resolution: float | None = ...,
    level_height: float | None = ...,
    max_seconds: float | None = ...,
    max_memory: int | str | None = ...,
) -> Site: ...
def load_plan(
    path: _Path,
    site: Site,
    *,
    home: str | None = ...,
    format: str | None = ...,
    kml_relative: Literal["auto", "terrain", "takeoff"] = ...,
    altitude_default: float | None = ...,
) -> Plan: ...
def write_plan(plan: Plan, path: _Path, *, format: str | None = ..., waypoints: _Points | None = ...) -> None: ...
def audit(
    site: Site,
    waypoints: _Points | None = ...,
    plan: Plan | None = ...,
    *,
    camera: str = ...,
    resolution: float | None = ...,
    threads: int | None = ...,
    max_seconds: float | None = ...,
    max_memory: int | str | None = ...,
    **options: Any,
) -> Audit: ...
def methods(family: Literal["waypoints", "tour", "trajectory"] | None = ...) -> list[dict[str, str]]: ...
def plan_tour(
    points: _Points,
    *,
    turn_radius: float = ...,
    speed: float = ...,
    method: str = ...,
    closed: bool = ...,
    headings: int = ...,
    delta: float = ...,
    delta_samples: int = ...,
    clusters: int = ...,
    seed: int = ...,
    step: float = ...,
    threads: int | None = ...,
    max_seconds: float | None = ...,
    max_memory: int | str | None = ...,
) -> Planned: ...
def plan_trajectory(
    site: Site,
    waypoints: _Points,
    *,
    method: str = ...,
    v_hor: float = ...,
    v_ver: float = ...,
    a_hor: float = ...,
    a_ver: float = ...,
    loop: bool = ...,
    clearance: float = ...,
    delta: float = ...,
    seed: int = ...,
    along_track: float = ...,
    threads: int | None = ...,
    max_seconds: float | None = ...,
    max_memory: int | str | None = ...,
) -> Planned: ...
def plan_waypoints(
    site: Site,
    *,
    method: str = ...,
    fov_deg: float = ...,
    zmin: float = ...,
    zmax: float = ...,
    target_coverage: float = ...,
    altitude: float | None = ...,
    seed: int = ...,
    optimize_altitudes: bool = ...,
    resolution: float | None = ...,
    threads: int | None = ...,
    max_seconds: float | None = ...,
    max_memory: int | str | None = ...,
) -> Planned: ...
def optimize(
    site: Site,
    waypoints: _Points,
    *,
    zmin: float = ...,
    zmax: float = ...,
    absolute: bool = ...,
    clearance: float = ...,
    separation: float = ...,
    target_coverage: float | None = ...,
    fov_deg: float = ...,
    seed: int = ...,
    resolution: float | None = ...,
    threads: int | None = ...,
    max_seconds: float | None = ...,
    max_memory: int | str | None = ...,
) -> dict[str, Any]: ...
def read_tsplib(path: _Path) -> tuple[str, npt.NDArray[np.float64]]: ...
def tsplib_length(points: _Points, order: Sequence[int]) -> int: ...
