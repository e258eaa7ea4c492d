"""Plotting helpers (matplotlib, an optional dependency: ``pip install hgaplan[plot]``; without
it every drawing function raises hgaplan._extras.MissingExtra, a ModuleNotFoundError, saying so).

Every function draws on a given ``matplotlib.axes.Axes`` and returns it, or builds a
``matplotlib.figure.Figure`` without pyplot, so library code never touches the global pyplot
state or a GUI backend (no ``plt.show()``): save with ``fig.savefig(path)``.

Sections: the workspace; the global planner (the paper's Figures 2 to 4); the local planner
(arm configurations and trajectories, Figures 7, 10, 11, 15, 16, and an animated GIF).
"""

from __future__ import annotations

import functools
from typing import Any, Callable, Optional, Sequence, Tuple, TypeVar

import numpy as np

from ._extras import require

__all__ = [
    "plot_workspace",
    "plot_decomposition",
    "plot_graph",
    "plot_route",
    "global_path_figure",
    "arm_points",
    "plot_arm",
    "plot_plan",
    "plan_figure",
    "save_plan_figure",
    "interpolate_plan",
    "save_plan_animation",
    "animation_titles",
    "save_plan_html",
    "require_matplotlib",
    "PALETTE",
]

#: One colour scheme for the picture, the animation and the HTML viewer (hex, so the viewer's
#: CSS and SVG use the same values).
PALETTE = {
    "obstacle_face": "#8c8c8c",
    "obstacle_edge": "#333333",
    "free_link": "#17becf",  # the MAKLINK free links
    "route": "#ff7f0e",  # the end-effector route, dashed
    "ig": "#ff7f0e",  # the intermediate goals, dots
    "start": "#000000",  # the start pose
    "final": "#1f77b4",  # the arm: the final pose in the picture, the moving arm in the animation and viewer
    "trace": "#9467bd",  # the end effector's path through the configurations
    "goal": "#ffd700",  # the goal, a star
    "region": "#2ca02c",  # the free regions of the decomposition (the viewer's toggle), translucent
}

OBSTACLE_STYLE = {"facecolor": PALETTE["obstacle_face"], "edgecolor": PALETTE["obstacle_edge"], "linewidth": 1.0,
                  "zorder": 2}
LINK_STYLE = {"color": PALETTE["free_link"], "linewidth": 0.9, "zorder": 3}
GRAPH_STYLE = {"color": "tab:orange", "linewidth": 1.0, "zorder": 4}
ROUTE_STYLE = {"color": PALETTE["route"], "linewidth": 1.8, "linestyle": "--", "zorder": 6}


def require_matplotlib(feature: str = "hgaplan.plotting"):
    """The matplotlib module, or MissingExtra naming ``feature``: ``pip install 'hgaplan[plot]'``."""
    return require("matplotlib", "plot", feature)


_F = TypeVar("_F", bound=Callable[..., Any])


def _needs_matplotlib(function: _F) -> _F:
    """The function raises MissingExtra (naming it) before anything else when matplotlib is missing."""

    @functools.wraps(function)
    def checked(*args, **kwargs):
        require_matplotlib(f"hgaplan.plotting.{function.__name__}")
        return function(*args, **kwargs)

    return checked  # type: ignore[return-value]


def _geometry(scene: Any) -> Tuple[Tuple[float, float, float, float], list]:
    """(bounds, obstacles) of a Scenario, or of a (bounds, obstacles) pair."""
    if hasattr(scene, "bounds") and hasattr(scene, "obstacles"):
        return tuple(scene.bounds), [np.asarray(o, dtype=float) for o in scene.obstacles]
    bounds, obstacles = scene
    return tuple(bounds), [np.asarray(o, dtype=float) for o in obstacles]


def _new_axes(ax=None, figsize=(7.0, 4.5)):
    if ax is not None:
        return ax
    from matplotlib.figure import Figure  # no pyplot: no global state, no GUI backend

    return Figure(figsize=figsize).add_subplot(1, 1, 1)


def _region_centres(decomposition) -> np.ndarray:
    """A point inside each convex region: the mean of its vertices."""
    return np.array([np.asarray(r).mean(axis=0) for r in decomposition.regions]).reshape(-1, 2)


# --- the workspace ---------------------------------------------------------------------------


@_needs_matplotlib
def plot_workspace(scene: Any, ax=None, *, names: bool = False):
    """The walls and the obstacles. ``scene`` is a Scenario or a ``(bounds, obstacles)`` pair."""
    from matplotlib.patches import Polygon as PolygonPatch
    from matplotlib.patches import Rectangle

    ax = _new_axes(ax)
    (xmin, ymin, xmax, ymax), obstacles = _geometry(scene)
    ax.add_patch(Rectangle((xmin, ymin), xmax - xmin, ymax - ymin, fill=False, edgecolor="black", linewidth=1.5))
    for i, o in enumerate(obstacles):
        ax.add_patch(PolygonPatch(o, closed=True, **OBSTACLE_STYLE))
        if names:
            label = getattr(scene, "obstacle_names", None)
            ax.annotate(label[i] if label else str(i), o.mean(axis=0), ha="center", va="center", fontsize=8, zorder=7)
    pad = 0.02 * max(xmax - xmin, ymax - ymin)
    ax.set_xlim(xmin - pad, xmax + pad)
    ax.set_ylim(ymin - pad, ymax + pad)
    ax.set_aspect("equal")
    return ax


# --- the global planner: the paper's Figures 2 (free links), 3 (graph) and 4 (route) ----------


@_needs_matplotlib
def plot_decomposition(decomposition, ax=None, *, numbers: bool = True, fill: bool = False):
    """Free links and the regions they cut out, regions numbered V1, V2, ... (Figure 2)."""
    from matplotlib.collections import LineCollection
    from matplotlib.patches import Polygon as PolygonPatch

    ax = _new_axes(ax)
    if fill:
        for i, r in enumerate(decomposition.regions):
            ax.add_patch(PolygonPatch(np.asarray(r), closed=True, facecolor=f"C{i % 10}", alpha=0.12, zorder=1))
    links = np.asarray(decomposition.free_links).reshape(-1, 2, 2)
    if len(links):
        ax.add_collection(LineCollection(links, **LINK_STYLE))
    if numbers:
        for i, c in enumerate(_region_centres(decomposition)):
            ax.annotate(f"V{i + 1}", c, ha="center", va="center", fontsize=7, color="navy", zorder=7)
    ax.set_aspect("equal")
    return ax


@_needs_matplotlib
def plot_graph(decomposition, ax=None, *, highlight: Optional[Sequence[int]] = None, labels: bool = False):
    """The graph G over the regions (Figure 3): a node per region, an edge per free link drawn
    through the link's midpoint. ``highlight``: link indices to draw in bold (a route's links)."""
    from matplotlib.collections import LineCollection

    ax = _new_axes(ax)
    centres = _region_centres(decomposition)
    links = np.asarray(decomposition.free_links).reshape(-1, 2, 2)
    edges = np.asarray(decomposition.edges).reshape(-1, 3)
    bold = set(highlight or [])
    normal, strong = [], []
    for a, b, link in edges:
        if a < 0 or b < 0:
            continue
        mid = links[link].mean(axis=0)
        (strong if link in bold else normal).append([centres[a], mid, centres[b]])
    if normal:
        ax.add_collection(LineCollection(normal, **GRAPH_STYLE))
    if strong:
        ax.add_collection(LineCollection(strong, **{**GRAPH_STYLE, "color": "tab:green", "linewidth": 2.5}))
    if labels:
        for a, b, link in edges:
            ax.annotate(f"E{link + 1}", links[link].mean(axis=0), fontsize=6, color="tab:brown", zorder=7)
    if len(centres):
        ax.scatter(centres[:, 0], centres[:, 1], s=14, color="tab:orange", edgecolor="black", linewidth=0.4, zorder=5)
    ax.set_aspect("equal")
    return ax


@_needs_matplotlib
def plot_route(route_points, ax=None, *, intermediate_goals=None, start=None, goal=None):
    """The route, dashed (Figure 4), with optional intermediate goals as dots."""
    ax = _new_axes(ax)
    pts = np.asarray(route_points, dtype=float).reshape(-1, 2)
    if len(pts):
        ax.plot(pts[:, 0], pts[:, 1], label="route", **ROUTE_STYLE)
        start = pts[0] if start is None else start
        goal = pts[-1] if goal is None else goal
    if intermediate_goals is not None:
        igs = np.asarray(intermediate_goals, dtype=float).reshape(-1, 2)
        if len(igs):
            ax.scatter(igs[:, 0], igs[:, 1], s=9, color=PALETTE["ig"], zorder=7, label="intermediate goals")
    if start is not None:
        ax.scatter([start[0]], [start[1]], marker="o", s=40, color="tab:green", edgecolor="black", zorder=8, label="start")
    if goal is not None:
        ax.scatter([goal[0]], [goal[1]], marker="*", s=90, color=PALETTE["goal"], edgecolor="black", zorder=8, label="goal")
    ax.set_aspect("equal")
    return ax


@_needs_matplotlib
def global_path_figure(scene: Any, path=None, *, kind: Optional[str] = None, figsize=(15.0, 4.2)):
    """A Figure with the paper's Figures 2, 3 and 4 side by side for a Scenario (``path``: a
    GlobalPath, computed with ``hgaplan.plan_global_path(scene, kind)`` when omitted)."""
    from matplotlib.figure import Figure

    from . import _core

    if path is None:
        path = _core.plan_global_path(scene, kind)
    d = path.decomposition
    fig = Figure(figsize=figsize, layout="constrained")
    axes = fig.subplots(1, 3)
    route = path.route
    for ax in axes:
        plot_workspace(scene, ax)
    plot_decomposition(d, axes[0], fill=True)
    axes[0].set_title(f"free links: {d.link_count} links, {d.region_count} regions")
    plot_decomposition(d, axes[1], numbers=False)
    plot_graph(d, axes[1], highlight=route.links if route is not None else None)
    axes[1].set_title("graph G (route edges in green)")
    plot_decomposition(d, axes[2], numbers=False)
    if route is not None:
        plot_route(route.points, axes[2], intermediate_goals=path.intermediate_goals)
        axes[2].set_title(f"route: {len(route.links)} links, length {route.length:.3g}")
        axes[2].legend(loc="upper right", fontsize=7)
    else:
        axes[2].set_title("no route: the goal is not connected to the start")
    return fig


# --- the local planner: arm configurations and trajectories (the paper's Figures 7, 10, 11, 15, 16)
# and an animated GIF of the motion. `plan` is a hgaplan.Plan or the dict of a result JSON file.


def _plan_part(plan: Any, name: str) -> np.ndarray:
    value = plan[name] if isinstance(plan, dict) else getattr(plan, name)
    return np.asarray(value, dtype=float)


def arm_points(scenario: Any, q) -> np.ndarray:
    """Joint positions of configuration ``q``: a (k+1, 2) array, base first, end effector last."""
    return np.asarray(scenario.forward(np.asarray(q, dtype=float)), dtype=float)


@_needs_matplotlib
def plot_arm(scenario: Any, q, ax=None, *, color="tab:blue", alpha: float = 1.0, linewidth: Optional[float] = None,
             joints: bool = True, zorder: int = 7):
    """One configuration of the arm: links as lines (bars drawn at their width), joints as dots."""
    ax = _new_axes(ax)
    xy = arm_points(scenario, q)
    width = float(getattr(scenario, "width", 0.0) or 0.0)
    if width > 0.0:
        from matplotlib.patches import Polygon as PolygonPatch

        for a, b in zip(xy[:-1], xy[1:]):
            d = b - a
            n = np.array([-d[1], d[0]]) / max(np.hypot(*d), 1e-300) * (0.5 * width)
            ax.add_patch(PolygonPatch([a - n, b - n, b + n, a + n], closed=True, facecolor=color, edgecolor=color,
                                      alpha=alpha * 0.6, linewidth=0.5, zorder=zorder))
    ax.plot(xy[:, 0], xy[:, 1], "-", color=color, alpha=alpha, linewidth=linewidth or 1.4, zorder=zorder,
            solid_capstyle="round")
    if joints:
        ax.plot(xy[:-1, 0], xy[:-1, 1], "o", color=color, alpha=alpha, markersize=2.5, zorder=zorder + 1)
        ax.plot(xy[-1:, 0], xy[-1:, 1], "s", color=color, alpha=alpha, markersize=3.0, zorder=zorder + 1)
    return ax


def _route_and_goals(plan: Any, ax, label: bool) -> None:
    points = _plan_part(plan, "route").reshape(-1, 2)
    if len(points):
        ax.plot(points[:, 0], points[:, 1], label="route" if label else None, **ROUTE_STYLE)
    igs = _plan_part(plan, "intermediate_goals").reshape(-1, 2)
    if len(igs):
        ax.scatter(igs[:, 0], igs[:, 1], s=12, color=PALETTE["ig"], edgecolor="black", linewidth=0.4, zorder=7,
                   label=f"intermediate goals ({len(igs)})" if label else None)


def _goal(scenario: Any, ax, label: bool) -> None:
    goal = np.asarray(scenario.goal, dtype=float)
    ax.plot([goal[0]], [goal[1]], linestyle="none", marker="*", color=PALETTE["goal"], markeredgecolor="black",
            markersize=13, zorder=9, label="goal" if label else None)


@_needs_matplotlib
def plot_plan(scenario: Any, plan: Any, ax=None, *, every: int = 1, rows: Optional[Sequence[int]] = None,
              route: bool = True, names: bool = False, legend: bool = True):
    """The workspace, the route and its intermediate goals, and the arm's configurations overlaid,
    fading in from the start to the last (the final pose drawn solid), the start pose black and
    the end effector's path, with a legend naming each. ``every`` keeps one configuration in so
    many (the start and the last are always drawn); ``rows`` picks configurations explicitly (a
    partial trajectory, as in Figure 7(a)-(c)). Colours: PALETTE."""
    ax = plot_workspace(scenario, ax, names=names)
    configs = _plan_part(plan, "configurations")
    n = len(configs)
    if route:
        _route_and_goals(plan, ax, legend)
    if rows is None:
        rows = sorted(set(range(0, n, max(1, int(every)))) | ({n - 1} if n else set()))
    drawn = [r for r in rows if 0 < r < n - 1]
    for j, r in enumerate(drawn):
        plot_arm(scenario, configs[r], ax, color=PALETTE["final"], alpha=0.12 + 0.38 * r / max(1, n - 1), linewidth=1.0,
                 joints=False, zorder=5)
    if drawn and legend:
        ax.plot([], [], color=PALETTE["final"], alpha=0.35, linewidth=1.0,
                label=f"configurations in between ({len(drawn)})")
    if n:
        plot_arm(scenario, configs[0], ax, color=PALETTE["start"], linewidth=1.6)
        plot_arm(scenario, configs[-1], ax, color=PALETTE["final"], linewidth=2.0)
        ee = np.array([arm_points(scenario, q)[-1] for q in configs])
        ax.plot(ee[:, 0], ee[:, 1], "-", color=PALETTE["trace"], linewidth=1.0, alpha=0.9, zorder=8,
                label="end-effector trace" if legend else None)
        if legend:
            ax.plot([], [], "-o", color=PALETTE["start"], linewidth=1.6, markersize=2.5, label="start pose")
            ax.plot([], [], "-o", color=PALETTE["final"], linewidth=2.0, markersize=2.5,
                    label="final pose" if n > 1 else "start = final pose")
    _goal(scenario, ax, legend)
    if legend:
        _legend(ax)
    return ax


def _legend(ax) -> None:
    # Order: the arm first, then what the planner made, then the goal.
    order = ["arm", "start pose", "final pose", "start = final pose", "configurations in between", "end-effector trace",
             "route", "intermediate goals", "goal"]
    handles, labels = ax.get_legend_handles_labels()
    rank = {lab: next((i for i, o in enumerate(order) if lab.startswith(o)), len(order)) for lab in labels}
    pairs = sorted(zip(handles, labels), key=lambda p: rank[p[1]])
    handles, labels = [h for h, _ in pairs], [lab for _, lab in pairs]
    fig = ax.figure
    engine = fig.get_layout_engine() if hasattr(fig, "get_layout_engine") else None
    if type(engine).__name__ == "ConstrainedLayoutEngine" and len(fig.axes) == 1:
        # Beside the axes, where the constrained layout makes room for it (matplotlib >= 3.7); a
        # legend placed outside the axes by hand would be cut off.
        try:
            fig.legend(handles, labels, loc="outside right center", fontsize=7, frameon=False)
            return
        except ValueError:  # an older matplotlib: no "outside" locations
            pass
    ax.legend(handles, labels, loc="best", fontsize=7, framealpha=0.85)


@_needs_matplotlib
def plan_figure(scenario: Any, plan: Any, *, every: int = 1, figsize=(9.0, 4.4), title: Optional[str] = None,
                legend: bool = True):
    """A Figure of the whole trajectory (see plot_plan), titled with the outcome, the IGs and the
    plan's time; a long title (a failed plan's reason) is wrapped to stay within the figure."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, layout="constrained")
    ax = fig.add_subplot(1, 1, 1)
    plot_plan(scenario, plan, ax, every=every, legend=legend)
    if title is None:
        name = getattr(scenario, "name", "") or "plan"
        title = f"{name}: {_outcome(plan)}"
    ax.set_title(title, fontsize=9, wrap=True)
    return fig


def _value(plan: Any, name: str) -> Any:
    """A part of a Plan or a result dict; None when a (partial) dict lacks it."""
    return plan.get(name) if isinstance(plan, dict) else getattr(plan, name, None)


def _outcome(plan: Any) -> str:
    """``success, 22 of 22 IGs, 23 configurations, 276 ms`` or ``FAILED (reason), ...``."""
    success, reason = _value(plan, "success"), _value(plan, "reason")
    n = len(_plan_part(plan, "intermediate_goals").reshape(-1, 2))
    reached = sum(1 for g in _value(plan, "per_goal") or [] if g.get("reached"))
    configs = len(_plan_part(plan, "configurations"))
    seconds = (_value(plan, "timings") or {}).get("total_seconds")
    time_text = f", {_ms(seconds)}" if seconds is not None else ""
    head = "success" if success else f"FAILED ({reason})"
    return f"{head}, {reached} of {n} IGs reached, {configs} configurations{time_text}"


def _ms(seconds: float) -> str:
    return f"{seconds * 1000:.3g} ms" if seconds < 10 else f"{seconds:.3g} s"


@_needs_matplotlib
def save_plan_figure(scenario: Any, plan: Any, path, *, dpi: int = 150, **kwargs) -> None:
    """Writes plan_figure(scenario, plan, **kwargs) to ``path`` (PNG, SVG, PDF by its suffix)."""
    plan_figure(scenario, plan, **kwargs).savefig(path, dpi=dpi)


def interpolate_plan(plan: Any, frames_per_motion: int = 4) -> np.ndarray:
    """The trajectory as executed: every motion between contiguous configurations is the straight
    joint-space motion the planner certified, sampled ``frames_per_motion`` times. (N, k) array."""
    configs = _plan_part(plan, "configurations")
    if len(configs) < 2:
        return configs.copy()
    steps = max(1, int(frames_per_motion))
    t = np.arange(steps) / steps
    frames = [a + t[:, None] * (b - a) for a, b in zip(configs[:-1], configs[1:])]
    return np.vstack(frames + [configs[-1:]])


def animation_titles(scenario: Any, plan: Any, frames_per_motion: int = 4) -> list:
    """The title of each frame of save_plan_animation: the scene, the IG the arm is moving to
    (IG i is the goal of the motion from configuration i-1 to i) and the plan's time. A path whose
    rows are not the chain's, one per IG (refined, or ended by a direct connection), is titled by
    its motions instead."""
    steps = max(1, int(frames_per_motion))
    configs = _plan_part(plan, "configurations")
    n_igs = len(_plan_part(plan, "intermediate_goals").reshape(-1, 2))
    seconds = (_value(plan, "timings") or {}).get("total_seconds")
    name = getattr(scenario, "name", "") or "plan"
    planned = f", planned in {_ms(seconds)}" if seconds is not None else ""
    count = len(interpolate_plan(plan, frames_per_motion))
    motions = len(configs) - 1
    by_ig = motions == n_igs and not _value(plan, "connection_rows")
    chain = _value(plan, "chain_configurations")
    if chain is not None and by_ig:
        chain = np.asarray(chain, dtype=float)
        by_ig = chain.shape == configs.shape and np.array_equal(chain, configs)
    goal = (lambda i: f"IG {i} of {n_igs}") if by_ig else (lambda i: f"motion {i} of {motions}")
    titles = []
    for r in range(count):
        if r == count - 1:
            if len(configs) <= 1:
                where = "start pose"
            else:
                where = f"final pose, {motions} of {n_igs} IGs" if by_ig else f"final pose, {motions} motions"
        elif r == 0:
            where = f"start pose, moving to {goal(1)}" if by_ig else f"start pose, {goal(1)}"
        else:
            where = f"moving to {goal(r // steps + 1)}" if by_ig else goal(r // steps + 1)
        titles.append(f"{name}: {where}{planned}")
    return titles


@_needs_matplotlib
def save_plan_animation(scenario: Any, plan: Any, path, *, frames_per_motion: int = 4, fps: float = 12.0,
                        figsize=(7.6, 4.0), dpi: int = 80, trail: bool = True, legend: bool = True) -> int:
    """An animated GIF of the arm moving along the plan, in the colours of the picture (PALETTE),
    titled with the IG the arm is moving to and the plan's time (Pillow writes it; matplotlib's
    Agg canvas renders each frame, no pyplot). Returns the number of frames."""
    require("PIL", "plot", "hgaplan.plotting.save_plan_animation (GIF frames by Pillow)")
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from PIL import Image

    frames = interpolate_plan(plan, frames_per_motion)
    titles = animation_titles(scenario, plan, frames_per_motion)
    configs = _plan_part(plan, "configurations")
    fig = Figure(figsize=figsize, dpi=dpi, layout="constrained")
    canvas = FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    plot_workspace(scenario, ax)
    _route_and_goals(plan, ax, legend)
    _goal(scenario, ax, legend)
    if len(configs):
        plot_arm(scenario, configs[0], ax, color=PALETTE["start"], alpha=0.35, linewidth=1.2, joints=False, zorder=5)
    (arm_line,) = ax.plot([], [], "-o", color=PALETTE["final"], linewidth=2.0, markersize=3, zorder=7, label="arm")
    (trail_line,) = ax.plot([], [], "-", color=PALETTE["trace"], linewidth=1.0, alpha=0.9, zorder=6,
                            label="end-effector trace" if trail else None)
    if legend:
        ax.plot([], [], "-", color=PALETTE["start"], alpha=0.35, linewidth=1.2, label="start pose")
        _legend(ax)
    ee = []
    images = []
    for r, q in enumerate(frames):
        xy = arm_points(scenario, q)
        arm_line.set_data(xy[:, 0], xy[:, 1])
        ee.append(xy[-1])
        if trail:
            e = np.asarray(ee)
            trail_line.set_data(e[:, 0], e[:, 1])
        ax.set_title(titles[r], fontsize=8)
        canvas.draw()
        rgba = np.asarray(canvas.buffer_rgba())
        images.append(Image.fromarray(rgba[:, :, :3].copy()).convert("P", palette=Image.ADAPTIVE))
    duration = int(round(1000.0 / fps))
    images[0].save(path, save_all=True, append_images=images[1:], duration=duration, loop=0, optimize=False)
    return len(images)


def save_plan_html(scenario: Any, plans: Any, path, *, labels: Optional[Sequence[str]] = None,
                   title: Optional[str] = None):
    """The plan viewer: one self-contained HTML page (inline SVG and JavaScript, no network) of
    one or more plans of ``scenario`` side by side, with a slider and a play button over the
    configurations, the free links as a toggle, per-IG figures on hover and a banner for a
    failed plan. ``plans``: a Plan, a result dict or a path to a result JSON file, or a list of
    them. Returns the path. See hgaplan.viewer. Needs no matplotlib."""
    from .viewer import save_plan_html as save

    return save(scenario, plans, path, labels=labels, title=title)
