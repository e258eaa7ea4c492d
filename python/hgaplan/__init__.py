"""hgaplan: hierarchical genetic path planning for planar manipulators among polygon obstacles.

The C++ core (hgaplan._core) does the geometry and the planning; this package adds loading from
files, strings and dicts, plotting, experiments and benchmark reports.
"""

from ._core import Contact, Scenario, ScenarioError, __version__
from .scenario import example_path, examples, load_scenario

__all__ = [
    "Contact",
    "Scenario",
    "ScenarioError",
    "__version__",
    "example_path",
    "examples",
    "load_scenario",
]
