"""Independent references for the tests: forward kinematics in numpy, validity and clearance
in shapely. Nothing here calls hgaplan's geometry."""

from __future__ import annotations

import numpy as np
import shapely
from shapely.geometry import LineString, Polygon, box
from shapely.ops import unary_union


def forward(base, links, q) -> np.ndarray:
    """(k+1, 2) joint positions; joint angles are relative, so headings are their running sums."""
    q = np.asarray(q, dtype=float)
    headings = np.cumsum(q)
    steps = np.stack([np.cos(headings), np.sin(headings)], axis=1) * np.asarray(links, dtype=float)[:, None]
    return np.vstack([np.asarray(base, dtype=float), np.asarray(base, dtype=float) + np.cumsum(steps, axis=0)])


def forward_batch(base, links, Q) -> np.ndarray:
    """forward() for each row of Q at once: (n, k+1, 2), the same numbers (the same running sums)."""
    Q = np.asarray(Q, dtype=float)
    headings = np.cumsum(Q, axis=1)
    steps = np.stack([np.cos(headings), np.sin(headings)], axis=2) * np.asarray(links, dtype=float)[None, :, None]
    base = np.broadcast_to(np.asarray(base, dtype=float), (len(Q), 1, 2))
    return np.concatenate([base, base + np.cumsum(steps, axis=1)], axis=1)


class Reference:
    """Validity of configurations of one scenario, decided by shapely."""

    def __init__(self, scenario):
        self.base = np.asarray(scenario.base)
        self.links = np.asarray(scenario.links)
        self.width = float(scenario.width)
        self.limits = np.asarray(scenario.joint_limits)
        self.self_collision = bool(scenario.self_collision)
        self.bounds = scenario.bounds
        self.obstacles = unary_union([Polygon(v) for v in scenario.obstacles]) if scenario.obstacles else None
        self.walls = box(*self.bounds)

    def link_shapes(self, q):
        p = forward(self.base, self.links, q)
        shapes = []
        for a, b in zip(p[:-1], p[1:]):
            if self.width > 0:
                d = b - a
                n = np.array([-d[1], d[0]]) / np.linalg.norm(d) * self.width / 2
                shapes.append(Polygon([a - n, b - n, b + n, a + n]))
            else:
                shapes.append(LineString([a, b]))
        return shapes

    def collides(self, q) -> bool:
        q = np.asarray(q)
        if np.any(q < self.limits[:, 0]) or np.any(q > self.limits[:, 1]):
            return True
        shapes = self.link_shapes(q)
        for s in shapes:
            if not self.walls.covers(s):
                return True
            if self.obstacles is not None and s.intersects(self.obstacles):
                return True
        if self.self_collision:
            for i in range(len(shapes)):
                for j in range(i + 2, len(shapes)):
                    if shapes[i].intersects(shapes[j]):
                        return True
        return False

    def clearance(self, q) -> float:
        """Distance from the arm to the nearest obstacle or wall (0 when touching or outside)."""
        shapes = self.link_shapes(q)
        best = np.inf
        xmin, ymin, xmax, ymax = self.bounds
        for s in shapes:
            if not self.walls.covers(s):
                return 0.0
            x, y = np.asarray(s.exterior.coords if isinstance(s, Polygon) else s.coords).T
            best = min(best, x.min() - xmin, y.min() - ymin, xmax - x.max(), ymax - y.max())
            if self.obstacles is not None:
                best = min(best, s.distance(self.obstacles))
        return float(max(best, 0.0))

    def obstacle_distance(self, q) -> float:
        """Distance from the arm to the obstacles alone: small values are ambiguous cases."""
        if self.obstacles is None:
            return np.inf
        return float(min(s.distance(self.obstacles) for s in self.link_shapes(q)))


def scaled(document: dict, factor: float) -> dict:
    """A copy of a scenario document with every length multiplied by factor."""
    doc = {k: v for k, v in document.items()}
    doc["workspace"] = {"bounds": [x * factor for x in document["workspace"]["bounds"]]}
    doc["obstacles"] = [
        {**o, "vertices": [[x * factor, y * factor] for x, y in o["vertices"]]} for o in document.get("obstacles", [])
    ]
    robot = dict(document["robot"])
    robot["base"] = [x * factor for x in robot.get("base", [0.0, 0.0])]
    robot["links"] = [x * factor for x in robot["links"]]
    robot["width"] = robot.get("width", 0.0) * factor
    doc["robot"] = robot
    doc["goal"] = [x * factor for x in document["goal"]]
    if "planner" in doc:
        doc["planner"] = {k: v for k, v in doc["planner"].items() if k not in ("goal_tolerance", "ig_spacing")}
    return doc


__all__ = ["Reference", "forward", "scaled", "shapely"]
