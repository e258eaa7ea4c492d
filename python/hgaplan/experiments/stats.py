"""Statistics of run records (dicts): quartiles, medians, selecting and grouping, and the
median time of a timed call."""

from __future__ import annotations

import math
import statistics
import time
from typing import Any, Callable, Iterable, Optional, Sequence

import numpy as np


def _finite(values: Iterable[Any]) -> list[float]:
    return [float(x) for x in values if x is not None and math.isfinite(x)]


def quartiles(values: Iterable[Any]) -> tuple[float, float, float]:
    """(25th, 50th, 75th percentile) of the finite values (None and NaN left out; linear
    interpolation); three NaNs when there are none."""
    v = _finite(values)
    if not v:
        return (math.nan,) * 3
    q = np.percentile(np.asarray(v, dtype=float), [25, 50, 75])
    return float(q[0]), float(q[1]), float(q[2])


def median(values: Iterable[Any]) -> float:
    """The median of the finite values (None and NaN left out); NaN when there are none."""
    v = _finite(values)
    return statistics.median(v) if v else math.nan


def finite_values(rows: Iterable[dict], key: str) -> list[float]:
    """``row[key]`` of every row where it is there and finite."""
    return _finite(r.get(key) for r in rows)


def select(rows: Iterable[dict], **match: Any) -> list[dict]:
    """The rows whose fields equal ``match``."""
    return [r for r in rows if all(r.get(k) == v for k, v in match.items())]


def group_by(rows: Iterable[dict], *keys: str) -> dict:
    """Rows by the tuple of their ``keys`` fields, in the order first seen."""
    groups: dict = {}
    for r in rows:
        groups.setdefault(tuple(r.get(k) for k in keys), []).append(r)
    return groups


def paired_medians(fns: Sequence[Callable[[], Any]], repeats: int) -> list[float]:
    """Median seconds of each call over ``repeats`` runs after one warm-up run each; the calls run
    in turn within every repeat, so that the load of a shared machine falls on all of them alike."""
    for fn in fns:
        fn()
    times: list[list[float]] = [[] for _ in fns]
    for _ in range(repeats):
        for i, fn in enumerate(fns):
            t0 = time.perf_counter()
            fn()
            times[i].append(time.perf_counter() - t0)
    return [statistics.median(t) for t in times]


def median_seconds(fn: Callable[[], Any], repeats: int, warmup: Optional[Callable[[], Any]] = None) -> float:
    """Median seconds of ``fn()`` over ``repeats`` runs after one warm-up run (of ``warmup``, a
    cheaper call touching the same memory, when given)."""
    (warmup or fn)()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)
