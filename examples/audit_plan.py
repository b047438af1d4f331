#!/usr/bin/env python3
"""Audit a QGroundControl plan over a mesh from Python (docs/python.md).

    PYTHONPATH=build/python /usr/bin/python3 examples/audit_plan.py [--mesh M --plan P --crs C --origin E,N] [--out DIR]

Without --plan it first writes the sample city's waypoints as a QGC .plan (lat/lon in UTM 33N,
the mesh's (0, 0) placed at E 500000, N 5000000) and reads that back, the way a plan made in QGC
over a georeferenced mesh arrives. Prints the audit's figures, writes the CLI's files into --out
and, when matplotlib is installed, a plot of the per-sample camera counts (counts.png).
"""

import argparse
import tempfile
from pathlib import Path

import numpy as np

import vantage

ROOT = Path(__file__).resolve().parents[1]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mesh", default=ROOT / "meshes" / "city_small.obj")
    ap.add_argument("--plan", help="a flight plan (.plan, .waypoints, .kml, .kmz, Litchi .csv)")
    ap.add_argument("--crs", default="EPSG:32633")
    ap.add_argument("--origin", default="500000,5000000", help="where the mesh's (0,0) lies in --crs: E,N")
    ap.add_argument("--resolution", type=float, default=2.0)
    ap.add_argument("--out", default="audit_plan_out")
    args = ap.parse_args()

    origin = [float(v) for v in args.origin.split(",")]
    site = vantage.load_site(mesh=args.mesh, crs=args.crs, origin=origin, resolution=args.resolution)
    print(site, "bounds", site.bounds.tolist())

    plan_path = args.plan
    if plan_path is None:
        csv = vantage.load_plan(ROOT / "meshes" / "city_small.waypoints.csv", site)
        plan_path = Path(tempfile.mkdtemp()) / "city_small.plan"
        vantage.write_plan(csv, plan_path)  # QGC .plan from the extension
    plan = vantage.load_plan(plan_path, site)
    print(plan, "altitudes:", sorted(set(plan.altitude_references)))

    audit = vantage.audit(site, plan=plan, max_seconds=120)
    print(f"coverage {100 * audit.coverage:.2f} % ({audit.covered_area_m2:.0f} of {audit.target_area_m2:.0f} m2), "
          f"{len(audit.cameras)} cameras ({audit.camera_model}), best GSD median {audit.gsd_median_cm:.2f} cm")
    if audit.holes:
        h = audit.holes[0]
        print(f"largest hole {h['area_m2']:.0f} m2 at ({h['centroid'][0]:.1f}, {h['centroid'][1]:.1f})")
    unsafe = [leg for leg in audit.legs if leg["unsafe"]]
    print(f"legs: {len(audit.legs)}, {len(unsafe)} unsafe")

    out = Path(args.out)
    audit.write(out)
    print(f"wrote {out}/coverage.json, coverage.png, coverage.tif, holes.geojson, report.html")

    s = audit.samples
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: no counts.png (pip install matplotlib, or apt-get install python3-matplotlib)")
        return
    fig, ax = plt.subplots(figsize=(7, 6))
    sc = ax.scatter(s["x"], s["y"], c=np.minimum(s["count"], 10), s=2, cmap="viridis", marker="s")
    ax.plot(audit.cameras[:, 0], audit.cameras[:, 1], "r.-", lw=0.8)
    ax.set_aspect("equal")
    ax.set_title(f"cameras seeing each sample: coverage {100 * audit.coverage:.1f} %")
    fig.colorbar(sc, label="cameras (10 = 10 or more)")
    fig.savefig(out / "counts.png", dpi=120)
    print(f"wrote {out}/counts.png")


if __name__ == "__main__":
    main()
