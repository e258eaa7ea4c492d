"""Seeded scene documents (scenario format v1) for the tests."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
from shapely.geometry import LineString, Point, Polygon

from reference import forward

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def example(name: str = "three_obstacles") -> dict:
    return json.loads((EXAMPLES / f"{name}.json").read_text())


def regular_polygon(cx, cy, r, n, phase=0.0):
    return [[cx + r * math.cos(phase + 2 * math.pi * k / n), cy + r * math.sin(phase + 2 * math.pi * k / n)] for k in range(n)]


def l_shape(cx, cy, s, rotation=0.0):
    pts = np.array([[0, 0], [2, 0], [2, 0.6], [0.6, 0.6], [0.6, 2], [0, 2]], dtype=float) * s
    c, si = math.cos(rotation), math.sin(rotation)
    pts = pts @ np.array([[c, si], [-si, c]])
    return (pts + [cx, cy]).tolist()


def random_scene(seed: int, links: int, obstacles: int, *, width: float = 0.0, nonconvex: bool = False,
                 size: float = 10.0) -> dict:
    """An arm of total length ~0.45 size from the centre, among obstacles that miss its start pose.

    The start is a gentle curve; obstacles overlapping it (or too near the base) are redrawn.
    """
    rng = np.random.default_rng(seed)
    half = size / 2
    length = 0.45 * size / links
    start = np.full(links, 0.6 / links)
    start[0] = 0.3
    pose = forward([0.0, 0.0], [length] * links, start)
    arm = LineString(pose).buffer(width / 2 + 1e-3 * size)
    placed = []
    tries = 0
    while len(placed) < obstacles and tries < 100 * obstacles:
        tries += 1
        cx, cy = rng.uniform(-half * 0.95, half * 0.95, 2)
        r = rng.uniform(0.02, 0.08) * size
        if nonconvex and rng.random() < 0.4:
            verts = l_shape(cx, cy, r * 0.6, rng.uniform(0, 2 * math.pi))
        else:
            verts = regular_polygon(cx, cy, r, int(rng.integers(3, 9)), rng.uniform(0, 2 * math.pi))
        poly = Polygon(verts)
        if not poly.is_valid or poly.intersects(arm) or poly.distance(Point(0, 0)) < 0.05 * size:
            continue
        if np.max(np.abs(np.array(verts))) >= half:  # stay inside the bounds
            continue
        placed.append({"name": f"O{len(placed)}", "vertices": verts})
    return {
        "name": f"random-{seed}",
        "workspace": {"bounds": [-half, -half, half, half]},
        "obstacles": placed,
        "robot": {"base": [0.0, 0.0], "links": [length] * links, "width": width},
        "start": start.tolist(),
        "goal": pose[-1].tolist(),
    }
