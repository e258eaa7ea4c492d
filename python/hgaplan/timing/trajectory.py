"""The timed trajectory: what retime returns, and its JSON document (``python -m hgaplan retime``)."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from typing import Any, Optional

import numpy as np

from .._core import ScenarioError

#: The "format" of a timed trajectory document.
FORMAT = "hgaplan-timed-trajectory"


@dataclass(frozen=True)
class TimedTrajectory:
    """A path timed under joint velocity and acceleration limits, sampled every
    ``sample_period`` seconds.

    ``times`` (N,) seconds, from 0, strictly increasing, one period apart; ``positions``,
    ``velocities`` and ``accelerations`` (N, k): radians, rad/s, rad/s^2 per joint. A controller
    that moves linearly from each position to the next executes motions that each passed the
    certified motion check (``chords`` of them). ``waypoints`` are the path's configurations;
    of its ``corners`` (interior waypoints) the arm passes ``blended`` on a rounded curve
    without stopping and stops at ``stops`` (indices into the waypoints): at ``reversals`` of
    them because the path turns back there (not blended by design), at the others because their
    blend still failed the check after it was tightened; ``tightened`` corners had their curve
    pulled closer to the corner because a chord failed the check (the fallback).
    ``plan`` is the plan's result document when the path came from a plan.
    """

    times: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray
    accelerations: np.ndarray
    sample_period: float
    max_velocity: np.ndarray
    max_acceleration: np.ndarray
    waypoints: np.ndarray
    corners: int = 0
    blended: int = 0
    tightened: int = 0
    stops: tuple = ()
    reversals: int = 0
    chords: int = 0
    seconds: float = 0.0
    plan: Optional[dict] = field(default=None, repr=False, compare=False)

    @property
    def duration(self) -> float:
        """Seconds from the first sample to the last."""
        return float(self.times[-1])

    @property
    def samples(self) -> int:
        return int(len(self.times))

    def at(self, t: float) -> np.ndarray:
        """The configuration at time ``t`` as a controller following the samples linearly has it."""
        t = min(max(float(t), 0.0), self.duration)
        return np.array([np.interp(t, self.times, column) for column in self.positions.T])

    def __repr__(self) -> str:
        return (f"TimedTrajectory({self.duration:.3f} s, {self.samples} samples every {self.sample_period:g} s, "
                f"{self.blended} of {self.corners} corners blended, {len(self.stops)} stops)")

    def to_dict(self) -> dict:
        """The timed trajectory document (JSON-ready): times, positions, velocities,
        accelerations, the limits used, the waypoints, the certification and the plan."""
        doc = {
            "format": FORMAT,
            "version": 1,
            "sample_period": self.sample_period,
            "duration": self.duration,
            "max_velocity": self.max_velocity.tolist(),
            "max_acceleration": self.max_acceleration.tolist(),
            "times": self.times.tolist(),
            "positions": self.positions.tolist(),
            "velocities": self.velocities.tolist(),
            "accelerations": self.accelerations.tolist(),
            "waypoints": self.waypoints.tolist(),
            "certification": {
                "chords": self.chords,
                "check": "the certified straight joint-space motion check (hgaplan._core.check_motion)",
                "corners": self.corners,
                "blended": self.blended,
                "tightened": self.tightened,
                "stops": list(self.stops),
                "reversals": self.reversals,
            },
            "seconds": self.seconds,
        }
        if self.plan is not None:
            doc["plan"] = self.plan
        return doc

    def to_json(self, indent: Optional[int] = None) -> str:
        return json.dumps(self.to_dict(), indent=indent, allow_nan=False)


def _rows(value: Any, where: str, width: Optional[int] = None) -> np.ndarray:
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ScenarioError(f"{where}: expected rows of numbers") from None
    if a.ndim != 2 or a.shape[0] == 0 or (width is not None and a.shape[1] != width):
        cols = f"{width} " if width is not None else ""
        raise ScenarioError(f"{where}: expected rows of {cols}numbers, got shape {list(a.shape)}")
    if not np.isfinite(a).all():
        raise ScenarioError(f"{where}: has a value that is not a finite number")
    return a


def is_timed_document(doc: Any) -> bool:
    return isinstance(doc, dict) and doc.get("format") == FORMAT


def from_dict(doc: dict, where: str = "timed", dof: Optional[int] = None) -> TimedTrajectory:
    """A TimedTrajectory from its document, checked: ScenarioError naming ``where`` and the key."""
    if not is_timed_document(doc):
        raise ScenarioError(f"{where}: not a timed trajectory (\"format\": \"{FORMAT}\")")
    missing = [k for k in ("times", "positions", "velocities", "accelerations", "sample_period") if k not in doc]
    if missing:
        raise ScenarioError(f"{where}: missing {', '.join(missing)}")
    times = np.asarray(_rows([doc["times"]], f"{where}: times")[0])
    positions = _rows(doc["positions"], f"{where}: positions", dof)
    k = positions.shape[1]
    velocities = _rows(doc["velocities"], f"{where}: velocities", k)
    accelerations = _rows(doc["accelerations"], f"{where}: accelerations", k)
    if not (len(times) == len(positions) == len(velocities) == len(accelerations)):
        raise ScenarioError(f"{where}: times, positions, velocities and accelerations need one row per time")
    if times[0] != 0 or (np.diff(times) <= 0).any():
        raise ScenarioError(f"{where}: times must start at 0 and increase strictly")
    period = doc["sample_period"]
    if isinstance(period, bool) or not isinstance(period, (int, float)) or not (math.isfinite(period) and period > 0):
        raise ScenarioError(f"{where}: sample_period must be a finite number > 0")
    certification = doc.get("certification") or {}
    limits = [np.asarray(doc.get(key) or [], dtype=float) for key in ("max_velocity", "max_acceleration")]
    return TimedTrajectory(
        times=times, positions=positions, velocities=velocities, accelerations=accelerations,
        sample_period=float(period), max_velocity=limits[0], max_acceleration=limits[1],
        waypoints=_rows(doc.get("waypoints") or positions[[0, -1]], f"{where}: waypoints", k),
        corners=int(certification.get("corners", 0)), blended=int(certification.get("blended", 0)),
        tightened=int(certification.get("tightened", 0)), stops=tuple(certification.get("stops", ())),
        reversals=int(certification.get("reversals", 0)),
        chords=int(certification.get("chords", 0)), seconds=float(doc.get("seconds") or 0.0),
        plan=doc.get("plan") if isinstance(doc.get("plan"), dict) else None)


__all__ = ["FORMAT", "TimedTrajectory", "from_dict", "is_timed_document"]
