"""Hashes of plans for fixed seeds: a check that a change leaves the planner's plans bit-identical.

    python benchmarks/plan_hashes.py [--instances 2] [--classes ...] [--threads 1 2]

Plans every example in examples/ and the first instances of a few suite classes
(hgaplan.scenes.SUITE_CLASSES) with seeds 1 and 2 at each thread count, and prints one line per
plan: the scene, seed, threads, success and a SHA-256 of the plan's configurations (their bytes,
float64, C order) and chain configurations. Run it before and after a change and diff the output.
A plan that ran out of its time limit may differ between runs (it depends on the machine's speed),
so such plans are marked "timed out" and their hash is not comparable.
"""

from __future__ import annotations

import argparse
import hashlib

import numpy as np

import hgaplan
from hgaplan.scenes import SUITE_CLASSES


def digest(plan) -> str:
    h = hashlib.sha256()
    for a in (plan.configurations, plan.chain_configurations):
        h.update(np.ascontiguousarray(a, dtype=np.float64).tobytes())
    return h.hexdigest()[:16]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--instances", type=int, default=2)
    parser.add_argument("--classes", nargs="+", default=["clutter-6", "clutter-16", "wall-contact", "s-bend",
                                                         "teeth-comb", "posts-100", "gap", "door"])
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--time-limit", type=float, default=60.0)
    args = parser.parse_args()
    scenes = [(name, hgaplan.load_scenario(hgaplan.example_path(name))) for name in hgaplan.examples()]
    for c in args.classes:
        for i in range(args.instances):
            scenes.append((f"{c}:{i}", hgaplan.load_scenario(SUITE_CLASSES[c](i))))
    for name, s in scenes:
        for seed in args.seeds:
            for threads in args.threads:
                p = hgaplan.plan(s, seed=seed, threads=threads, time_limit=args.time_limit)
                note = " timed out" if p.status == hgaplan.PlanStatus.time_limit else ""
                print(f"{name:<24} seed {seed} threads {threads} success {int(bool(p.success))} "
                      f"{digest(p)}{note}", flush=True)


if __name__ == "__main__":
    main()
