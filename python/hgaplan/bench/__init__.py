"""The benchmark suite: ``python -m hgaplan bench [--out DIR] [--quick] [--scheduler ADDRESS]``.

Five parts, every run an independent job handed to :class:`hgaplan.experiments.Runner`:

1. ``collision``: collision evaluations per second for 6, 20, 50, 100 links among 3, 30, 300
   obstacles, next to a plain all-pairs loop of Box2D overlap tests.
2. ``examples``: the example scenes (examples/*.json) for hga, the conventional GA and each OMPL
   planner, many seeds, medians and spread.
3. ``scaling``: arms of 6 to 100 links (same total length) in a cluttered scene and through a
   narrow passage, the passage's width, and obstacles from 3 to 300.
4. ``horn``: OMPL's KinematicChainBenchmark horn rebuilt in scenario format, 6 to 30 links.
5. ``threads``: our planner with 1 and 2 threads.

Our planners run through ``hga_plan plan``, OMPL's through ``hga_ompl`` (built only when CMake
finds OMPL; without it the suite runs our planners and says so). Both use hgaplan's collision
checker and certified motion check. The metrics of both sides come from one function,
:func:`hgaplan.experiments.trajectory_metrics`, applied to the returned configurations.

Output in ``--out``: ``runs.json`` (every run), ``benchmarks.md`` (tables, verdicts on the issue's
targets) and PNG plots. ``--suite general`` runs the scene suite of ``hgaplan.scenes.SUITE_CLASSES``
instead and writes ``general.json`` and ``general.md``.

Modules: :mod:`.jobs` (the settings, the jobs and the functions they call), :mod:`.report`
(``benchmarks.md``), :mod:`.general` (``general.md``), :mod:`.cli` (the command).
"""


from ..experiments import find_tool, trajectory_metrics
from ..scenes import cluttered_scene, horn_scene, passage_scene
from .cli import main
from .general import general_report, write_general_report
from .jobs import (DEFAULT_SUITES, GENERAL_PLANNERS, LABELS, OMPL, OPTIMISING_OMPL, OURS, SUITES, collision_rate,
                   general_jobs, plan_jobs, run_planner)
from .report import summarise, verdicts, write_report

__all__ = [
    "DEFAULT_SUITES",
    "GENERAL_PLANNERS",
    "LABELS",
    "OMPL",
    "OPTIMISING_OMPL",
    "OURS",
    "SUITES",
    "cluttered_scene",
    "collision_rate",
    "find_tool",
    "general_jobs",
    "general_report",
    "horn_scene",
    "main",
    "passage_scene",
    "plan_jobs",
    "run_planner",
    "summarise",
    "trajectory_metrics",
    "verdicts",
    "write_general_report",
    "write_report",
]
