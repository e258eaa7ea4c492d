"""Figures of the reproduction report (matplotlib, no pyplot: every function builds a Figure).

Each function takes plain data (scenarios and plan result documents as parsed from the JSON of
``hga_plan plan`` / ``Plan.to_json()``, and lists of run summaries) and returns a
``matplotlib.figure.Figure``; ``save(fig, path)`` writes it at a modest size; :func:`make_figures`
draws them all for a report. The decomposition figures (the paper's Figures 2 to 4) and the
animated GIF come from :mod:`hgaplan.plotting`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Mapping, Optional, Sequence

import numpy as np

from .. import plotting
from ..experiments import finite_values, quartiles, select
from .settings import CHECKS, MODES

MODE_STYLE = {
    "hga": {"color": "tab:blue", "label": "hga (inherited population)"},
    "conventional": {"color": "tab:red", "label": "conventional GA (random population)"},
}


def _figure(figsize):
    from matplotlib.figure import Figure

    return Figure(figsize=figsize, layout="constrained")


def save(fig, path: Path, dpi: int = 80) -> Path:
    """Write a figure as PNG (the canvas is Agg's; no GUI backend is touched)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    FigureCanvasAgg(fig)
    fig.savefig(path, dpi=dpi)
    return Path(path)


def arm_points(scenario, configurations) -> np.ndarray:
    """(n, k+1, 2) joint positions of n configurations."""
    q = np.asarray(configurations, dtype=float).reshape(-1, scenario.dof)
    return np.asarray(scenario.forward_batch(q)).reshape(len(q), scenario.dof + 1, 2)


def plot_trajectory(scenario, document: Mapping[str, Any], ax, *, every: int = 1, title: Optional[str] = None):
    """The arm's configurations overlaid on the workspace, light to dark along the trajectory
    (the paper's Figures 7, 10, 11, 15, 16); invalid configurations drawn in red."""
    from matplotlib.collections import LineCollection

    plotting.plot_workspace(scenario, ax)
    configurations = document.get("configurations") or []
    if not configurations:
        return ax
    points = arm_points(scenario, configurations)
    n = len(points)
    keep = sorted(set(range(0, n, max(1, every))) | {n - 1})
    shades = [0.25 + 0.75 * i / max(1, n - 1) for i in keep]
    import matplotlib

    cmap = matplotlib.colormaps["Blues"]
    colours = [cmap(s) for s in shades]
    bad = [i for i in keep if scenario.collides(configurations[i])]
    for i in bad:
        colours[keep.index(i)] = (0.85, 0.1, 0.1, 1.0)
    ax.add_collection(LineCollection([points[i] for i in keep], colors=colours, linewidths=0.8, zorder=4))
    tips = points[:, -1, :]
    ax.plot(tips[:, 0], tips[:, 1], color="black", linewidth=0.6, zorder=5)
    igs = np.asarray(document.get("intermediate_goals") or [], dtype=float).reshape(-1, 2)
    if len(igs):
        ax.scatter(igs[:, 0], igs[:, 1], s=5, color="tab:orange", zorder=6)
    ax.scatter([scenario.goal[0]], [scenario.goal[1]], marker="*", s=70, color="gold", edgecolor="black", zorder=7)
    ax.scatter([scenario.base[0]], [scenario.base[1]], marker="s", s=20, color="black", zorder=7)
    if title:
        ax.set_title(title, fontsize=9)
    return ax


def trajectories_figure(scenario, documents: Mapping[str, Mapping[str, Any]], *, suptitle: str = ""):
    """One panel per mode (hga, conventional) with the planned trajectory of the same seed."""
    fig = _figure((5.0 * len(documents), 3.6))
    axes = np.atleast_1d(fig.subplots(1, len(documents)))
    for ax, (mode, doc) in zip(axes, documents.items()):
        m = doc.get("metrics", {})
        status = "success" if doc.get("success") else "failed"
        plot_trajectory(scenario, doc, ax,
                        title=f"{mode}: {status}, avg link variation {m.get('average_variation', float('nan')):.3f} rad, "
                              f"{m.get('invalid_configurations', 0)} bad conf., {m.get('invalid_motions', 0)} bad motions")
        ax.tick_params(labelsize=7)
    if suptitle:
        fig.suptitle(suptitle, fontsize=10)
    return fig


def variation_bars(runs_by_mode: Mapping[str, Sequence[Mapping[str, Any]]], *, title: str = ""):
    """Per-link average variation between contiguous configurations, median over seeds with the
    interquartile range, hga next to conventional; the last group is the average of the links
    (the paper's Figures 8, 9 and 12)."""
    fig = _figure((6.4, 3.2))
    ax = fig.add_subplot(1, 1, 1)
    modes = list(runs_by_mode)
    k = max((len(r["link_variation"]) for rs in runs_by_mode.values() for r in rs), default=0)
    x = np.arange(k + 1)
    width = 0.8 / max(1, len(modes))
    for j, mode in enumerate(modes):
        rows = [r for r in runs_by_mode[mode] if r.get("link_variation")]
        med, lo, hi = [], [], []
        for i in range(k + 1):
            vals = [r["average_variation"] if i == k else r["link_variation"][i] for r in rows]
            q1, q2, q3 = quartiles(vals)
            med.append(q2), lo.append(q2 - q1), hi.append(q3 - q2)
        style = MODE_STYLE.get(mode, {"color": f"C{j}", "label": mode})
        ax.bar(x + (j - (len(modes) - 1) / 2) * width, med, width, yerr=[lo, hi], capsize=2,
               color=style["color"], alpha=0.8, label=f"{style['label']} (n={len(rows)})")
    ax.set_xticks(x, [f"link {i + 1}" for i in range(k)] + ["average"], fontsize=7)
    ax.set_ylabel("variation per step (rad)", fontsize=8)
    ax.legend(fontsize=7)
    ax.set_title(title, fontsize=9)
    return fig


def generations_figure(runs_by_mode: Mapping[str, Sequence[Mapping[str, Any]]], *, title: str = ""):
    """Generations needed per IG (reached IGs only, as in the paper's Figure 13): the median over
    seeds and the interquartile band, per IG index."""
    fig = _figure((6.4, 3.0))
    ax = fig.add_subplot(1, 1, 1)
    for j, (mode, rows) in enumerate(runs_by_mode.items()):
        n = max((len(r["generations"]) for r in rows), default=0)
        stats = []
        for i in range(n):
            vals = [r["generations"][i] for r in rows if i < len(r["generations"]) and r["reached"][i]]
            stats.append(quartiles(vals))
        s = np.asarray(stats).reshape(-1, 3)
        style = MODE_STYLE.get(mode, {"color": f"C{j}", "label": mode})
        ig = np.arange(1, n + 1)
        ax.plot(ig, s[:, 1], marker="o", markersize=2.5, color=style["color"], label=style["label"])
        ax.fill_between(ig, s[:, 0], s[:, 2], color=style["color"], alpha=0.2)
    ax.set_yscale("log")
    ax.set_xlabel("intermediate goal", fontsize=8)
    ax.set_ylabel("generations to reach (log)", fontsize=8)
    ax.legend(fontsize=7)
    ax.set_title(title, fontsize=9)
    return fig


def reach_curve(rows: Sequence[Mapping[str, Any]], max_generations: int, *, first_only: bool = False) -> np.ndarray:
    """Share of IGs reached within g generations, g = 0 .. max_generations (unreached IGs and IGs
    the plan never attempted count as not reached)."""
    gens = []
    total = 0
    for r in rows:
        pairs = list(zip(r["generations"], r["reached"]))[: 1 if first_only else None]
        total += 1 if first_only else max(r.get("goal_count", len(pairs)), len(pairs))
        gens += [g for g, ok in pairs if ok]
    g = np.sort(np.asarray(gens, dtype=float))
    grid = np.arange(max_generations + 1)
    return np.searchsorted(g, grid, side="right") / max(1, total)


def convergence_figure(rows_by_population: Mapping[int, Sequence[Mapping[str, Any]]], max_generations: int,
                       *, title: str = ""):
    """Convergence for several population sizes (the paper's Figure 14, measured from what the
    plans report): the share of IGs reached within g generations, for the first IG (random start)
    and for all IGs."""
    import matplotlib

    fig = _figure((8.4, 3.0))
    axes = fig.subplots(1, 2)
    cmap = matplotlib.colormaps["viridis"]
    pops = sorted(rows_by_population)
    for j, pop in enumerate(pops):
        colour = cmap(j / max(1, len(pops) - 1))
        for ax, first in zip(axes, (True, False)):
            curve = reach_curve(rows_by_population[pop], max_generations, first_only=first)
            ax.plot(np.arange(len(curve)), curve, color=colour, label=f"population {pop}")
    for ax, name in zip(axes, ("IG 1 (random initial population)", "all IGs")):
        ax.set_xscale("symlog", linthresh=10)
        ax.set_xlabel("generations", fontsize=8)
        ax.set_ylabel("share reached", fontsize=8)
        ax.set_ylim(0, 1.02)
        ax.set_title(name, fontsize=9)
        ax.tick_params(labelsize=7)
    axes[1].legend(fontsize=7)
    if title:
        fig.suptitle(title, fontsize=10)
    return fig


def sweep_figure(values: Sequence[float], series: Mapping[str, Sequence[Sequence[float]]], *, xlabel: str,
                 ylabel: str, title: str = "", logx: bool = False):
    """Median and interquartile range of a measure against a swept option, one line per series."""
    fig = _figure((4.4, 3.0))
    ax = fig.add_subplot(1, 1, 1)
    xs = np.asarray(values, dtype=float)
    for j, (name, per_value) in enumerate(series.items()):
        q = np.asarray([quartiles(v) for v in per_value]).reshape(-1, 3)
        colour = MODE_STYLE.get(name, {}).get("color", f"C{j}")
        ax.plot(xs, q[:, 1], marker="o", markersize=3, color=colour, label=name)
        ax.fill_between(xs, q[:, 0], q[:, 2], color=colour, alpha=0.2)
    if logx:
        ax.set_xscale("symlog", linthresh=min(v for v in values if v > 0) if any(v > 0 for v in values) else 1)
    ax.set_xlabel(xlabel, fontsize=8)
    ax.set_ylabel(ylabel, fontsize=8)
    ax.legend(fontsize=7)
    ax.tick_params(labelsize=7)
    ax.set_title(title, fontsize=9)
    return fig


def make_figures(report) -> None:
    """All PNGs and the GIF of a :class:`hgaplan.reproduce.report.Report` into ``report.out``;
    ``report.figures`` maps a key to the file name."""
    import hgaplan

    out = report.out
    s = report.settings
    fig_names = report.figures

    def scenario(example):
        return hgaplan.load_scenario(hgaplan.example_path(example))

    # Figures 2-4: the decomposition, the graph and the route.
    for example in ("three_obstacles", "u_obstacle"):
        if example in s.examples:
            name = f"global_{example}.png"
            save(plotting.global_path_figure(scenario(example), figsize=(13.0, 3.6)), out / name, dpi=72)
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
                fig = trajectories_figure(sc, docs, suptitle=f"{example}, collision_check={check}, seed 1")
                save(fig, out / name, dpi=64)
                fig_names[f"trajectories:{example}:{check}"] = name
            by_mode = {mode: report.comparison(example, check, mode) for mode in MODES}
            if all(by_mode.values()):
                name = f"variation_{example}_{check}.png"
                n = len(by_mode["hga"])
                fig = variation_bars(by_mode, title=f"{example} ({check} check): link variation, median and IQR over {n} seeds")
                save(fig, out / name, dpi=72)
                fig_names[f"variation:{example}:{check}"] = name
                name = f"generations_{example}_{check}.png"
                fig = generations_figure(by_mode, title=f"{example} ({check} check): generations per IG")
                save(fig, out / name, dpi=72)
                fig_names[f"generations:{example}:{check}"] = name
    pops = {p: select(report.runs, experiment="population", population=p) for p in s.populations}
    if any(pops.values()):
        max_gen = max((r["max_generations"] or 600) for rows in pops.values() for r in rows)
        fig = convergence_figure(pops, max_gen, title=f"{s.convergence_example}: convergence against population (hga, configuration check)")
        save(fig, out / "convergence.png", dpi=72)
        fig_names["convergence"] = "convergence.png"
    for example in s.sweep_examples:
        rows = select(report.runs, experiment="inherit", example=example)
        if rows:
            vals = list(s.inherit_fractions)
            series = {"avg link variation (rad)": [finite_values(select(rows, inherit_fraction=v), "average_variation") for v in vals]}
            fig = sweep_figure(vals, series, xlabel="inherit_fraction", ylabel="rad", title=f"{example}: inherited fraction (hga)")
            save(fig, out / f"inherit_{example}.png", dpi=72)
            fig_names[f"inherit:{example}"] = f"inherit_{example}.png"
        rows = select(report.runs, experiment="smoothness", example=example)
        if rows:
            vals = list(s.smoothness_weights)
            series = {mode: [finite_values(select(rows, mode=mode, smoothness_weight=v), "average_variation") for v in vals] for mode in MODES}
            fig = sweep_figure(vals, series, xlabel="smoothness_weight", ylabel="avg link variation (rad)",
                                       title=f"{example}: smoothness weight", logx=True)
            save(fig, out / f"smoothness_{example}.png", dpi=72)
            fig_names[f"smoothness:{example}"] = f"smoothness_{example}.png"
    # the kept plan (seed 1) of hga with the motion check, successful if there is one
    kept = [r for check in ("motion", "configuration") for r in report.comparison(s.gif_example, check, "hga")
            if "document" in r and r["document"].get("configurations")]
    kept.sort(key=lambda r: (not r["success"], r["check"] != "motion"))
    if kept:
        plotting.save_plan_animation(scenario(s.gif_example), kept[0]["document"], out / f"plan_{s.gif_example}.gif",
                                     figsize=(6.4, 3.6), dpi=75, fps=15.0)
        fig_names["gif"] = f"plan_{s.gif_example}.gif"
