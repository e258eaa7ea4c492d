"""Numbers and durations as the reports print them."""

from __future__ import annotations

import math
from typing import Any


def fmt(v: Any, digits: int = 3) -> str:
    """The benchmark reports' number: "–" for None or a non-finite float, "0", thousands grouped
    from 1000 on ("12,345"), else ``digits`` significant digits; anything not a float as ``str``."""
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "–"
    if isinstance(v, float):
        if v == 0:
            return "0"
        if abs(v) >= 1000:
            return f"{v:,.0f}"
        return f"{v:.{digits}g}"
    return str(v)


def fmt_exp(x: Any, digits: int = 3) -> str:
    """The reproduction report's number: "–" for None or a non-finite value, two-digit exponent
    notation from 1e4 on and below 1e-3 ("2.5e-04"), else ``digits`` significant digits."""
    if x is None or not math.isfinite(x):
        return "–"
    if x != 0 and (abs(x) >= 1e4 or abs(x) < 1e-3):
        return f"{x:.2e}"
    return f"{x:.{digits}g}"


def duration(seconds: float) -> str:
    """``45s`` or ``3m05s`` (rounded to the second); "?" when not finite."""
    if not math.isfinite(seconds):
        return "?"
    seconds = int(round(seconds))
    return f"{seconds // 60}m{seconds % 60:02d}s" if seconds >= 60 else f"{seconds}s"
