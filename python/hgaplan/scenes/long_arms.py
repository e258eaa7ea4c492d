"""The long-arm classes (200, 500 and 1500 links), each feasible by construction: a witness
path of certified straight joint-space motions from the start to a posture on the goal is known
when the scene is made (it is not given to the planner; :func:`long_arm_witness` returns it).

- ``posts-N``: an arm of reach 10 among three to five square posts, swinging from one smooth
  posture to another (the base turned by 0.8 to 2.2 rad, the arm's curvature changed by up to 1.5
  rad over its length); the witness is two straight motions through the posture half way (the
  scene the issue on long arms describes: "two straight joint motions would do").
- ``corridor-N``: an arm crumpled in a long straight corridor of its own length (half width 4.5
  links), as a wave of 3 links' amplitude and 12 to 14 links' wavelength; the goal is where the
  tip reaches when the wave flattens to an amplitude of 0.8 link, about a third of the reach
  farther along. The witness is the wave flattening in 24 certified steps.

The certificate is hgaplan's own motion check (``hgaplan._core.check_motion``), the check every
plan is verified with. It is what makes these scenes slow to make: a certified swing of a long arm
takes many configuration checks (a corridor-500 witness about 10 minutes), so the corridor
class is made at 200 links only, and the classes are not in
the general suite's default list: ``bench --suite general --classes posts-200,...`` or
``benchmarks/bench_long_arms.py`` run them.
"""

from __future__ import annotations

import json
import math

import numpy as np

from .._core import ScenarioError, check_motion, parse_scenario
from ._common import _random_posts, _rect, _smooth_pose, _suite_document, _tip_points


_MOTION_QUERIES = 2_000_000  # enough for a certified motion of 1500 links, which bounds each link's sweep


def _free_path(doc: dict, path: list[np.ndarray]) -> bool:
    """Whether every posture of `path` is valid in `doc` and every straight motion between
    neighbours is certified free."""
    try:
        scenario = parse_scenario(json.dumps(doc))
    except ScenarioError:
        return False
    if any(scenario.collides(np.asarray(q, float)) for q in path):
        return False
    return all(check_motion(scenario, a, b, max_queries=_MOTION_QUERIES)["status"] == "free"
               for a, b in zip(path[:-1], path[1:]))


def _posts(instance: int, links: int) -> tuple[dict, list[np.ndarray]]:
    rng = np.random.default_rng(11000 + 7 * links + instance)
    reach = 10.0
    lengths = [reach / links] * links
    bounds = (-12.0, -12.0, 12.0, 12.0)
    while True:
        obstacles = _random_posts(rng, 3, 6)
        # A few draws of postures for each set of posts: most draws through posts fail. The three
        # postures differ by a turn of the base and a uniform change of curvature (a bend spread
        # over all joints), so that the motions are simple swings, cheap to certify: a fresh
        # random shape for each would move every joint, and the certified check's bound on the
        # links' sweep adds up all those changes.
        for _ in range(20):
            heading = rng.uniform(-math.pi, math.pi)
            turn = rng.uniform(0.8, 2.2) * rng.choice([-1.0, 1.0])
            start = _smooth_pose(rng, links, heading, 1.5)
            bends = rng.uniform(-1.5, 1.5, 2) / links
            via = start.copy()
            via[0] += turn / 2
            via[1:] += bends[0]
            goal_pose = via.copy()
            goal_pose[0] += turn / 2
            goal_pose[1:] += bends[1]
            start, via, goal_pose = (np.array([math.remainder(q, 2 * math.pi) for q in p])
                                     for p in (start, via, goal_pose))
            goal = _tip_points(lengths, goal_pose)[-1]
            doc = _suite_document(f"posts-{links}-{instance}", bounds, obstacles, lengths, start, goal)
            if _free_path(doc, [start, via, goal_pose]):
                return doc, [start, via, goal_pose]


def _follow(curve: np.ndarray, link: float, links: int) -> np.ndarray:
    """Relative angles of the posture whose joints lie on `curve` (dense points, x increasing,
    starting at the base), each joint one link (a chord) beyond the previous: follow the leader."""
    joints = [curve[0]]
    i = 0
    for _ in range(links):
        here = joints[-1]
        window = curve[i:i + 400]
        d = np.linalg.norm(window - here, axis=1)
        j = int(np.argmax(d >= link))  # the first point a link or more away (the curve leaves monotonically)
        if d[j] < link:
            raise ValueError("the curve is too short for the arm")
        a, b = window[j - 1], window[j]
        # The point on segment a-b at distance link from here: |a + t (b - a) - here| = link.
        u, v = a - here, b - a
        qa, qb, qc = v @ v, 2 * u @ v, u @ u - link * link
        t = (-qb + math.sqrt(qb * qb - 4 * qa * qc)) / (2 * qa)
        joints.append(a + t * v)
        i += j - 1
    headings = np.arctan2(*np.diff(np.asarray(joints), axis=0)[:, ::-1].T)
    return np.diff(np.concatenate([[0.0], headings]))


def _wave(links: int, link: float, amplitude: float, wavelength: float) -> np.ndarray:
    """The posture whose joints lie on y = a(x) sin(2 pi x / wavelength) along +x, its amplitude
    rising from 0 over the first wavelength so the base leaves straight."""
    x = np.linspace(0.0, links * link * 1.05, 60 * links)
    ramp = np.clip(x / wavelength, 0.0, 1.0)
    y = amplitude * ramp * np.sin(2 * math.pi * x / wavelength)
    return _follow(np.stack([x, y], axis=1), link, links)


def _corridor(instance: int, links: int) -> tuple[dict, list[np.ndarray]]:
    reach = 10.0
    link = reach / links
    rng = np.random.default_rng(12000 + 7 * links + instance)
    wavelength = rng.uniform(12.0, 14.0) * link
    half = 4.5 * link
    start_amplitude, goal_amplitude = 3.0 * link, 0.8 * link
    steps = np.linspace(start_amplitude, goal_amplitude, 25)
    path = [_wave(links, link, a, wavelength) for a in steps]
    goal = _tip_points([link] * links, path[-1])[-1]
    # The corridor: two walls along x from just behind the base to beyond the stretched arm, an
    # end wall, and the base a little inside the mouth (bounds close the space behind it).
    x0, x1 = -2.0 * link, reach + 4.0 * link
    bounds = (x0 - 4.0 * link, -half - 4.0 * link, x1 + 4.0 * link, half + 4.0 * link)
    obstacles = [{"name": "wall-below", "vertices": _rect(x0, bounds[1], x1, -half)},
                 {"name": "wall-above", "vertices": _rect(x0, half, x1, bounds[3])},
                 {"name": "end", "vertices": _rect(x1, bounds[1], bounds[2], bounds[3])}]
    # The tip of a wave ends where it ends: the goal is where the flattened wave puts it.
    doc = _suite_document(f"corridor-{links}-{instance}", bounds, obstacles, [link] * links, path[0], goal)
    if not _free_path(doc, path):
        raise RuntimeError(f"corridor-{links}-{instance}: the constructed witness is not free")
    return doc, path


def long_posts_scene(instance: int, links: int) -> dict:
    """posts-N, instance i (see the module's description)."""
    return _posts(instance, links)[0]


def long_corridor_scene(instance: int, links: int) -> dict:
    """corridor-N, instance i (see the module's description)."""
    return _corridor(instance, links)[0]


def long_arm_witness(kind: str, instance: int, links: int) -> list[np.ndarray]:
    """The constructed path of the scene (start first, a posture on the goal last): postures joined
    by certified straight motions. kind is "posts" or "corridor"."""
    if kind == "posts":
        return _posts(instance, links)[1]
    if kind == "corridor":
        return _corridor(instance, links)[1]
    raise ValueError(f"unknown long-arm kind {kind!r}; known: posts, corridor")


LONG_ARM_CLASSES = {
    "posts-200": lambda i: long_posts_scene(i, 200),
    "posts-500": lambda i: long_posts_scene(i, 500),
    "posts-1500": lambda i: long_posts_scene(i, 1500),
    "corridor-200": lambda i: long_corridor_scene(i, 200),
}
"""The long-arm classes: class name -> generator of instance i, a scenario dict."""
