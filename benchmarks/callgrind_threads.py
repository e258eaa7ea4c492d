"""Per-thread instruction counts of long-arm plans (issue 22), the machine-independent side of
bench_long_arms.py's 1-vs-2-thread times: each plan of the chosen instances is run by
``hga_plan plan`` under ``valgrind --tool=callgrind --separate-threads=yes --fair-sched=yes`` at 1
and at 2 threads. Printed for each: the 1-thread plan's instructions in Planner::plan (inclusive);
at 2 threads, the planning thread's in Planner::plan and the pool worker's; and the ratio of the
1-thread count to the larger of the two threads' counts. Every thread's instructions lie on the
critical path, so that larger count bounds it from below and the ratio bounds the speed-up from
above; a thread that waits for the other counts nothing, so the bound is tight only where each
parallel step is shared evenly. Valgrind runs one thread at a time (fair-sched: in turns), and
the tasks go to whichever thread asks first, so the split varies a little from run to run; the
sum of the two counts does not (the tasks are fixed). Counts leave out the kernel (page faults)
and any wait for a core.

    .venv/bin/python benchmarks/callgrind_threads.py --instances 0,1,2
"""

from __future__ import annotations

import argparse
import re
import statistics
import subprocess
import tempfile
from pathlib import Path

from bench_long_arms import scene_file

from hgaplan.experiments import find_tool
from hgaplan.scenes import LONG_ARM_CLASSES


def inclusive(out: Path, symbol: str) -> int:
    """The inclusive instruction count of the first function whose name contains `symbol`."""
    text = subprocess.run(["callgrind_annotate", "--inclusive=yes", "--threshold=100", str(out)], capture_output=True,
                          text=True, check=True).stdout
    for line in text.splitlines():
        if symbol in line:
            return int(line.split()[0].replace(",", ""))
    return 0


def total(out: Path) -> int:
    match = re.search(r"^summary: (\d+)", out.read_text(), re.M)
    return int(match.group(1)) if match else 0


def profile(hga_plan: str, scene: Path, threads: int) -> tuple[int, int]:
    """(Planner::plan on the planning thread, the worker's whole count) of one plan."""
    with tempfile.TemporaryDirectory() as tmp:
        base = Path(tmp) / "cg.out"
        subprocess.run(["valgrind", "--tool=callgrind", "--separate-threads=yes", "--fair-sched=yes",
                        f"--callgrind-out-file={base}",
                        hga_plan, "plan", str(scene), "--seed", "1", "--threads", str(threads), "-q", "-o",
                        str(Path(tmp) / "plan.json")], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
        parts = sorted(Path(tmp).glob("cg.out-*"))
        main = inclusive(parts[0], "hgaplan::Planner::plan(")
        worker = sum(total(p) for p in parts[1:])
        return main, worker


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--classes", default=",".join(LONG_ARM_CLASSES))
    parser.add_argument("--instances", default="0")
    parser.add_argument("--out", default="bench-long-arms", help="where bench_long_arms.py keeps its scenes")
    parser.add_argument("--bin-dir", default=None)
    args = parser.parse_args()
    hga_plan = find_tool("hga_plan", args.bin_dir)
    if hga_plan is None:
        raise SystemExit("hga_plan not found (build the project, or pass --bin-dir)")
    print("instructions (M): 1 thread's Planner::plan | 2 threads: planning thread's Planner::plan, worker (sum) | "
          "1 thread / the larger")
    for cls in args.classes.split(","):
        ratios = []
        for i in (int(x) for x in args.instances.split(",")):
            scene, _ = scene_file(Path(args.out), cls, i)
            one, _ = profile(hga_plan, scene, 1)
            main_thread, worker = profile(hga_plan, scene, 2)
            ratios.append(one / max(main_thread, worker))
            print(f"  {cls}-{i}: {one / 1e6:.1f} | {main_thread / 1e6:.1f}, {worker / 1e6:.1f} "
                  f"({(main_thread + worker) / 1e6:.1f}) | {ratios[-1]:.2f}x", flush=True)
        print(f"{cls}: median ratio {statistics.median(ratios):.2f}x over {len(ratios)} instance(s)", flush=True)


if __name__ == "__main__":
    main()
