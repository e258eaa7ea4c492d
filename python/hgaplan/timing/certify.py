"""retime: a path of waypoints in, a certified timed trajectory out.

1. The path is checked: every waypoint valid and every straight motion between two of them
   passing the certified motion check (a plan's are; a user's or OMPL's path must be too).
2. Its corners are rounded by blends (hgaplan.timing.path) and each rest-to-rest section is
   timed by TOPP-RA and sampled every period (hgaplan.timing.profile).
3. Every chord between two consecutive samples, the straight motion a controller makes from one
   setpoint to the next, is checked with the certified motion check. Where a chord fails, the
   blends it crosses are pulled in towards their corners (radius / 4, up to three times) and the
   section is timed again; a corner that still fails becomes a stop, where the path is the
   exact polyline: its chords then lie on the waypoints' own certified motions.
"""

from __future__ import annotations

import math
import time
from typing import Any, Optional

import numpy as np

from .. import _core
from .._core import ScenarioError
from ..scenario import ScenarioSource, load_scenario
from .limits import resolve_limits
from .path import BlendedPath, initial_radii
from .profile import Samples, TimingFailed, sample, time_optimal_profile, toppra
from .trajectory import TimedTrajectory

#: Seconds between samples by default: 100 Hz, the rate (or below the rate) at which arm
#: controllers take setpoints (ROS joint trajectory controllers, vendors' streaming interfaces)
#: and interpolate linearly between them; at this rate a sample's velocity differs from the
#: next by at most max_acceleration x 0.01 s.
DEFAULT_SAMPLE_PERIOD = 0.01

#: How often a failing blend is pulled in (radius / TIGHTEN_FACTOR) before its corner is a stop.
MAX_TIGHTENINGS = 3
TIGHTEN_FACTOR = 4.0


def _configurations(s, configurations: Any) -> np.ndarray:
    try:
        q = np.asarray(configurations, dtype=float)
    except (TypeError, ValueError):
        raise ScenarioError("configurations: expected rows of joint angles (numbers)") from None
    if q.ndim != 2 or q.shape[1] != s.dof or len(q) == 0:
        raise ScenarioError(f"configurations: expected rows of {s.dof} joint angles, got shape {list(q.shape)}")
    bad = np.argwhere(~np.isfinite(q))
    if len(bad):
        i, j = bad[0]
        raise ScenarioError(f"configurations[{i}][{j}]: must be a finite number, got {q[i, j]}")
    return q


def _period(value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ScenarioError(f"sample_period: expected a number of seconds, got {type(value).__name__}")
    if not (math.isfinite(value) and value > 0):
        raise ScenarioError(f"sample_period: must be a finite number of seconds > 0, got {float(value):g}")
    return float(value)


def _check_path(s, q: np.ndarray) -> None:
    """ScenarioError naming the first invalid configuration or uncertified motion."""
    for i, row in enumerate(q):
        contact = s.check(row)
        if contact:
            raise ScenarioError(f"configurations[{i}]: configuration {i + 1} is not valid: {contact.reason}")
    for i in range(len(q) - 1):
        r = _core.check_motion(s, q[i], q[i + 1])
        if r["status"] != "free":
            raise ScenarioError(
                f"configurations[{i}] to [{i + 1}]: the straight motion from configuration {i + 1} to {i + 2} does not "
                f"pass the certified motion check ({r['status']} at {r['t']:.3g} of it, {r['kind']} contact of link "
                f"{r['link'] + 1}): only certified paths are timed")


def _distinct(q: np.ndarray) -> np.ndarray:
    """Indices of the rows kept: each differs from the one kept before it."""
    keep = [0]
    for i in range(1, len(q)):
        if np.max(np.abs(q[i] - q[keep[-1]])) > 1e-12:
            keep.append(i)
    return np.asarray(keep)


class _Section:
    """One rest-to-rest stretch of the path, timed, sampled and its chords checked."""

    def __init__(self, s, waypoints: np.ndarray, radii: np.ndarray, period: float, v: np.ndarray, a: np.ndarray):
        self.path = BlendedPath(waypoints, radii, np.asarray(s.joint_limits))
        self.samples: Samples = sample(self.path, time_optimal_profile(self.path, v, a), period, v, a)
        self.failed = [c for c in range(len(self.samples.times) - 1)
                       if _core.check_motion(s, self.samples.positions[c], self.samples.positions[c + 1])["status"] != "free"]

    def corners_of_failures(self) -> set:
        """Local waypoint indices of the blends that a failing chord crosses."""
        s = self.samples.s
        out = set()
        for c in self.failed:
            crossed = {j for j, s0, s1 in self.path.blend_intervals() if s0 < s[c + 1] and s1 > s[c]}
            if not crossed:
                raise RuntimeError(f"a chord of a straight motion failed the certified motion check at s = {s[c]:.6g} "
                                   "although the whole motion passed it")
            out |= crossed
        return out


def retime(scenario: ScenarioSource, configurations: Any, max_velocity: Optional[Any] = None,
           max_acceleration: Optional[Any] = None, sample_period: float = DEFAULT_SAMPLE_PERIOD,
           plan: Optional[dict] = None) -> TimedTrajectory:
    """Time the path ``configurations`` ((n, k) waypoints joined by straight joint-space motions:
    a plan's, OMPL's, a user's) under per-joint limits, time-optimally up to the corners' blends
    (TOPP-RA), from rest to rest, sampled every ``sample_period`` seconds (default 0.01).

    ``max_velocity`` (rad/s) and ``max_acceleration`` (rad/s^2) are one number or one per joint,
    defaulting to the robot's fields. Every waypoint must be valid and every motion between two
    must pass the certified motion check. What is guaranteed: every sample is within the limits
    (velocity, acceleration, and their finite differences), the first and last samples are the
    path's ends, and every chord between consecutive samples passes the certified motion check;
    a straight path (two waypoints) is timed along its straight line. ``plan``: a plan's
    document to keep with the result (for the viewer). Raises ScenarioError naming a bad input,
    MissingExtra without toppra (``pip install hgaplan[timing]``).
    """
    toppra()  # first, so a missing toppra is said before anything else, and its import is not timed
    started = time.perf_counter()
    s = load_scenario(scenario)
    q = _configurations(s, configurations)
    v, a = resolve_limits(s, max_velocity, max_acceleration)
    period = _period(sample_period)
    _check_path(s, q)
    kept = _distinct(q)
    w = q[kept]
    if len(w) == 1:
        zeros = np.zeros((1, s.dof))
        return TimedTrajectory(times=np.zeros(1), positions=w.copy(), velocities=zeros, accelerations=zeros.copy(),
                               sample_period=period, max_velocity=v, max_acceleration=a, waypoints=q,
                               seconds=time.perf_counter() - started, plan=plan)
    radii = initial_radii(w)
    reversals = int((radii[1:-1] == 0).sum())
    tightened = np.zeros(len(w), dtype=int)
    cache: dict = {}
    while True:
        ends = [0] + [j for j in range(1, len(w) - 1) if radii[j] == 0] + [len(w) - 1]
        sections = []
        for lo, hi in zip(ends[:-1], ends[1:]):
            key = (lo, hi, radii[lo + 1:hi].tobytes())
            if key not in cache:
                try:
                    cache[key] = _Section(s, w[lo:hi + 1], radii[lo:hi + 1], period, v, a)
                except TimingFailed:
                    cache[key] = None  # stop at every corner of this stretch instead
            sections.append((lo, hi, cache[key]))
        changed = False
        for lo, hi, section in sections:
            if section is None and hi - lo == 1:
                raise TimingFailed(f"TOPP-RA found no time law for the straight motion from configuration "
                                   f"{kept[lo] + 1} to {kept[hi] + 1}")
            corners = range(1, hi - lo) if section is None else sorted(section.corners_of_failures())
            for j in corners:
                tightened[lo + j] += 1
                stop = section is None or tightened[lo + j] > MAX_TIGHTENINGS
                radii[lo + j] = 0.0 if stop else radii[lo + j] / TIGHTEN_FACTOR
                changed = True
        if not changed:
            break
    parts = [section.samples for _, _, section in sections]
    count = 1 + sum(len(p.times) - 1 for p in parts)

    def joined(name: str) -> np.ndarray:
        # Each section's first sample is the previous one's last (the stop between them).
        return np.vstack([getattr(parts[0], name)[:1]] + [getattr(p, name)[1:] for p in parts])

    interior = len(w) - 2
    stops = [j for j in range(1, len(w) - 1) if radii[j] == 0]
    return TimedTrajectory(
        times=np.arange(count) * period, positions=joined("positions"), velocities=joined("velocities"),
        accelerations=joined("accelerations"),
        sample_period=period, max_velocity=v, max_acceleration=a, waypoints=q,
        corners=max(interior, 0), blended=max(interior, 0) - len(stops), tightened=int((tightened > 0).sum()),
        stops=tuple(int(kept[j]) for j in stops), reversals=reversals, chords=count - 1,
        seconds=time.perf_counter() - started, plan=plan)


__all__ = ["DEFAULT_SAMPLE_PERIOD", "MAX_TIGHTENINGS", "retime"]
