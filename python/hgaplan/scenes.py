"""Seeded scene generators for benchmarks and experiments (scenario format v1 dicts).

Obstacles that would make the start pose invalid are redrawn, using hgaplan's own validator, so
every generated scene loads.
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


def hexagon_scene() -> dict:
    """The 6-link arm of the example among three hexagons: the collision benchmark's small case."""
    obstacles = [
        {"name": "H1", "vertices": regular_polygon(2.6, 2.4, 0.8, 6)},
        {"name": "H2", "vertices": regular_polygon(-1.2, 3.6, 0.9, 6, 0.3)},
        {"name": "H3", "vertices": regular_polygon(-3.4, 1.2, 0.7, 6, 0.1)},
    ]
    start = [0.3, 0.1, 0.1, 0.1, 0.1, 0.1]
    return _document((-7.0, -1.0, 7.0, 7.0), obstacles, [1.0] * 6, start, [-3.5, 4.0], 0.0, "three-hexagons")
