"""What the experiments share: ``python -m hgaplan bench`` (:mod:`hgaplan.bench`), ``python -m
hgaplan reproduce`` (:mod:`hgaplan.reproduce`) and the scripts in ``benchmarks/``.

- :mod:`.run`: :func:`run_plan`, one plan run through one of two back-ends: in this process
  (``hgaplan.plan``) or as a program (``hga_plan plan``, or OMPL's peer ``hga_ompl``).
- :mod:`.runner`: :class:`Runner`, independent jobs on a process pool or a Dask cluster.
- :mod:`.progress`: progress bars on stderr for jobs and for one plan's IGs.
- :mod:`.stats`: quartiles, medians and grouping of run records.
- :mod:`.formatting`: numbers and durations as the reports print them.
- :mod:`.machine`: the machine, the commit and a process's peak memory, for the reports.
- :mod:`.metrics`: :func:`trajectory_metrics`, the quality of a trajectory measured the same way
  for every planner.
- :mod:`.callgrind`: :func:`callgrind_inclusive`, instruction counts of a command's functions,
  for the benchmarks' ``--callgrind`` modes.
"""

from .callgrind import callgrind_inclusive, count_of
from .formatting import duration, fmt, fmt_exp
from .machine import cpu_model, load_average, machine_info, machine_line, peak_rss_mb, revision
from .metrics import trajectory_metrics
from .progress import PlanProgress, ProgressBar, progress_bar, text_progress
from .run import BACKENDS, PlanRun, find_tool, run_plan
from .runner import JobError, Runner, default_workers
from .stats import finite_values, group_by, median, median_seconds, paired_medians, quartiles, select

__all__ = [
    "BACKENDS",
    "JobError",
    "PlanProgress",
    "PlanRun",
    "ProgressBar",
    "Runner",
    "callgrind_inclusive",
    "count_of",
    "cpu_model",
    "default_workers",
    "duration",
    "finite_values",
    "find_tool",
    "fmt",
    "fmt_exp",
    "group_by",
    "load_average",
    "machine_info",
    "machine_line",
    "median",
    "median_seconds",
    "paired_medians",
    "peak_rss_mb",
    "progress_bar",
    "quartiles",
    "revision",
    "run_plan",
    "select",
    "text_progress",
    "trajectory_metrics",
]
