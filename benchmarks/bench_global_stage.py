"""Time of hga's body-aware global stage on the general suite's scenes (a script, not a test):
prints figures, asserts nothing.

    python benchmarks/bench_global_stage.py [--classes clutter-6,clutter-10] [--instances 10] [--repeat 5]
    python benchmarks/bench_global_stage.py --callgrind --classes clutter-6,horn [--instances 10]

The global stage is everything before the first GA run: the decomposition, the body route
(with and without the base joint's cut and the disc about the base), the IGs, and each IG's
body channel and backbone (``hgaplan._core.body_global_path``, what the planner runs). On a
short arm in clutter it is a large share of an easy plan. Per class: the median and the
slowest instance's median of --repeat runs, one thread, and how the route was found on each
instance: C with the base joint's cut, S without it where the cut's searches were skipped (the
route found without it keeps clear of it, issue 23), b a body route without the cut, - the
tip's route.

With ``--callgrind`` each class's --instances global stages run once under valgrind's callgrind
instead, and the instructions they took are printed, in all and in their main parts (inclusive
counts, summed over the instances): the same on any load, what to compare between two builds
(run it with PYTHONPATH set to another build's install, e.g. main's, for the other).
"""

from __future__ import annotations

import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

# The global stage's parts whose inclusive instruction counts --callgrind prints.
PARTS = {
    "decompositions": "hgaplan::decompose(hgaplan::Workspace const&)",
    "body route searches": "hgaplan::find_body_route(hgaplan::Decomposition const&, hgaplan::Decomposition const&,",
    "optimal crossings": "hgaplan::detail::optimal_crossings(",
    "locate": "hgaplan::Decomposition::locate(",
    "malloc": "malloc",
    "free": "free",
}


def how(info: dict) -> str:
    if info.get("cut_skipped"):
        return "S"
    return "C" if info["cut"] else ("b" if info["body_route"] else "-")


def timed(classes: list[str], instances: int, repeat: int) -> None:
    import hgaplan
    from hgaplan import _core
    from hgaplan.experiments import load_average
    from hgaplan.scenes import SUITE_CLASSES

    print(f"load average before: {load_average()}")
    print(f"{'class':<14} {'median ms':>10} {'slowest ms':>11}  slowest instance  route per instance")
    for name in classes:
        per_instance, routes = [], ""
        for i in range(instances):
            scenario = hgaplan.load_scenario(SUITE_CLASSES[name](i))
            times = []
            for _ in range(repeat):
                t = time.perf_counter()
                _, info = _core.body_global_path(scenario)
                times.append(time.perf_counter() - t)
            per_instance.append((statistics.median(times), i))
            routes += how(info)
        slowest = max(per_instance)
        print(f"{name:<14} {1e3 * statistics.median(t for t, _ in per_instance):>10.2f} {1e3 * slowest[0]:>11.2f}  "
              f"{slowest[1]:>16}  {routes}")
    print(f"load average after: {load_average()}")


CHILD = """
import sys, hgaplan
from hgaplan import _core
from hgaplan.scenes import SUITE_CLASSES
cls, n = sys.argv[1], int(sys.argv[2])
routes = ""
for i in range(n):
    _, info = _core.body_global_path(hgaplan.load_scenario(SUITE_CLASSES[cls](i)))
    routes += "S" if info.get("cut_skipped") else ("C" if info["cut"] else ("b" if info["body_route"] else "-"))
print(routes)
"""


def callgrind(classes: list[str], instances: int) -> None:
    import hgaplan

    python = sys.executable
    print(f"instructions of {instances} global stages a class (hgaplan::plan_global_stage, inclusive), "
          f"hgaplan from {os.path.dirname(hgaplan.__file__)}")
    print(f"{'class':<14} {'total':>14} " + " ".join(f"{p:>20}" for p in PARTS) + "  routes")
    for name in classes:
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "callgrind.out")
            run = subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}",
                                  "--toggle-collect=hgaplan::plan_global_stage*", python, "-c", CHILD, name,
                                  str(instances)], capture_output=True, text=True)
            if run.returncode != 0:
                sys.exit(f"valgrind failed: {run.stderr[-2000:]}")
            listing = subprocess.run(["callgrind_annotate", "--inclusive=yes", out], capture_output=True,
                                     text=True).stdout
        total, counts = 0, {}
        for line in listing.splitlines():
            m = re.match(r"\s*([\d,]+)\s+\(\s*[\d.]+%\)\s+(\S*?):(.*?) \[", line)
            if not m:
                continue
            n = int(m.group(1).replace(",", ""))
            if m.group(3).startswith("hgaplan::plan_global_stage("):
                total = max(total, n)
            for part, symbol in PARTS.items():
                if part in counts:
                    continue
                if (part in ("malloc", "free") and m.group(2).endswith("malloc.c") and m.group(3) == symbol) or \
                        (part not in ("malloc", "free") and m.group(3).startswith(symbol)):
                    counts[part] = n
        print(f"{name:<14} {total:>14,} " + " ".join(f"{counts.get(p, 0):>20,}" for p in PARTS) +
              f"  {run.stdout.strip()}", flush=True)


def main() -> None:
    from hgaplan.scenes import SUITE_CLASSES

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--classes", default=",".join(SUITE_CLASSES), help="comma-separated suite classes")
    parser.add_argument("--instances", type=int, default=10)
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--callgrind", action="store_true", help="instruction counts under callgrind instead of times")
    args = parser.parse_args()
    classes = [c.strip() for c in args.classes.split(",")]
    if args.callgrind:
        callgrind(classes, args.instances)
    else:
        timed(classes, args.instances, args.repeat)


if __name__ == "__main__":
    main()
