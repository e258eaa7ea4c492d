"""What the scene generators share: polygons, the scenario document, and arm postures."""

from __future__ import annotations

import json
import math

import numpy as np

from .._core import ScenarioError, parse_scenario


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


def _random_posts(rng, low: int, high: int) -> list[dict]:
    """low to high - 1 square posts of circumradius 0.3 to 0.8, 2.5 to 7 from the origin."""
    posts = []
    for i in range(int(rng.integers(low, high))):
        r = rng.uniform(0.3, 0.8)
        d, a = rng.uniform(2.5, 7.0), rng.uniform(-math.pi, math.pi)
        square = regular_polygon(d * math.cos(a), d * math.sin(a), r, 4, a)
        posts.append({"name": f"post-{i}", "vertices": square})
    return posts


def _smooth_pose(rng, k: int, heading: float, bend: float) -> np.ndarray:
    q = rng.normal(0.0, bend / math.sqrt(k), k)
    q[0] = heading
    return q

