"""Shared fixtures of the Python suite: the repository's sample meshes, the CLI binary ctest
passes in (VANTAGE_CLI), the shared data (skipped when absent), and a helper running the CLI."""

import json
import os
import subprocess
from pathlib import Path

import pytest

import vantage

SOURCE = Path(os.environ.get("VANTAGE_SOURCE_DIR", Path(__file__).resolve().parents[2]))
MESHES = SOURCE / "meshes"
SHARED = Path(os.environ.get("VANTAGE_SHARED_DATA", SOURCE.parent / "shared" / "data"))
CITY = MESHES / "city_small.obj"
CITY_WAYPOINTS = MESHES / "city_small.waypoints.csv"


def cli_path():
    cli = os.environ.get("VANTAGE_CLI")
    if not cli or not Path(cli).exists():
        pytest.skip("the vantage CLI is not built (VANTAGE_CLI unset)")
    return cli


def run_cli(*args, expect=0):
    """Runs the CLI; returns the completed process (its exit code checked against `expect`)."""
    p = subprocess.run([cli_path(), *map(str, args)], capture_output=True, text=True, timeout=240)
    assert p.returncode == expect, f"vantage {' '.join(map(str, args))} exited {p.returncode}: {p.stderr}"
    return p


def read_json(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


@pytest.fixture(scope="session")
def city():
    # Coarse enough to keep the suite fast, fine enough that the towers occlude.
    return vantage.load_site(mesh=CITY, resolution=4.0)


@pytest.fixture(scope="session")
def city_plan(city):
    return vantage.load_plan(CITY_WAYPOINTS, city)
