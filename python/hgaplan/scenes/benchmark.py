"""The benchmark's scenes (``python -m hgaplan bench`` and ``benchmarks/*.py``): random clutter,
scaling in links, narrow passages, OMPL's horn, collision rates and the decomposition's
obstacles."""

from __future__ import annotations

import json
import math
from typing import Optional

import numpy as np

from .._core import ScenarioError, parse_scenario
from ._common import _document, l_shape, regular_polygon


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

