"""A suite class whose optimum is known by construction: an arm through a door.

A thick arm stands in a door (a slot through a wall), its first links in the slot, the rest in
the open space above the wall. The goal turns one or two of the joints above the wall, the links
below staying still, and the straight joint-space motion that does it is checked free when the
scene is made (by hgaplan's certified motion check). So the motion's total joint change (L1)
is known: with a goal_configuration (even instances) it is the optimum exactly (no path between
two postures changes the joints by less than the straight motion between them); with a point goal
(odd instances: the tip of that posture) it is an upper bound on the optimum, which a planner
may beat by another posture on the goal.
"""

from __future__ import annotations

import json
import math

import numpy as np

from .._core import ScenarioError, measure_trajectory, parse_scenario
from ._common import _rect, _suite_document, _tip_points


def _door(instance: int) -> tuple[dict, float]:
    rng = np.random.default_rng(9000 + instance)
    k = (6, 7, 8, 9, 10)[instance % 5]
    link = 0.5
    width = 0.15 * link
    m = 2 + int(rng.integers(0, 2))  # links in and below the door
    gap = width + 2 * rng.uniform(0.03, 0.06)
    low, high = 0.5 * link, (m - 0.5) * link
    reach = k * link
    bound = reach + 0.5
    obstacles = [{"name": "wall-left", "vertices": _rect(-bound, low, -gap / 2, high)},
                 {"name": "wall-right", "vertices": _rect(gap / 2, low, bound, high)}]
    lengths = [link] * k
    turns = 1 + (instance // 5) % 2  # one joint turned, or two
    while True:
        start = np.zeros(k)
        start[0] = math.pi / 2
        start[m] = rng.uniform(-1.0, 1.0)
        start[m + 1:] = rng.normal(0.0, 0.5 / math.sqrt(k - m), k - m - 1)
        goal_posture = start.copy()
        joints = [m] if turns == 1 else [m, int(rng.integers(m + 1, k))]
        for j in joints:
            goal_posture[j] += rng.choice([-1.0, 1.0]) * rng.uniform(math.pi / 3, math.pi / 2)
        goal = _tip_points(lengths, goal_posture)[-1]
        doc = _suite_document(f"door-{k}-{instance}", (-bound, -0.5, bound, bound), obstacles, lengths, start, goal)
        doc["robot"]["width"] = width
        if instance % 2 == 0:
            doc["goal_configuration"] = [float(q) for q in goal_posture]
        try:
            scenario = parse_scenario(json.dumps(doc))
        except ScenarioError:
            continue
        check = measure_trajectory(scenario, np.array([doc["start"], goal_posture]))
        if check["invalid_configurations"] == 0 and check["invalid_motions"] == 0:
            return doc, float(np.abs(goal_posture - np.asarray(doc["start"])).sum())


def door_scene(instance: int) -> dict:
    """A 6- to 10-link arm of width 0.075 (links 0.5) standing in a slot through a wall, the
    slot 0.06 to 0.12 wider than the arm; the goal turns one joint above the wall (instances 0-4,
    10-14, ...) or two (5-9, ...) by pi/3 to pi/2. Even instances give the goal_configuration,
    odd ones only its tip. :func:`door_optimum` is the known joint change."""
    return _door(instance)[0]


def door_optimum(instance: int) -> float:
    """The total joint change of the constructed motion of :func:`door_scene` (instance): the
    optimum for even instances (a goal_configuration), an upper bound on it for odd ones (a point
    goal)."""
    return _door(instance)[1]
