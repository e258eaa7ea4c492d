"""What the page embeds: the scene, and one panel per plan, checked against the scene."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Optional, Sequence, Union

import numpy as np

from .._core import ScenarioError
from ..scenario import ScenarioSource, load_scenario
from .documents import PlanSource, load_plan_document, number, points, stopped_at
from .documents import label as default_label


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
        "seconds": number(timings.get("total_seconds")),
        "metrics": {key: number(metrics.get(key)) for key in ("average_variation", "total_joint_change", "min_clearance",
                                                               "goals_reached", "total_generations", "backtracks")},
        "options": {key: opts[key] for key in ("mode", "seed", "collision_check", "route") if key in opts},
    }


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
        doc = load_plan_document(p, where)
        label = labels[i] if labels is not None else default_label(doc, i)
        if isinstance(p, (str, os.PathLike)) and labels is None:
            label = f"{Path(p).name}: {label}"
        panels.append(panel_data(s, doc, where, label))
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
        },
        "panels": panels,
    }


__all__ = ["page_data", "panel_data"]
