"""Planners from Python through the registry: the CLI's tour order on a TSPLIB instance, the
CLI's trajectory, the waypoint generators, statuses and budgets."""

import numpy as np
import pytest

import vantage
from conftest import CITY, CITY_WAYPOINTS, SHARED, read_json, run_cli

TSPLIB = SHARED / "tsplib"


def tsplib_points(name):
    path = TSPLIB / f"{name}.tsp"
    if not path.exists():
        pytest.skip("shared data absent")
    return vantage.read_tsplib(path)


def tsplib_optimum(name):
    for line in (TSPLIB / "optima.txt").read_text().splitlines():
        if line.strip() and not line.startswith("#"):
            k, v = (s.strip() for s in line.split(":"))
            if k == name:
                return int(v)
    raise KeyError(name)


@pytest.mark.parametrize("method", ["csa", "alternating"])
def test_tour_through_tsplib_gives_the_cli_order(method, tmp_path):
    name, points = tsplib_points("eil51")
    assert name == "eil51" and points.shape == (51, 2)
    csv = tmp_path / "eil51.csv"
    np.savetxt(csv, np.column_stack([points, np.zeros(len(points))]), delimiter=",", header="x,y,z", comments="", fmt="%.17g")
    run_cli("plan", "tour", "--waypoints", csv, "--method", method, "--turn-radius", 2, "--out", tmp_path / "out", "-q")
    cli = read_json(tmp_path / "out" / "tour.json")
    t = vantage.plan_tour(points, turn_radius=2.0, method=method)
    assert t.status == "complete" and t.family == "tour"
    assert t.order.tolist() == cli["order"]
    assert t.length_m == pytest.approx(cli["length_m"], rel=1e-9)
    assert sorted(t.order.tolist()) == list(range(51))
    # Dubins legs are never shorter than the straight tour the optimum bounds from below.
    assert vantage.tsplib_length(points, t.order.tolist()) >= tsplib_optimum("eil51")
    assert t.length_m >= t.lower_bound_m


def test_tour_path_and_time():
    pts = np.array([[0.0, 0.0, 50.0], [400.0, 0.0, 50.0], [400.0, 300.0, 50.0], [0.0, 300.0, 50.0]])
    t = vantage.plan_tour(pts, turn_radius=20.0, speed=10.0, step=5.0)
    assert t.time_s == pytest.approx(t.length_m / 10.0)
    assert t.path.shape[1] == 3 and np.all(t.path[:, 2] == 50.0)
    # Any closed tour through a rectangle's corners is at least its perimeter.
    assert t.length_m >= 1400.0 - 1e-6
    steps = np.linalg.norm(np.diff(t.path[:, :2], axis=0), axis=1)
    assert steps.max() <= 5.0 + 1e-6


def test_tour_errors():
    with pytest.raises(vantage.Error) as e:
        vantage.plan_tour([[0, 0], [1, 1]], method="lattice")
    assert e.value.exit_code == 1 and "csa" in e.value.message
    with pytest.raises(ValueError, match="points"):
        vantage.plan_tour([[0.0, 0.0]])
    with pytest.raises(vantage.Error):
        vantage.plan_tour([[0, 0], [10, 0], [5, 5]], turn_radius=-1.0)


def test_tour_budget_gives_best_so_far():
    _, points = tsplib_points("pr1002")
    t = vantage.plan_tour(points, method="ga", max_seconds=0.05)
    assert t.status == "stopped_at_budget"
    assert sorted(t.order.tolist()) == list(range(len(points)))


def test_trajectory_equals_the_cli(city, city_plan, tmp_path):
    # The trajectory does not depend on the target raster: a coarse one keeps the CLI quick.
    run_cli("plan", "trajectory", "--mesh", CITY, "--waypoints", CITY_WAYPOINTS, "--method", "som", "--resolution", 10, "--out", tmp_path, "-q")
    cli = read_json(tmp_path / "trajectory.json")
    t = vantage.plan_trajectory(city, city_plan.waypoints, method="som")
    assert t.status == "complete"
    assert t.order.tolist() == cli["order"]
    assert t.time_s == pytest.approx(cli["time_s"], rel=1e-12)
    assert t.length_m == pytest.approx(cli["length_m"], rel=1e-12)
    assert t.clearance_violations == 0
    assert t.speed.max() <= 10.0 * 1.05  # v_hor 10, v_ver 3: at most their norm ≈ 10.4
    assert np.all(np.diff(t.t) >= 0)
    np.testing.assert_allclose(t.path[0], city_plan.waypoints[0], atol=1e-9)


def test_waypoints_lattice_covers(city):
    w = vantage.plan_waypoints(city, method="lattice", zmax=120.0)
    assert w.family == "waypoints" and w.status == "complete"
    assert w.path.shape[1] == 3 and len(w.path) == int(w.metrics["count"])
    # Its own audit says the same as an audit of its waypoints from Python.
    a = vantage.audit(city, waypoints=w.path)
    assert a.coverage == pytest.approx(w.coverage, abs=1e-12)


def test_optimize_keeps_the_bounds_and_reports_its_coverage(city, city_plan):
    r = vantage.optimize(city, city_plan.waypoints, zmin=10.0, zmax=120.0, max_seconds=60)
    assert r["status"] in {"converged", "time_budget"}
    w = r["waypoints"]
    np.testing.assert_array_equal(w[:, :2], city_plan.waypoints[:, :2])  # x, y stay
    height = w[:, 2] - city.surface_z(w)
    assert height.min() >= 10.0 - 1e-3 and height.max() <= 120.0 + 1e-3
    # The optimizer's own count of its coverage is the audit's of the same waypoints.
    assert vantage.audit(city, waypoints=w).coverage == pytest.approx(r["coverage"], abs=1e-9)
