"""hgaplan: hierarchical genetic path planning for planar manipulators among polygon obstacles.

The C++ core (hgaplan._core) does the geometry and the planning; this package adds loading from
files, strings and dicts, plotting, experiments and benchmark reports.
"""

from ._core import Contact, PlanStatus, Scenario, ScenarioError, __version__, planner_options
from ._core import Decomposition, GlobalPath, Route, decompose, find_route, intermediate_goals, plan_global_path
from .scenario import example_path, examples, load_scenario
from .planning import Plan, Planner, plan, plan_many, planner
from .refinement import Refinement, refine

__all__ = [
    "Contact",
    "Decomposition",
    "GlobalPath",
    "PlanStatus",
    "Route",
    "Scenario",
    "ScenarioError",
    "__version__",
    "decompose",
    "find_route",
    "intermediate_goals",
    "plan_global_path",
    "planner_options",
    "example_path",
    "examples",
    "load_scenario",
    "Plan",
    "Planner",
    "plan",
    "plan_many",
    "planner",
    "Refinement",
    "refine",
]
