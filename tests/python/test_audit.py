"""Audits from Python against the CLI on the same inputs: the same coverage.json record, the
same per-sample counts; samples as numpy views; write() gives the CLI's files; budgets and
argument errors."""

import csv

import numpy as np
import pytest

import vantage
from conftest import CITY, CITY_WAYPOINTS, read_json, run_cli

# Wall-clock figures differ between any two runs.
TIMING_KEYS = {"seconds", "trace_seconds"}


def without_timing(record):
    return {k: v for k, v in record.items() if k not in TIMING_KEYS}


@pytest.fixture(scope="module")
def cli_audit(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli_audit")
    run_cli("audit", "--mesh", CITY, "--waypoints", CITY_WAYPOINTS, "--resolution", 4, "--samples-csv", "--out", out, "-q")
    return out


@pytest.fixture(scope="module")
def py_audit(city, city_plan):
    return vantage.audit(city, plan=city_plan)


def test_summary_equals_the_cli_coverage_json(cli_audit, py_audit):
    cli = read_json(cli_audit / "coverage.json")
    py = py_audit.summary
    assert set(py) == set(cli)
    assert without_timing(py) == without_timing(cli)
    assert py["coverage"] == pytest.approx(py_audit.coverage, rel=0, abs=0)
    assert 0.3 < py_audit.coverage < 1.0  # towers occlude: a real, partial number


def test_samples_sum_to_the_cli_counts(cli_audit, py_audit):
    s = py_audit.samples
    with open(cli_audit / "samples.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == len(s["count"])
    assert int(s["count"].sum()) == sum(int(r["count"]) for r in rows)
    # Sample by sample, in the same order, at the same places.
    np.testing.assert_array_equal(s["count"], [int(r["count"]) for r in rows])
    np.testing.assert_allclose(s["x"], [float(r["x"]) for r in rows], atol=1e-3)
    np.testing.assert_array_equal(s["i"], [int(r["i"]) for r in rows])


def test_samples_are_numpy_views(py_audit):
    s = py_audit.samples
    for key, dtype in [("x", np.float64), ("z", np.float64), ("count", np.uint32), ("gsd_cm", np.float32)]:
        a = s[key]
        assert isinstance(a, np.ndarray) and a.dtype == dtype
        assert not a.flags.owndata and not a.flags.writeable  # a view of the audit's own arrays
    # The covered area from the samples is the audit's: area-weighted share of count > 0.
    seen = s["count"] > 0
    share = s["area_m2"][seen].astype(np.float64).sum() / s["area_m2"].astype(np.float64).sum()
    assert share == pytest.approx(py_audit.coverage, rel=1e-6)
    assert py_audit.covered_area_m2 == pytest.approx(s["area_m2"][seen].astype(np.float64).sum(), rel=1e-5)
    # A view outlives the name of the audit it came from.
    x = vantage.audit(vantage.load_site(mesh=CITY, resolution=20.0), waypoints=[[200.0, 200.0, 300.0]]).samples["x"]
    assert np.isfinite(x).all() and len(x) > 0


def test_write_gives_the_cli_files(py_audit, cli_audit, tmp_path):
    py_audit.write(tmp_path / "out", samples_csv=True)
    for name in ["coverage.json", "coverage.png", "coverage.tif", "holes.geojson", "samples.csv", "report.html"]:
        assert (tmp_path / "out" / name).exists(), name
        assert (cli_audit / name).exists(), name
    assert without_timing(read_json(tmp_path / "out" / "coverage.json")) == without_timing(read_json(cli_audit / "coverage.json"))
    assert (tmp_path / "out" / "samples.csv").read_bytes() == (cli_audit / "samples.csv").read_bytes()
    assert read_json(tmp_path / "out" / "holes.geojson") == read_json(cli_audit / "holes.geojson")


def test_waypoints_array_audits_like_the_plan(city, city_plan, py_audit):
    a = vantage.audit(city, waypoints=city_plan.waypoints)
    assert a.coverage == py_audit.coverage
    np.testing.assert_array_equal(a.samples["count"], py_audit.samples["count"])
    assert a.camera_model == "waypoints"
    assert len(a.legs) == len(city_plan) - 1
    assert a.holes and a.holes[0]["area_m2"] >= a.holes[-1]["area_m2"]


def test_one_camera_over_flat_ground_sees_its_cone(tmp_path):
    # Analytic: a 90° cone at height h over z = 0 sees the disc of radius h (all within the area).
    import json

    area = tmp_path / "area.geojson"
    area.write_text(json.dumps({"type": "Polygon", "coordinates": [[[0, 0], [200, 0], [200, 200], [0, 200], [0, 0]]]}))
    site = vantage.load_site(area=area, resolution=1.0)
    a = vantage.audit(site, waypoints=[[100.0, 100.0, 50.0]], fov_deg=90.0)
    s = a.samples
    r = np.hypot(s["x"] - 100.0, s["y"] - 100.0)
    inside = r < 50.0 - 1.0
    outside = r > 50.0 + 1.0
    assert np.all(s["count"][inside] == 1) and np.all(s["count"][outside] == 0)
    assert a.covered_area_m2 == pytest.approx(np.pi * 50.0**2, rel=0.01)


def test_frustum_camera_equals_the_cli(city, city_plan, tmp_path):
    run_cli("audit", "--mesh", CITY, "--waypoints", CITY_WAYPOINTS, "--resolution", 4, "--camera", "frustum",
            "--heading", "fixed", "30", "--gimbal-pitch", "-80", "--out", tmp_path, "-q")
    a = vantage.audit(city, plan=city_plan, camera="frustum", heading=30.0, gimbal_pitch_deg=-80.0)
    assert a.summary["camera"]["model"] == "frustum"
    assert without_timing(a.summary) == without_timing(read_json(tmp_path / "coverage.json"))
    assert a.coverage != vantage.audit(city, plan=city_plan).coverage  # a tilted rectangle is not the cone


def test_bad_audit_arguments(city, city_plan):
    with pytest.raises(ValueError, match="waypoints"):
        vantage.audit(city, waypoints=np.zeros((5, 2)))
    with pytest.raises(TypeError, match="waypoints"):
        vantage.audit(city, waypoints=np.array([[True, False, True]]))
    with pytest.raises(ValueError, match="exactly one"):
        vantage.audit(city)
    with pytest.raises(TypeError, match="fov"):
        vantage.audit(city, plan=city_plan, fovdeg=60)
    with pytest.raises(vantage.Error) as e:
        vantage.audit(city, plan=city_plan, fov_deg=-5)
    assert e.value.exit_code == 1
    with pytest.raises(ValueError, match="max_seconds"):
        vantage.audit(city, plan=city_plan, max_seconds=-1)


def test_budget_stops_the_call(city, city_plan):
    with pytest.raises(vantage.Error) as e:
        vantage.audit(city, plan=city_plan, resolution=0.5, max_seconds=1e-6)
    assert "did not finish" in e.value.message and e.value.exit_code == 2
    # The site is not spent by it: the next call has its own budget.
    assert vantage.audit(city, plan=city_plan, max_seconds=600).coverage > 0


def test_memory_limit_of_one_call(city, city_plan, py_audit):
    # A 20 cm raster over the sample city (4 million samples) does not fit 64 MB: refused
    # before it is taken, with the CLI's message naming the limit.
    with pytest.raises(vantage.Error) as e:
        vantage.audit(city, plan=city_plan, resolution=0.2, max_memory="64M")
    assert "max_memory" in e.value.message and e.value.exit_code == 2, e.value.message
    # Bytes or a size text; a limit that fits changes nothing.
    roomy = vantage.audit(city, plan=city_plan, max_memory=4 << 30)
    np.testing.assert_array_equal(roomy.samples["count"], py_audit.samples["count"])
    assert vantage.audit(city, plan=city_plan, max_memory="4G").coverage == py_audit.coverage
    with pytest.raises(ValueError, match="at least 1 MiB"):
        vantage.audit(city, plan=city_plan, max_memory=1000)
    with pytest.raises(vantage.Error, match="max_memory must be a size"):
        vantage.audit(city, plan=city_plan, max_memory="lots")
    with pytest.raises(TypeError, match="max_memory"):
        vantage.audit(city, plan=city_plan, max_memory=2.5e9)
    # The planners take it as well.
    assert vantage.plan_waypoints(city, method="lattice", max_memory="1G").status == "complete"


def test_threads_give_identical_results(city, city_plan, py_audit):
    one = vantage.audit(city, plan=city_plan, threads=1)
    np.testing.assert_array_equal(one.samples["count"], py_audit.samples["count"])
    np.testing.assert_array_equal(one.samples["gsd_cm"], py_audit.samples["gsd_cm"])


def test_plan_triggers_are_the_cameras_as_in_the_cli(tmp_path):
    # A QGC plan of the sample waypoints with a distance trigger (206, every 25 m) on over the
    # whole route: the audit's cameras are the trigger events, in Python as in the CLI.
    import json

    geo = ["--crs", "EPSG:32633", "--origin", "500000,5000000"]
    site = vantage.load_site(mesh=CITY, crs="EPSG:32633", origin=(500000, 5000000), resolution=8.0)
    vantage.write_plan(vantage.load_plan(CITY_WAYPOINTS, site), tmp_path / "plain.plan")
    doc = read_json(tmp_path / "plain.plan")
    items = doc["mission"]["items"]

    def trigger(dist):
        return {"type": "SimpleItem", "autoContinue": True, "doJumpId": 0, "command": 206, "frame": 2,
                "params": [dist, 0, 1, 0, 0, 0, 0]}

    doc["mission"]["items"] = [trigger(25)] + items + [trigger(0)]
    plan_path = tmp_path / "triggers.plan"
    plan_path.write_text(json.dumps(doc))
    run_cli("audit", "--mesh", CITY, *geo, "--resolution", 8, "--plan", plan_path, "--out", tmp_path / "cli", "-q")
    a = vantage.audit(site, plan=vantage.load_plan(plan_path, site))
    assert a.camera_model == "events"
    assert len(a.cameras) > 3 * 16  # 25 m apart along ~1.5 km of legs
    assert without_timing(a.summary) == without_timing(read_json(tmp_path / "cli" / "coverage.json"))
