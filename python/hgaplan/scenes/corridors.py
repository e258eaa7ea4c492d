"""The suite's corridor classes: an arm folded in a chamber or curled behind its base that must
lead its body through an S-bend, a corridor of staggered teeth or into a comb's slot."""

from __future__ import annotations

import math

import numpy as np

from ._common import _rect, _suite_document, _tip_points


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

