"""Planning from Python: ``hgaplan.plan(scenario, **options) -> Plan``."""

from __future__ import annotations

import json
import weakref
from typing import Any, Callable, Optional

from . import _core
from ._core import Plan, Planner
from ._core import ScenarioError
from .scenario import ScenarioSource, _plain, load_scenario
from .timing import DEFAULT_SAMPLE_PERIOD

ProgressCallback = Callable[[dict], Any]
"""Called on the planning thread with a dict: event ("global_done", "goal_started",
"generation" (at most every 20 ms), "goal_finished", "verified"), goal_index (0-based),
goal_count, generation, best_distance, best_valid, reached, connected (a direct connection reached the goal), elapsed (seconds)."""


def _options_json(options: dict) -> Optional[str]:
    """The keyword options as the JSON text the core reads, checked like a dict source: NaN,
    infinity or a value JSON cannot hold is a ScenarioError naming ``planner.<option>``."""
    if not options:
        return None
    return json.dumps(_plain(options, "planner"))


def plan(scenario: ScenarioSource, progress: Optional[ProgressCallback] = None, **options: Any) -> Plan:
    """Plan a collision-free trajectory for ``scenario``.

    ``scenario`` is a Scenario, a path to a JSON file, a JSON text or a dict (see
    load_scenario). Keyword arguments override the scenario's planner options by their names
    (``mode="conventional"``, ``seed=3``, ``threads=2``, ``population=200``, ``time_limit=5``,
    ...; every option, its default and range: ``hgaplan.planner_options()``); ``None`` for
    goal_tolerance, ig_spacing or time_limit means the default. An unknown name is a
    ScenarioError naming it. The GIL is
    released while C++ plans, so other Python threads run meanwhile; Ctrl-C stops the plan
    within a few milliseconds and raises KeyboardInterrupt.

    Returns a Plan: ``success``, ``status`` (a PlanStatus), ``reason``, ``configurations`` ((n+1, k) array, the start
    first), ``intermediate_goals``, ``route``, ``free_links``, ``per_goal``, ``metrics``,
    ``timings``, ``options`` and ``to_json()`` (the document ``hga_plan plan`` writes).
    A planning failure is a Plan with success False; bad input raises ScenarioError.
    """
    handle = load_scenario(scenario)
    result = _core._plan(handle, _options_json(options), progress)
    _PLANNED_FOR[result] = handle
    return result


def plan_many(scenario: ScenarioSource, goals, progress: Optional[ProgressCallback] = None,
              **options: Any) -> list[Plan]:
    """Plan ``scenario`` once for each of ``goals``, from its start: many goals in one workspace.

    ``goals`` are rows of (x, y) (a list or an (n, 2) array), or dicts ``{"goal": [x, y],
    "goal_configuration": [...]}`` (the scenario format's keys). Options as for :func:`plan`. Each
    plan is the plan ``plan`` would give for that goal (same options and seed): the collision
    checker and the workspace's decompositions are made once and shared, which is what makes it
    faster than separate calls. A bad goal raises ScenarioError naming it (``goals[3]: goal: ...``)
    before anything is planned.
    """
    handle = load_scenario(scenario)
    rows = goals.tolist() if hasattr(goals, "tolist") else list(goals)
    plans = _core._plan_many(handle, rows, _options_json(options), progress)
    for result in plans:  # Plan.timed checks the motions in the workspace, whatever the goal
        _PLANNED_FOR[result] = handle
    return plans


def planner(**options: Any) -> Planner:
    """A reusable Planner with these options over the defaults (its thread pool lives as long as
    it does); ``planner(...).plan(scenario, progress=None)`` ignores the scenario's own options."""
    return Planner(_options_json(options))


#: The scenario each Plan of plan() or Planner.plan was made for (Plan.timed's default), held
#: only as long as the Plan lives.
_PLANNED_FOR: "weakref.WeakKeyDictionary[Plan, Any]" = weakref.WeakKeyDictionary()

_planner_plan = Planner.plan


def _plan_and_remember(self: Planner, scenario, *args: Any, **kwargs: Any) -> Plan:
    result = _planner_plan(self, scenario, *args, **kwargs)
    _PLANNED_FOR[result] = scenario
    return result


_plan_and_remember.__doc__ = _planner_plan.__doc__
Planner.plan = _plan_and_remember


def timed(self: Plan, scenario: Optional[ScenarioSource] = None, max_velocity: Any = None,
          max_acceleration: Any = None, sample_period: float = DEFAULT_SAMPLE_PERIOD):
    """The plan timed under joint limits: a hgaplan.timing.TimedTrajectory (``times``,
    ``positions``, ``velocities``, ``accelerations``, ``duration``), the plan's document kept in
    its ``plan`` for the viewer. ``scenario`` defaults to the one the plan was made for
    (hgaplan.plan or Planner.plan); the limits (rad/s, rad/s^2, one value or one per joint) to the
    robot's ``max_velocity`` and ``max_acceleration``. See hgaplan.timing.retime for what is
    certified. Needs toppra: ``pip install hgaplan[timing]``."""
    from .timing import retime

    if scenario is None:
        scenario = _PLANNED_FOR.get(self)
        if scenario is None:
            raise ScenarioError("scenario: this Plan was not made by hgaplan.plan or Planner.plan here: "
                                "give the scenario it was planned for (plan.timed(scenario))")
    return retime(scenario, self.configurations, max_velocity=max_velocity, max_acceleration=max_acceleration,
                  sample_period=sample_period, plan=json.loads(self.to_json()))


Plan.timed = timed

__all__ = ["Plan", "Planner", "ProgressCallback", "plan", "plan_many", "planner"]
