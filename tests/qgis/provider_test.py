"""The QGIS Processing provider (qgis/vantage) run headless by qgis_process: vantage:audit on the
sample city writes the CLI's own coverage.json (timing keys apart) and coverage.gpkg, and a bad
mesh fails with the CLI's one-line message as the algorithm's error. Exits 77 (ctest: skipped)
with a message when QGIS is not installed.

Usage: provider_test.py VANTAGE_CLI SOURCE_DIR SCRATCH_DIR
"""
import json
import os
import shutil
import subprocess
import sys

SKIP = 77


def strip_timing(value):
    if isinstance(value, dict):
        return {k: strip_timing(v) for k, v in value.items() if "seconds" not in k and k != "threads"}
    if isinstance(value, list):
        return [strip_timing(v) for v in value]
    return value


def main():
    cli, source, scratch = sys.argv[1:4]
    qgis_process = shutil.which("qgis_process.bin") or "/usr/bin/qgis_process.bin"
    if not os.path.exists(qgis_process):
        print("QGIS is not installed (no qgis_process.bin; scripts/install-deps.sh qgis installs it): provider test skipped")
        return SKIP
    shutil.rmtree(scratch, ignore_errors=True)
    os.makedirs(scratch)
    # A private profile (HOME) with the plugin folder on QGIS_PLUGINPATH; Debian's qgis_process
    # wrapper adds a GUI-only option through QGIS_OPTS, so the .bin is called with it cleared.
    env = dict(os.environ, HOME=scratch, QT_QPA_PLATFORM="offscreen", QGIS_PLUGINPATH=os.path.join(source, "qgis"),
               VANTAGE_BIN=cli, QGIS_OPTS="", XDG_RUNTIME_DIR=scratch)

    def qgis(*args):
        return subprocess.run([qgis_process, *args], env=env, capture_output=True, text=True, timeout=240)

    enabled = qgis("plugins", "enable", "vantage")
    if enabled.returncode != 0:
        print("cannot enable the plugin:", enabled.stdout, enabled.stderr)
        return 1
    mesh = os.path.join(source, "meshes", "city_small.obj")
    plan = os.path.join(source, "meshes", "city_small.waypoints.csv")
    # PLAN goes to --plan (every plan format, the waypoints CSV too), as the provider passes it.
    site = ["--mesh", mesh, "--plan", plan, "--resolution", "4", "--crs", "EPSG:32631", "--origin", "448000,5411000"]
    # The CLI's own run.
    direct = os.path.join(scratch, "cli")
    r = subprocess.run([cli, "audit", *site, "--out", direct, "-q"], capture_output=True, text=True)
    if r.returncode != 0:
        print("the CLI failed:", r.stderr)
        return 1
    # The same through the provider.
    via = os.path.join(scratch, "qgis")
    r = qgis("--json", "run", "vantage:audit", "--", f"MESH={mesh}", f"PLAN={plan}", "RESOLUTION=4", "CRS=EPSG:32631",
             "ORIGIN=448000,5411000", f"OUTPUT={via}")
    if r.returncode != 0:
        print("vantage:audit failed:", r.stdout, r.stderr)
        return 1
    ok = True
    a = strip_timing(json.load(open(os.path.join(direct, "coverage.json"))))
    b = strip_timing(json.load(open(os.path.join(via, "coverage.json"))))
    if a != b:
        print("coverage.json differs between the CLI and vantage:audit")
        ok = False
    results = json.loads(r.stdout).get("results", {})
    if results.get("GPKG") != os.path.join(via, "coverage.gpkg") or not os.path.isfile(results["GPKG"]):
        print("vantage:audit did not report coverage.gpkg:", results)
        ok = False
    # A bad mesh: the CLI's message is the algorithm's error.
    bad = os.path.join(scratch, "bad.obj")
    with open(bad, "w") as f:
        f.write("v 0 0 0\nv 1 0 0\nf 1 2 7\n")
    cli_err = subprocess.run([cli, "audit", "--mesh", bad, "--waypoints", plan, "--out", os.path.join(scratch, "bad_cli")],
                             capture_output=True, text=True)
    message = cli_err.stderr.strip().splitlines()[-1].replace("vantage: error: ", "")
    r = qgis("run", "vantage:audit", "--", f"MESH={bad}", f"PLAN={plan}", f"OUTPUT={os.path.join(scratch, 'bad_qgis')}")
    if cli_err.returncode == 0 or r.returncode == 0:
        print("the bad mesh did not fail:", cli_err.returncode, r.returncode)
        ok = False
    elif message not in r.stdout + r.stderr:
        print(f"the algorithm's error does not carry the CLI's message '{message}':", r.stdout, r.stderr)
        ok = False
    if ok:
        print("vantage:audit = the CLI's coverage.json; bad mesh error:", message)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
