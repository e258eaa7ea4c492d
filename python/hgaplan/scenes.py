"""Seeded scene generators for benchmarks and experiments (scenario format v1 dicts), the only
place they are written: ``python -m hgaplan bench``, ``reproduce`` and ``benchmarks/*.py`` take
theirs from here.

Obstacles that would make the start pose invalid are redrawn, using hgaplan's own validator, so
every generated scene loads. :func:`decomposition_scene` gives bare obstacles (no arm) for
``hgaplan.decompose``.
"""

from __future__ import annotations

import json
import math
from typing import Optional

import numpy as np

from ._core import ScenarioError, parse_scenario


def regular_polygon(cx: float, cy: float, r: float, n: int, phase: float = 0.0) -> list[list[float]]:
    """A regular n-gon around (cx, cy) with circumradius r, counter-clockwise."""
    return [[cx + r * math.cos(phase + 2 * math.pi * k / n), cy + r * math.sin(phase + 2 * math.pi * k / n)] for k in range(n)]


def l_shape(cx: float, cy: float, size: float, rotation: float = 0.0) -> list[list[float]]:
    """A non-convex L of arm width 0.3 size, its corner at (cx, cy)."""
    pts = np.array([[0, 0], [1, 0], [1, 0.3], [0.3, 0.3], [0.3, 1], [0, 1]], dtype=float) * size
    c, s = math.cos(rotation), math.sin(rotation)
    return (pts @ np.array([[c, s], [-s, c]]) + [cx, cy]).tolist()


def _document(bounds, obstacles, links, start, goal, width, name):
    return {
        "name": name,
        "workspace": {"bounds": list(bounds)},
        "obstacles": obstacles,
        "robot": {"base": [0.0, 0.0], "links": list(links), "width": width},
        "start": list(start),
        "goal": list(goal),
    }


def random_scene(seed: int, links: int, obstacles: int, *, size: float = 10.0, reach: Optional[float] = None,
                 width: float = 0.0, nonconvex: float = 0.0, radius: tuple[float, float] = (0.02, 0.07)) -> dict:
    """An arm at the centre of a square workspace of side `size` among random polygons.

    `reach` is the arm's total length (default 0.45 size), split over `links` equal links; the
    start is a gentle curve and the goal its end point (so the scene loads; set your own goal).
    `nonconvex` is the share of L-shaped obstacles; `radius` the obstacle size range as a
    fraction of `size`.
    """
    rng = np.random.default_rng(seed)
    half = size / 2
    length = (reach if reach is not None else 0.45 * size) / links
    start = np.full(links, 0.6 / links)
    start[0] = 0.3
    headings = np.cumsum(start)
    tip = (length * np.array([np.cos(headings).sum(), np.sin(headings).sum()])).tolist()
    bounds = (-half, -half, half, half)
    placed: list[dict] = []
    tries = 0
    while len(placed) < obstacles and tries < 200 * max(obstacles, 1):
        tries += 1
        cx, cy = rng.uniform(-0.95 * half, 0.95 * half, 2)
        r = rng.uniform(*radius) * size
        if rng.random() < nonconvex:
            vertices = l_shape(cx, cy, 1.5 * r, rng.uniform(0, 2 * math.pi))
        else:
            vertices = regular_polygon(cx, cy, r, int(rng.integers(3, 9)), rng.uniform(0, 2 * math.pi))
        if np.max(np.abs(vertices)) >= half or math.hypot(cx, cy) < r + 0.05 * size:
            continue
        candidate = {"name": f"O{len(placed)}", "vertices": vertices}
        try:
            parse_scenario(json.dumps(_document(bounds, placed + [candidate], [length] * links, start, tip, width, "")))
        except ScenarioError:
            continue
        placed.append(candidate)
    return _document(bounds, placed, [length] * links, start.tolist(), tip, width, f"random-{seed}-{links}x{obstacles}")


# --------------------------------------------------------------------------------------------
# The benchmark's scenes: scaling in links, narrow passages, OMPL's horn, collision rates and the
# decomposition's obstacles.


def _arm(links: int, reach: float, first: float, bend: float) -> tuple[list[float], list[float]]:
    """Equal links of total length `reach`; start: first joint `first`, the rest share `bend`."""
    start = [first] + [bend / max(links - 1, 1)] * (links - 1)
    return [reach / links] * links, start


def cluttered_scene(links: int, obstacles: int = 30, seed: int = 0, reach: float = 4.0) -> dict:
    """An arm of `reach` total length at the centre of a 10 x 10 workspace among `obstacles`
    random convex polygons (smaller when there are more), from a gentle curve to the right to a
    goal up on the left. Obstacles that would invalidate the start or cover the goal are redrawn."""
    rng = np.random.default_rng(seed)
    link_lengths, start = _arm(links, reach, 0.3, 0.6)
    goal = (-2.4, 2.2)
    bounds = (-5.0, -5.0, 5.0, 5.0)
    radius = 0.45 * (30.0 / max(obstacles, 1)) ** 0.4
    placed: list[dict] = []
    tries = 0
    while len(placed) < obstacles and tries < 300 * max(obstacles, 1):
        tries += 1
        cx, cy = rng.uniform(-4.6, 4.6, 2)
        r = radius * rng.uniform(0.6, 1.2)
        if math.hypot(cx, cy) < r + 0.6 or math.hypot(cx - goal[0], cy - goal[1]) < r + 0.4:
            continue
        vertices = regular_polygon(cx, cy, r, int(rng.integers(3, 9)), rng.uniform(0, 2 * math.pi))
        if np.max(np.abs(vertices)) >= 4.95:
            continue
        candidate = {"name": f"O{len(placed)}", "vertices": vertices}
        # Checking every candidate against the start is quadratic; near the arm only.
        if math.hypot(cx, cy) < reach + r:
            try:
                parse_scenario(json.dumps(_document(bounds, [candidate], link_lengths, start, goal, 0.0, "")))
            except ScenarioError:
                continue
        placed.append(candidate)
    return _document(bounds, placed, link_lengths, start, goal, 0.0, f"cluttered-{links}x{obstacles}-s{seed}")


def passage_scene(links: int, width: float, reach: float = 4.0) -> dict:
    """A wall across the workspace at x = 1.6..1.9 with one gap of `width` at y = 0; the arm starts
    curled up on the near side and its goal (3.2, 0.3) is behind the wall."""
    link_lengths, start = _arm(links, reach, 1.2, 0.6)
    h = width / 2
    wall = [
        {"name": "wall-low", "vertices": [[1.6, -4.9], [1.9, -4.9], [1.9, -h], [1.6, -h]]},
        {"name": "wall-high", "vertices": [[1.6, h], [1.9, h], [1.9, 4.9], [1.6, 4.9]]},
    ]
    return _document((-5.0, -5.0, 5.0, 5.0), wall, link_lengths, start, (3.2, 0.3), 0.0, f"passage-{links}-w{width:g}")


def horn_scene(links: int, thickness: float = 0.004) -> dict:
    """OMPL's KinematicChainBenchmark "horn" for a chain of `links` links of length 1/links, in
    scenario format: the two walls of d-1 segments each (turning by pi/d per segment, lengths
    w (1 +- pi eps), from (w, -+eps), w = 1/d, eps = log(d)/d) become thin rectangles; the start is
    OMPL's (0, pi/d, ..., pi/d) and the goal the tip of OMPL's goal configuration
    (pi - 0.001, 0, ..., 0)."""
    d = links
    w, eps = 1.0 / d, math.log(d) / d
    obstacles = []
    for side, sign in (("outer", -1.0), ("inner", 1.0)):
        x, y, theta = w, sign * eps, 0.0
        scale = w * (1.0 - sign * math.pi * eps)
        for i in range(d - 1):
            theta += math.pi / d
            xn, yn = x + math.cos(theta) * scale, y + math.sin(theta) * scale
            # The segment thickened to a rectangle of `thickness` (its outward normal side).
            nx, ny = -math.sin(theta) * thickness, math.cos(theta) * thickness
            if sign < 0:  # the outer wall grows away from the channel
                nx, ny = -nx, -ny
            quad = [[x, y], [xn, yn], [xn + nx, yn + ny], [x + nx, y + ny]]
            area = sum(quad[j][0] * quad[(j + 1) % 4][1] - quad[(j + 1) % 4][0] * quad[j][1] for j in range(4))
            if area < 0:
                quad.reverse()
            obstacles.append({"name": f"{side}-{i}", "vertices": quad})
            x, y = xn, yn
    start = [0.0] + [math.pi / d] * (d - 1)
    goal_angle = math.pi - 0.001
    # The tip of the straight goal configuration is at distance exactly the reach: pull it in by
    # a rounding error so that "within reach" holds in floating point.
    goal = ((1 - 1e-9) * math.cos(goal_angle), (1 - 1e-9) * math.sin(goal_angle))
    return _document((-1.1, -1.1, 1.1, 1.1), obstacles, [1.0 / d] * d, start, goal, 0.0, f"horn-{d}")


def collision_scene(links: int, obstacles: int, seed: int = 0) -> dict:
    """The collision benchmark's scene: :func:`random_scene` with smaller obstacles when there are
    more than 30 (``bench``'s collision suite and benchmarks/bench_collision.py)."""
    radius = (0.02, 0.07) if obstacles <= 30 else (0.008, 0.025)
    return random_scene(seed, links, obstacles, radius=radius)


def start_perturbations(scenario, n: int, rng) -> np.ndarray:
    """(n, k) configurations near a loaded scenario's start: normal perturbations of spread
    0.15 * 6 / sqrt(k) / 2.5 per joint, clipped to the joint limits (a mix of valid and colliding)."""
    lo, hi = scenario.joint_limits[:, 0], scenario.joint_limits[:, 1]
    spread = 0.15 * 6 / scenario.dof ** 0.5 / 2.5
    return np.clip(scenario.start + rng.normal(0.0, spread, size=(n, scenario.dof)), lo, hi)


def decomposition_scene(seed: int, vertices: int, cluttered: bool) -> tuple[tuple, list, int]:
    """Obstacles of about ``vertices`` vertices in all for ``hgaplan.decompose`` (no arm):
    convex and star-shaped polygons of 5 to 10 vertices in a square workspace that grows with the
    count, so the density stays the same; ``cluttered`` packs larger ones so that many touch or
    overlap, else they stay apart. Returns (bounds, obstacles as (n, 2) arrays, vertex count)."""
    rng = np.random.default_rng(seed)
    side = 10.0 * math.sqrt(max(vertices, 10) / 10.0)
    bounds = (0.0, 0.0, side, side)
    obstacles = []
    centres = []
    total = 0
    radius = 1.8 if cluttered else 0.9
    tries = 0
    while total < vertices and tries < 100000:
        tries += 1
        k = int(min(vertices - total, rng.integers(5, 11)))
        if k < 3:
            k = 3
        r = radius * rng.uniform(0.5, 1.0)
        c = rng.uniform(r, side - r, size=2)
        if not cluttered and any(np.hypot(*(c - c2)) < r + r2 + 0.1 for c2, r2 in centres):
            continue
        centres.append((c, r))
        angles = rng.uniform(0, 2 * math.pi) + (np.arange(k) + 0.8 * rng.uniform(size=k)) * 2 * math.pi / k
        radii = r * (np.ones(k) if rng.uniform() < 0.5 else rng.uniform(0.35, 1.0, size=k))
        obstacles.append(np.column_stack([c[0] + radii * np.cos(angles), c[1] + radii * np.sin(angles)]))
        total += k
    return bounds, obstacles, total


# --------------------------------------------------------------------------------------------
# The general scene suite: seeded generators, one per class of scene a user draws. Every
# instance loads (the start is valid, the goal in free space and within reach); each class says
# why it is feasible (by construction, or because a planner solved it: see `bench --suite general`).


def _rect(x0: float, y0: float, x1: float, y1: float) -> list[list[float]]:
    return [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]


def _rotate(points, angle: float, centre=(0.0, 0.0)) -> list[list[float]]:
    c, s = math.cos(angle), math.sin(angle)
    cx, cy = centre
    return [[cx + c * (x - cx) - s * (y - cy), cy + s * (x - cx) + c * (y - cy)] for x, y in points]


def _tip_points(links, q, base=(0.0, 0.0)) -> np.ndarray:
    """Joint positions (k+1, 2) of relative angles q."""
    headings = np.cumsum(q)
    steps = np.stack([np.cos(headings), np.sin(headings)], axis=1) * np.asarray(links)[:, None]
    return np.vstack([np.asarray(base, float), np.asarray(base, float) + np.cumsum(steps, axis=0)])


def _loads(doc: dict) -> bool:
    try:
        parse_scenario(json.dumps(doc))
        return True
    except ScenarioError:
        return False


def _suite_document(name, bounds, obstacles, links, start, goal, base=(0.0, 0.0)) -> dict:
    start = [float(math.remainder(q, 2 * math.pi)) for q in start]  # into the default joint limits
    doc = _document(bounds, obstacles, links, start, [float(goal[0]), float(goal[1])], 0.0, name)
    doc["robot"]["base"] = [float(base[0]), float(base[1])]
    return doc


def _smooth_pose(rng, k: int, heading: float, bend: float) -> np.ndarray:
    q = rng.normal(0.0, bend / math.sqrt(k), k)
    q[0] = heading
    return q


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


def _corridor_blocks(cells: list[tuple[float, float, float, float]], bounds) -> list[dict]:
    return [{"name": f"block-{i}", "vertices": _rect(*c)} for i, c in enumerate(cells)
            if c[2] - c[0] > 1e-9 and c[3] - c[1] > 1e-9 and c[0] >= bounds[0] and c[3] <= bounds[3]]


def _curled_start(k: int, link: float, base) -> tuple[np.ndarray, np.ndarray]:
    """A start curled clockwise from the base to the left and up: an arc over 0.9 pi, so it
    stays left of the base (in the chamber). Returns the angles and the joint positions."""
    q = np.full(k, -0.9 * math.pi / k)
    q[0] = math.pi
    return q, _tip_points([link] * k, q, base)


def _posture_along(path, links) -> np.ndarray:
    """Relative angles of the posture whose joints lie on a polyline (base first), each one link
    length (as a chord) beyond the previous: follow-the-leader along the path."""
    path = np.asarray(path, float)
    dense = [path[0]]
    for a, b in zip(path[:-1], path[1:]):
        n = max(2, int(np.ceil(np.linalg.norm(b - a) / (min(links) / 200))))
        dense.extend(a + (b - a) * t for t in np.linspace(0, 1, n)[1:])
    dense = np.asarray(dense)
    joints, i = [dense[0]], 0
    for l in links:
        while i + 1 < len(dense) and np.linalg.norm(dense[i] - joints[-1]) < l:
            i += 1
        d = dense[i] - joints[-1]
        joints.append(joints[-1] + l * d / np.linalg.norm(d))
    headings = np.arctan2(*np.diff(np.asarray(joints), axis=0)[:, ::-1].T)
    return np.diff(np.concatenate([[0.0], headings]))


def _folded_start(k: int, link: float, mouth, chamber: float) -> tuple[np.ndarray, np.ndarray, tuple]:
    """A start folded in a chamber left of `mouth` (where a corridor begins): the base `chamber`
    to the left of it, the arm up, right and down again, its tip just before the mouth, so that
    the tip leads the body into the corridor. Returns the angles, joint positions and base."""
    reach = k * link
    mx, my = mouth
    base = (mx - chamber, my)
    rise = (reach - chamber + 0.2) / 2
    path = [base, (base[0], my + rise), (mx - 0.6, my + rise), (mx - 0.6, my), (mx - 0.1, my)]
    q = _posture_along(path, [link] * k)
    return q, _tip_points([link] * k, q, base), base


def _chamber_bounds(points: np.ndarray, xmax: float, ymin: float, ymax: float) -> tuple:
    """Bounds holding the corridor's extent and the curled start with a margin of 0.5."""
    return (float(points[:, 0].min()) - 0.5, min(ymin, float(points[:, 1].min()) - 0.5), xmax,
            max(ymax, float(points[:, 1].max()) + 0.5))


def s_bend_scene(instance: int) -> dict:
    """A Z-shaped corridor (right, up, right) of width 4 to 6 links from a chamber where the
    20- to 40-link arm lies folded (up, right, down) with its tip at the corridor's mouth; the goal
    is near the corridor's far end, 42 to 50% of the reach along the corridor's centre line from
    the mouth (the base is 35% of it back in the chamber): the body must follow the tip through
    both bends.
    The obstacles are the blocks around the corridor; they touch each other and the walls."""
    rng = np.random.default_rng(5000 + instance)
    k = (20, 25, 30, 35, 40)[instance % 5]
    reach = 10.0
    link = reach / k
    lengths = [link] * k
    w = rng.uniform(4.0, 6.0) * link
    a, b = rng.uniform(0.15, 0.2) * reach, rng.uniform(0.12, 0.18) * reach
    c = rng.uniform(0.42, 0.5) * reach - a - b
    x0, y1 = 0.0, 0.0
    x2, y2 = x0 + a, y1 + b
    xend = x2 + c + 1.0
    h = w / 2
    start, points, base = _folded_start(k, link, (x0, y1), 0.35 * reach)
    bounds = _chamber_bounds(points, xend, y1 - h - 1.0, y2 + h + 1.0)
    blocks = _corridor_blocks([
        (x0, bounds[1], xend, y1 - h),
        (x0, y1 + h, x2 - h, bounds[3]),
        (x2 + h, y1 - h, xend, y2 - h),
        (x2 - h, y2 + h, xend, bounds[3]),
    ], bounds)
    goal = (x2 + c - 0.5 * h, y2)
    return _suite_document(f"s-bend-{k}-{instance}", bounds, blocks, lengths, start, goal, base=base)


def coiled_start_scene(instance: int) -> dict:
    """The S-bend corridor of s_bend_scene with its base at the corridor's mouth and the 20- to
    40-link arm curled behind it in the chamber, its tip far from the mouth: the tip must come
    back past the base, the whole arm folded up, before it can lead the body in. The goal is 75
    to 85% of the reach along the corridor."""
    rng = np.random.default_rng(8000 + instance)
    k = (20, 25, 30, 35, 40)[instance % 5]
    reach = 10.0
    link = reach / k
    w = rng.uniform(4.0, 6.0) * link
    a, b = rng.uniform(0.25, 0.3) * reach, rng.uniform(0.2, 0.3) * reach
    c = rng.uniform(0.75, 0.85) * reach - a - b
    x2, y2 = a, b
    xend = x2 + c + 1.0
    h = w / 2
    base = (-0.05, 0.0)
    start, points = _curled_start(k, link, base)
    bounds = _chamber_bounds(points, xend, -h - 1.0, y2 + h + 1.0)
    blocks = _corridor_blocks([
        (0.0, bounds[1], xend, -h),
        (0.0, h, x2 - h, bounds[3]),
        (x2 + h, -h, xend, y2 - h),
        (x2 - h, y2 + h, xend, bounds[3]),
    ], bounds)
    goal = (x2 + c - 0.5 * h, y2)
    return _suite_document(f"coiled-start-{k}-{instance}", bounds, blocks, [link] * k, start, goal, base=base)


def teeth_scene(instance: int) -> dict:
    """Even instances: a corridor with staggered teeth from its two walls (the way zig-zags); odd
    instances: a comb of fingers hanging from the top wall, the goal deep in one slot. 40 to 60
    links folded in a chamber at the left, the tip at the mouth (as in s_bend_scene)."""
    rng = np.random.default_rng(6000 + instance)
    k = (40, 45, 50, 55, 60)[(instance // 2) % 5]
    reach = 12.0
    link = reach / k
    lengths = [link] * k
    start, points, base = _folded_start(k, link, (0.0, 0.0), 0.35 * reach)
    if instance % 2 == 0:
        height = rng.uniform(7.0, 9.0) * link
        tooth, pitch = rng.uniform(0.5, 0.6) * height, rng.uniform(0.8, 1.0) * height
        length = 0.45 * reach
        bounds = _chamber_bounds(points, length + 1.0, -height / 2 - 1.0, height / 2 + 1.0)
        obstacles = [{"name": "below", "vertices": _rect(0.0, bounds[1], length + 1.0, -height / 2)},
                     {"name": "above", "vertices": _rect(0.0, height / 2, length + 1.0, bounds[3])}]
        x, top = 0.6 * pitch, True
        thick = 0.25 * pitch
        while x + thick < length - 0.3 * pitch:
            y0, y1 = (height / 2 - tooth, height / 2) if top else (-height / 2, -height / 2 + tooth)
            obstacles.append({"name": f"tooth-{len(obstacles) - 2}", "vertices": _rect(x, y0, x + thick, y1)})
            x, top = x + pitch, not top
        goal = (length - 0.2 * pitch, 0.0)
        name = f"teeth-{k}-{instance}"
    else:
        slot = rng.uniform(5.0, 7.0) * link
        finger = rng.uniform(0.3, 0.6) * slot
        depth = rng.uniform(0.15, 0.2) * reach
        span = 0.3 * reach
        top = depth + 1.5
        bounds = _chamber_bounds(points, span + 1.0, -1.0, top)
        top = bounds[3]
        obstacles = []
        x = 0.5
        while x + finger < span:
            obstacles.append({"name": f"finger-{len(obstacles)}", "vertices": _rect(x, top - depth, x + finger, top)})
            x += finger + slot
        pick = int(rng.integers(max(len(obstacles) - 2, 1), max(len(obstacles), 2)))
        pick = min(pick, len(obstacles) - 1)
        fx = obstacles[pick]["vertices"][1][0]
        goal = (fx + slot / 2, top - 0.3 * depth)
        name = f"comb-{k}-{instance}"
    return _suite_document(name, bounds, obstacles, lengths, start, goal, base=base)


def posts_scene(instance: int, links: int = 100) -> dict:
    """A 100-link arm (reach 10) in open space among two to four square posts; start and goal
    are tips of smooth valid postures."""
    rng = np.random.default_rng(7000 + instance)
    k = links
    reach = 10.0
    lengths = [reach / k] * k
    bounds = (-12.0, -12.0, 12.0, 12.0)
    while True:
        obstacles = []
        for i in range(int(rng.integers(2, 5))):
            r = rng.uniform(0.3, 0.8)
            d, a = rng.uniform(2.5, 7.0), rng.uniform(-math.pi, math.pi)
            obstacles.append({"name": f"post-{i}", "vertices": regular_polygon(d * math.cos(a), d * math.sin(a), r, 4, a)})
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
}
"""The general suite: class name -> generator of instance i (0, 1, ...), a scenario dict."""


def general_suite(instances: int = 10, classes: Optional[list[str]] = None) -> list[tuple[str, int, dict]]:
    """(class, instance, scenario) for `instances` instances of each class (all by default)."""
    names = classes or list(SUITE_CLASSES)
    unknown = [c for c in names if c not in SUITE_CLASSES]
    if unknown:
        raise ValueError(f"unknown scene class {unknown[0]!r}; known: {', '.join(SUITE_CLASSES)}")
    return [(c, i, SUITE_CLASSES[c](i)) for c in names for i in range(instances)]
