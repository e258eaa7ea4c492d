"""The route walk (PlannerOptions::walk, off by default) against the defaults, paired (issue 23):
per class, each instance and seed planned with the walk on and off; how many runs the walk
planned, and on those runs the median ratio walk / chain of the refined total joint change and of
the plan time, with the quartiles. One thread; the machines are shared and noisy, so compare the
ratios within one run.

    .venv/bin/python benchmarks/bench_walk.py --classes clutter-6,clutter-10,clutter-16,gap --instances 10 --seeds 1,2
"""

from __future__ import annotations

import argparse
import os

import hgaplan
from hgaplan.experiments import quartiles
from hgaplan.scenes import SUITE_CLASSES


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--classes", default="clutter-6,clutter-10,clutter-16,gap")
    parser.add_argument("--instances", type=int, default=10)
    parser.add_argument("--seeds", default="1,2")
    parser.add_argument("--time-limit", type=float, default=10.0)
    args = parser.parse_args()
    seeds = [int(s) for s in args.seeds.split(",")]
    print(f"hgaplan {hgaplan.__version__}, {args.instances} instances x seeds {seeds}, {args.time_limit:g} s a plan, "
          f"one thread; load average {os.getloadavg()[0]:.1f}")
    print(f"{'class':<14} {'walked':>7} {'L1 walk/chain':>22} {'time walk/chain':>22} {'success walk, chain':>20}")
    for cls in args.classes.split(","):
        pairs = []
        for i in range(args.instances):
            scenario = hgaplan.load_scenario(SUITE_CLASSES[cls](i))
            for seed in seeds:
                on = hgaplan.plan(scenario, seed=seed, time_limit=args.time_limit, threads=1, walk=True)
                off = hgaplan.plan(scenario, seed=seed, time_limit=args.time_limit, threads=1, walk=False)
                pairs.append((on, off))
        walked = [(a, b) for a, b in pairs if a.success and b.success and a.method.startswith("walk")]
        l1 = [a.metrics["total_joint_change"] / b.metrics["total_joint_change"] for a, b in walked]
        time = [a.timings["total_seconds"] / b.timings["total_seconds"] for a, b in walked]

        def cell(values):
            if not values:
                return "-"
            q1, median, q3 = quartiles(values)
            return f"{median:.2f}x [{q1:.2f}-{q3:.2f}]"

        ok_on = sum(a.success for a, _ in pairs)
        ok_off = sum(b.success for _, b in pairs)
        print(f"{cls:<14} {len(walked):>3}/{len(pairs):<3} {cell(l1):>22} {cell(time):>22} "
              f"{ok_on:>9}, {ok_off}/{len(pairs)}", flush=True)


if __name__ == "__main__":
    main()
