"""The joint limits a timing uses: given as arguments, else the robot's ``max_velocity`` and
``max_acceleration`` fields; checked like the scenario's own fields, naming the bad value."""

from __future__ import annotations

import math
from typing import Any, Optional

import numpy as np

from .._core import ScenarioError

_WHAT = {"max_velocity": ("velocity", "rad/s"), "max_acceleration": ("acceleration", "rad/s^2")}


def joint_limits(value: Any, field: str, dof: int) -> np.ndarray:
    """``value`` (one number for every joint, or a sequence of 1 or ``dof`` numbers, each finite
    and > 0) as a (dof,) array. Raises ScenarioError naming ``field`` and the index, as the
    scenario's parser does (``max_velocity[2]: joint 3's velocity limit must be ...``)."""
    what, unit = _WHAT[field]
    if isinstance(value, (bool, np.bool_)) or isinstance(value, (str, bytes)):
        raise ScenarioError(f"{field}: expected a number or one number per joint ({unit}), got {type(value).__name__}")
    if np.ndim(value) == 0:
        values, single = [value], True
    else:
        try:
            values = list(value)
        except TypeError:
            raise ScenarioError(f"{field}: expected a number or one number per joint ({unit}), "
                                f"got {type(value).__name__}") from None
        single = False
        if len(values) not in (1, dof):
            raise ScenarioError(f"{field}: expected 1 or {dof} values, got {len(values)}")
    out = []
    for i, x in enumerate(values):
        where = field if single else f"{field}[{i}]"
        joint = f"the {what} limit of every joint" if single or len(values) == 1 else f"joint {i + 1}'s {what} limit"
        if isinstance(x, (bool, np.bool_)) or not isinstance(x, (int, float, np.integer, np.floating)):
            raise ScenarioError(f"{where}: {joint} must be a number ({unit}), got {type(x).__name__}")
        x = float(x)
        if not (math.isfinite(x) and x > 0):
            raise ScenarioError(f"{where}: {joint} must be a finite number > 0, got {x:g}")
        out.append(x)
    return np.full(dof, out[0]) if len(out) == 1 else np.asarray(out)


def resolve_limits(scenario, max_velocity: Optional[Any], max_acceleration: Optional[Any]):
    """(max_velocity, max_acceleration) as (k,) arrays: the arguments where given, else the
    robot's fields; ScenarioError when neither gives one."""
    dof = int(scenario.dof)
    out = []
    for field, given in (("max_velocity", max_velocity), ("max_acceleration", max_acceleration)):
        if given is None:
            given = getattr(scenario, field, None)
            if given is None:
                what, unit = _WHAT[field]
                raise ScenarioError(f"{field}: no joint {what} limit: give {field}= ({unit}, one value or one per "
                                    f"joint) or robot.{field} in the scenario")
        out.append(joint_limits(given, field, dof))
    return out[0], out[1]


__all__ = ["joint_limits", "resolve_limits"]
