"""One plan run, through one of two back-ends with one interface.

``run_plan(scene, options, backend=...)`` returns a :class:`PlanRun`: the result document (the
JSON that ``hga_plan plan -o`` writes and ``Plan.to_json()`` returns, or ``hga_ompl``'s), the wall
time of the plan, or why there is no document.

- ``"in-process"``: ``hgaplan.plan(scene, **options)`` in this process. ``python -m hgaplan
  reproduce`` runs this way: only our planner, thousands of short plans (no process start each),
  and the figures want the whole document.
- ``"program"``: ``hga_plan plan`` as a subprocess, or with ``ompl_planner`` OMPL's peer
  ``hga_ompl``. ``python -m hgaplan bench`` runs this way: OMPL's planners exist only as that
  program, so ours run as a program too and both sides pay the same start-up and JSON costs; a run
  that does not stop is killed at ``timeout``.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping, Optional

BACKENDS = ("in-process", "program")


@dataclass
class PlanRun:
    """What one run gave: ``document`` (None when the run gave none), the wall time in seconds
    around the plan (the program's whole run for the program back-end; None when no program was
    found to run), and ``error``, why there is no document (None when there is one; a document of
    a failed plan has ``success`` false and a ``reason``)."""

    document: Optional[dict]
    wall_seconds: Optional[float]
    error: Optional[str] = None


def find_tool(name: str, bin_dir: Optional[str] = None) -> Optional[str]:
    """Path of hga_plan / hga_ompl: ``bin_dir``, $HGAPLAN_BIN_DIR, the running Python's bin/
    (where pip installs them), then PATH."""
    candidates = [bin_dir, os.environ.get("HGAPLAN_BIN_DIR"), str(Path(sys.executable).parent)]
    for directory in candidates:
        if directory:
            path = Path(directory) / name
            if path.is_file() and os.access(path, os.X_OK):
                return str(path)
    return shutil.which(name)


def run_plan(scene: Any, options: Optional[Mapping[str, Any]] = None, *, backend: str = "in-process",
             ompl_planner: Optional[str] = None, bin_dir: Optional[str] = None,
             timeout: Optional[float] = None) -> PlanRun:
    """Plans ``scene`` (a scenario dict, a path to its JSON file, or a Scenario) with planner
    ``options`` by their names (``mode``, ``seed``, ``threads``, ``time_limit``, ...; for OMPL's
    peer the flags ``hga_ompl`` takes, such as ``seed`` and ``time_limit``).

    ``backend`` is one of :data:`BACKENDS` (see the module); ``ompl_planner`` (``"rrtconnect"``,
    ...) runs OMPL's peer and needs the program back-end; ``bin_dir`` is where to look for the
    programs first (:func:`find_tool`); ``timeout`` (seconds, program back-end) kills a program
    that has not stopped by then. Bad input gives a PlanRun with an ``error`` in both back-ends
    (``ScenarioError``'s message, or the program's exit-2 message), so that one bad run does not
    stop a suite.
    """
    options = dict(options or {})
    if backend == "in-process":
        if ompl_planner is not None:
            raise ValueError(f"OMPL's {ompl_planner} runs only as the hga_ompl program: backend='program'")
        return _in_process(scene, options)
    if backend == "program":
        return _program(scene, options, ompl_planner, bin_dir, timeout)
    raise ValueError(f"backend must be one of {', '.join(BACKENDS)}, while {backend!r} was given")


def _in_process(scene: Any, options: dict) -> PlanRun:
    from .. import ScenarioError, plan

    t0 = time.perf_counter()
    try:
        result = plan(scene, **options)
    except ScenarioError as e:
        return PlanRun(None, time.perf_counter() - t0, str(e))
    wall = time.perf_counter() - t0
    return PlanRun(json.loads(result.to_json()), wall)


def _flag_value(value: Any) -> str:
    return ("true" if value else "false") if isinstance(value, bool) else str(value)


def _program(scene: Any, options: dict, ompl_planner: Optional[str], bin_dir: Optional[str],
             timeout: Optional[float]) -> PlanRun:
    ours = ompl_planner is None
    tool = find_tool("hga_plan" if ours else "hga_ompl", bin_dir)
    if tool is None:
        return PlanRun(None, None, "hga_plan not found" if ours else "hga_ompl not built")
    with tempfile.TemporaryDirectory(prefix="hgaplan-run-") as tmp:
        result_path = Path(tmp, "result.json")
        if isinstance(scene, (str, Path)):
            scenario_path = Path(scene)
        else:
            scenario_path = Path(tmp, "scene.json")
            scenario_path.write_text(scene.to_json() if hasattr(scene, "to_json") else json.dumps(scene))
        cmd = [tool, "plan", str(scenario_path)] if ours else [tool, str(scenario_path), "--planner", ompl_planner]
        cmd += ["-o", str(result_path), "-q"]
        for key, value in options.items():
            cmd += ["--" + key.replace("_", "-"), _flag_value(value)]
        t0 = time.perf_counter()
        try:
            proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
        except subprocess.TimeoutExpired:
            return PlanRun(None, time.perf_counter() - t0, "the program did not stop")
        wall = time.perf_counter() - t0
        # Exit 0: success, 1: a plan that failed (with its document); anything else: no plan.
        if proc.returncode not in (0, 1) or not result_path.is_file():
            return PlanRun(None, wall, (proc.stderr or proc.stdout).strip()[-500:] or f"exit {proc.returncode}")
        return PlanRun(json.loads(result_path.read_text()), wall)
