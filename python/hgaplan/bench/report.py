"""The benchmark report (``benchmarks.md``): per-planner summaries, the tables, the verdicts on the
targets and the PNG plots."""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any, Optional, Sequence

from ..experiments import fmt, group_by, median, quartiles
from .jobs import LABELS, OMPL


def summarise(runs: Sequence[dict]) -> dict:
    """Per planner: success rate, the median and quartiles of the time (a failure counts as the
    time limit: the time a user waits before knowing), and medians of the quality metrics over
    successful runs."""
    out: dict[str, Any] = {"runs": len(runs)}
    if not runs:
        return out
    ok = [r for r in runs if r.get("success")]
    out["success"] = len(ok) / len(runs)
    times = [r.get("seconds", r["time_limit"]) if r.get("success") else r["time_limit"] for r in runs]
    out["time_q"] = quartiles(times)
    out["time_ok_q"] = quartiles([r["seconds"] for r in ok])
    for key in ("total_joint_change", "max_joint_change", "end_effector_path_length", "min_clearance", "waypoints",
                "average_variation"):
        vals = [r["metrics"][key] for r in ok if r.get("metrics", {}).get(key) is not None]
        out[key] = median(vals)
    out["ik_seconds"] = median(r["timings"]["ik_seconds"] for r in runs if "ik_seconds" in r.get("timings", {}))
    out["invalid"] = sum(r.get("metrics", {}).get("invalid_configurations", 0) + r.get("metrics", {}).get("invalid_motions", 0)
                         for r in runs if r.get("metrics"))
    errors = [r["error"] for r in runs if r.get("error")]
    if errors:
        out["error"] = errors[0]
    return out


def _time_cell(s: dict) -> str:
    lo, med, hi = s.get("time_q", (math.nan,) * 3)
    return f"{fmt(med)} [{fmt(lo)}–{fmt(hi)}]"


def _plot_family(out: Path, runs: list[dict], family: str, xlabel: str, title: str, logx: bool = True) -> Optional[str]:
    try:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
    except ImportError:  # pragma: no cover - matplotlib is a dependency of the bench extra
        return None
    sel = [r for r in runs if r.get("family") == family]
    if not sel:
        return None
    fig = Figure(figsize=(10, 4))
    FigureCanvasAgg(fig)
    ax_t, ax_s = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)
    for planner, group in sorted(group_by(sel, "planner").items(), key=lambda kv: list(LABELS).index(kv[0][0])):
        by_size = sorted(group_by(group, "size").items())
        xs = [k[0] for k, _ in by_size]
        stats = [summarise(g) for _, g in by_size]
        med = [s["time_q"][1] for s in stats]
        lo = [s["time_q"][1] - s["time_q"][0] for s in stats]
        hi = [s["time_q"][2] - s["time_q"][1] for s in stats]
        ax_t.errorbar(xs, med, yerr=[lo, hi], marker="o", capsize=3, label=LABELS[planner[0]])
        ax_s.plot(xs, [100 * s["success"] for s in stats], marker="o", label=LABELS[planner[0]])
    for ax in (ax_t, ax_s):
        ax.set_xlabel(xlabel)
        if logx:
            ax.set_xscale("log")
        ax.grid(True, alpha=0.3)
    ax_t.set_yscale("log")
    ax_t.set_ylabel("time to solution, s (median, quartiles; failure = limit)")
    ax_s.set_ylabel("success, %")
    ax_s.set_ylim(-5, 105)
    ax_s.legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    name = f"{family}.png"
    fig.savefig(out / name, dpi=110)
    return name


def _plot_collision(out: Path, rows: list[dict]) -> Optional[str]:
    try:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
    except ImportError:  # pragma: no cover
        return None
    if not rows:
        return None
    fig = Figure(figsize=(7, 4))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    for obstacles, group in sorted(group_by(rows, "obstacles_requested").items()):
        group = sorted(group, key=lambda r: r["links"])
        xs = [r["links"] for r in group]
        ax.plot(xs, [r["ours_per_second"] for r in group], marker="o", label=f"hgaplan, {obstacles[0]} obstacles")
        ax.plot(xs, [r["reference_per_second"] for r in group], marker="x", linestyle="--",
                label=f"all-pairs Box2D, {obstacles[0]} obstacles")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("links")
    ax.set_ylabel("collision evaluations / s (one thread)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "collision.png", dpi=110)
    return "collision.png"


def _planner_table(runs: list[dict], rows_key: str, row_label: str) -> list[str]:
    lines = [f"| {row_label} | planner | runs | success | time s, median [quartiles] | of which IK s | joint change rad | "
             "max joint change | EE path | min clearance | waypoints | invalid |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    order = list(LABELS)
    for (row, planner), group in sorted(group_by(runs, rows_key, "planner").items(),
                                        key=lambda kv: (kv[0][0], order.index(kv[0][1]))):
        s = summarise(group)
        lines.append(f"| {fmt(row)} | {LABELS[planner]} | {s['runs']} | {100 * s['success']:.0f}% | {_time_cell(s)} | "
                     f"{fmt(s['ik_seconds'])} | {fmt(s['total_joint_change'])} | {fmt(s['max_joint_change'])} | "
                     f"{fmt(s['end_effector_path_length'])} | {fmt(s['min_clearance'])} | {fmt(s['waypoints'])} | "
                     f"{s['invalid']} |")
    return lines


def _ratio(a: float, b: float) -> float:
    return a / b if b and math.isfinite(a) and math.isfinite(b) else math.nan


def _label(key: tuple) -> str:
    """(suite, family, size) -> "three_obstacles", "passage 12", ..."""
    suite, family, size = key
    return str(family) if suite in ("examples", "threads") else f"{family} {fmt(size)}"


def verdicts(runs: list[dict], have_ompl: bool) -> list[str]:
    """The issue's targets, each with the measured figure and met / missed."""
    lines: list[str] = []
    if not have_ompl:
        return ["- OMPL planners not run: the targets against OMPL could not be measured."]
    scene_runs = [r for r in runs if r.get("suite") in ("examples", "scaling", "horn")]
    # 1. success at least that of OMPL's best planner, scene by scene.
    missed: list[str] = []
    unsolved: list[str] = []
    scenes = group_by(scene_runs, "suite", "family", "size")
    for key, group in sorted(scenes.items(), key=lambda kv: str(kv[0])):
        per = {p[0]: summarise(g) for p, g in group_by(group, "planner").items()}
        if "hga" not in per:
            continue
        best = max((per[p]["success"], p) for p in per if p in OMPL) if any(p in OMPL for p in per) else None
        if best and best[0] == 0 and per["hga"]["success"] == 0:
            unsolved.append(_label(key))
            continue
        if best and per["hga"]["success"] < best[0]:
            missed.append(f"{_label(key)}: hga {100 * per['hga']['success']:.0f}% vs "
                          f"{LABELS[best[1]]} {100 * best[0]:.0f}%")
    n = len([1 for g in scenes.values() if any(r["planner"] == "hga" for r in g)]) - len(unsolved)
    lines.append(f"- **Success at least OMPL's best on every scene**: {'met' if not missed else 'missed'} "
                 f"(on {n - len(missed)} of the {n} scenes that some planner solved)"
                 + ("; missed on " + "; ".join(missed) if missed else "")
                 + (f". No planner solved {', '.join(unsolved)}" if unsolved else "") + ".")

    def med_time(group, planner):
        sel = [r for r in group if r["planner"] == planner]
        return summarise(sel)["time_q"][1] if sel else math.nan

    # 2. time ratio on the examples <= 1, and <= 0.1 on the narrow passages with >= 10 links.
    parts, ok = [], True
    for (family,), group in sorted(group_by([r for r in runs if r.get("suite") == "examples"], "family").items()):
        ratio = _ratio(med_time(group, "hga"), med_time(group, "rrtconnect"))
        ok &= ratio <= 1.0
        parts.append(f"{family} {fmt(ratio)}")
    lines.append(f"- **Median time hga / RRTConnect <= 1 on the example scenes**: {'met' if ok and parts else 'missed'} "
                 f"({', '.join(parts) or 'no runs'}).")
    parts, ok = [], True
    narrow = [r for r in runs if r.get("family") in ("passage", "passage-width", "horn")
              and (r.get("family") != "passage" or r.get("size", 0) >= 10)
              and (r.get("family") != "horn" or r.get("size", 0) >= 10)]
    for (family, size), group in sorted(group_by(narrow, "family", "size").items()):
        solved = {p: summarise([r for r in group if r["planner"] == p]).get("success", 0) for p in ("hga", "rrtconnect")}
        if not any(solved.values()):
            parts.append(f"{family} {fmt(size)}: neither hga nor RRTConnect solved it")
            continue
        ratio = _ratio(med_time(group, "hga"), med_time(group, "rrtconnect"))
        ok &= ratio <= 0.1
        parts.append(f"{family} {fmt(size)}: {fmt(ratio)}")
    lines.append(f"- **Median time hga / RRTConnect <= 0.1 on narrow passages with >= 10 links**: "
                 f"{'met' if ok and parts else 'missed'} ({'; '.join(parts) or 'no runs'}).")

    # 3. joint change: <= RRTConnect's simplified path, and <= 50% of the conventional GA's.
    parts_r, parts_c, ok_r, ok_c = [], [], True, True
    for key, group in sorted(scenes.items(), key=lambda kv: str(kv[0])):
        per = {p[0]: summarise(g) for p, g in group_by(group, "planner").items()}
        if "hga" not in per:
            continue
        h = per["hga"]["total_joint_change"]
        if "rrtconnect" in per:
            r = _ratio(h, per["rrtconnect"]["total_joint_change"])
            if math.isfinite(r):
                ok_r &= r <= 1.0
                parts_r.append(f"{_label(key)}: {fmt(r)}")
        if "conventional" in per:
            c = _ratio(h, per["conventional"]["total_joint_change"])
            if math.isfinite(c):
                ok_c &= c <= 0.5
                parts_c.append(f"{_label(key)}: {fmt(c)}")
    def verdict(ok: bool, parts: list) -> str:
        return ("met" if ok else "missed") if parts else "not measured: no scene where both succeeded"

    lines.append(f"- **Total joint change hga <= RRTConnect's simplified path** (ratio of medians over successful "
                 f"runs): {verdict(ok_r, parts_r)} ({'; '.join(parts_r) or '–'}).")
    lines.append(f"- **Total joint change hga <= 50% of the conventional GA's**: {verdict(ok_c, parts_c)} "
                 f"({'; '.join(parts_c) or '–'}).")
    return lines


def write_report(out: Path, runs: list[dict], collision: list[dict], info: dict, settings: dict, runner_desc: str,
                 have_ompl: bool, quick: bool, elapsed: float, report: Optional[Path] = None,
                 notes: Optional[str] = None) -> Path:
    """Writes the Markdown report (default OUT/benchmarks.md; the plots always go to OUT, linked
    relative to the report)."""
    report = Path(report) if report is not None else out / "benchmarks.md"
    report.parent.mkdir(parents=True, exist_ok=True)

    def link(png: str) -> str:
        return Path(os.path.relpath(out / png, report.parent)).as_posix()

    lines = ["# Benchmarks", ""]
    lines += [f"Generated by `python -m hgaplan bench{' --quick' if quick else ''}` in {elapsed / 60:.1f} min on "
              f"{runner_desc}.", ""]
    lines += ["## Machine", "",
              f"- CPU: {info['cpu']} ({info['nproc']} logical cores)",
              f"- OS: {info['os']}, Python {info['python']}, hgaplan commit {info['commit'] or 'unknown'}",
              f"- Load average at the start: {', '.join(fmt(x) for x in info['load_average'])} "
              "(the machine is shared: timings are noisy; compare medians and ratios within this run)."]
    ompl_versions = sorted({r.get("ompl_version") for r in runs if r.get("ompl_version")})
    if have_ompl:
        lines.append(f"- OMPL {', '.join(ompl_versions) or '(version unknown)'} through `hga_ompl`: hgaplan's "
                     "CollisionChecker as the state validity checker and its certified check_motion as the motion "
                     "validator, a RealVectorStateSpace bounded by the joint limits, an IK goal region "
                     "(GoalLazySamples, valid damped-least-squares solutions), OMPL's PathSimplifier.")
    else:
        lines.append("- **OMPL planners not run** (`hga_ompl` not built because CMake did not find OMPL, or "
                     "`--no-ompl`): only our planners ran, so there is no OMPL comparison.")
    lines += ["", "Times are each program's own total (IK, planning and simplification for OMPL; global "
              "planner, GA and re-check for ours); a failed run counts as the time limit in the medians. "
              "Quality metrics are medians over successful runs, computed for every planner by one "
              "function (`hgaplan.bench.trajectory_metrics`) from the returned configurations; `invalid` "
              "counts configurations and motions that fail the independent re-check (motions: the certified "
              "check_motion).", ""]

    lines += ["## Targets", ""] + verdicts(runs, have_ompl) + [""]
    if notes:
        lines += [notes.strip(), ""]

    if collision:
        lines += ["## 1. Collision evaluations per second", "",
                  "One thread, the same configurations for both (perturbations of the start pose), median of "
                  f"{settings['repeats']} repeats.", "",
                  "| links | obstacles | convex pieces | colliding | hgaplan /s | all-pairs Box2D /s | ratio |",
                  "|---|---|---|---|---|---|---|"]
        for r in sorted(collision, key=lambda r: (r["links"], r["obstacles"])):
            lines.append(f"| {r['links']} | {r['obstacles']} | {r['pieces']} | {100 * r['colliding']:.0f}% | "
                         f"{r['ours_per_second']:,.0f} | {r['reference_per_second']:,.0f} | {r['ratio']:.1f}x |")
        png = _plot_collision(out, collision)
        if png:
            lines += ["", f"![collision evaluations]({link(png)})"]
        lines.append("")

    sections = [
        ("examples", "2. Example scenes", "family", "scene", None),
        ("scaling:cluttered", "3a. Scaling in links: cluttered scene (30 obstacles, total length 4)", "size", "links",
         ("cluttered", "links", True)),
        ("scaling:passage", f"3b. Scaling in links: narrow passage (gap {settings['passage_width']:g})", "size", "links",
         ("passage", "links", True)),
        ("scaling:passage-width", "3c. Narrow passage of shrinking width (12 links)", "size", "gap width",
         ("passage-width", "gap width", True)),
        ("scaling:obstacles", "3d. Obstacles from 3 to 300 (12 links)", "size", "obstacles",
         ("obstacles", "obstacles", True)),
        ("horn:horn", "4. OMPL's kinematic-chain horn", "size", "links", ("horn", "links", True)),
    ]
    for key, title, row_key, row_label, plot in sections:
        suite, _, family = key.partition(":")
        sel = [r for r in runs if r.get("suite") == suite and (not family or r.get("family") == family)]
        if not sel:
            continue
        limit = sel[0]["time_limit"]
        lines += [f"## {title}", "", f"Time limit {limit:g} s per run; seeds 1, 2, ... per planner and row (the runs "
                  "column).", ""]
        lines += _planner_table(sel, row_key, row_label)
        if plot:
            png = _plot_family(out, runs, plot[0], plot[1], title, logx=plot[2])
            if png:
                lines += ["", f"![{title}]({link(png)})"]
        failures = [r for r in sel if not r.get("success")]
        reasons = group_by(failures, "planner")
        if reasons:
            lines += ["", "Typical failure reasons: " + "; ".join(
                f"{LABELS[p[0]]}: {(g[0].get('reason') or g[0].get('error') or '')[:120]}" for p, g in reasons.items())]
        lines.append("")

    threads = [r for r in runs if r.get("suite") == "threads"]
    if threads:
        lines += ["## 5. Threads (our planner, hga)", "",
                  "| scene | threads | runs | success | time s, median [quartiles] | speed-up | same trajectory as 1 thread |",
                  "|---|---|---|---|---|---|---|"]
        for (family,), group in sorted(group_by(threads, "family").items()):
            one = summarise([r for r in group if r["threads"] == 1])
            for (t,), g in sorted(group_by(group, "threads").items()):
                s = summarise(g)
                same = []
                for r in g:
                    ref = next((x for x in group if x["threads"] == 1 and x["seed"] == r["seed"]), None)
                    if ref is not None and "configurations" in r and "configurations" in ref:
                        same.append(r["configurations"] == ref["configurations"])
                lines.append(f"| {family} | {t} | {s['runs']} | {100 * s['success']:.0f}% | {_time_cell(s)} | "
                             f"{fmt(_ratio(one['time_q'][1], s['time_q'][1]))} | "
                             f"{sum(same)} of {len(same)} |")
        lines += ["", "The speed-up is the ratio of the medians; on a shared 2-core machine the second thread "
                  "competes with every other process. The last column checks that the thread count does not change "
                  "the result (bit-identical configurations).", ""]

    report.write_text("\n".join(lines) + "\n")
    return report
