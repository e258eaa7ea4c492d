"""``python -m hgaplan bench``: the arguments, the runs and the files they write (``runs.json`` and
the report, or for ``--suite general`` ``general.json`` and ``general.md``)."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Optional

from ..experiments import Runner, find_tool, machine_info, progress_bar
from .general import write_general_report
from .jobs import DEFAULT_SUITES, GENERAL_PLANNERS, SUITES, collision_rate, general_jobs, plan_jobs, run_planner
from .jobs import settings as suite_settings
from .report import write_report

#: The first line of the package's docstring, the command's description.
DESCRIPTION = "The benchmark suite: ``python -m hgaplan bench [--out DIR] [--quick] [--scheduler ADDRESS]``."


def main(argv: Optional[list[str]] = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m hgaplan bench", description=DESCRIPTION)
    parser.add_argument("--out", default="bench-out", help="output directory (default: bench-out)")
    parser.add_argument("--quick", action="store_true", help="CI-sized run (well under 2 minutes on 2 cores)")
    parser.add_argument("--scheduler", default=None, help="dask.distributed scheduler address (default: local processes)")
    parser.add_argument("--workers", type=int, default=None, help="local worker processes (default: half the cores; 0 = inline)")
    parser.add_argument("--suites", "--suite", dest="suites", default=",".join(DEFAULT_SUITES),
                        help=f"comma-separated subset of {','.join(SUITES)} (default: all but general)")
    parser.add_argument("--instances", type=int, default=10, help="instances per class of the general suite")
    parser.add_argument("--classes", default=None, help="comma-separated classes of the general suite (default: all)")
    parser.add_argument("--planners", default=",".join(GENERAL_PLANNERS), help="planners of the general suite "
                        "(hga-tip: hga without body guidance; hga-walk: with the route walk)")
    parser.add_argument("--seeds", type=int, default=None, help="seeds per planner on the example scenes")
    parser.add_argument("--scaling-seeds", type=int, default=None, help="seeds per planner on the scaling and horn scenes")
    parser.add_argument("--time-limit", type=float, default=None, help="seconds per run (every planner)")
    parser.add_argument("--bin-dir", default=None, help="directory of hga_plan and hga_ompl")
    parser.add_argument("--no-ompl", action="store_true", help="run our planners only, even if hga_ompl exists")
    parser.add_argument("--ours-seeds", type=int, default=None, help="seeds for hga and conventional on the example scenes "
                        "(default: as --seeds)")
    parser.add_argument("--examples", default=None, metavar="DIR", help="directory of the example scenes "
                        "(default: the repository's examples/, or the installed ones)")
    parser.add_argument("--first-seed", type=int, default=1, help="seeds run are first, first+1, ... (to extend a run)")
    parser.add_argument("--report", default=None, help="path of the Markdown report (default: OUT/benchmarks.md)")
    parser.add_argument("--notes", default=None, help="a Markdown file inserted after the targets (the discussion)")
    parser.add_argument("--report-from", nargs="+", default=None, metavar="RUNS_JSON",
                        help="run nothing: merge these runs.json files and write the report into --out")
    args = parser.parse_args(argv)

    suites = [s.strip() for s in args.suites.split(",") if s.strip()]
    unknown = sorted(set(suites) - set(SUITES))
    if unknown:
        parser.error(f"unknown suite(s) {', '.join(unknown)}; choose from {', '.join(SUITES)}")
    settings = suite_settings(args.quick)
    if args.seeds is not None:
        settings["example_seeds"] = settings["ours_example_seeds"] = args.seeds
    if args.scaling_seeds is not None:
        settings["scaling_seeds"] = settings["horn_seeds"] = args.scaling_seeds
    if args.time_limit is not None:
        for key in ("example_limit", "scaling_limit", "horn_limit", "thread_limit"):
            settings[key] = args.time_limit

    settings["first_seed"] = args.first_seed
    settings["examples_dir"] = args.examples
    if args.ours_seeds is not None:
        settings["ours_example_seeds"] = args.ours_seeds

    notes = Path(args.notes).read_text() if args.notes else None
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    if suites == ["general"]:
        return _run_general(args, out)
    if args.report_from:
        docs = [json.loads(Path(p).read_text()) for p in args.report_from]
        merged = {**docs[0], "collision": [c for d in docs for c in d["collision"]], "runs": [r for d in docs for r in d["runs"]],
                  "elapsed_seconds": sum(d["elapsed_seconds"] for d in docs), "ompl": any(d["ompl"] for d in docs),
                  "runner": " and ".join(sorted({d["runner"] for d in docs})) + f" ({len(docs)} invocations merged)"}
        for d in docs[1:]:
            merged["settings"] = {**d["settings"], **{k: v for k, v in merged["settings"].items()}}
        (out / "runs.json").write_text(json.dumps(merged, indent=1, default=float))
        report = write_report(out, merged["runs"], merged["collision"], merged["machine"], merged["settings"],
                              merged["runner"], merged["ompl"], merged["quick"], merged["elapsed_seconds"], args.report, notes)
        print(f"hgaplan bench: report {report} from {len(docs)} files", file=sys.stderr)
        return 0
    have_ompl = _tools(args)
    if have_ompl is None:
        return 2
    if not have_ompl:
        why = "--no-ompl" if args.no_ompl else "hga_ompl not built (CMake did not find OMPL)"
        print(f"hgaplan bench: {why}: running our planners only", file=sys.stderr)
    info = machine_info()
    t0 = time.perf_counter()
    collision: list[dict] = []
    runs: list[dict] = []
    with Runner(scheduler=args.scheduler, workers=args.workers) as runner:
        desc = runner.describe()
        print(f"hgaplan bench: {desc}", file=sys.stderr)
        if "collision" in suites:
            jobs = [{"links": k, "obstacles": n, "evaluations": settings["evaluations"] if k <= 20 else
                     max(settings["evaluations"] // 5, 200), "repeats": settings["repeats"]}
                    for k in settings["collision_links"] for n in settings["collision_obstacles"]]
            collision = runner.map(collision_rate, jobs, progress=progress_bar("collision"))
            for job, row in zip(jobs, collision):
                row["obstacles_requested"] = job["obstacles"]
        jobs = plan_jobs(settings, suites, have_ompl, args.bin_dir)
        if jobs:
            runs = runner.map(run_planner, jobs, progress=progress_bar("planning", unit="runs"))
    elapsed = time.perf_counter() - t0
    document = {"machine": info, "settings": settings, "runner": desc, "ompl": have_ompl, "quick": args.quick,
                "elapsed_seconds": elapsed, "collision": collision, "runs": runs}
    (out / "runs.json").write_text(json.dumps(document, indent=1, default=float))
    report = write_report(out, runs, collision, info, settings, desc, have_ompl, args.quick, elapsed, args.report, notes)
    print(f"hgaplan bench: {len(runs)} planning runs, {len(collision)} collision cases in {elapsed:.0f} s; "
          f"report {report}", file=sys.stderr)
    return 0


def _tools(args) -> Optional[bool]:
    """Whether OMPL's peer is to run (hga_ompl found and not --no-ompl); None, after saying so,
    when hga_plan itself is missing."""
    if find_tool("hga_plan", args.bin_dir) is None:
        print("hgaplan bench: hga_plan not found (install the package or pass --bin-dir)", file=sys.stderr)
        return None
    return not args.no_ompl and find_tool("hga_ompl", args.bin_dir) is not None


def _run_general(args, out: Path) -> int:
    """bench --suite general: the scene suite against OMPL, its report as OUT/general.md (or
    --report); with --report-from GENERAL_JSON..., the report of earlier runs (several: their runs
    together, e.g. an optimising planner run apart at one seed)."""
    report = Path(args.report) if args.report else out / "general.md"
    if args.report_from:
        docs = [json.loads(Path(p).read_text()) for p in args.report_from]
        doc = docs[0]
        if len(docs) > 1:
            planners = [p for d in docs for p in d["settings"]["planners"]]
            doc = {**docs[0], "runs": [r for d in docs for r in d["runs"]],
                   "elapsed_seconds": sum(d["elapsed_seconds"] for d in docs),
                   "runner": " and ".join(dict.fromkeys(d["runner"] for d in docs)) + f" ({len(docs)} runs merged)",
                   "settings": {**docs[0]["settings"], "planners": list(dict.fromkeys(planners)),
                                "seeds": max(d["settings"]["seeds"] for d in docs)}}
        write_general_report(doc, report)
        print(f"hgaplan bench: report {report} from {', '.join(args.report_from)}", file=sys.stderr)
        return 0
    have_ompl = _tools(args)
    if have_ompl is None:
        return 2
    limit = args.time_limit if args.time_limit is not None else (2.0 if args.quick else 10.0)
    seeds = args.seeds or (1 if args.quick else 3)
    instances = 1 if args.quick else args.instances
    classes = [c.strip() for c in args.classes.split(",")] if args.classes else None
    planners = [p.strip() for p in args.planners.split(",") if p.strip()]
    jobs = general_jobs(instances, seeds, limit, planners, have_ompl, args.bin_dir, classes)
    t0 = time.perf_counter()
    with Runner(scheduler=args.scheduler, workers=args.workers) as runner:
        desc = runner.describe()
        runs = runner.map(run_planner, jobs, progress=progress_bar("general", unit="runs"))
    elapsed = time.perf_counter() - t0
    for r in runs:
        r.pop("configurations", None)
    doc = {"machine": machine_info(), "runner": desc, "elapsed_seconds": elapsed, "runs": runs,
           "settings": {"instances": instances, "seeds": seeds, "limit": limit, "planners": planners}}
    (out / "general.json").write_text(json.dumps(doc, indent=1, default=float))
    write_general_report(doc, report, pictures=not args.quick)
    print(f"hgaplan bench: {len(runs)} general-suite runs in {elapsed:.0f} s; report {report}", file=sys.stderr)
    return 0
