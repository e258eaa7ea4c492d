"""``python -m hgaplan reproduce``: the arguments, the runs, ``results.json``, the figures and the
report (``<out>/report.md``, and ``--report`` elsewhere with its images linked relative to it)."""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from dataclasses import asdict, replace
from pathlib import Path
from typing import Optional

from ..experiments import duration, revision
from .figures import make_figures
from .jobs import comparison_jobs, run_all, sweep_jobs
from .report import Report, write_report
from .settings import FULL, QUICK, Settings


def main(argv: Optional[list[str]] = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m hgaplan reproduce",
                                     description="Run the paper's experiments (hga vs the conventional GA) and write the report.")
    parser.add_argument("--out", type=Path, default=Path("reproduction"),
                        help="folder for the report (<out>/report.md), figures and results (default: ./reproduction)")
    parser.add_argument("--report", type=Path, default=None,
                        help="also write the report here, its images linked relative to it (the repository keeps "
                             "docs/reproduction.md beside docs/reproduction/)")
    parser.add_argument("--seeds", type=int, default=None, help="seeds per example, mode and check (default 20; quick 3)")
    parser.add_argument("--quick", action="store_true", help="few seeds, small populations, three examples (< 2 minutes)")
    parser.add_argument("--workers", type=int, default=None, help="parallel plans (default: all cores)")
    parser.add_argument("--examples", nargs="+", default=None, help="only these examples")
    parser.add_argument("--report-only", action="store_true",
                        help="no planning: redraw the figures and rewrite the report from <out>/results.json")
    args = parser.parse_args(argv)
    s = QUICK if args.quick else FULL
    if args.seeds is not None:
        if args.seeds < 1:
            parser.error("--seeds must be at least 1")
        s = replace(s, seeds=args.seeds, sweep_seeds=min(s.sweep_seeds, args.seeds))
    if args.examples:
        import hgaplan

        for e in args.examples:
            hgaplan.example_path(e)  # ScenarioError for an unknown name
        s = replace(s, examples=tuple(args.examples),
                    sweep_examples=tuple(e for e in s.sweep_examples if e in args.examples))
    workers = args.workers if args.workers is not None else (os.cpu_count() or 1)

    import matplotlib

    matplotlib.use("Agg")
    out: Path = args.out
    out.mkdir(parents=True, exist_ok=True)
    started = time.monotonic()
    built_from = revision()
    if args.report_only:
        saved = json.loads((out / "results.json").read_text())
        s = Settings(**{k: tuple(v) if isinstance(v, list) else v for k, v in saved["settings"].items()})
        runs = saved["runs"]
        args.quick = saved.get("quick", args.quick)
        report = Report(settings=s, runs=runs, out=out, quick=args.quick)
        make_figures(report)
        report.seconds = saved["seconds"]
        report.revision = saved.get("revision", "")
    else:
        runs = run_all(comparison_jobs(s), workers, "hga vs conventional")
        runs += run_all(sweep_jobs(s), workers, "population/inherit/smooth")
        report = Report(settings=s, runs=runs, out=out, quick=args.quick, revision=built_from)
        print("figures ...", file=sys.stderr)
        make_figures(report)
        report.seconds = time.monotonic() - started
    (out / "results.json").write_text(json.dumps({"settings": asdict(s), "seconds": report.seconds, "quick": args.quick,
                                                  "revision": report.revision, "runs": runs}, separators=(",", ":")))
    report.prefix = ""
    write_report(report, out / "report.md")
    written = [out / "report.md"]
    if args.report is not None and args.report.resolve() != (out / "report.md").resolve():
        args.report.parent.mkdir(parents=True, exist_ok=True)
        relative = Path(os.path.relpath(out.resolve(), args.report.parent.resolve())).as_posix()
        report.prefix = "" if relative == "." else f"{relative}/"
        write_report(report, args.report)
        written.append(args.report)
    print(f"report:  {', '.join(map(str, written))}\nfigures: {out}/ ({len(report.figures)} files)\n"
          f"time:    {duration(report.seconds)}", file=sys.stderr)
    return 0
