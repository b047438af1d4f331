"""Sites and plans from Python: the loader's results against independent numbers, the errors
a Python user gets for bad input, and the plan round trip."""

import json

import numpy as np
import pytest

import vantage
from conftest import CITY, CITY_WAYPOINTS, MESHES, run_cli


def test_site_reports_the_mesh(city):
    assert city.triangles == 30040  # meshes/README.md
    b = city.bounds
    assert b.shape == (2, 3) and b.dtype == np.float64
    np.testing.assert_allclose(b[0], [0.0, 0.0, 0.0], atol=1e-6)
    assert 399.0 < b[1][0] <= 400.0 + 1e-6 and 399.0 < b[1][1] <= 400.0 + 1e-6
    assert 125.0 < b[1][2] < 125.2  # 400 x 400 x 125.1
    assert city.crs is None and city.origin is None
    assert city.inputs == [str(CITY)]


def test_flat_ground_surface_is_zero(tmp_path):
    # No mesh: the ground plane z = 0 under the area; off it, no surface (NaN).
    area = tmp_path / "area.geojson"
    area.write_text(json.dumps({"type": "Polygon", "coordinates": [[[0, 0], [100, 0], [100, 50], [0, 50], [0, 0]]]}))
    site = vantage.load_site(area=area, resolution=5.0)
    assert site.flat_ground
    z = site.surface_z([[10.0, 10.0], [99.0, 49.0], [50.0, 25.0]])
    np.testing.assert_array_equal(z, [0.0, 0.0, 0.0])
    assert np.isnan(site.surface_z([[5000.0, 5000.0]]))[0]
    np.testing.assert_allclose(site.area_bounds, [[0, 0], [100, 50]])


def test_surface_z_finds_roofs_and_ground(city):
    # The top surface is never below the ground and reaches the towers' roofs somewhere.
    xs, ys = np.meshgrid(np.linspace(1, 399, 60), np.linspace(1, 399, 60))
    z = city.surface_z(np.column_stack([xs.ravel(), ys.ravel()]))
    assert z.shape == (3600,)
    assert np.all(np.isfinite(z))
    assert z.min() == pytest.approx(0.0, abs=1e-4)  # Embree traces in float
    assert 40.0 < z.max() <= 125.2


def test_load_plan_reads_the_csv(city_plan):
    expected = np.loadtxt(CITY_WAYPOINTS, delimiter=",", skiprows=1)
    np.testing.assert_array_equal(city_plan.waypoints, expected[:, :3])
    assert city_plan.format == "csv"
    assert len(city_plan) == len(expected)
    assert np.all(np.isnan(city_plan.attitudes["yaw_deg"]))  # x,y,z only
    ev = city_plan.camera_events()
    assert ev["position"].shape == (0, 3)


def test_write_plan_round_trip(city, city_plan, tmp_path):
    out = tmp_path / "moved.csv"
    moved = city_plan.waypoints + [0.0, 0.0, -20.0]
    vantage.write_plan(city_plan, out, waypoints=moved)
    again = vantage.load_plan(out, city)
    np.testing.assert_allclose(again.waypoints, moved, atol=1e-9)


def test_write_plan_as_qgc_needs_a_georeference(city_plan, tmp_path):
    with pytest.raises(vantage.Error) as e:
        vantage.write_plan(city_plan, tmp_path / "p.plan")
    assert e.value.exit_code == 1 and e.value.category == "usage"
    assert not (tmp_path / "p.plan").exists()


def test_qgc_plan_round_trip_through_a_crs(tmp_path):
    site = vantage.load_site(mesh=CITY, crs="EPSG:32633", origin=(500000, 5000000), resolution=8.0)
    plan = vantage.load_plan(CITY_WAYPOINTS, site)
    vantage.write_plan(plan, tmp_path / "p.plan")
    back = vantage.load_plan(tmp_path / "p.plan", site)
    assert back.format == "qgc"
    # lat/lon and back through PROJ: millimetres.
    np.testing.assert_allclose(back.waypoints, plan.waypoints, atol=2e-3)


def test_missing_mesh_raises_vantage_error_naming_it(tmp_path):
    missing = tmp_path / "nowhere.obj"
    with pytest.raises(vantage.Error) as e:
        vantage.load_site(mesh=missing)
    assert str(missing) in str(e.value)
    assert e.value.exit_code == 2
    assert isinstance(e.value, Exception) and e.value.message == str(e.value)


def test_cli_gives_the_same_message(tmp_path):
    missing = tmp_path / "nowhere.obj"
    with pytest.raises(vantage.Error) as e:
        vantage.load_site(mesh=missing)
    p = run_cli("audit", "--mesh", missing, "--waypoints", CITY_WAYPOINTS, "--out", tmp_path / "o", expect=e.value.exit_code)
    assert e.value.message in p.stderr


def test_malformed_plan_names_file_and_line(city, tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("x,y,z\n1,2,3\n4,five,6\n")
    with pytest.raises(vantage.Error) as e:
        vantage.load_plan(bad, city)
    assert str(bad) in e.value.message and e.value.exit_code == 2


def test_bad_arguments_are_type_and_value_errors(city):
    with pytest.raises(ValueError, match="xy"):
        city.surface_z(np.zeros((4, 4)))
    with pytest.raises(ValueError, match="xy"):
        city.surface_z(np.zeros(3))
    with pytest.raises(TypeError, match="xy"):
        city.surface_z(np.array([["a", "b"]]))
    with pytest.raises(ValueError, match="row 1"):
        city.surface_z([[0.0, 0.0], [np.nan, 1.0]])
    with pytest.raises(TypeError, match="mesh"):
        vantage.load_site(mesh=42)
    with pytest.raises(ValueError, match="up"):
        vantage.load_site(mesh=CITY, up="x")
    with pytest.raises(vantage.Error):
        vantage.load_site()  # no surface and no area: the CLI's usage error


def test_methods_are_the_registry():
    assert vantage.methods() == json.loads(run_cli("plan", "methods", "--json").stdout)
    assert {m["family"] for m in vantage.methods()} == {"waypoints", "tour", "trajectory"}
    assert [m["name"] for m in vantage.methods("tour")] == ["spiral", "alternating", "ga", "gwo", "dp", "csa"]
