"""Many goals in one workspace (issue 23): ``hgaplan.plan_many`` against one ``hgaplan.plan`` call
a goal, in one run, interleaved by repeats (the machines are shared and noisy: the ratio is the
figure). Each separate call loads the scenario from its document with the goal set, as a user
replanning for a new goal would; plan_many shares the checker and the decompositions. The plans
are checked to be the same.

    .venv/bin/python benchmarks/bench_plan_many.py --goals 100 --class clutter-6 --instance 2
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import numpy as np

import hgaplan
from hgaplan.scenes import SUITE_CLASSES


def goals_in_free_space(doc: dict, n: int, seed: int) -> list[list[float]]:
    """n goals drawn uniformly in the arm's reach, each one a scenario accepts (free, in the bounds)."""
    rng = np.random.default_rng(seed)
    s = hgaplan.load_scenario(doc)
    out = []
    while len(out) < n:
        g = np.asarray(s.base) + rng.uniform(-s.reach, s.reach, 2)
        try:
            hgaplan.load_scenario({**doc, "goal": g.tolist(), "goal_configuration": None} if "goal_configuration" in doc
                                  else {**doc, "goal": g.tolist()})
        except hgaplan.ScenarioError:
            continue
        out.append(g.tolist())
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--class", dest="cls", default="clutter-6")
    parser.add_argument("--instance", type=int, default=2)
    parser.add_argument("--goals", type=int, default=100)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--time-limit", type=float, default=10.0)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--threads", type=int, default=0, help="threads of both ways (0: all cores, the default)")
    args = parser.parse_args()
    doc = SUITE_CLASSES[args.cls](args.instance)
    doc.pop("goal_configuration", None)
    goals = goals_in_free_space(doc, args.goals, 7)
    options = {"seed": args.seed, "time_limit": args.time_limit, "threads": args.threads}
    many_t, separate_t = [], []
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        many = hgaplan.plan_many(json.dumps(doc), goals, **options)
        many_t.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        separate = [hgaplan.plan({**doc, "goal": g}, **options) for g in goals]
        separate_t.append(time.perf_counter() - t0)
        same = all(np.array_equal(a.configurations, b.configurations) for a, b in zip(many, separate))
        if not same:
            raise SystemExit("plan_many and separate calls gave different plans")
    ok = sum(p.success for p in many)
    methods = [p.method for p in many if p.success]
    print(f"{args.cls} instance {args.instance}, threads {args.threads or 'all'}: {args.goals} goals, {ok} planned "
          f"(direct {methods.count('direct')}, chain+direct {methods.count('chain+direct')}, "
          f"chain {methods.count('chain')}), the same plans both ways")
    print(f"plan_many: median {statistics.median(many_t):.3f} s ({1e3 * statistics.median(many_t) / args.goals:.2f} ms a goal)")
    print(f"separate:  median {statistics.median(separate_t):.3f} s ({1e3 * statistics.median(separate_t) / args.goals:.2f} ms a goal)")
    ratios = [s / m for s, m in zip(separate_t, many_t)]
    print(f"separate / plan_many: median {statistics.median(ratios):.2f}x (min {min(ratios):.2f}, max {max(ratios):.2f}) "
          f"over {args.repeats} interleaved repeats")


if __name__ == "__main__":
    main()
