"""Two audits in two Python threads against one alone (issue 29): with the GIL released during
the trace, two single-threaded audits on 2 cores take about the time of one.

Run by hand or by `make bench-python` (not by ctest: a timing, not a test), from the repository root:
    PYTHONPATH=build/python /usr/bin/python3 tests/python/bench_threads.py [--repeats 5]
Prints each repeat's ratio (wall time of two together / one alone) and their median.
"""

import argparse
import statistics
import threading
import time
from pathlib import Path

import vantage

ROOT = Path(__file__).resolve().parents[2]


def one(site, plan):
    return vantage.audit(site, plan=plan, threads=1)


def timed(f):
    t = time.perf_counter()
    f()
    return time.perf_counter() - t


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--resolution", type=float, default=1.0, help="target spacing, m (1 m: ~160k samples)")
    args = ap.parse_args()
    site = vantage.load_site(mesh=ROOT / "meshes" / "city_small.obj", resolution=args.resolution)
    plan = vantage.load_plan(ROOT / "meshes" / "city_small.waypoints.csv", site)
    one(site, plan)  # warm up (page faults, TBB start)
    ratios = []
    for r in range(args.repeats):
        alone = timed(lambda: one(site, plan))

        def two():
            threads = [threading.Thread(target=one, args=(site, plan)) for _ in range(2)]
            for t in threads:
                t.start()
            for t in threads:
                t.join()

        together = timed(two)
        ratios.append(together / alone)
        print(f"repeat {r + 1}: one {alone:.3f} s, two in two threads {together:.3f} s, ratio {ratios[-1]:.2f}")
    print(f"median ratio {statistics.median(ratios):.2f} (1.0 = fully concurrent, 2.0 = serialised)")


if __name__ == "__main__":
    main()
