"""The viewer's input: plan result documents (a Plan, a dict, or a JSON file), checked, with
messages that name the file and the key."""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any, Optional, Union

import numpy as np

from .._core import ScenarioError
from ..timing.trajectory import is_timed_document

PlanSource = Union[dict, str, "os.PathLike[str]", Any]

#: Keys of a result document the viewer needs (the rest is optional).
_REQUIRED = ("success", "reason", "configurations", "intermediate_goals", "route", "free_links", "per_goal")


def read_document(source: PlanSource, where: str = "plan") -> tuple:
    """(document, where) of a Plan (its ``to_json()``), a TimedTrajectory (its ``to_dict()``), a
    dict, or a path to a JSON file (``where`` is then the path). Raises ScenarioError naming it."""
    if isinstance(source, dict):
        doc = source
    elif hasattr(source, "to_dict") and hasattr(source, "times"):
        doc = source.to_dict()
    elif hasattr(source, "to_json") and hasattr(source, "configurations"):
        doc = json.loads(source.to_json())
    elif isinstance(source, (str, os.PathLike)):
        path = Path(source)
        where = str(path)
        try:
            text = path.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as e:
            raise ScenarioError(f"{where}: cannot read the plan ({getattr(e, 'strerror', None) or e})") from None
        try:
            doc = json.loads(text)
        except json.JSONDecodeError as e:
            raise ScenarioError(f"{where}: malformed JSON at line {e.lineno}, column {e.colno}: {e.msg}") from None
    else:
        raise ScenarioError(f"{where}: expected a Plan, a result dict or a path, got {type(source).__name__}")
    if not isinstance(doc, dict):
        raise ScenarioError(f"{where}: a plan result is a JSON object, got {type(doc).__name__}")
    return doc, where


def check_plan_document(doc: dict, where: str) -> dict:
    missing = [k for k in _REQUIRED if k not in doc]
    if missing:
        raise ScenarioError(f"{where}: not a plan result (hga_plan plan -o): missing {', '.join(missing)}")
    return doc


def load_plan_document(plan: PlanSource, where: str = "plan") -> dict:
    """The result document of ``plan``: a Plan (its ``to_json()``), a dict, or a path to a JSON
    file. Raises ScenarioError naming the file and the missing or malformed key."""
    return check_plan_document(*read_document(plan, where))


def load_path_document(source: PlanSource, where: str = "plan") -> dict:
    """A document with the path's ``configurations``: a plan result, the plan kept in a timed
    trajectory document, or any JSON object with "configurations" (rows of joint angles)."""
    doc, where = read_document(source, where)
    if is_timed_document(doc) and isinstance(doc.get("plan"), dict):
        doc = doc["plan"]
    if "configurations" not in doc:
        raise ScenarioError(f"{where}: has no \"configurations\" (a plan result of hga_plan plan -o, or rows of "
                            "joint angles)")
    return doc


def points(value: Any, where: str, width: int = 2) -> list:
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ScenarioError(f"{where}: expected numbers") from None
    if a.size == 0:
        return []
    if a.ndim != 2 or a.shape[1] != width:
        raise ScenarioError(f"{where}: expected rows of {width} numbers, got shape {list(a.shape)}")
    if not np.isfinite(a).all():
        raise ScenarioError(f"{where}: has a value that is not a finite number")
    return a.tolist()


def number(x: Any) -> Optional[float]:
    """A JSON-safe number: None for missing or non-finite values."""
    if isinstance(x, bool) or x is None:
        return None
    try:
        v = float(x)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


def stopped_at(doc: dict) -> Optional[int]:
    """The 1-based IG a failed plan stopped at: the first IG not reached, else the IG after the
    last one planned; None when every IG was reached (a failure of the re-check, or success)."""
    per_goal = doc.get("per_goal") or []
    for i, g in enumerate(per_goal):
        if not g.get("reached", False):
            return i + 1
    n = len(doc.get("intermediate_goals") or [])
    if len(per_goal) < n or n == 0:
        return len(per_goal) + 1
    return None


def label(doc: dict, index: int) -> str:
    opts = doc.get("options") or {}
    parts = [str(opts["mode"])] if "mode" in opts else []
    if "seed" in opts:
        parts.append(f"seed {opts['seed']}")
    return ", ".join(parts) or f"plan {index + 1}"


__all__ = ["PlanSource", "check_plan_document", "label", "load_path_document", "load_plan_document", "number",
           "points", "read_document", "stopped_at"]
