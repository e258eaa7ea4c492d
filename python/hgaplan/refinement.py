"""Refinement of any path: ``hgaplan.refine(scenario, configurations) -> Refinement``.

The planner refines its own plans (the ``refine`` option, on by default); this is the same stage for
any certified path: OMPL's, another planner's, a plan made with ``refine=False``, or a user's own.
See ``cpp/include/hgaplan/refine/refine.hpp`` for what it does.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional

import numpy as np

from . import _core
from .scenario import ScenarioSource, load_scenario


@dataclass(frozen=True)
class Refinement:
    """A refined path and what the refinement did."""

    configurations: np.ndarray
    """(m, k): the refined path, the start first (exactly the input's start)."""
    before: dict
    """The input's measures: total_joint_change (L1), joint_path_length (L2),
    end_effector_path_length, max_joint_change, average_variation, waypoints."""
    after: dict
    """The same measures of the result; total_joint_change is never larger than before's."""
    attempts: int
    accepted: int
    motion_checks: int
    queries: int
    rounds: int
    timed_out: bool
    """The time limit ended it (the result then depends on the machine's speed)."""
    out_of_budget: bool
    seconds: float


def refine(scenario: ScenarioSource, configurations, *, seed: int = 1, keep_end: Optional[bool] = None,
           goal_tolerance: Optional[float] = None, time_limit: float = math.inf,
           max_queries: Optional[int] = None) -> Refinement:
    """Shorten a collision-free path of ``scenario`` (rows of joint angles joined by straight motions).

    Every configuration and motion of the input must be valid (certified by the planner's motion
    check); otherwise a ScenarioError names the first row that is not. The result keeps the start,
    is certified the same way and is never longer in total joint change. ``keep_end``: keep the
    last configuration exactly (the default when the scenario has a goal_configuration); False lets
    it move with the end effector held within ``goal_tolerance`` (default: the planner's, 2% of the
    shortest link) of the scenario's goal. Deterministic for a seed, unless ``time_limit`` (seconds)
    ends it first; ``max_queries`` bounds the work (distance queries of the motion checks; default
    3000 a link up to 150000, as the planner's; 0: no bound but the rounds).
    """
    handle = load_scenario(scenario)
    rows = np.ascontiguousarray(np.asarray(configurations, dtype=float))
    if rows.ndim != 2:
        raise _core.ScenarioError(f"configurations: expected an (n, {handle.dof}) array, got shape {rows.shape}")
    if keep_end is None:
        keep_end = handle.goal_configuration is not None
    if goal_tolerance is None:
        goal_tolerance = 0.02 * float(np.min(handle.links))
    if not (goal_tolerance > 0 and math.isfinite(goal_tolerance)):
        raise _core.ScenarioError(f"goal_tolerance: must be a finite number > 0, got {goal_tolerance}")
    if not time_limit > 0:
        raise _core.ScenarioError(f"time_limit: must be > 0, got {time_limit}")
    if max_queries is not None and (isinstance(max_queries, bool) or not isinstance(max_queries, int)
                                    or max_queries < 0):
        raise _core.ScenarioError(f"max_queries: must be a whole number >= 0, got {max_queries!r}")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise _core.ScenarioError(f"seed: must be a whole number >= 0, got {seed!r}")
    d = _core._refine(handle, rows, seed, bool(keep_end), float(goal_tolerance), float(time_limit), max_queries)
    return Refinement(**d)


__all__ = ["Refinement", "refine"]
