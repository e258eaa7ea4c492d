"""The base joint's limits on the general suite's wrap-around scenes (a script, not a test):
prints figures, asserts nothing.

    python benchmarks/bench_base_limits.py [--instances 1,8] [--seeds 1,2,3] [--time-limit 10]

Each instance is planned three ways: with its own limits ([-pi, pi] for every joint) and the
planner option base_cut off, so that the body route ignores the base joint's range; with its own
limits and the defaults (the route keeps off the base joint's cut where it can); and with the
base joint allowed [-2 pi, 2 pi], the cut off, the other joints as they were. Instances 1 and 8
are those that failed at every seed before base_cut: their shortest route sweeps the tip round
the base across -x, the angle the base link cannot turn through.
"""

from __future__ import annotations

import argparse
import math
import time

import hgaplan
from hgaplan.experiments import load_average, median
from hgaplan.scenes import SUITE_CLASSES


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--instances", default="1,8", help="wrap-around instances (the suite's failing ones)")
    parser.add_argument("--seeds", default="1,2,3")
    parser.add_argument("--time-limit", type=float, default=10.0)
    args = parser.parse_args()
    instances = [int(i) for i in args.instances.split(",")]
    seeds = [int(s) for s in args.seeds.split(",")]
    print(f"load average before: {load_average()}")
    print(f"{'instance':<20} {'base limits':<18} {'planned':>8} {'median s':>9}   failures: status, and how the search from the goal ended")
    for i in instances:
        doc = SUITE_CLASSES["wrap-around"](i)
        k = len(doc["robot"]["links"])
        wide = [[-2 * math.pi, 2 * math.pi]] + [[-math.pi, math.pi]] * (k - 1)
        for label, limits, cut in (("[-pi, pi], no cut", None, False), ("[-pi, pi]", None, True),
                                   ("[-2pi, 2pi]", wide, False)):
            setting = {**doc, "robot": {**doc["robot"], **({"joint_limits": limits} if limits else {})},
                       "planner": {**doc.get("planner", {}), "base_cut": cut}}
            scenario = hgaplan.load_scenario(setting)
            times, reasons = [], []
            for seed in seeds:
                t = time.perf_counter()
                plan = hgaplan.plan(scenario, seed=seed, time_limit=args.time_limit, threads=1)
                if plan.success:
                    times.append(time.perf_counter() - t)
                else:
                    reasons.append(f"seed {seed}: {plan.status.name}, " + plan.reason.split("; ")[-1][:110])
            shown = f"{median(times):.3f}" if times else "-"
            print(f"{doc['name']:<20} {label:<18} {len(times):>3} of {len(seeds)} {shown:>9}   {'; '.join(reasons)}")
    print(f"load average after: {load_average()}")


if __name__ == "__main__":
    main()
