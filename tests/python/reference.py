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


def motion_samples(scenario, a, b, resolution):
    """Configurations along the straight motion a -> b, so close that no point of the arm moves
    more than `resolution` between two of them (the tip's displacement bound)."""
    links = np.asarray(scenario.links)
    reach_from = np.cumsum(links[::-1])[::-1]  # joint i to the tip, along the chain
    bound = float(np.sum(reach_from * np.abs(b - a)))
    n = int(min(4000, max(2, np.ceil(bound / resolution))))
    t = np.linspace(0.0, 1.0, n + 1)[:, None]
    return a + t * (b - a)


def invalid_rows(ref: Reference, scenario, configs) -> np.ndarray:
    """Which configurations collide, decided by shapely on all links at once (vectorised)."""
    configs = np.asarray(configs, dtype=float)
    k = configs.shape[1]
    pts = np.array([forward(ref.base, ref.links, q) for q in configs])  # (N, k+1, 2)
    bad = np.any(configs < ref.limits[:, 0], axis=1) | np.any(configs > ref.limits[:, 1], axis=1)
    xmin, ymin, xmax, ymax = ref.bounds
    half = ref.width / 2
    out = (pts[..., 0].min(1) - half < xmin) | (pts[..., 1].min(1) - half < ymin)
    out |= (pts[..., 0].max(1) + half > xmax) | (pts[..., 1].max(1) + half > ymax)
    bad |= out
    segs = shapely.linestrings(np.stack([pts[:, :-1], pts[:, 1:]], axis=2).reshape(-1, 2, 2))
    shapes = shapely.buffer(segs, half, cap_style="flat") if ref.width > 0 else segs
    shapes = shapes.reshape(len(configs), k)
    if ref.obstacles is not None:
        shapely.prepare(ref.obstacles)
        bad |= shapely.intersects(shapes, ref.obstacles).any(axis=1)
    if ref.self_collision:
        for i in range(k):
            for j in range(i + 2, k):
                bad |= shapely.intersects(shapes[:, i], shapes[:, j])
    return bad


class Path:
    """A path (rows of joint angles) as a plan-like object for recheck()."""

    def __init__(self, configurations):
        self.configurations = np.asarray(configurations)


def recheck(scenario, plan, resolution=None):
    """(invalid configurations, invalid motions) of a plan, by shapely: every row, and every motion
    sampled so finely that no point of the arm moves more than `resolution` (default 1% of the
    shortest link) between samples."""
    ref = Reference(scenario)
    configs = np.asarray(plan.configurations)
    resolution = resolution or 0.01 * float(np.min(scenario.links))
    bad_configs = int(invalid_rows(ref, scenario, configs).sum())
    bad_motions = 0
    for a, b in zip(configs[:-1], configs[1:]):
        if invalid_rows(ref, scenario, motion_samples(scenario, a, b, resolution)).any():
            bad_motions += 1
    return bad_configs, bad_motions
