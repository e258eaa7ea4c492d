"""Benchmark of the local motion planner (a script, not a test): prints figures, asserts nothing.

    python benchmarks/bench_planner.py [--seeds 5] [--examples three_obstacles,two_obstacles] [--quick]

1. hga (the defaults, and the paper's Step 0) versus conventional on the example scenes,
   single-threaded, backtracking off: plan time, generations per IG (also without IG_1),
   evaluations per second, success (also with the default backtracking); medians over seeds,
   the worst seed's generations per IG and time, and the conventional/hga ratios of the medians.
2. Threads 1 versus 2 at population 400: evaluations per second of the same plan (the results
   are bit-identical, so the work is the same), median over seeds, and the ratio.
3. The paper's first example (6 links, 3 obstacles) with about 30 IGs, single-threaded.

Targets from the issue: hga >= 5x fewer generations per IG than conventional; >= 1.6x from 1
to 2 threads at population 400; the 30-IG 6-link plan under 50 ms single-threaded.
"""

from __future__ import annotations

import argparse
import os
import sys

import numpy as np

import hgaplan
from hgaplan.experiments import load_average, median, run_plan


def run(scenario, **options):
    """One plan in this process; its time and the generations per IG."""
    result = run_plan(scenario, options)
    if result.document is None:
        raise RuntimeError(result.error)
    doc = result.document
    gens = np.array([g["generations"] for g in doc["per_goal"]], dtype=float)
    reached = np.array([g["reached"] for g in doc["per_goal"]], dtype=bool)
    return {
        "success": doc["success"],
        "seconds": result.wall_seconds,
        "igs": len(doc["intermediate_goals"]),
        "gens_per_ig": float(gens.mean()) if len(gens) else float("nan"),
        "gens_per_ig_after_first": float(gens[1:].mean()) if len(gens) > 1 else float("nan"),
        "median_gens_per_ig": float(np.median(gens)) if len(gens) else float("nan"),
        # As the paper's Figure 13: IGs that were not reached left out.
        "gens_per_reached_ig": float(gens[reached].mean()) if reached.any() else float("nan"),
        "evals_per_second": doc["metrics"]["evaluations_per_second"],
        "average_variation": doc["metrics"]["average_variation"],
        "total_joint_change": doc["metrics"]["total_joint_change"],
    }


# The configurations compared. Generations per IG are compared with backtracking off, so that
# they count one GA run per IG; success is shown with the defaults (backtracking on) as well. The
# GA is what is measured here, so every variant plans the whole chain (no direct connection that
# skips IGs) and keeps it as planned (no refinement): docs/general_suite.md measures those.
VARIANTS = {
    "hga": dict(mode="hga", direct=False, refine=False),
    "hga-paper": dict(mode="hga", seed_from_start=False, shift_inherited=False, body_guidance=False,
                      goal_postures=0, stall_window=0, direct=False, refine=False),  # the paper's Step 0
    "conventional": dict(mode="conventional", direct=False, refine=False),
}


def modes(examples, seeds):
    print("1. hga versus conventional (threads 1, medians over seeds %d..%d)" % (seeds[0], seeds[-1]))
    print("   hga = the defaults (IG_1 seeded from the start, inherited copies moved to the new IG);")
    print("   hga-paper = the paper's Step 0 (IG_1 random, inherited copies as they are, no body guidance). backtracks=0 here.")
    header = (f"{'scene':<16} {'mode':<13} {'ok':>5} {'IGs':>4} {'time ms':>8} {'gen/IG':>7} {'gen/IG>1':>9} "
              f"{'median':>7} {'reached':>8} {'evals/s':>9} {'link var':>9} {'ok+bt':>6}   "
              f"{'worst seed: gen/IG':>18} {'time ms':>8}")
    print(header)
    ratios = []
    for name in examples:
        s = hgaplan.load_scenario(hgaplan.example_path(name))
        summary = {}
        for mode, variant in VARIANTS.items():
            rows = [run(s, seed=seed, threads=1, **{"backtracks": 0, "goal_postures": 0, **variant}) for seed in seeds]
            m = {key: median([r[key] for r in rows]) for key in rows[0] if key != "success"}
            ok = sum(r["success"] for r in rows)
            # The same with the default backtracking budget: success only.
            ok_bt = sum(run(s, seed=seed, threads=1, **variant)["success"] for seed in seeds)
            summary[mode] = m
            # The spread: the seed with the most generations per IG, and its plan time.
            worst = max(range(len(rows)), key=lambda i: (rows[i]["gens_per_ig"], rows[i]["seconds"]))
            print(f"{name:<16} {mode:<13} {ok:>2}/{len(rows):<2} {m['igs']:>4.0f} {m['seconds'] * 1e3:>8.1f} "
                  f"{m['gens_per_ig']:>7.2f} {m['gens_per_ig_after_first']:>9.2f} {m['median_gens_per_ig']:>7.1f} "
                  f"{m['gens_per_reached_ig']:>8.2f} {m['evals_per_second']:>9.3g} {m['average_variation']:>9.4f} "
                  f"{ok_bt:>3}/{len(rows)}   {'seed ' + str(seeds[worst]) + ': ':>10}{rows[worst]['gens_per_ig']:>8.2f} "
                  f"{rows[worst]['seconds'] * 1e3:>8.1f}")
        ratios.append((name, summary))
    print()
    print("   columns: time ms to gen/IG>1 and link var are medians over the seeds of each plan's value;")
    print("   gen/IG is a plan's mean over all its IGs (an unreached IG counts max_generations), gen/IG>1 the")
    print("   same without IG_1, median the plan's median over IGs, reached its mean over reached IGs (Figure 13);")
    print("   ok+bt: success with the default backtracks (8); worst seed: the seed whose plan has the most")
    print("   generations per IG, with that plan's gen/IG and time")
    for name, summary in ratios:
        conventional = summary["conventional"]
        for mode in ("hga", "hga-paper"):
            m = summary[mode]
            r_all = conventional["gens_per_ig"] / max(m["gens_per_ig"], 1e-9)
            r_after = conventional["gens_per_ig_after_first"] / max(m["gens_per_ig_after_first"], 1e-9)
            shown = lambda r: "inf" if r > 1e6 else f"{r:.2f}x"  # noqa: E731 (0 generations: no ratio)
            print(f"   {name:<16} conventional/{mode:<9} generations per IG: {shown(r_all)} "
                  f"(after IG_1: {shown(r_after)})   target >= 5x: {'met' if r_all >= 5 else 'NOT met'}")
    print()


def threads(example, seeds, population):
    load = load_average()[0]
    print(f"2. threads 1 versus 2 at population {population} ({example}, conventional GA, medians over seeds; "
          f"{os.cpu_count()} cores, load average {load:.1f}: a loaded machine cannot show the scaling)")
    # The conventional GA runs generations at every IG. The hga with its defaults reaches most
    # IGs with the first tier of its initial population (two evaluations), which leaves the
    # threads nothing to share and measures their start-up instead.
    s = hgaplan.load_scenario(hgaplan.example_path(example))
    rates = {}
    for t in (1, 2):
        rows = [run(s, seed=seed, threads=t, population=population, mode="conventional") for seed in seeds]
        rates[t] = median([r["evals_per_second"] for r in rows])
        print(f"   threads {t}: {rates[t]:.3g} evaluations/s, plan {median([r['seconds'] for r in rows]) * 1e3:.0f} ms")
    ratio = rates[2] / rates[1]
    print(f"   scaling 1 -> 2 threads: {ratio:.2f}x   target >= 1.6x: {'met' if ratio >= 1.6 else 'NOT met'}")
    print()


def thirty_igs(seeds):
    print("3. 6 links, 3 obstacles, about 30 IGs, threads 1")
    s = hgaplan.load_scenario(hgaplan.example_path("three_obstacles"))
    default = run(s, seed=seeds[0], threads=1)
    # The spacing that gives about 30 IGs on this route.
    route = hgaplan.plan_global_path(s, None, None).route
    spacing = route.length / 30.0
    rows = [run(s, seed=seed, threads=1, ig_spacing=spacing) for seed in seeds]
    t = median([r["seconds"] for r in rows])
    print(f"   default spacing: {default['igs']} IGs, {default['seconds'] * 1e3:.1f} ms")
    print(f"   spacing {spacing:.3f}: {rows[0]['igs']} IGs, median {t * 1e3:.1f} ms over {len(rows)} seeds, "
          f"{sum(r['success'] for r in rows)}/{len(rows)} succeeded   target < 50 ms: {'met' if t < 0.05 else 'NOT met'}")
    for check in ("configuration",):
        rows = [run(s, seed=seed, threads=1, ig_spacing=spacing, collision_check=check) for seed in seeds]
        t = median([r["seconds"] for r in rows])
        print(f"   (collision_check={check}, the paper's: median {t * 1e3:.1f} ms, "
              f"{sum(r['success'] for r in rows)}/{len(rows)} succeeded with motions re-checked)")
    print()


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--examples", default="three_obstacles,two_obstacles,three_link_40,u_obstacle")
    parser.add_argument("--quick", action="store_true", help="3 seeds, two scenes")
    args = parser.parse_args(argv)
    seeds = list(range(1, (3 if args.quick else args.seeds) + 1))
    examples = args.examples.split(",")
    if args.quick:
        examples = examples[:2]
    print(f"hgaplan {hgaplan.__version__}, Python {sys.version.split()[0]}\n")
    modes(examples, seeds)
    threads("two_obstacles", seeds, 400)
    thirty_igs(seeds)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
