"""``python -m hgaplan reproduce``: the experiments of the paper's section 4, measured and reported.

For every example scene it plans with the hierarchical GA (``mode="hga"``: each IG's population
seeded from the previous one) and with the conventional GA (a random population for every IG),
over many seeds, with the paper's configuration-only collision check and with our certified motion
check; then it sweeps the population size (convergence, the paper's Figure 14), the inherited
fraction and the smoothness weight. It writes PNG figures, an animated GIF, ``results.json`` (every
run's summary) and ``report.md``, where each measured figure stands next to the paper's claim with a
verdict.

Runs are independent jobs handed to :class:`hgaplan.runner.Runner` (a process pool; each plan runs
single-threaded, which gives the same result as any thread count).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import re
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Optional, Sequence

import numpy as np

PAPER_EXAMPLES = ("three_obstacles", "two_obstacles", "narrow_passage", "three_link_40")
OWN_EXAMPLES = ("hyper_redundant_20", "u_obstacle")
MODES = ("hga", "conventional")
CHECKS = ("configuration", "motion")

DESCRIPTIONS = {
    "three_obstacles": "6 links, three obstacles (paper Fig. 7); population 100, 600 generations, 10% inherited",
    "two_obstacles": "6 links, a small and a much larger obstacle the random GA reaches over (Figs. 10-13)",
    "narrow_passage": "6 links, crowded, through a 1.3-wide gap in a wall (Fig. 15)",
    "three_link_40": "3 links (3-gene chromosome), 40 IGs along the funnel-optimised route (Fig. 16, vs. a 120-gene chromosome in [33])",
    "hyper_redundant_20": "ours: 20 links of 0.3, joint limits +-0.8 rad, four obstacles",
    "u_obstacle": "ours: 6 links reaching 1.6 deep into the 1.6-wide cavity of a non-convex U-shaped obstacle",
}


@dataclass(frozen=True)
class Settings:
    """What one reproduction runs. ``FULL`` and ``QUICK`` below; the command line overrides seeds."""

    examples: tuple = PAPER_EXAMPLES + OWN_EXAMPLES
    seeds: int = 20
    #: examples whose motion-check runs are costly get at most this many seeds (0: no cap)
    heavy_seeds: int = 6
    heavy: tuple = ("hyper_redundant_20",)
    #: examples planned with the motion check too (all of them in a full run)
    motion_examples: Optional[tuple] = None
    population: Optional[int] = None  # None: each example's own (100)
    populations: tuple = (20, 50, 100, 200, 400)
    convergence_example: str = "three_obstacles"
    inherit_fractions: tuple = (0.0, 0.1, 0.5, 1.0)
    smoothness_weights: tuple = (0.0, 0.01, 0.1, 1.0)
    sweep_examples: tuple = ("three_obstacles", "two_obstacles")
    sweep_seeds: int = 10
    time_limit: float = 30.0
    gif_example: str = "three_obstacles"


FULL = Settings()
QUICK = Settings(
    examples=("three_obstacles", "two_obstacles", "three_link_40"),
    seeds=3,
    motion_examples=("three_obstacles",),
    population=50,
    populations=(20, 50, 100),
    inherit_fractions=(0.0, 0.1, 1.0),
    smoothness_weights=(0.0, 0.1),
    sweep_examples=("three_obstacles",),
    sweep_seeds=2,
    time_limit=10.0,
)


# --- one plan -----------------------------------------------------------------------------------


def _scenario_path(example: str) -> str:
    from . import example_path

    return str(example_path(example))


def _hga_plan_executable() -> str:
    beside = Path(sys.executable).with_name("hga_plan")
    return str(beside) if beside.exists() else (shutil.which("hga_plan") or "hga_plan")


def _plan_document(example: str, options: dict) -> dict:
    """The plan's result document (the JSON of ``hga_plan plan``), from ``hgaplan.plan`` when the
    Python API is there, else from the executable."""
    import hgaplan

    if hasattr(hgaplan, "plan"):
        plan = hgaplan.plan(hgaplan.load_scenario(_scenario_path(example)), **options)
        return json.loads(plan.to_json())
    with tempfile.TemporaryDirectory(prefix="hgaplan-reproduce-") as tmp:
        out = Path(tmp) / "result.json"
        cmd = [_hga_plan_executable(), "plan", _scenario_path(example), "-q", "-o", str(out)]
        for key, value in options.items():
            cmd += [f"--{key.replace('_', '-')}", str(value)]
        run = subprocess.run(cmd, capture_output=True, text=True)
        if run.returncode not in (0, 1) or not out.exists():
            raise RuntimeError(f"hga_plan exited with {run.returncode}: {run.stderr.strip()[-400:]}")
        return json.loads(out.read_text())


def run_one(example: str, experiment: str, options: dict, keep: bool = False) -> dict:
    """Plans one example with the given planner options; returns a summary of the run (and the
    whole result document when ``keep``). Module-level so that it pickles for the runner."""
    started = time.perf_counter()
    doc = _plan_document(example, {"threads": 1, **options})
    wall = time.perf_counter() - started
    m = doc.get("metrics", {})
    per_goal = doc.get("per_goal", [])
    summary = {
        "example": example,
        "experiment": experiment,
        "mode": doc["options"].get("mode", options.get("mode")),
        "check": doc["options"].get("collision_check", options.get("collision_check")),
        "seed": doc["options"].get("seed"),
        "population": doc["options"].get("population"),
        "inherit_fraction": doc["options"].get("inherit_fraction"),
        "smoothness_weight": doc["options"].get("smoothness_weight"),
        "max_generations": doc["options"].get("max_generations"),
        "success": bool(doc.get("success")),
        "reason": doc.get("reason") or "",
        "goal_count": len(doc.get("intermediate_goals") or []),
        "generations": [int(g["generations"]) for g in per_goal],
        "reached": [bool(g["reached"]) for g in per_goal],
        "link_variation": list(m.get("link_variation") or []),
        "average_variation": m.get("average_variation"),
        "total_joint_change": m.get("total_joint_change"),
        "max_joint_change": m.get("max_joint_change"),
        "end_effector_path_length": m.get("end_effector_path_length"),
        "min_clearance": m.get("min_clearance"),
        "invalid_configurations": int(m.get("invalid_configurations") or 0),
        "invalid_motions": int(m.get("invalid_motions") or 0),
        "evaluations": m.get("total_evaluations"),
        "seconds": (doc.get("timings") or {}).get("total_seconds", wall),
        "wall_seconds": wall,
    }
    if keep:
        summary["document"] = doc
    return summary


# --- running many -------------------------------------------------------------------------------


def _run_all(jobs: list[dict], workers: int, label: str) -> list[dict]:
    """The one place that hands jobs to an executor."""
    from .runner import progress_bar

    progress = progress_bar(label, len(jobs), unit="plans")
    try:
        from .runner import Runner
    except ImportError:  # the runner is optional: a plain process pool does the same
        Runner = None
    if Runner is not None:
        with Runner(workers=workers) as runner:
            results = runner.map(run_one, jobs, progress=progress)
    else:
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(max_workers=max(1, workers)) as pool:
            futures = [pool.submit(run_one, **job) for job in jobs]
            results = []
            for f in futures:
                results.append(f.result())
                progress(len(results), len(jobs))
    progress.close()
    return results


def _duration(seconds: float) -> str:
    if not math.isfinite(seconds):
        return "?"
    seconds = int(round(seconds))
    return f"{seconds // 60}m{seconds % 60:02d}s" if seconds >= 60 else f"{seconds}s"


# --- the experiments ----------------------------------------------------------------------------


#: The paper's method exactly: IG_1 random, inherited chromosomes as they were, one greedy pass.
#: Our extensions (seed_from_start, shift_inherited, backtracks; all on by default) are measured
#: in benchmarks/bench_planner.py and docs/benchmarks.md, not here.
PAPER_SEEDING = {"seed_from_start": False, "shift_inherited": False, "backtracks": 0, "body_guidance": False,
                 "goal_postures": 0}


def _base_options(s: Settings) -> dict:
    opts = {"time_limit": s.time_limit, **PAPER_SEEDING}
    if s.population is not None:
        opts["population"] = s.population
    return opts


def comparison_jobs(s: Settings) -> list[dict]:
    """hga vs conventional, both collision checks, seeds 1..N on every example."""
    jobs = []
    motion = s.examples if s.motion_examples is None else s.motion_examples
    for example in s.examples:
        for check in CHECKS:
            if check == "motion" and example not in motion:
                continue
            n = s.seeds
            if check == "motion" and example in s.heavy and s.heavy_seeds:
                n = min(n, s.heavy_seeds)
            for mode in MODES:
                for seed in range(1, n + 1):
                    jobs.append({"example": example, "experiment": "comparison", "keep": seed == 1,
                                 "options": {**_base_options(s), "mode": mode, "collision_check": check, "seed": seed}})
    return jobs


def sweep_jobs(s: Settings) -> list[dict]:
    """Population (hga, the convergence example), inherit_fraction (hga) and smoothness_weight
    (both modes), with the paper's configuration check, seeds 1..sweep_seeds."""
    jobs = []
    base = {"time_limit": s.time_limit, "collision_check": "configuration", **PAPER_SEEDING}
    for pop in s.populations:
        for seed in range(1, s.sweep_seeds + 1):
            jobs.append({"example": s.convergence_example, "experiment": "population",
                         "options": {**base, "mode": "hga", "population": pop, "seed": seed}})
    for example in s.sweep_examples:
        for fraction in s.inherit_fractions:
            for seed in range(1, s.sweep_seeds + 1):
                jobs.append({"example": example, "experiment": "inherit",
                             "options": {**_base_options(s), **base, "mode": "hga", "inherit_fraction": fraction,
                                         "seed": seed}})
        for weight in s.smoothness_weights:
            for mode in MODES:
                for seed in range(1, s.sweep_seeds + 1):
                    jobs.append({"example": example, "experiment": "smoothness",
                                 "options": {**_base_options(s), **base, "mode": mode, "smoothness_weight": weight,
                                             "seed": seed}})
    return jobs


# --- statistics ---------------------------------------------------------------------------------


def _values(rows, key) -> list[float]:
    return [float(r[key]) for r in rows if r.get(key) is not None and math.isfinite(float(r[key]))]


def quartiles(values: Sequence[float]) -> tuple[float, float, float]:
    v = [x for x in values if x is not None and math.isfinite(x)]
    if not v:
        return (float("nan"),) * 3
    q = np.percentile(np.asarray(v, dtype=float), [25, 50, 75])
    return float(q[0]), float(q[1]), float(q[2])


def reached_generations(rows) -> list[int]:
    """Generations of every reached IG of every run (the paper's Fig. 13 leaves unreached ones out)."""
    return [g for r in rows for g, ok in zip(r["generations"], r["reached"]) if ok]


def _fmt(x: float, digits: int = 3) -> str:
    if x is None or not math.isfinite(x):
        return "–"
    if x != 0 and (abs(x) >= 1e4 or abs(x) < 1e-3):
        return f"{x:.2e}"
    return f"{x:.{digits}g}"


def _med(values, digits: int = 3) -> str:
    """``median [q1, q3]``."""
    q1, q2, q3 = quartiles(values)
    if not math.isfinite(q2):
        return "–"
    return f"{_fmt(q2, digits)} [{_fmt(q1, digits)}, {_fmt(q3, digits)}]"


def _first_generations(rows) -> list[int]:
    """Generations of IG 1 per run; an unreached IG 1 counts as max_generations (censored)."""
    return [r["generations"][0] if r["reached"][0] else (r["max_generations"] or 600) for r in rows if r["generations"]]


def _ok(rows) -> str:
    """``reached/n; success/n``."""
    return f"{sum(_all_reached(r) for r in rows)}/{len(rows)}; {sum(r['success'] for r in rows)}/{len(rows)}"


def _all_reached(r) -> bool:
    return bool(r["reached"]) and all(r["reached"]) and len(r["reached"]) == r["goal_count"]


def select(runs, **match) -> list[dict]:
    return [r for r in runs if all(r.get(k) == v for k, v in match.items())]


def reduction(hga: float, conventional: float) -> float:
    """1 - hga / conventional (0.5 = hga is half of conventional)."""
    if not (math.isfinite(hga) and math.isfinite(conventional)) or conventional <= 0:
        return float("nan")
    return 1.0 - hga / conventional


def variation_verdict(r: float) -> str:
    """The paper: the hga variation is about 50% lower."""
    if not math.isfinite(r):
        return "not measured"
    if r > 0.65:
        return f"**exceeded** ({r:.0%} lower)"
    if r >= 0.35:
        return f"**reproduced** ({r:.0%} lower)"
    if r > 0:
        return f"**not reproduced**: only {r:.0%} lower"
    return f"**not reproduced**: hga is {-r:.0%} higher"


# --- the report ---------------------------------------------------------------------------------


@dataclass
class Report:
    settings: Settings
    runs: list
    out: Path
    figures: dict = field(default_factory=dict)
    seconds: float = 0.0
    quick: bool = False
    #: how the report reaches the figures ("reproduction/" beside the folder, "" inside it)
    prefix: str = ""
    revision: str = ""

    def comparison(self, example, check, mode):
        return select(self.runs, experiment="comparison", example=example, check=check, mode=mode)


def _revision() -> str:
    """The package version and, when run inside the repository, its commit."""
    from . import __version__

    try:
        here = Path(__file__).resolve().parent
        for where in (Path.cwd(), here):
            run = subprocess.run(["git", "-C", str(where), "rev-parse", "--short", "HEAD"], capture_output=True, text=True)
            if run.returncode == 0:
                dirty = subprocess.run(["git", "-C", str(where), "status", "--porcelain", "--untracked-files=no"],
                                       capture_output=True, text=True).stdout.strip()
                return f"hgaplan {__version__}, commit {run.stdout.strip()}" + (" (with uncommitted changes)" if dirty else "")
    except OSError:
        pass
    return f"hgaplan {__version__}"


def _machine() -> str:
    from .runner import cpu_model

    cpu = cpu_model(platform.processor() or platform.machine())
    return f"{cpu}, {os.cpu_count()} logical cores, {platform.system()} {platform.release()}, Python {platform.python_version()}"


def make_figures(report: Report) -> None:
    """All PNGs and the GIF into ``report.out``; ``report.figures`` maps a key to the file name."""
    import hgaplan

    from . import figures, plotting

    out = report.out
    s = report.settings
    fig_names = report.figures

    def scenario(example):
        return hgaplan.load_scenario(hgaplan.example_path(example))

    # Figures 2-4: the decomposition, the graph and the route.
    for example in ("three_obstacles", "u_obstacle"):
        if example in s.examples:
            name = f"global_{example}.png"
            figures.save(plotting.global_path_figure(scenario(example), figsize=(13.0, 3.6)), out / name, dpi=72)
            fig_names[f"global:{example}"] = name
    for example in s.examples:
        sc = scenario(example)
        for check in CHECKS:
            docs = {}
            for mode in MODES:
                kept = [r for r in report.comparison(example, check, mode) if "document" in r]
                if kept:
                    docs[mode] = kept[0]["document"]
            if len(docs) == 2:
                name = f"trajectories_{example}_{check}.png"
                fig = figures.trajectories_figure(sc, docs, suptitle=f"{example}, collision_check={check}, seed 1")
                figures.save(fig, out / name, dpi=64)
                fig_names[f"trajectories:{example}:{check}"] = name
            by_mode = {mode: report.comparison(example, check, mode) for mode in MODES}
            if all(by_mode.values()):
                name = f"variation_{example}_{check}.png"
                n = len(by_mode["hga"])
                fig = figures.variation_bars(by_mode, title=f"{example} ({check} check): link variation, median and IQR over {n} seeds")
                figures.save(fig, out / name, dpi=72)
                fig_names[f"variation:{example}:{check}"] = name
                name = f"generations_{example}_{check}.png"
                fig = figures.generations_figure(by_mode, title=f"{example} ({check} check): generations per IG")
                figures.save(fig, out / name, dpi=72)
                fig_names[f"generations:{example}:{check}"] = name
    pops = {p: select(report.runs, experiment="population", population=p) for p in s.populations}
    if any(pops.values()):
        max_gen = max((r["max_generations"] or 600) for rows in pops.values() for r in rows)
        fig = figures.convergence_figure(pops, max_gen, title=f"{s.convergence_example}: convergence against population (hga, configuration check)")
        figures.save(fig, out / "convergence.png", dpi=72)
        fig_names["convergence"] = "convergence.png"
    for example in s.sweep_examples:
        rows = select(report.runs, experiment="inherit", example=example)
        if rows:
            vals = list(s.inherit_fractions)
            series = {"avg link variation (rad)": [_values(select(rows, inherit_fraction=v), "average_variation") for v in vals]}
            fig = figures.sweep_figure(vals, series, xlabel="inherit_fraction", ylabel="rad", title=f"{example}: inherited fraction (hga)")
            figures.save(fig, out / f"inherit_{example}.png", dpi=72)
            fig_names[f"inherit:{example}"] = f"inherit_{example}.png"
        rows = select(report.runs, experiment="smoothness", example=example)
        if rows:
            vals = list(s.smoothness_weights)
            series = {mode: [_values(select(rows, mode=mode, smoothness_weight=v), "average_variation") for v in vals] for mode in MODES}
            fig = figures.sweep_figure(vals, series, xlabel="smoothness_weight", ylabel="avg link variation (rad)",
                                       title=f"{example}: smoothness weight", logx=True)
            figures.save(fig, out / f"smoothness_{example}.png", dpi=72)
            fig_names[f"smoothness:{example}"] = f"smoothness_{example}.png"
    # the kept plan (seed 1) of hga with the motion check, successful if there is one
    kept = [r for check in ("motion", "configuration") for r in report.comparison(s.gif_example, check, "hga")
            if "document" in r and r["document"].get("configurations")]
    kept.sort(key=lambda r: (not r["success"], r["check"] != "motion"))
    if kept:
        figures.save_animation(scenario(s.gif_example), kept[0]["document"], out / f"plan_{s.gif_example}.gif")
        fig_names["gif"] = f"plan_{s.gif_example}.gif"


def _img(report: Report, key: str, alt: str) -> str:
    name = report.figures.get(key)
    return f"![{alt}]({report.prefix}{name})" if name else ""


def write_report(report: Report, path: Path) -> str:
    """The Markdown report; images are referenced as ``report.prefix + <file>``: no prefix inside the
    output folder, the folder's path relative to the report elsewhere (``--report``)."""
    s = report.settings
    L: list[str] = []
    add = L.append
    runs = report.runs
    n_runs = len(runs)
    add("# Reproducing the paper's experiments" + (" (quick run)" if report.quick else ""))
    add("")
    add(f"Generated by `python -m hgaplan reproduce{' --quick' if report.quick else ''}` "
        f"on {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())} ({report.revision}): {n_runs} plans in {_duration(report.seconds)} "
        f"on {_machine()}. The machine is shared with other work, so times are noisy; they are medians, "
        "and each plan runs single-threaded with two plans at a time.")
    add("")
    add(f"Seeds 1..{s.seeds} per example, mode and collision check (the costly motion-check runs of "
        f"{', '.join(s.heavy)} use {s.heavy_seeds}); sweeps use seeds 1..{s.sweep_seeds}. Every plan has a "
        f"time limit of {s.time_limit:g} s (a plan that hits it counts as failed). Values are `median [25th, 75th percentile]` over seeds. "
        "*hga*: each IG's initial population inherits `inherit_fraction` of the previous IG's last "
        "generation, IG_1's is random, one greedy pass (the paper's method: `seed_from_start`, "
        "`shift_inherited` false and `backtracks` 0; our defaults go past it and are measured in "
        "docs/benchmarks.md); *conventional*: a random population for every IG. "
        "*configuration* check: a chromosome is valid when the configuration is collision-free (the paper); "
        "*motion* check: the joint-space motion from the previous configuration must be collision-free too "
        "(certified; our default). Invalid configurations and motions are counted by an independent re-check "
        "of the finished trajectory.")
    add("")

    # --- claims ---
    add("## The paper's claims next to our measurements")
    add("")
    add("| claim (paper) | measured | verdict |")
    add("|---|---|---|")
    paper = [e for e in PAPER_EXAMPLES if e in s.examples]
    for check in CHECKS:
        for example in s.examples:
            h, c = report.comparison(example, check, "hga"), report.comparison(example, check, "conventional")
            if not h or not c:
                continue
            mh, mc = quartiles(_values(h, "average_variation"))[1], quartiles(_values(c, "average_variation"))[1]
            r = reduction(mh, mc)
            tag = "Figs. 8, 9, 12" if example in paper else "beyond the paper"
            add(f"| hga's link variation ~50% below conventional ({tag}): {example}, {check} check | "
                f"{_fmt(mh)} vs {_fmt(mc)} rad | {variation_verdict(r)} |")
    for check in CHECKS:
        gh = [g for e in s.examples for g in reached_generations(report.comparison(e, check, "hga"))]
        gc = [g for e in s.examples for g in reached_generations(report.comparison(e, check, "conventional"))]
        if gh and gc:
            mh, mc = quartiles(gh)[1], quartiles(gc)[1]
            ah, ac = float(np.mean(gh)), float(np.mean(gc))
            ratio = ac / ah if ah > 0 else float("inf")
            if ratio >= 1.5:
                verdict = f"**reproduced** ({ratio:.2g}x fewer on average)"
            elif ratio > 1.05:
                verdict = (f"**reproduced only marginally** ({ratio:.2g}x fewer on average): from a random population our GA "
                           f"already reaches most IGs in about {_fmt(mc)} generations, leaving inheritance little to save")
            elif ratio < 0.95:
                verdict = f"**not reproduced**: conventional needs {1 / ratio:.2g}x fewer"
            else:
                verdict = "**not reproduced**: about equal"
            add(f"| hga needs fewer generations per IG (Fig. 13), {check} check, all examples, reached IGs | "
                f"median {_fmt(mh)} vs {_fmt(mc)}, mean {_fmt(ah)} vs {_fmt(ac)} ({len(gh)} / {len(gc)} IGs) | {verdict} |")
    for check in CHECKS:
        rows_h = [r for e in s.examples for r in report.comparison(e, check, "hga")]
        rows_c = [r for e in s.examples for r in report.comparison(e, check, "conventional")]
        if not rows_h or not rows_c:
            continue
        bad_h = sum(r["invalid_configurations"] for r in rows_h), sum(r["invalid_motions"] for r in rows_h)
        bad_c = sum(r["invalid_configurations"] for r in rows_c), sum(r["invalid_motions"] for r in rows_c)
        plans_h = sum(1 for r in rows_h if r["invalid_configurations"] or r["invalid_motions"])
        plans_c = sum(1 for r in rows_c if r["invalid_configurations"] or r["invalid_motions"])
        if sum(bad_h) == 0 and sum(bad_c) > 0:
            verdict = "**reproduced**"
        elif sum(bad_h) == 0 and sum(bad_c) == 0:
            verdict = "**not reproduced**: neither produced any (the GA only accepts valid chromosomes for reached IGs)"
        elif bad_h[0] == 0 and bad_c[0] == 0 and bad_h[1] < bad_c[1]:
            verdict = ("**not reproduced** as stated: neither mode left an invalid configuration in these "
                       "runs; the motions between configurations, which the paper does not "
                       f"check, are invalid in both, hga fewer ({bad_h[1]} vs {bad_c[1]})")
        elif sum(bad_h) < sum(bad_c):
            verdict = f"**not reproduced** as stated: hga has fewer, but not none ({plans_h} of {len(rows_h)} plans)"
        else:
            verdict = "**not reproduced**: hga has as many or more"
        add(f"| conventional produces infeasible configurations, hga none (Figs. 11, 13), {check} check | "
            f"configurations / motions invalid: hga {bad_h[0]} / {bad_h[1]} in {plans_h} of {len(rows_h)} plans; "
            f"conventional {bad_c[0]} / {bad_c[1]} in {plans_c} of {len(rows_c)} plans | {verdict} |")
    for check in CHECKS:
        th = [x for e in s.examples for x in _values(report.comparison(e, check, "hga"), "seconds")]
        tc = [x for e in s.examples for x in _values(report.comparison(e, check, "conventional"), "seconds")]
        if th and tc:
            mh, mc = quartiles(th)[1], quartiles(tc)[1]
            ratio = mc / mh if mh > 0 else float("inf")
            verdict = (f"**reproduced** (hga {ratio:.2g}x faster)" if ratio >= 1.5 else
                       f"**reproduced only marginally** (hga {ratio:.2g}x faster)" if ratio > 1.05 else
                       "**not reproduced**: about equal" if ratio >= 0.95 else f"**not reproduced**: hga {1 / ratio:.2g}x slower")
            add(f"| the conventional GA needs more time (Conclusion), {check} check, all plans | median "
                f"{_fmt(mh)} s vs {_fmt(mc)} s | {verdict} |")
    pops = [(p, select(runs, experiment="population", population=p)) for p in s.populations]
    pops = [(p, rows) for p, rows in pops if rows]
    if pops:
        med = [quartiles(reached_generations(rows))[1] for _, rows in pops]
        first = [quartiles(_first_generations(rows))[1] for _, rows in pops]
        trend = " -> ".join(f"{p}: {_fmt(m)}" for (p, _), m in zip(pops, first))
        falling = all(b <= a * 1.05 for a, b in zip(first, first[1:])) and first[-1] < first[0]
        verdict = ("**reproduced**: generations to converge fall with the population" if falling else
                   "**not reproduced**: no steady fall with the population")
        add(f"| convergence depends strongly on the population size (Fig. 14), {s.convergence_example} | "
            f"median generations for IG 1 (random start) by population {trend}; all IGs "
            f"{' -> '.join(_fmt(m) for m in med)} | {verdict} |")
    if "three_link_40" in s.examples:
        conf = report.comparison("three_link_40", "configuration", "hga")
        motion = report.comparison("three_link_40", "motion", "hga")
        if conf or motion:
            reached = sum(_all_reached(r) for r in conf)
            ok = sum(r["success"] for r in motion)
            igs = quartiles(_values(conf + motion, "goal_count"))[1]
            if conf and reached >= 0.9 * len(conf):
                verdict = "**reproduced** with the paper's check" + (
                    "" if not motion or ok >= 0.9 * len(motion) else f"; with the motion check {len(motion) - ok} of {len(motion)} fail")
            else:
                verdict = f"**not reproduced**: {len(conf) - reached} of {len(conf)} plans leave IGs unreached"
            add(f"| a 3-gene chromosome plans a 40-configuration trajectory (Fig. 16) | {_fmt(igs)} IGs; configuration check: "
                f"every IG reached in {reached} of {len(conf)} hga plans; motion check: {ok} of {len(motion)} plans fully valid | {verdict} |")
    if "narrow_passage" in s.examples:
        cells = {}
        for mode in MODES:
            conf = report.comparison("narrow_passage", "configuration", mode)
            motion = report.comparison("narrow_passage", "motion", mode)
            cells[mode] = (sum(_all_reached(r) for r in conf), len(conf), sum(r["success"] for r in motion), len(motion))
        h, c = cells["hga"], cells["conventional"]
        if h[1] and h[3]:
            good = h[0] >= 0.9 * h[1] and h[2] >= 0.9 * h[3]
            verdict = ("**reproduced**" if good else
                       f"**not reproduced reliably**: hga completes only {h[2]} of {h[3]} motion-checked plans "
                       f"(IGs left unreached after 600 generations once the inherited population is stuck), "
                       f"though it beats conventional ({c[2]} of {c[3]})" if h[2] > c[2] else
                       f"**not reproduced**: hga completes {h[2]} of {h[3]}, conventional {c[2]} of {c[3]}")
            add(f"| the hga works well through a narrow passage in a crowded workspace (Fig. 15) | every IG reached "
                f"(configuration check): hga {h[0]}/{h[1]}, conventional {c[0]}/{c[1]}; full success (motion check): "
                f"hga {h[2]}/{h[3]}, conventional {c[2]}/{c[3]} | {verdict} |")
    for check in CHECKS:
        worse, better = [], []
        total = {m: [0, 0] for m in MODES}
        for example in s.examples:
            h, c = report.comparison(example, check, "hga"), report.comparison(example, check, "conventional")
            if not h or not c:
                continue
            key = "success" if check == "motion" else None
            sh = sum(r["success"] if key else _all_reached(r) for r in h)
            sc = sum(r["success"] if key else _all_reached(r) for r in c)
            total["hga"][0] += sh
            total["hga"][1] += len(h)
            total["conventional"][0] += sc
            total["conventional"][1] += len(c)
            (worse if sh < sc else better if sh > sc else []).append(f"{example} {sh}/{len(h)} vs {sc}/{len(c)}")
        if total["hga"][1]:
            what = "full success" if check == "motion" else "every IG reached"
            add(f"| (not a claim of the paper) success rate, {check} check: {what} | hga {total['hga'][0]}/{total['hga'][1]}, "
                f"conventional {total['conventional'][0]}/{total['conventional'][1]} | "
                + (f"hga lower on {'; '.join(worse)}" if worse else "hga never lower")
                + (f"; higher on {'; '.join(better)}" if better else "") + " |")
    add("")
    add("Notes. *Success* requires every IG reached and every configuration and motion valid on re-check, so "
        "with the configuration check (which does not look at motions while planning) most plans of both modes "
        "fail on invalid motions; the tables give \"every IG reached\" as the paper's notion of success. "
        "Generations per IG count reached IGs only, as the paper's Figure 13 does. Plans that hit the time "
        "limit (shared machine: two plans at a time while other work ran) count as failures; the failure "
        "reasons are listed per example.")
    add("")

    # --- examples ---
    add("## The example scenes")
    add("")
    add("| example | scene | IGs | hga success (configuration / motion check) | conventional success |")
    add("|---|---|---|---|---|")
    for example in s.examples:
        cells = []
        for mode in MODES:
            parts = []
            for check in CHECKS:
                rows = report.comparison(example, check, mode)
                parts.append(f"{sum(r['success'] for r in rows)}/{len(rows)}" if rows else "–")
            cells.append(" / ".join(parts))
        igs = quartiles(_values(select(runs, experiment="comparison", example=example), "goal_count"))[1]
        add(f"| `{example}` | {DESCRIPTIONS.get(example, '')} | {_fmt(igs)} | {cells[0]} | {cells[1]} |")
    add("")
    for key, title in (("global:three_obstacles", "three_obstacles: free links and numbered regions (Fig. 2), graph (Fig. 3), route and IGs (Fig. 4)"),
                       ("global:u_obstacle", "u_obstacle: the same for the non-convex obstacle")):
        if key in report.figures:
            add(f"{title}:")
            add("")
            add(_img(report, key, title))
            add("")

    # --- per example ---
    add("## hga against the conventional GA, per example")
    add("")
    for example in s.examples:
        add(f"### {example}")
        add("")
        add(DESCRIPTIONS.get(example, ""))
        add("")
        for check in CHECKS:
            h, c = report.comparison(example, check, "hga"), report.comparison(example, check, "conventional")
            if not h or not c:
                continue
            add(f"**{check} check** ({len(h)} seeds per mode)")
            add("")
            add("| measure | hga | conventional |")
            add("|---|---|---|")
            add(f"| success (every IG reached, every configuration and motion valid) | {sum(r['success'] for r in h)}/{len(h)} | "
                f"{sum(r['success'] for r in c)}/{len(c)} |")
            add(f"| every IG reached | {sum(_all_reached(r) for r in h)}/{len(h)} | "
                f"{sum(_all_reached(r) for r in c)}/{len(c)} |")
            add(f"| average link variation (rad) | {_med(_values(h, 'average_variation'))} | {_med(_values(c, 'average_variation'))} |")
            k = len(h[0]["link_variation"])
            if k <= 8:
                for i in range(k):
                    vh = [r["link_variation"][i] for r in h if r["link_variation"]]
                    vc = [r["link_variation"][i] for r in c if r["link_variation"]]
                    add(f"| link {i + 1} variation (rad) | {_med(vh)} | {_med(vc)} |")
            add(f"| generations per reached IG | {_med(reached_generations(h))} | {_med(reached_generations(c))} |")
            add(f"| generations per plan (all IGs, unreached ones included) | {_med([sum(r['generations']) for r in h])} | "
                f"{_med([sum(r['generations']) for r in c])} |")
            add(f"| IGs not reached (all seeds) | {sum(len(r['reached']) - sum(r['reached']) for r in h)} | "
                f"{sum(len(r['reached']) - sum(r['reached']) for r in c)} |")
            add(f"| invalid configurations (sum; plans with any) | {sum(r['invalid_configurations'] for r in h)}; "
                f"{sum(1 for r in h if r['invalid_configurations'])} | {sum(r['invalid_configurations'] for r in c)}; "
                f"{sum(1 for r in c if r['invalid_configurations'])} |")
            add(f"| invalid motions (sum; plans with any) | {sum(r['invalid_motions'] for r in h)}; "
                f"{sum(1 for r in h if r['invalid_motions'])} | {sum(r['invalid_motions'] for r in c)}; "
                f"{sum(1 for r in c if r['invalid_motions'])} |")
            add(f"| total joint change (rad) | {_med(_values(h, 'total_joint_change'))} | {_med(_values(c, 'total_joint_change'))} |")
            add(f"| end-effector path length | {_med(_values(h, 'end_effector_path_length'))} | {_med(_values(c, 'end_effector_path_length'))} |")
            add(f"| minimum clearance | {_med(_values(h, 'min_clearance'))} | {_med(_values(c, 'min_clearance'))} |")
            add(f"| plan time (s) | {_med(_values(h, 'seconds'))} | {_med(_values(c, 'seconds'))} |")
            add("")
            for key, alt in ((f"trajectories:{example}:{check}", "trajectories"), (f"variation:{example}:{check}", "variation"),
                             (f"generations:{example}:{check}", "generations per IG")):
                if key in report.figures:
                    add(_img(report, key, f"{example} {check}: {alt}"))
                    add("")
            failures = {}
            for r in h + c:
                if r["reason"]:
                    key = (r["mode"], re.sub(r"\d+(\.\d+)?(e-?\d+)?", "#", r["reason"]))
                    failures[key] = failures.get(key, 0) + 1
            if failures:
                add("Failure reasons (numbers as #): " + "; ".join(
                    f"{mode} {n}x `{text}`" for (mode, text), n in sorted(failures.items(), key=lambda kv: (kv[0][0] != "hga", -kv[1]))))
                add("")

    # --- convergence ---
    if pops:
        add("## Convergence against the population size (Fig. 14)")
        add("")
        add("The planner reports, per IG, the generations used and whether the IG was reached, but not the "
            "best fitness of every generation; the convergence curves are therefore the share of IGs reached "
            "within g generations (an empirical distribution of generations-to-reach), for IG 1, whose "
            "population is random as in any GA, and for all IGs. *Asked of the planner*: a per-generation "
            "best-fitness history in `per_goal` would allow the paper's exact Figure 14.")
        add("")
        add(f"{s.convergence_example}, hga, configuration check, seeds 1..{s.sweep_seeds}:")
        add("")
        add("| population | every IG reached; full success | generations IG 1 (unreached = max) | generations per reached IG | evaluations per plan | plan time (s) |")
        add("|---|---|---|---|---|---|")
        for p, rows in pops:
            first = _first_generations(rows)
            add(f"| {p} | {_ok(rows)} | {_med(first)} | {_med(reached_generations(rows))} | "
                f"{_med(_values(rows, 'evaluations'))} | {_med(_values(rows, 'seconds'))} |")
        add("")
        add(_img(report, "convergence", "convergence"))
        add("")

    # --- sweeps ---
    for example in s.sweep_examples:
        rows = select(runs, experiment="inherit", example=example)
        if rows:
            add(f"## Effect of `inherit_fraction` ({example}, hga, configuration check)")
            add("")
            add("| inherit_fraction | every IG reached; full success | average link variation (rad) | generations per reached IG | invalid motions (sum) | plan time (s) |")
            add("|---|---|---|---|---|---|")
            for v in s.inherit_fractions:
                rs = select(rows, inherit_fraction=v)
                add(f"| {v:g} | {_ok(rs)} | {_med(_values(rs, 'average_variation'))} | "
                    f"{_med(reached_generations(rs))} | {sum(r['invalid_motions'] for r in rs)} | {_med(_values(rs, 'seconds'))} |")
            add("")
            add(_img(report, f"inherit:{example}", "inherit fraction"))
            add("")
        rows = select(runs, experiment="smoothness", example=example)
        if rows:
            add(f"## Effect of `smoothness_weight` ({example}, configuration check; our extension, 0 = the paper)")
            add("")
            add("| smoothness_weight | mode | every IG reached; full success | average link variation (rad) | generations per reached IG | plan time (s) |")
            add("|---|---|---|---|---|---|")
            for v in s.smoothness_weights:
                for mode in MODES:
                    rs = select(rows, smoothness_weight=v, mode=mode)
                    add(f"| {v:g} | {mode} | {_ok(rs)} | {_med(_values(rs, 'average_variation'))} | "
                        f"{_med(reached_generations(rs))} | {_med(_values(rs, 'seconds'))} |")
            add("")
            add(_img(report, f"smoothness:{example}", "smoothness weight"))
            add("")
    if "gif" in report.figures:
        add(f"## One plan, animated ({s.gif_example}, hga, seed 1)")
        add("")
        add(_img(report, "gif", "animation"))
        add("")
    text = "\n".join(L) + "\n"
    path.write_text(text, encoding="utf-8")
    return text


# --- the command --------------------------------------------------------------------------------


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
    revision = _revision()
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
        runs = _run_all(comparison_jobs(s), workers, "hga vs conventional")
        runs += _run_all(sweep_jobs(s), workers, "population/inherit/smooth")
        report = Report(settings=s, runs=runs, out=out, quick=args.quick, revision=revision)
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
          f"time:    {_duration(report.seconds)}", file=sys.stderr)
    return 0
