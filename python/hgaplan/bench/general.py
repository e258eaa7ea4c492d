"""The general scene suite's report (``general.md``, ``bench --suite general``): successes, times
and joint change per class of ``hgaplan.scenes.SUITE_CLASSES`` and planner, hga's failures by
kind, and a picture of a typical success and failure per class."""

from __future__ import annotations

import math
import statistics
from pathlib import Path

from ..experiments import fmt, run_plan
from .quality import quality_report


def general_report(runs: list[dict], limit: float) -> list[str]:
    """Markdown: per class and planner, successes over runs (and over instances some planner
    solved), median time of the successful runs and its spread, median total joint change."""
    classes = list(dict.fromkeys(r["family"] for r in runs))
    for r in runs:
        r.setdefault("label", r["planner"])
    planners = list(dict.fromkeys(r["label"] for r in runs))
    lines = ["| class | instances (solved by any) | " + " | ".join(planners) + " |",
             "| --- | --- | " + " | ".join("---" for _ in planners) + " |"]
    for cls in classes:
        rows = [r for r in runs if r["family"] == cls]
        instances = sorted({r["size"] for r in rows})
        solved = sorted({r["size"] for r in rows if r.get("success")})
        cells = []
        for planner in planners:
            mine = [r for r in rows if r["label"] == planner]
            ok = [r for r in mine if r.get("success")]
            if not mine:
                cells.append("-")
                continue
            cell = f"{len(ok)}/{len(mine)}"
            if ok:
                t = sorted(r["seconds"] for r in ok)
                change = statistics.median(r["metrics"]["total_joint_change"] for r in ok)
                cell += f", {fmt(statistics.median(t))} s (worst {fmt(t[-1])}), dq {fmt(change)}"
            cells.append(cell)
        lines.append(f"| {cls} | {len(instances)} ({len(solved)}) | " + " | ".join(cells) + " |")
    lines.append("")
    lines.append(f"Each cell: successful runs / runs, the median time of the successful runs and the slowest one "
                 f"(failures are not in the time; each run had {limit:g} s), and the median total joint change "
                 f"(radians) of the successful plans. 'Solved by any' counts the instances some planner solved: "
                 f"the feasibility evidence for instances not feasible by construction.")
    failures: dict[str, dict[str, int]] = {}
    for r in runs:
        if r["label"] == "hga" and not r.get("success"):
            reason = (r.get("reason") or r.get("error") or "?").split(":")[0].split(" at IG")[0]
            reason = "IGs not reached" if "IGs not reached" in reason else reason
            failures.setdefault(r["family"], {}).setdefault(reason, 0)
            failures[r["family"]][reason] += 1
    if failures:
        lines += ["", "hga's failures by class and kind:", ""]
        for cls, kinds in failures.items():
            lines.append(f"- {cls}: " + ", ".join(f"{n} {k}" for k, n in sorted(kinds.items(), key=lambda x: -x[1])))
        # How soon a failure ends: a plan that cannot succeed should not spend the whole limit.
        ended = sorted(r["seconds"] for r in runs if r["label"] == "hga" and not r.get("success") and "seconds" in r)
        if ended:
            lines += ["", f"hga's {len(ended)} failed runs ended after a median {fmt(statistics.median(ended))} s "
                          f"(the slowest {fmt(ended[-1])} s; each run had {limit:g} s)."]
    return lines


def _general_pictures(runs: list[dict], folder: Path) -> dict:
    """One picture of a successful and one of a failed hga run per class (re-planned in process
    on the class's instance, same seed and limit), as PNGs in `folder`;
    {class: [(what, path relative to folder's parent), ...]}."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .. import load_scenario
    from ..plotting import plan_figure
    from ..scenes import SUITE_CLASSES

    folder.mkdir(parents=True, exist_ok=True)
    pictures: dict[str, list] = {}
    for cls in dict.fromkeys(r["family"] for r in runs):
        for outcome in (True, False):
            picked = next((r for r in runs if r["family"] == cls and r.get("label", r["planner"]) == "hga"
                           and bool(r.get("success")) == outcome), None)
            if picked is None or cls not in SUITE_CLASSES:
                continue
            scenario = load_scenario(SUITE_CLASSES[cls](int(picked["size"])))
            run = run_plan(scenario, {"seed": picked["seed"], "time_limit": picked["time_limit"], "threads": 1})
            if run.document is None:
                raise RuntimeError(f"{cls} instance {picked['size']}: {run.error}")
            result = run.document
            # A success twice: the path as planned (the chain of GA answers) and refined.
            shown = [(result, "success" if outcome else f"failure: {result['reason']}", "")]
            if outcome and result.get("refinement", {}).get("ran"):
                planned = {**result, "configurations": result["chain_configurations"]}
                shown = [(planned, "success, as planned", "-planned"), (result, "success, refined", "")]
            for doc, what, suffix in shown:
                fig = plan_figure(scenario, doc, every=max(1, len(doc["configurations"]) // 12))
                name = f"{cls}-{'success' if outcome else 'failure'}{suffix}.png"
                fig.savefig(folder / name, dpi=70)
                plt.close(fig)
                pictures.setdefault(cls, []).append((what, f"{folder.name}/{name}"))
    return pictures


def write_general_report(doc: dict, report: Path, pictures: bool = True) -> Path:
    """Writes the general suite's report from its runs document (general.json; an optional "note"
    says where its runs came from when they were merged from several runs)."""
    runs, s = doc["runs"], doc["settings"]
    info = doc["machine"]
    lines = ["# The general scene suite", "",
             f"`python -m hgaplan bench --suite general` ({len(runs)} runs in {doc['elapsed_seconds']:.0f} s, "
             f"{doc['runner']}; {info.get('cpu', '')}, {info.get('os', '')}, load average at the start "
             f"{fmt((info.get('load_average') or [math.nan])[0], 2)}, commit {info.get('commit') or '?'}). Scenes: "
             f"`hgaplan.scenes.SUITE_CLASSES`, {s['instances']} instance(s) a class, {s['seeds']} seed(s) a "
             f"planner, {s['limit']:g} s a run; every planner uses hgaplan's collision checker and certified "
             "motion check.", ""]
    if doc.get("note"):  # where the runs came from, when they were merged from several runs
        lines += [doc["note"], ""]
    lines += general_report(runs, s["limit"])
    from ..scenes import KNOWN_OPTIMA

    quality = quality_report(runs, KNOWN_OPTIMA)
    if quality:
        lines += ["", "## Path quality"] + quality
    found = _general_pictures(runs, report.parent / report.stem) if pictures else {}  # pictures beside it
    if found:
        lines += ["", "## Typical hga plans", "",
                  "For each class, hga's first successful and first failed run of the table, planned again in "
                  "process with the same seed and limit (a run stopped by the time limit can end at another IG); "
                  "a success is shown as planned (the chain of GA answers, one configuration per IG) and refined.",
                  ""]
        for cls, items in found.items():
            lines.append(f"**{cls}**: " + " ".join(f"![{what}]({path})" for what, path in items))
            lines.append("")
    report.write_text("\n".join(lines) + "\n")
    return report
