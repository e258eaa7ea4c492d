"""Stress scene: a 200-link arm among 500 obstacles, planned under a time limit; wall time and peak memory.

    python benchmarks/bench_stress.py [--time-limit S] [--threads N] [--links K] [--obstacles M]
                                      [--regenerate]

The default scene is tests/data/stress_200x500.json (made by this script with --regenerate from
hgaplan.scenes.random_scene, seed 1, obstacles of 0.8-2 % of the workspace side, the goal moved
to a free point 3 units from the base). Each plan runs in a fresh subprocess so that its peak
resident memory (getrusage ru_maxrss) is its own. It must either plan or fail with a
"time limit" reason, finishing within the limit plus a small overhead.
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import time
from pathlib import Path

SCENE = Path(__file__).resolve().parents[1] / "tests" / "data" / "stress_200x500.json"

# Run in the child: plan, then report what it did and the child's own peak memory.
CHILD = r"""
import json, sys, time
import hgaplan
from hgaplan.experiments import peak_rss_mb
doc = json.load(open(sys.argv[1]))
options = json.loads(sys.argv[2])
t = time.perf_counter()
plan = hgaplan.plan(doc, **options)
wall = time.perf_counter() - t
print(json.dumps({"wall": wall, "success": plan.success, "reason": plan.reason,
                  "goals": len(plan.intermediate_goals), "reached": sum(g["reached"] for g in plan.per_goal),
                  "timings": plan.timings, "peak_rss_mb": peak_rss_mb()}))
"""


def generate(links: int, obstacles: int, seed: int = 1) -> dict:
    import hgaplan
    from hgaplan.scenes import random_scene

    doc = random_scene(seed, links, obstacles, radius=(0.008, 0.02))
    for k in range(72):  # the first free point on a circle of radius 3 around the base
        a = 2 * math.pi * k / 72
        doc["goal"] = [3 * math.cos(a), 3 * math.sin(a)]
        try:
            hgaplan.load_scenario(doc)
            break
        except hgaplan.ScenarioError:
            continue
    doc["name"] = f"stress-{links}x{len(doc['obstacles'])}"
    return doc


def run(scene: Path, options: dict, timeout: float) -> dict:
    """Plans `scene` in a subprocess; the child's report plus the parent-side wall time."""
    start = time.perf_counter()
    proc = subprocess.run(
        [sys.executable, "-c", CHILD, str(scene), json.dumps(options)],
        capture_output=True,
        text=True,
        timeout=timeout,
        check=False,
    )
    if proc.returncode != 0:
        raise RuntimeError(f"the plan's process failed with exit {proc.returncode}:\n{proc.stderr}")
    report = json.loads(proc.stdout.strip().splitlines()[-1])
    report["process_wall"] = time.perf_counter() - start
    return report


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--time-limit", type=float, default=10.0)
    parser.add_argument("--threads", type=int, default=0)
    parser.add_argument("--links", type=int, default=200)
    parser.add_argument("--obstacles", type=int, default=500)
    parser.add_argument("--regenerate", action="store_true", help=f"rewrite {SCENE.name} first")
    args = parser.parse_args()
    scene = SCENE
    if args.regenerate or (args.links, args.obstacles) != (200, 500):
        doc = generate(args.links, args.obstacles)
        if (args.links, args.obstacles) == (200, 500):
            SCENE.write_text(json.dumps(doc) + "\n")
        else:
            scene = Path(f"/tmp/stress_{args.links}x{args.obstacles}.json")
            scene.write_text(json.dumps(doc))
    r = run(scene, {"time_limit": args.time_limit, "threads": args.threads}, timeout=args.time_limit + 120)
    t = r["timings"]
    print(f"{scene.name}: {'success' if r['success'] else 'FAILED: ' + r['reason']}")
    print(
        f"  IGs {r['reached']} of {r['goals']} reached; plan {r['wall']:.2f} s (limit {args.time_limit} s; "
        f"global {t['global_seconds']:.2f}, GA {t['local_seconds']:.2f}, re-check {t['verify_seconds']:.2f}); "
        f"process {r['process_wall']:.2f} s; peak RSS {r['peak_rss_mb']:.0f} MiB"
    )


if __name__ == "__main__":
    main()
