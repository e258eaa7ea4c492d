"""Timed trajectories of plans (a script, not a test): prints figures, asserts nothing.

    python benchmarks/bench_timing.py [--classes clutter-6,s-bend] [--instances 3] [--max-velocity 1]
                                      [--max-acceleration 2] [--sample-period 0.01]

For each built-in example and each instance of the chosen suite classes: plan it (defaults,
seed 1, one thread, 10 s limit), then time two paths by hgaplan.timing.retime: the plan's own
configurations ("plan", many short motions, one per IG) and the same path with vertices removed
where one certified straight motion joins them ("shortcut", a few long motions, as a refined
path has). Per path: the duration, the samples, the corners blended without stopping, those
whose blend had to be tightened (the fallback), the stops (at reversals, by design, and where
a tightened blend still failed: the fallback's last resort), and the seconds retime took (toppra
already imported). Then, per kind of path, the totals.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

import hgaplan
from hgaplan import _core
from hgaplan.experiments import load_average
from hgaplan.scenes import SUITE_CLASSES
from hgaplan.timing import retime


def shortcut(scenario, q: np.ndarray) -> np.ndarray:
    """Greedy vertex removal: from each kept configuration, jump to the farthest one that a single
    certified straight motion reaches."""
    kept, i = [0], 0
    while i < len(q) - 1:
        j = len(q) - 1
        while j > i + 1 and _core.check_motion(scenario, q[i], q[j])["status"] != "free":
            j -= 1
        kept.append(j)
        i = j
    return q[kept]


def scenes(classes: list, instances: int):
    for name in hgaplan.examples():
        yield name, hgaplan.load_scenario(hgaplan.example_path(name))
    for c in classes:
        for i in range(instances):
            yield f"{c}/{i}", hgaplan.load_scenario(SUITE_CLASSES[c](i))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--classes", default="clutter-6,clutter-10,wrap-around,s-bend,horn,gap",
                        help="comma-separated suite classes ('' for the examples only)")
    parser.add_argument("--instances", type=int, default=3)
    parser.add_argument("--max-velocity", type=float, default=1.0, help="rad/s, every joint")
    parser.add_argument("--max-acceleration", type=float, default=2.0, help="rad/s^2, every joint")
    parser.add_argument("--sample-period", type=float, default=0.01, help="seconds")
    args = parser.parse_args()
    import toppra  # noqa: F401  (imported once before any timing is measured)

    print(f"load average before: {load_average()}")
    print(f"limits: {args.max_velocity:g} rad/s, {args.max_acceleration:g} rad/s^2 per joint; "
          f"sample period {args.sample_period:g} s")
    print(f"{'scene':<16} {'path':<9} {'wayp.':>6} {'seconds':>8} {'samples':>8} {'corners':>8} {'blended':>8} "
          f"{'tightened':>9} {'stops':>6} {'revers.':>7} {'retime ms':>10}")
    totals: dict = {}
    classes = [c for c in args.classes.split(",") if c]
    for name, s in scenes(classes, args.instances):
        plan = hgaplan.plan(s, seed=1, threads=1, time_limit=10)
        if not plan.success:
            print(f"{name:<16} (plan failed: {plan.status.name}; not timed)")
            continue
        q = np.asarray(plan.configurations)
        for kind, path in (("plan", q), ("shortcut", shortcut(s, q))):
            t = time.perf_counter()
            timed = retime(s, path, args.max_velocity, args.max_acceleration, args.sample_period)
            ms = 1e3 * (time.perf_counter() - t)
            print(f"{name:<16} {kind:<9} {len(path):>6} {timed.duration:>8.2f} {timed.samples:>8} {timed.corners:>8} "
                  f"{timed.blended:>8} {timed.tightened:>9} {len(timed.stops):>6} {timed.reversals:>7} {ms:>10.0f}")
            total = totals.setdefault(kind, {"paths": 0, "corners": 0, "tightened": 0, "stops": 0, "reversals": 0,
                                             "ms": [], "seconds": [], "samples": [], "with_fallback": 0})
            total["paths"] += 1
            total["corners"] += timed.corners
            total["tightened"] += timed.tightened
            total["stops"] += len(timed.stops)
            total["reversals"] += timed.reversals
            total["with_fallback"] += bool(timed.tightened)
            total["ms"].append(ms)
            total["seconds"].append(timed.duration)
            total["samples"].append(timed.samples)
    for kind, t in totals.items():
        print(f"{kind}: {t['paths']} paths, {t['corners']} corners, {t['tightened']} tightened, {t['stops']} stops "
              f"({t['reversals']} at reversals); {t['with_fallback']} paths needed the fallback; median duration "
              f"{statistics.median(t['seconds']):.2f} s, median samples {statistics.median(t['samples']):.0f}; retime "
              f"median {statistics.median(t['ms']):.0f} ms, slowest {max(t['ms']):.0f} ms")
    print(f"load average after: {load_average()}")


if __name__ == "__main__":
    main()
