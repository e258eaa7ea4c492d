"""Time-optimal timing of one rest-to-rest section of a path by TOPP-RA (Pham & Pham, "A New
Approach to Time-Optimal Path Parameterization Based on Reachability Analysis", IEEE T-RO
2018), and its sampling at a fixed period.

TOPP-RA gives the path velocity sd at the grid's points; between two of them the path
acceleration is constant (toppra's ParametrizeConstAccel), which is evaluated here, vectorised.
The limits TOPP-RA sees are a little tighter than the real ones (LIMIT_MARGIN), and the sampled
section is slowed down uniformly in time until its velocities and accelerations, evaluated
densely and by finite differences of the samples, are within the real limits (a motion slowed
by a factor c has its velocities divided by c and its accelerations by c^2).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._core import ScenarioError
from .._extras import require
from .path import BlendedPath

#: TOPP-RA is given the limits times this, so that the between-grid-points error of the curved
#: pieces seldom needs the uniform slow-down.
LIMIT_MARGIN = 0.99

#: At most this many samples per section (a guard against a period far too fine for the motion).
MAX_SAMPLES = 1_000_000

_TOPPRA_NOTE = ("toppra 0.6.10 ships wheels for CPython 3.11 and 3.13 on x86-64 Linux; elsewhere pip "
                "builds it from source, which needs Cython and a C++ compiler")


def toppra():
    """The toppra module, or MissingExtra saying how to install it."""
    return require("toppra", "timing", "hgaplan.timing (time parameterisation by TOPP-RA)", _TOPPRA_NOTE)


class TimingFailed(RuntimeError):
    """TOPP-RA found no parameterisation of a section (for instance a badly conditioned curve)."""


@dataclass
class Profile:
    """The time law s(t) of a section: grid points, path velocities and the constant path
    accelerations between them, and the times the grid's points are reached."""

    grid: np.ndarray
    sd: np.ndarray
    sdd: np.ndarray
    t: np.ndarray

    @property
    def duration(self) -> float:
        return float(self.t[-1])

    def at(self, times: np.ndarray):
        """(s, sd, sdd) at ``times`` (seconds from the section's start)."""
        times = np.clip(np.asarray(times, dtype=float), 0.0, self.t[-1])
        i = np.clip(np.searchsorted(self.t, times, side="right") - 1, 0, len(self.sdd) - 1)
        dt = times - self.t[i]
        s = self.grid[i] + self.sd[i] * dt + 0.5 * self.sdd[i] * dt * dt
        sd = np.maximum(self.sd[i] + self.sdd[i] * dt, 0.0)
        return np.minimum(s, self.grid[i + 1]), sd, self.sdd[i]


def time_optimal_profile(path: BlendedPath, max_velocity: np.ndarray, max_acceleration: np.ndarray) -> Profile:
    """TOPP-RA's rest-to-rest time law along ``path`` under |dq_j/dt| <= max_velocity[j] and
    |d2q_j/dt2| <= max_acceleration[j] (times LIMIT_MARGIN). Raises TimingFailed."""
    ta = toppra()
    # Solved with the velocities scaled to at most 1 (time scaled by the same factor) so the
    # solver's fixed bounds on the path velocity never bind; the law is scaled back after.
    scale = float(np.max(max_velocity))
    v = LIMIT_MARGIN * np.asarray(max_velocity, dtype=float) / scale
    a = LIMIT_MARGIN * np.asarray(max_acceleration, dtype=float) / scale ** 2
    grid = path.gridpoints()
    constraints = [ta.constraint.JointVelocityConstraint(np.stack([-v, v], axis=1)),
                   ta.constraint.JointAccelerationConstraint(np.stack([-a, a], axis=1))]
    algorithm = ta.algorithm.TOPPRA(constraints, path, gridpoints=grid, solver_wrapper="seidel")
    _, sd, _ = algorithm.compute_parameterization(0.0, 0.0)
    if sd is None or not np.isfinite(sd).all():
        raise TimingFailed(f"TOPP-RA found no time law ({algorithm.problem_data.return_code})")
    sd = np.maximum(np.asarray(sd, dtype=float), 0.0) * scale
    sd[0] = sd[-1] = 0.0  # from rest to rest, as asked: what is left there is the solver's rounding
    x = sd * sd
    ds = np.diff(grid)
    sdd = (x[1:] - x[:-1]) / (2.0 * ds)
    mean = sd[1:] + sd[:-1]
    if not (mean > 0).all():
        raise TimingFailed("TOPP-RA's path velocity vanished inside the section")
    t = np.concatenate([[0.0], np.cumsum(2.0 * ds / mean)])
    return Profile(grid=grid, sd=sd, sdd=sdd, t=t)


@dataclass
class Samples:
    """One section sampled every ``period`` seconds from its start to its end (the last sample
    exactly at the end): the times from the section's start, s, and q, dq/dt, d2q/dt2."""

    times: np.ndarray
    s: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray
    accelerations: np.ndarray
    slowdown: float


def _evaluate(path: BlendedPath, profile: Profile, times: np.ndarray, c: float):
    """s, q, dq/dt, d2q/dt2 of the section slowed by c, at ``times`` of the slowed motion."""
    s, sd, sdd = profile.at(times / c)
    d1, d2 = path(s, 1), path(s, 2)
    return s, path(s), d1 * (sd / c)[:, None], (d2 * (sd * sd)[:, None] + d1 * sdd[:, None]) / (c * c)


def _excess(values: np.ndarray, limits: np.ndarray) -> float:
    return float(np.max(np.abs(values) / limits)) if len(values) else 0.0


def sample(path: BlendedPath, profile: Profile, period: float, max_velocity: np.ndarray,
           max_acceleration: np.ndarray) -> Samples:
    """The section sampled every ``period`` s, slowed down so that its duration is a whole number
    of periods and every velocity and acceleration is within the limits: at the samples, at four
    points per TOPP-RA stage and per period, and as the samples' finite differences."""
    v_lim, a_lim = np.asarray(max_velocity, dtype=float), np.asarray(max_acceleration, dtype=float)
    stages = profile.t
    dense = (stages[:-1, None] + np.diff(stages)[:, None] * np.linspace(0, 1, 4, endpoint=False)).ravel()
    if not profile.duration / period <= MAX_SAMPLES:
        raise ScenarioError(f"sample_period: {period:g} s would take more than {MAX_SAMPLES} samples for a motion "
                            f"of {profile.duration:.6g} s")
    c = 1.0
    for _ in range(8):
        # Dense checks of the continuous motion, then of what a controller is sent.
        n = max(1, int(np.ceil(c * profile.duration / period - 1e-9)))
        c = n * period / profile.duration
        times = np.arange(n + 1) * period
        probe = np.concatenate([c * dense, times, times[:-1] + 0.5 * period])
        _, _, v, a = _evaluate(path, profile, probe, c)
        need = max(_excess(v, v_lim), np.sqrt(_excess(a, a_lim)))
        s, q, v, a = _evaluate(path, profile, times, c)
        # Exactly the section's ends, at rest, not their rounded evaluation.
        q[0], q[-1] = path.start, path.end
        v[0] = v[-1] = 0.0
        fd_v = np.diff(q, axis=0) / period
        fd_a = np.diff(q, 2, axis=0) / period ** 2
        need = max(need, _excess(fd_v, v_lim), np.sqrt(_excess(fd_a, a_lim)))
        if need <= 1.0:
            return Samples(times=times, s=s, positions=q, velocities=v, accelerations=a, slowdown=c)
        c *= need * (1.0 + 1e-9)
    raise TimingFailed("the sampled motion could not be brought within the limits")


__all__ = ["LIMIT_MARGIN", "MAX_SAMPLES", "Profile", "Samples", "TimingFailed", "sample", "time_optimal_profile", "toppra"]
