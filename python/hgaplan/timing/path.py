"""The geometric path that is timed: the waypoints' polyline with each corner rounded by a
quintic blend whose control points lie on the polyline.

The blend at waypoint C between the incoming direction u1 and the outgoing u2, of radius d,
is the quintic Bezier curve with control points A, (A+C)/2, C, C, (C+B)/2, B, where
A = C - d u1 and B = C + d u2. Its end tangents and zero curvature match the straight pieces
(the path is C2), and, as a Bezier curve, it lies in the triangle A, C, B: within d of the
corner, between the two motions it replaces, and within the joint limits (a box, convex) when
the waypoints are. Radius 0 leaves the corner sharp; the timing stops the arm there.

The path parameter s is the length along the straight pieces (|dq/ds| = 1 there); a blend of
radius d spans 2.5 d of it. Nothing here needs toppra: the object has the interface toppra's
AbstractGeometricPath asks for (``path(s, order)``, ``dof``, ``path_interval``).
"""

from __future__ import annotations

from math import comb
from typing import Optional

import numpy as np

#: A blend takes at most this share of each motion next to its corner, so two blends on one
#: motion never overlap and leave a fifth of it straight.
BLEND_SHARE = 0.4

#: Corners that turn back more sharply than this cosine (about 154 degrees) are not blended:
#: the blend's speed along the path would almost vanish at its middle, and the arm stops anyway.
REVERSAL_COSINE = -0.9

#: Power-basis coefficients of a quintic Bezier curve: c_j = sum_i _BEZIER[j, i] P_i.
_BEZIER = np.array([[comb(5, j) * comb(j, i) * (-1) ** (j - i) if i <= j else 0 for i in range(6)]
                    for j in range(6)], dtype=float)


def initial_radii(waypoints: np.ndarray) -> np.ndarray:
    """Blend radius per waypoint (0 at the ends and at reversals): BLEND_SHARE of the shorter
    motion next to the corner."""
    q = np.asarray(waypoints, dtype=float)
    radii = np.zeros(len(q))
    if len(q) < 3:
        return radii
    steps = np.diff(q, axis=0)
    lengths = np.linalg.norm(steps, axis=1)
    units = steps / lengths[:, None]
    cosines = np.einsum("ij,ij->i", units[:-1], units[1:])
    radii[1:-1] = BLEND_SHARE * np.minimum(lengths[:-1], lengths[1:])
    radii[1:-1][cosines < REVERSAL_COSINE] = 0.0
    return radii


class BlendedPath:
    """The path through ``waypoints`` (m, k) with blend radii ``radii`` (m,) at its interior
    waypoints, each > 0 and at most BLEND_SHARE of the motions beside it (the ends' radii are
    ignored). Consecutive waypoints must differ. ``limits`` ((k, 2) joint limits): positions are
    clipped into them, which only removes rounding, since the path lies in the box of its
    waypoints (and a waypoint at a limit would otherwise be evaluated a rounding outside it)."""

    def __init__(self, waypoints: np.ndarray, radii: np.ndarray, limits: Optional[np.ndarray] = None):
        q = np.asarray(waypoints, dtype=float)
        if q.ndim != 2 or len(q) < 2:
            raise ValueError("a path needs at least two waypoints")
        steps = np.diff(q, axis=0)
        lengths = np.linalg.norm(steps, axis=1)
        if not (lengths > 0).all():
            raise ValueError("consecutive waypoints must differ")
        units = steps / lengths[:, None]
        d = np.zeros(len(q))
        d[1:-1] = np.asarray(radii, dtype=float)[1:-1]
        if (d[1:-1] <= 0).any() or (d[1:-1] > BLEND_SHARE * np.minimum(lengths[:-1], lengths[1:]) * (1 + 1e-12)).any():
            raise ValueError("interior blend radii must be > 0 and at most BLEND_SHARE of the motions beside them")
        k = q.shape[1]
        coefficients, spans, blends = [], [], []
        for j in range(len(steps)):
            if j > 0:  # the blend at waypoint j
                a, c, b = q[j] - d[j] * units[j - 1], q[j], q[j] + d[j] * units[j]
                control = np.stack([a, 0.5 * (a + c), c, c, 0.5 * (c + b), b])
                blends.append((j, len(spans)))
                coefficients.append(_BEZIER @ control)
                spans.append(2.5 * d[j])
            start, end = q[j] + d[j] * units[j], q[j + 1] - d[j + 1] * units[j]
            line = np.zeros((6, k))
            line[0], line[1] = start, end - start
            coefficients.append(line)
            spans.append(lengths[j] - d[j] - d[j + 1])
        self._coefficients = np.ascontiguousarray(np.asarray(coefficients).transpose(1, 0, 2))  # (6, pieces, k)
        self._spans = np.asarray(spans)
        self._breaks = np.concatenate([[0.0], np.cumsum(self._spans)])
        self._blends = blends
        self._waypoints = q
        self._limits = None if limits is None else np.asarray(limits, dtype=float)
        self.is_blend = np.zeros(len(spans), dtype=bool)
        self.is_blend[[piece for _, piece in blends]] = True

    @property
    def dof(self) -> int:
        return int(self._waypoints.shape[1])

    @property
    def path_interval(self) -> np.ndarray:
        return np.array([0.0, self._breaks[-1]])

    @property
    def start(self) -> np.ndarray:
        return self._waypoints[0].copy()

    @property
    def end(self) -> np.ndarray:
        return self._waypoints[-1].copy()

    @property
    def length(self) -> float:
        return float(self._breaks[-1])

    @property
    def breaks(self) -> np.ndarray:
        """Where the pieces begin and end along s: (pieces + 1,)."""
        return self._breaks.copy()

    def blend_intervals(self) -> list:
        """(waypoint index, s0, s1) of each blend."""
        return [(j, float(self._breaks[p]), float(self._breaks[p + 1])) for j, p in self._blends]

    def gridpoints(self, stages: int = 300, per_blend: int = 16) -> np.ndarray:
        """TOPP-RA's grid: every piece boundary, each straight piece cut into pieces of at most
        length / stages and each blend into ``per_blend`` (the limits are enforced exactly between
        the grid's points on straight pieces, approximately on curved ones)."""
        step = self.length / max(1, int(stages))
        points = [np.zeros(1)]
        for p, span in enumerate(self._spans):
            n = per_blend if self.is_blend[p] else max(1, int(np.ceil(span / step - 1e-9)))
            points.append(self._breaks[p] + span * np.arange(1, n + 1) / n)
        grid = np.concatenate(points)
        grid[-1] = self._breaks[-1]
        return grid

    def __call__(self, s, order: int = 0) -> np.ndarray:
        """q(s), dq/ds or d2q/ds2 (order 0, 1, 2): (k,) for a scalar s, else (len(s), k)."""
        scalar = np.ndim(s) == 0
        s = np.atleast_1d(np.asarray(s, dtype=float))
        piece = np.clip(np.searchsorted(self._breaks, s, side="right") - 1, 0, len(self._spans) - 1)
        span = self._spans[piece]
        tau = np.clip((s - self._breaks[piece]) / span, 0.0, 1.0)
        # Horner's scheme on the pieces' power-basis coefficients, differentiated as asked.
        c = self._coefficients
        if order not in (0, 1, 2):
            raise ValueError(f"order {order} is not supported (0, 1 or 2)")
        factors = [np.ones(6), np.arange(6.0), np.arange(6.0) * np.arange(-1.0, 5.0)][order]
        t = tau[:, None]
        out = factors[5] * c[5][piece]
        for j in range(4, order - 1, -1):
            out = out * t + factors[j] * c[j][piece]
        if order:
            out = out / (span ** order)[:, None]
        if order == 0 and self._limits is not None:
            out = np.clip(out, self._limits[:, 0], self._limits[:, 1])
        return out[0] if scalar else out


__all__ = ["BLEND_SHARE", "REVERSAL_COSINE", "BlendedPath", "initial_radii"]
