"""Where a plan's time goes, per class of the general suite (issues 22 and 23: measure first).

For each class: the median plan time of the successful runs, each stage's median share of a plan
(direct connection, global stage, local stage (the GA chain, with the direct connections along it),
refinement, re-check), and how the paths were found. The machines are shared and noisy: the
shares within one run are what to compare. With ``--callgrind CLASS:INSTANCE`` one plan runs under
valgrind's callgrind instead, and the inclusive instruction counts of the planner's main functions
are printed (instructions, not seconds: the same on any load).

    .venv/bin/python benchmarks/bench_stages.py --instances 5 --classes clutter-6,clutter-10,gap
    .venv/bin/python benchmarks/bench_stages.py --callgrind clutter-6:2
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import tempfile

import hgaplan
from hgaplan.experiments import callgrind_inclusive, count_of
from hgaplan.scenes import SUITE_CLASSES

STAGES = ("direct_seconds", "global_seconds", "local_seconds", "refine_seconds", "verify_seconds")
# The functions whose inclusive instruction counts --callgrind prints, by what they stand for.
FUNCTIONS = {
    "plan": "hgaplan::Planner::plan(",
    "direct connections": "hgaplan::DirectConnector::connect(",
    "route walk": "hgaplan::walk_route(",
    "  route backbones": "hgaplan::route_backbones(",
    "  goal postures": "hgaplan::goal_postures_near(",
    "global stage: tip's route": "hgaplan::plan_tip_stage(",
    "global stage: body's guide": "hgaplan::add_body_guide(",
    "  decompositions": "hgaplan::decompose(hgaplan::Workspace const&)",
    "  body route search": "hgaplan::find_body_route(",
    "  backbones (taut paths)": "hgaplan::taut_path(",
    "forward chain": "hgaplan::ChainPlanner::forward(",
    "  GA evaluations": "hgaplan::GeneticSolver::evaluate(",
    "  backbone fits (the chain's and the walk's)": "hgaplan::fit_backbone(",
    "backward search": "hgaplan::ChainPlanner::meet(",
    "refinement": "hgaplan::refine_path(",
    "re-check": "hgaplan::measure_trajectory(",
    "motion checks (all)": "hgaplan::check_motion(",
    "configuration checks (all)": "hgaplan::CollisionChecker::collides_positions(",
}


def stages(classes: list[str], instances: int, seeds: list[int], limit: float) -> None:
    print(f"hgaplan {hgaplan.__version__}, {instances} instances x seeds {seeds}, {limit:g} s a plan, one thread; "
          f"load average {os.getloadavg()[0]:.1f}")
    head = f"{'class':<14} {'ok':>6} {'median s':>9} " + " ".join(f"{s.split('_')[0]:>8}" for s in STAGES) + \
        "   direct/walk/chain+direct/chain"
    print(head)
    for cls in classes:
        rows = []
        for i in range(instances):
            scenario = hgaplan.load_scenario(SUITE_CLASSES[cls](i))
            for seed in seeds:
                p = hgaplan.plan(scenario, seed=seed, time_limit=limit, threads=1)
                rows.append(p)
        ok = [p for p in rows if p.success]
        if not ok:
            print(f"{cls:<14} {0:>3}/{len(rows):<2}")
            continue
        total = [p.timings["total_seconds"] for p in ok]
        shares = [statistics.median(p.timings[s] / p.timings["total_seconds"] for p in ok) for s in STAGES]
        methods = [p.method for p in ok]
        print(f"{cls:<14} {len(ok):>3}/{len(rows):<2} {statistics.median(total):>9.4f} " +
              " ".join(f"{100 * s:>7.1f}%" for s in shares) +
              f"   {methods.count('direct')}/{sum(m.startswith('walk') for m in methods)}/"
              f"{methods.count('chain+direct')}/{methods.count('chain')}", flush=True)


def callgrind(target: str, seed: int) -> None:
    cls, instance = target.rsplit(":", 1)
    with tempfile.TemporaryDirectory() as tmp:
        doc = os.path.join(tmp, "scene.json")
        with open(doc, "w") as f:
            json.dump(SUITE_CLASSES[cls](int(instance)), f)
        code = f"import hgaplan; p = hgaplan.plan({doc!r}, seed={seed}, threads=1); print(p, p.method)"
        stdout, rows = callgrind_inclusive([sys.executable, "-c", code], "hgaplan::Planner::plan*")
        print(stdout.strip())
    counts = {name: count_of(rows, symbol) for name, symbol in FUNCTIONS.items()}
    total = counts.get("plan", 0)
    print(f"{cls} instance {instance}, seed {seed}: {total:,} instructions in Planner::plan")
    for name in FUNCTIONS:
        n = counts.get(name, 0)
        print(f"  {name:<30} {n:>15,} {100 * n / total if total else 0:6.1f}%")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--classes", default=",".join(SUITE_CLASSES))
    parser.add_argument("--instances", type=int, default=5)
    parser.add_argument("--seeds", default="1")
    parser.add_argument("--time-limit", type=float, default=10.0)
    parser.add_argument("--callgrind", metavar="CLASS:INSTANCE", default=None,
                        help="one plan under callgrind: instructions by function instead of seconds by stage")
    args = parser.parse_args()
    seeds = [int(s) for s in args.seeds.split(",")]
    if args.callgrind:
        callgrind(args.callgrind, seeds[0])
    else:
        stages([c.strip() for c in args.classes.split(",")], args.instances, seeds, args.time_limit)


if __name__ == "__main__":
    main()
