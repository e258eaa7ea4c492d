"""The general scene suite: seeded generators, one per class of scene a user draws
(``bench --suite general``). Every instance loads (the start is valid, the goal in free space and
within reach); each class says why it is feasible (by construction, or because a planner solved
it)."""

from __future__ import annotations

import math
from typing import Optional

import numpy as np

from ._common import _loads, _random_posts, _rect, _rotate, _smooth_pose, _suite_document, _tip_points, regular_polygon
from .benchmark import horn_scene, passage_scene
from .constructed import door_optimum, door_scene
from .corridors import coiled_start_scene, s_bend_scene, teeth_scene
from .long_arms import LONG_ARM_CLASSES


def clutter_scene(instance: int, links: int) -> dict:
    """Random convex clutter (14 polygons) around an arm of reach 4 at the centre of a 10 x 10
    workspace. Start and goal are tips of random smooth valid postures, so both postures exist;
    that a motion joins them is shown by a planner solving it (bench --suite general)."""
    rng = np.random.default_rng(1000 + 17 * links + instance)
    reach, k = 4.0, links
    lengths = [reach / k] * k
    bounds = (-5.0, -5.0, 5.0, 5.0)
    while True:
        obstacles = []
        while len(obstacles) < 14:
            cx, cy = rng.uniform(-4.5, 4.5, 2)
            r = rng.uniform(0.3, 0.6)
            if math.hypot(cx, cy) < r + 0.5:
                continue
            obstacles.append({"name": f"O{len(obstacles)}",
                              "vertices": regular_polygon(cx, cy, r, int(rng.integers(3, 8)), rng.uniform(0, 6.3))})
        start = goal_pose = None
        for _ in range(200):
            q = _smooth_pose(rng, k, rng.uniform(-math.pi, math.pi), 1.2)
            if _loads(_suite_document("", bounds, obstacles, lengths, q, _tip_points(lengths, q)[-1])):
                if start is None:
                    start = q
                elif np.linalg.norm(_tip_points(lengths, q)[-1] - _tip_points(lengths, start)[-1]) > 0.35 * reach * 2:
                    goal_pose = q
                    break
        if start is not None and goal_pose is not None:
            goal = _tip_points(lengths, goal_pose)[-1]
            return _suite_document(f"clutter-{k}-{instance}", bounds, obstacles, lengths, start, goal)


def reach_behind_scene(instance: int) -> dict:
    """A goal at 90 to 98% of the reach at the far end of a slot between two boxes, the start
    curled on the other side of the boxes: only nearly stretched postures in the slot reach it.
    Feasible by construction: the straight posture along the slot is free, and the arm can fold
    down to the base, swing round and unfold (the rest of the workspace is open)."""
    rng = np.random.default_rng(2000 + instance)
    k = (6, 8, 10, 12)[instance % 4]
    reach = 4.0
    lengths = [reach / k] * k
    rho = 0.90 + 0.08 * rng.random()
    phi = rng.uniform(-math.pi, math.pi)
    gap = rng.uniform(0.15, 0.3) * reach / k
    near, far = rng.uniform(0.35, 0.5) * reach, rng.uniform(0.75, 0.85) * reach
    thick = 0.5 * reach / k
    boxes = [_rect(near, gap, far, gap + thick), _rect(near, -gap - thick, far, -gap)]
    obstacles = [{"name": f"slot-{i}", "vertices": _rotate(b, phi)} for i, b in enumerate(boxes)]
    goal = rho * reach * np.array([math.cos(phi), math.sin(phi)])
    side = 1.0 if rng.random() < 0.5 else -1.0
    start = np.full(k, side * 1.6 / k)
    start[0] = phi + side * rng.uniform(1.8, 2.6)
    return _suite_document(f"reach-behind-{k}-{instance}", (-5.0, -5.0, 5.0, 5.0), obstacles, lengths, start, goal)


def wrap_around_scene(instance: int) -> dict:
    """A wide plate over the base; the start lies under it, the goal is above it: the arm must
    reach round one end. The reach is 1.3 to 1.5 times the shortest way round, so the posture
    round the end exists (feasible by construction: the open sides leave room to swing)."""
    rng = np.random.default_rng(3000 + instance)
    k = (8, 10, 12, 9, 11)[instance % 5]
    half, low, high = rng.uniform(1.0, 1.8), rng.uniform(0.6, 0.9), 0.0
    high = low + rng.uniform(0.3, 0.5)
    gx, gy = rng.uniform(-0.6, 0.6) * half, high + rng.uniform(0.6, 1.2)
    end = -half if gx < 0 else half
    detour = math.hypot(end, low) + (high - low) + math.hypot(gx - end, gy - high)
    reach = min(rng.uniform(1.3, 1.5) * detour, 4.4)
    lengths = [reach / k] * k
    angle = rng.uniform(-0.4, 0.4)
    plate = _rotate(_rect(-half, low, half, high), angle)
    goal = _rotate([[gx, gy]], angle)[0]
    side = -1.0 if end > 0 else 1.0  # start pointing away from the end the goal is nearer to
    start = np.zeros(k)
    start[0] = angle + (math.pi if side < 0 else 0.0) + side * 0.15
    start[1:] = side * 0.9 / k
    return _suite_document(f"wrap-around-{k}-{instance}", (-5.0, -5.0, 5.0, 5.0),
                           [{"name": "plate", "vertices": plate}], lengths, start, goal)


def wall_contact_scene(instance: int) -> dict:
    """Boxes that touch the walls and each other; the base near the bottom-left corner and the
    start stretched along the bottom wall (0.15 above it). The goal is in the open middle:
    reaching it means lifting the arm off the wall without hitting the boxes."""
    rng = np.random.default_rng(4000 + instance)
    k = (6, 8, 10, 12, 7)[instance % 5]
    width, height = 8.0, 5.0
    reach = rng.uniform(5.0, 6.0)
    lengths = [reach / k] * k
    base = (0.4, 0.15)
    x1 = rng.uniform(2.0, 3.0)
    x2 = x1 + rng.uniform(1.2, 2.0)
    obstacles = [
        {"name": "top-a", "vertices": _rect(x1, height - rng.uniform(1.2, 2.0), x2, height)},
        {"name": "top-b", "vertices": _rect(x2, height - rng.uniform(0.8, 1.6), min(x2 + 1.5, width), height)},
        {"name": "right", "vertices": _rect(width - 0.8, 1.0, width, height - 2.0)},
        {"name": "floor", "vertices": _rect(base[0] + reach + 0.3, 0.0, min(base[0] + reach + 1.0, width - 0.8), rng.uniform(0.8, 1.4))},
    ]
    goal = (rng.uniform(1.0, 3.5), rng.uniform(2.0, 2.8))
    start = np.zeros(k)
    start[1:] = rng.normal(0.0, 0.004, k - 1)
    return _suite_document(f"wall-contact-{k}-{instance}", (0.0, 0.0, width, height), obstacles, lengths, start,
                           goal, base=base)



def posts_scene(instance: int, links: int = 100) -> dict:
    """A 100-link arm (reach 10) in open space among two to four square posts; start and goal
    are tips of smooth valid postures."""
    rng = np.random.default_rng(7000 + instance)
    k = links
    reach = 10.0
    lengths = [reach / k] * k
    bounds = (-12.0, -12.0, 12.0, 12.0)
    while True:
        obstacles = _random_posts(rng, 2, 5)
        start = _smooth_pose(rng, k, rng.uniform(-math.pi, math.pi), 1.5)
        goal_pose = _smooth_pose(rng, k, rng.uniform(-math.pi, math.pi), 1.5)
        goal = _tip_points(lengths, goal_pose)[-1]
        if (_loads(_suite_document("", bounds, obstacles, lengths, start, goal))
                and _loads(_suite_document("", bounds, obstacles, lengths, goal_pose, goal))):
            return _suite_document(f"posts-{k}-{instance}", bounds, obstacles, lengths, start, goal)


def horn_suite_scene(instance: int) -> dict:
    """OMPL's horn (KinematicChainBenchmark) at 6 to 20 links (see :func:`horn_scene`)."""
    return horn_scene((6, 7, 8, 9, 10, 12, 14, 16, 18, 20)[instance % 10])


def gap_scene(instance: int) -> dict:
    """A wall across the workspace with one gap of 0.25 to 1.5 (see :func:`passage_scene`), 6 to
    12 links of reach 4: the goal is behind the wall."""
    widths = (0.25, 0.3, 0.4, 0.5, 0.6, 0.75, 0.9, 1.0, 1.25, 1.5)
    scene = passage_scene((6, 8, 10, 12)[instance % 4], widths[instance % 10])
    scene["name"] = f"gap-{scene['name']}-{instance}"
    return scene


SUITE_CLASSES = {
    "clutter-6": lambda i: clutter_scene(i, 6),
    "clutter-10": lambda i: clutter_scene(i, 10),
    "clutter-16": lambda i: clutter_scene(i, 16),
    "clutter-25": lambda i: clutter_scene(i, 25),
    "reach-behind": reach_behind_scene,
    "wrap-around": wrap_around_scene,
    "wall-contact": wall_contact_scene,
    "s-bend": s_bend_scene,
    "coiled-start": coiled_start_scene,
    "teeth-comb": teeth_scene,
    "posts-100": posts_scene,
    "horn": horn_suite_scene,
    "gap": gap_scene,
    "door": door_scene,
}
"""The general suite: class name -> generator of instance i (0, 1, ...), a scenario dict."""

KNOWN_OPTIMA = {"door": door_optimum}
"""Classes whose optimum total joint change is known by construction: class name -> function of
the instance (see :mod:`hgaplan.scenes.constructed`)."""


def general_suite(instances: int = 10, classes: Optional[list[str]] = None) -> list[tuple[str, int, dict]]:
    """(class, instance, scenario) for `instances` instances of each class (by default all of
    SUITE_CLASSES; the long-arm classes of LONG_ARM_CLASSES when named)."""
    known = {**SUITE_CLASSES, **LONG_ARM_CLASSES}
    names = classes or list(SUITE_CLASSES)
    unknown = [c for c in names if c not in known]
    if unknown:
        raise ValueError(f"unknown scene class {unknown[0]!r}; known: {', '.join(known)}")
    return [(c, i, known[c](i)) for c in names for i in range(instances)]
