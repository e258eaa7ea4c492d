"""Plotting helpers (matplotlib, an optional dependency: ``pip install hgaplan[plot]``).

Every function draws on a given ``matplotlib.axes.Axes`` and returns it, or builds a
``matplotlib.figure.Figure`` without pyplot, so library code never touches the global pyplot
state or a GUI backend (no ``plt.show()``): save with ``fig.savefig(path)``.

Sections: the workspace; the global planner (the paper's Figures 2 to 4).
"""

from __future__ import annotations

from typing import Any, Optional, Sequence, Tuple

import numpy as np

__all__ = [
    "plot_workspace",
    "plot_decomposition",
    "plot_graph",
    "plot_route",
    "global_path_figure",
]

OBSTACLE_STYLE = {"facecolor": "0.55", "edgecolor": "0.2", "linewidth": 1.0, "zorder": 2}
LINK_STYLE = {"color": "tab:blue", "linewidth": 0.9, "zorder": 3}
GRAPH_STYLE = {"color": "tab:orange", "linewidth": 1.0, "zorder": 4}
ROUTE_STYLE = {"color": "tab:red", "linewidth": 1.8, "linestyle": "--", "zorder": 6}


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
            ax.scatter(igs[:, 0], igs[:, 1], s=9, color="tab:red", zorder=7, label="intermediate goals")
    if start is not None:
        ax.scatter([start[0]], [start[1]], marker="o", s=40, color="tab:green", edgecolor="black", zorder=8, label="start")
    if goal is not None:
        ax.scatter([goal[0]], [goal[1]], marker="*", s=90, color="gold", edgecolor="black", zorder=8, label="goal")
    ax.set_aspect("equal")
    return ax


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
