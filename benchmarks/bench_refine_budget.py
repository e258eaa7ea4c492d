"""Refinement's budget and cost against its gain (issue 21): per class, the chain's path as planned
(``refine=False``), then ``hgaplan.refine`` of it with several budgets (distance queries a link),
printing the median ratio of the refined total joint change to the chain's, the median queries
spent and the median share of refinement in plan + refinement time. One run, one thread; the
machines are shared and noisy, so compare budgets within a run.

The chain does not depend on the refinement, so two builds refine the same paths: ``--save`` keeps
each refined path's total joint change and queries, and ``--compare`` (on another build) prints
the paired ratios per class. ``--callgrind`` counts the instructions of the refinements of each
class instead of timing them (the same on any load).

    .venv/bin/python benchmarks/bench_refine_budget.py --classes clutter-6,clutter-25,gap,horn --per-link 3000,2000,1000,500
    .venv/bin/python benchmarks/bench_refine_budget.py --per-link 3000 --save before.json   # then, on the new build:
    .venv/bin/python benchmarks/bench_refine_budget.py --per-link 3000 --compare before.json --callgrind
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import sys
import tempfile
import time

import hgaplan
from hgaplan.experiments import callgrind_inclusive, count_of
from hgaplan.scenes import SUITE_CLASSES


def chains(cls: str, instances: int, seed: int) -> list[tuple[int, dict, list, float]]:
    """The chain's paths of three rows or more (the planner refines only those): instance, scene, rows, plan seconds."""
    out = []
    for i in range(instances):
        doc = SUITE_CLASSES[cls](i)
        plan = hgaplan.plan(doc, seed=seed, refine=False, time_limit=10, threads=1)
        if plan.success and len(plan.configurations) >= 3:
            out.append((i, doc, plan.configurations.tolist(), plan.timings["total_seconds"]))
    return out


def refine_chains(paths: list, seed: int, budgets: list[int]) -> dict[int, list[dict]]:
    rows: dict[int, list[dict]] = {b: [] for b in budgets}
    for i, doc, configurations, plan_seconds in paths:
        links = len(doc["robot"]["links"])
        for b in budgets:
            t0 = time.perf_counter()
            r = hgaplan.refine(doc, configurations, seed=seed, max_queries=b * links)
            seconds = time.perf_counter() - t0
            rows[b].append({"instance": i, "l1": r.after["total_joint_change"],
                            "ratio": r.after["total_joint_change"] / r.before["total_joint_change"],
                            "queries": r.queries, "share": seconds / (plan_seconds + seconds)})
    return rows


def callgrind_instructions(paths: list, args: argparse.Namespace) -> int:
    """Instructions spent in PathRefiner::refine over these refinements (refined again under callgrind)."""
    with tempfile.TemporaryDirectory() as tmp:
        given = os.path.join(tmp, "paths.json")
        with open(given, "w") as f:
            json.dump(paths, f)
        _, rows = callgrind_inclusive([sys.executable, __file__, "--refine-only", given, "--seed", str(args.seed),
                                       "--per-link", args.per_link], "hgaplan::PathRefiner::refine*")
    return count_of(rows, "hgaplan::PathRefiner::refine(")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--classes", default="clutter-6,clutter-25,gap,horn")
    parser.add_argument("--instances", type=int, default=10)
    parser.add_argument("--per-link", default="3000,2000,1000,500", help="budgets, distance queries a link")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--save", metavar="FILE", help="keep each refined path's L1 and queries in FILE (JSON)")
    parser.add_argument("--compare", metavar="FILE", help="paired ratios against a --save of another build")
    parser.add_argument("--callgrind", action="store_true", help="also count the refinements' instructions per class")
    parser.add_argument("--refine-only", metavar="FILE", help=argparse.SUPPRESS)  # --callgrind's child
    args = parser.parse_args()
    budgets = [int(b) for b in args.per_link.split(",")]
    if args.refine_only:
        refine_chains(json.load(open(args.refine_only)), args.seed, budgets)
        return
    saved = json.load(open(args.compare)) if args.compare else {}
    keep: dict = {}
    for cls in args.classes.split(","):
        paths = chains(cls, args.instances, args.seed)
        rows = refine_chains(paths, args.seed, budgets)
        for b in budgets:
            v = rows[b]
            if not v:
                print(f"{cls}: no path of three rows or more to refine")
                break
            keep[f"{cls}/{b}"] = v
            line = (f"{cls}, {b} queries a link: L1 refined / chain median {statistics.median(r['ratio'] for r in v):.3f}, "
                    f"queries median {statistics.median(r['queries'] for r in v):.0f}, "
                    f"refinement's share median {100 * statistics.median(r['share'] for r in v):.1f}% ({len(v)} instances)")
            old = {r["instance"]: r for r in saved.get(f"{cls}/{b}", [])}
            pairs = [(r, old[r["instance"]]) for r in v if r["instance"] in old]
            if pairs:
                l1 = [r["l1"] / o["l1"] for r, o in pairs]
                q = [r["queries"] / max(o["queries"], 1) for r, o in pairs]
                line += (f"; against {args.compare}: L1 geomean {math.exp(statistics.mean(map(math.log, l1))):.3f} "
                         f"[{min(l1):.3f}-{max(l1):.3f}], queries median {statistics.median(q):.3f}")
            print(line, flush=True)
        if args.callgrind:
            n = callgrind_instructions(paths, args)
            keep[f"{cls}/instructions"] = n
            before = saved.get(f"{cls}/instructions")
            print(f"{cls}: {n:,} instructions in refinement (budgets {args.per_link})" +
                  (f", {n / before:.3f}x {args.compare}'s" if before else ""), flush=True)
    if args.save:
        with open(args.save, "w") as f:
            json.dump(keep, f)


if __name__ == "__main__":
    main()
