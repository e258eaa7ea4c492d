"""What the page embeds: the scene with the free regions of its decomposition, and one panel per
plan (or timed trajectory), checked against the scene."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Optional, Sequence, Union

import numpy as np

from .._core import ScenarioError
from .. import _core
from ..scenario import ScenarioSource, load_scenario
from ..timing.trajectory import from_dict, is_timed_document
from .documents import PlanSource, check_plan_document, number, points, read_document, stopped_at
from .documents import label as default_label

#: The colour of joint j's line in the velocity plot (matplotlib's tab10, cycled).
JOINT_COLOURS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
                 "#bcbd22", "#17becf"]


def panel_data(scenario, doc: dict, where: str, label: str) -> dict:
    k = int(scenario.dof)
    configs = points(doc["configurations"], f"{where}: configurations", width=k) if doc["configurations"] else []
    if not configs:
        raise ScenarioError(f"{where}: configurations: the plan has no configuration (not even the start)")
    if not np.allclose(configs[0], np.asarray(scenario.start), rtol=0, atol=1e-9):
        raise ScenarioError(f"{where}: configurations[0] is not the scenario's start: is this a plan of another scenario?")
    per_goal = doc["per_goal"]
    if not isinstance(per_goal, list) or not all(isinstance(g, dict) for g in per_goal):
        raise ScenarioError(f"{where}: per_goal: expected a list of objects")
    clearance = np.asarray(scenario.clearance_batch(np.asarray(configs, dtype=float)), dtype=float)
    goals = []
    for g in per_goal:
        goals.append({key: (number(g.get(key)) if key not in ("reached", "valid") else bool(g.get(key)))
                      for key in ("generations", "evaluations", "best_fitness", "distance", "seconds", "reached", "valid")})
    metrics = doc.get("metrics") or {}
    timings = doc.get("timings") or {}
    opts = doc.get("options") or {}
    # Whether configuration i is the answer to IG i (the chain as planned), or the path was
    # refined or ended by a direct connection: then its rows are only waypoints.
    chain = doc.get("chain_configurations")
    by_ig = chain is None or (not doc.get("connection_rows") and np.shape(chain) == np.shape(configs)
                              and np.array_equal(np.asarray(chain, dtype=float), np.asarray(configs, dtype=float)))
    before = metrics.get("before_refinement") or {}
    return {
        "label": label,
        "success": bool(doc["success"]),
        "reason": str(doc.get("reason") or ""),
        "stopped_at": None if doc["success"] else stopped_at(doc),
        "configurations": configs,
        "clearance": [number(c) for c in clearance],
        "intermediate_goals": points(doc["intermediate_goals"], f"{where}: intermediate_goals"),
        "route": points(doc["route"], f"{where}: route"),
        "free_links": [points(link, f"{where}: free_links[{i}]") for i, link in enumerate(doc["free_links"] or [])],
        "per_goal": goals,
        "by_ig": bool(by_ig),
        "method": str(doc.get("method") or "chain"),
        "seconds": number(timings.get("total_seconds")),
        "metrics": {key: number(metrics.get(key)) for key in ("average_variation", "total_joint_change", "min_clearance",
                                                               "goals_reached", "total_generations", "backtracks")},
        "before_refinement": {key: number(before.get(key)) for key in ("total_joint_change", "waypoints")}
        if (doc.get("refinement") or {}).get("ran") else None,
        "options": {key: opts[key] for key in ("mode", "seed", "collision_check", "route") if key in opts},
    }


def timed_data(timed) -> dict:
    """A timed trajectory's part of a panel: the samples, the velocities and the limits."""
    return {
        "times": timed.times.tolist(),
        "positions": timed.positions.tolist(),
        "velocities": timed.velocities.tolist(),
        "max_velocity": timed.max_velocity.tolist(),
        "duration": timed.duration,
        "sample_period": timed.sample_period,
        "corners": timed.corners,
        "blended": timed.blended,
        "tightened": timed.tightened,
        "stops": list(timed.stops),
        "chords": timed.chords,
    }


def path_panel(scenario, timed, label: str) -> dict:
    """A panel of a timed path that came without a plan (retime of a user's or OMPL's path)."""
    configs = timed.waypoints.tolist()
    clearance = np.asarray(scenario.clearance_batch(np.ascontiguousarray(timed.waypoints)), dtype=float)
    return {"label": label, "success": True, "plan": False, "reason": "", "stopped_at": None,
            "configurations": configs, "clearance": [number(c) for c in clearance], "intermediate_goals": [],
            "route": [], "free_links": [], "per_goal": [], "seconds": None, "metrics": {}, "options": {}}


def source_panel(scenario, source: PlanSource, where: str, label: Optional[str], index: int) -> dict:
    """The panel of a plan result, a plan result with a "timed" document attached, or a timed
    trajectory (with its plan when it was timed from one)."""
    doc, where = read_document(source, where)
    k = int(scenario.dof)
    timed = None
    if is_timed_document(doc):
        timed = from_dict(doc, where, dof=k)
        doc = doc.get("plan") if isinstance(doc.get("plan"), dict) else None
    elif isinstance(doc.get("timed"), dict):
        timed = from_dict(doc["timed"], f"{where}: timed", dof=k)
    if doc is not None:
        check_plan_document(doc, where)
    if label is None:
        label = default_label(doc, index) if doc is not None else f"timed path {index + 1}"
        if isinstance(source, (str, os.PathLike)):
            label = f"{Path(source).name}: {label}"
    panel = panel_data(scenario, doc, where, label) if doc is not None else path_panel(scenario, timed, label)
    panel["timed"] = timed_data(timed) if timed is not None else None
    return panel


def scene_regions(scenario) -> list:
    """The convex free regions of the scenario's MAKLINK decomposition, each a list of points.
    The viewer computes them from the scene (a few milliseconds) instead of reading them from
    the plan: they depend on the scene alone, and plan files stay as hga_plan writes them."""
    return [np.asarray(r, dtype=float).tolist() for r in _core.decompose(scenario).regions]


def page_data(scenario: ScenarioSource, plans: Union[PlanSource, Sequence[PlanSource]],
              labels: Optional[Sequence[str]] = None) -> dict:
    """The data the page embeds: the scene and one panel per plan (checked against the scene)."""
    s = load_scenario(scenario)
    if isinstance(plans, (dict, str, os.PathLike)) or hasattr(plans, "to_json"):
        plans = [plans]
    plans = list(plans)
    if not plans:
        raise ScenarioError("plans: give at least one plan")
    if labels is not None and len(labels) != len(plans):
        raise ScenarioError(f"labels: {len(labels)} labels for {len(plans)} plans")
    panels = []
    for i, p in enumerate(plans):
        where = str(p) if isinstance(p, (str, os.PathLike)) else f"plans[{i}]"
        panels.append(source_panel(s, p, where, labels[i] if labels is not None else None, i))
    return {
        "scene": {
            "name": s.name,
            "bounds": list(s.bounds),
            "obstacles": [np.asarray(o, dtype=float).tolist() for o in s.obstacles],
            "obstacle_names": list(s.obstacle_names),
            "base": np.asarray(s.base, dtype=float).tolist(),
            "links": np.asarray(s.links, dtype=float).tolist(),
            "width": float(s.width),
            "goal": np.asarray(s.goal, dtype=float).tolist(),
            "regions": scene_regions(s),
        },
        "joint_colours": JOINT_COLOURS,
        "panels": panels,
    }


__all__ = ["JOINT_COLOURS", "page_data", "panel_data", "scene_regions", "source_panel", "timed_data"]
