"""Refinement's budget against its gain (issue 21): per class, the chain's path as planned
(``refine=False``), then ``hgaplan.refine`` of it with several budgets (distance queries a link),
printing the median ratio of the refined total joint change to the chain's and the median share
of refinement in plan + refinement time. One run, one thread; the machines are shared and noisy,
so compare budgets within a run.

    .venv/bin/python benchmarks/bench_refine_budget.py --classes clutter-6,clutter-25,gap,horn --per-link 3000,2000,1000,500
"""

from __future__ import annotations

import argparse
import statistics
import time

import hgaplan
from hgaplan.scenes import SUITE_CLASSES


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--classes", default="clutter-6,clutter-25,gap,horn")
    parser.add_argument("--instances", type=int, default=10)
    parser.add_argument("--per-link", default="3000,2000,1000,500", help="budgets, distance queries a link")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    budgets = [int(b) for b in args.per_link.split(",")]
    for cls in args.classes.split(","):
        rows: dict[int, list[tuple[float, float]]] = {b: [] for b in budgets}
        for i in range(args.instances):
            doc = SUITE_CLASSES[cls](i)
            plan = hgaplan.plan(doc, seed=args.seed, refine=False, time_limit=10, threads=1)
            if not plan.success or len(plan.configurations) < 3:
                continue  # the planner refines only paths of three rows or more
            links = len(doc["robot"]["links"])
            for b in budgets:
                t0 = time.perf_counter()
                r = hgaplan.refine(doc, plan.configurations, seed=args.seed, max_queries=b * links)
                seconds = time.perf_counter() - t0
                rows[b].append((r.after["total_joint_change"] / r.before["total_joint_change"],
                                seconds / (plan.timings["total_seconds"] + seconds)))
        for b in budgets:
            v = rows[b]
            if not v:
                print(f"{cls}: no path of three rows or more to refine")
                break
            print(f"{cls}, {b} queries a link: L1 refined / chain median {statistics.median(a for a, _ in v):.3f}, "
                  f"refinement's share median {100 * statistics.median(s for _, s in v):.1f}% ({len(v)} instances)")


if __name__ == "__main__":
    main()
