"""Long arms (issue 22): hga on the long-arm classes (``hgaplan.scenes.LONG_ARM_CLASSES``: posts at
200, 500 and 1500 links, a corridor at 200), one ``hga_plan plan`` process a run, with its time,
its peak memory (the child's own maximum resident set, from wait4) and, for each run at every
thread count asked for, whether the plans are bit-identical. Prints a table per class: success,
median time [interquartile range] and slowest, peak memory, how the plans were found, and the
median ratio of one thread's time to two threads' on the runs both solved.

With --repeats R each run (instance and seed) is made R times at each thread count, the thread
counts taking turns (1, 2, 1, 2, ...: paired, so a machine whose load drifts slows both alike);
a run's time is then the median of its R, every repeat's plan must be the same, and the ratio is
the median over the runs of their 1-thread / 2-thread medians, with its interquartile range.

The scenes are made once (their witness paths are certified, which takes minutes at 1500 links)
and kept in OUT/scenes.

    .venv/bin/python benchmarks/bench_long_arms.py --instances 10 --time-limit 10 --threads 1,2
    .venv/bin/python benchmarks/bench_long_arms.py --threads 1,2 --repeats 5
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

from hgaplan.experiments import find_tool, quartiles
from hgaplan.scenes import LONG_ARM_CLASSES


def scene_file(out: Path, cls: str, instance: int) -> tuple[Path, float]:
    """The scene's JSON in out/scenes (made on first use) and the seconds it took to make."""
    path = out / "scenes" / f"{cls}-{instance}.json"
    if path.exists():
        return path, 0.0
    t0 = time.perf_counter()
    doc = LONG_ARM_CLASSES[cls](instance)
    seconds = time.perf_counter() - t0
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(doc))
    return path, seconds


def run(hga_plan: str, scene: Path, seed: int, threads: int, limit: float) -> dict:
    """One plan in its own process: the result document's figures, wall time and peak memory."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "plan.json"
        args = [hga_plan, "plan", str(scene), "--seed", str(seed), "--threads", str(threads), "--time-limit",
                str(limit), "-q", "-o", str(out)]
        t0 = time.perf_counter()
        proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        _, status, usage = os.wait4(proc.pid, 0)
        wall = time.perf_counter() - t0
        proc.returncode = os.waitstatus_to_exitcode(status)
        stderr = proc.stderr.read().decode(errors="replace") if proc.stderr else ""
        if not out.exists():
            raise SystemExit(f"hga_plan failed on {scene} (exit {proc.returncode}): {stderr[-500:]}")
        doc = json.loads(out.read_text())
    configs = np.asarray(doc.get("configurations") or [], dtype=float)
    return {"success": bool(doc["success"]), "reason": doc.get("reason", ""), "method": doc.get("method", ""),
            "seconds": doc["timings"]["total_seconds"], "wall": wall, "peak_mb": usage.ru_maxrss / 1024,
            "hash": hashlib.sha256(configs.tobytes()).hexdigest()[:16],
            "joint_change": doc["metrics"].get("total_joint_change")}


def parallel_capacity(hga_plan: str, scene: Path, rounds: int = 5) -> float:
    """How many cores the machine gives now: two 1-thread plans of `scene` as two processes at
    once against one alone, 2 x alone / both (2.0 on two idle cores, 1.0 when they run one
    after the other), the median of `rounds` paired tries. A ratio of 2 threads to 1 can be no
    better than this."""
    args = [hga_plan, "plan", str(scene), "--seed", "1", "--threads", "1", "-q", "-o", os.devnull]
    ratios = []
    for _ in range(rounds):
        t0 = time.perf_counter()
        subprocess.run(args, stdout=subprocess.DEVNULL, check=True)
        alone = time.perf_counter() - t0
        t0 = time.perf_counter()
        procs = [subprocess.Popen(args, stdout=subprocess.DEVNULL) for _ in range(2)]
        for proc in procs:
            proc.wait()
        ratios.append(2 * alone / (time.perf_counter() - t0))
    return statistics.median(ratios)


def median_run(tries: list[dict]) -> dict:
    """One run's repeats as one: the first's figures with the median seconds, its hash the
    repeats' common one (or "differs")."""
    out = dict(tries[0])
    out["seconds"] = statistics.median(x["seconds"] for x in tries)
    out["peak_mb"] = max(x["peak_mb"] for x in tries)
    out["success"] = all(x["success"] for x in tries)
    if any(x["hash"] != out["hash"] for x in tries):
        out["hash"] = "differs"
    return out


def seconds_spread(values: list[float]) -> str:
    """median s [interquartile range] of the successful runs' seconds."""
    if not values:
        return "-"
    low, mid, high = quartiles(values)
    return f"{mid:.3g} s [{low:.3g}-{high:.3g}]"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--classes", default=",".join(LONG_ARM_CLASSES))
    parser.add_argument("--instances", type=int, default=10)
    parser.add_argument("--seeds", type=int, default=1)
    parser.add_argument("--time-limit", type=float, default=10.0)
    parser.add_argument("--threads", default="1,2", help="comma-separated thread counts (the first is the reference)")
    parser.add_argument("--out", default="bench-long-arms")
    parser.add_argument("--bin-dir", default=None)
    parser.add_argument("--repeats", type=int, default=1, help="runs of each plan at each thread count, in turns")
    args = parser.parse_args()
    hga_plan = find_tool("hga_plan", args.bin_dir)
    if hga_plan is None:
        raise SystemExit("hga_plan not found (build the project, or pass --bin-dir)")
    threads = [int(t) for t in args.threads.split(",")]
    out = Path(args.out)
    print(f"{args.instances} instance(s) a class, {args.seeds} seed(s), {args.time_limit:g} s a run, threads {threads}"
          f", {args.repeats} repeat(s) each, load average {os.getloadavg()[0]:.1f}")
    for cls in args.classes.split(","):
        made, rows = [], {t: [] for t in threads}
        for i in range(args.instances):
            scene, seconds = scene_file(out, cls, i)
            if seconds:
                made.append(seconds)
            for seed in range(1, args.seeds + 1):
                tries = {t: [] for t in threads}
                for _ in range(args.repeats):
                    for t in threads:
                        tries[t].append(run(hga_plan, scene, seed, t, args.time_limit))
                for t in threads:
                    rows[t].append(median_run(tries[t]))
        print(f"\n{cls}" + (f" (scenes made in a median {statistics.median(made):.1f} s)" if made else ""))
        for t in threads:
            r = rows[t]
            ok = [x for x in r if x["success"]]
            methods = {m: sum(x["method"] == m for x in ok) for m in sorted({x["method"] for x in ok})}
            print(f"  threads {t}: {len(ok)}/{len(r)} planned, {seconds_spread([x['seconds'] for x in ok])}, slowest "
                  f"{max((x['seconds'] for x in ok), default=float('nan')):.3g} s; peak memory median "
                  f"{statistics.median(x['peak_mb'] for x in r):.0f} MiB (max {max(x['peak_mb'] for x in r):.0f}); "
                  f"by {methods}; median joint change "
                  f"{statistics.median(x['joint_change'] for x in ok) if ok else float('nan'):.3g} rad")
            for x in r:
                if not x["success"]:
                    print(f"    failed after {x['seconds']:.3g} s: {x['reason'][:160]}")
        ref = rows[threads[0]]
        if len(threads) > 1:
            print(f"  cores available (two 1-thread plans of {cls}-0 at once against one): "
                  f"{parallel_capacity(hga_plan, scene_file(out, cls, 0)[0]):.2f}")
        for t in threads[1:]:
            same = sum(a["hash"] == b["hash"] != "differs" for a, b in zip(ref, rows[t]))
            both = [a["seconds"] / b["seconds"] for a, b in zip(ref, rows[t]) if a["success"] and b["success"]]
            spread = "[{:.2f}-{:.2f}]".format(*quartiles(both)[::2]) if both else ""
            ratio = statistics.median(both) if both else float("nan")
            print(f"  threads {threads[0]} / threads {t}: median time ratio {ratio:.2f}x {spread} on {len(both)} runs "
                  f"both planned; identical plans {same}/{len(ref)}")
        print(f"  (load average {os.getloadavg()[0]:.1f})")


if __name__ == "__main__":
    main()
