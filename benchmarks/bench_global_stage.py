"""Time of hga's body-aware global stage on the general suite's scenes (a script, not a test):
prints figures, asserts nothing.

    python benchmarks/bench_global_stage.py [--classes clutter-6,clutter-10] [--instances 10] [--repeat 5]

The global stage is everything before the first GA run: the decomposition, the body route
(with and without the base joint's cut and the disc about the base), the IGs, and each IG's
body channel and backbone (``hgaplan._core.body_global_path``, what the planner runs). On a
short arm in clutter it is a large share of an easy plan. Per class: the median and the
slowest instance's median of --repeat runs, one thread.
"""

from __future__ import annotations

import argparse
import statistics
import time

import hgaplan
from hgaplan import _core
from hgaplan.experiments import load_average
from hgaplan.scenes import SUITE_CLASSES


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--classes", default=",".join(SUITE_CLASSES), help="comma-separated suite classes")
    parser.add_argument("--instances", type=int, default=10)
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    print(f"load average before: {load_average()}")
    print(f"{'class':<14} {'median ms':>10} {'slowest ms':>11}  slowest instance")
    for name in args.classes.split(","):
        per_instance = []
        for i in range(args.instances):
            scenario = hgaplan.load_scenario(SUITE_CLASSES[name](i))
            times = []
            for _ in range(args.repeat):
                t = time.perf_counter()
                _core.body_global_path(scenario)
                times.append(time.perf_counter() - t)
            per_instance.append((statistics.median(times), i))
        slowest = max(per_instance)
        print(f"{name:<14} {1e3 * statistics.median(t for t, _ in per_instance):>10.2f} {1e3 * slowest[0]:>11.2f}  {slowest[1]}")
    print(f"load average after: {load_average()}")


if __name__ == "__main__":
    main()
