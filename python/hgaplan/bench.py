"""The benchmark suite: ``python -m hgaplan bench [--out DIR] [--quick] [--scheduler ADDRESS]``.

Five parts, every run an independent job handed to :class:`hgaplan.runner.Runner`:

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
:func:`trajectory_metrics`, applied to the returned configurations.

Output in ``--out``: ``runs.json`` (every run), ``benchmarks.md`` (tables, verdicts on the issue's
targets) and PNG plots.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any, Optional, Sequence

import numpy as np

from .runner import Runner, cpu_model, progress_bar

OURS = ["hga", "conventional"]
OMPL = ["rrtconnect", "kpiece1", "prm", "stride", "est"]
LABELS = {
    "hga": "hga",
    "conventional": "conventional GA",
    "rrtconnect": "RRTConnect",
    "kpiece1": "KPIECE1",
    "prm": "PRM",
    "stride": "STRIDE",
    "est": "EST",
}

# --------------------------------------------------------------------------------------------
# Executables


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


# --------------------------------------------------------------------------------------------
# The shared metrics


def trajectory_metrics(scenario, configurations) -> dict:
    """Quality of a trajectory (rows = configurations, joined by straight joint-space motions),
    computed the same way for every planner: the definitions of hgaplan's PlanMetrics.

    Returns total and maximum joint change (radians), the average link variation (the paper's
    mean absolute change of the absolute link angles between contiguous configurations), the
    end-effector path length, the minimum clearance over the configurations (0 if one collides),
    the number of invalid configurations (re-checked with the collision checker) and of
    waypoints. Motion validity needs the certified check_motion, which the Python module does not
    expose: the runners take ``invalid_motions`` from each program's own re-check, which is the
    same C++ check_motion on both sides.
    """
    from . import load_scenario

    s = load_scenario(scenario) if not hasattr(scenario, "collides_batch") else scenario
    Q = np.asarray(configurations, dtype=float).reshape(-1, s.dof)
    out: dict[str, Any] = {"waypoints": int(len(Q))}
    if len(Q) == 0:
        out.update(total_joint_change=None, max_joint_change=None, average_variation=None,
                   end_effector_path_length=None, min_clearance=None, invalid_configurations=0)
        return out
    collides = np.asarray(s.collides_batch(Q), dtype=bool)
    clearance = np.asarray(s.clearance_batch(Q), dtype=float)
    dq = np.abs(np.diff(Q, axis=0))
    dtheta = np.abs(np.diff(np.cumsum(Q, axis=1), axis=0))
    tips = np.asarray(s.forward_batch(Q))[:, -1, :]
    out["total_joint_change"] = float(dq.sum())
    out["max_joint_change"] = float(dq.max()) if dq.size else 0.0
    out["average_variation"] = float(dtheta.mean()) if dtheta.size else 0.0
    out["end_effector_path_length"] = float(np.linalg.norm(np.diff(tips, axis=0), axis=1).sum())
    out["min_clearance"] = 0.0 if collides.any() else float(clearance.min())
    out["invalid_configurations"] = int(collides.sum())
    return out


# --------------------------------------------------------------------------------------------
# Scenes (scenario format v1 dicts)


def _arm(links: int, reach: float, first: float, bend: float) -> tuple[list[float], list[float]]:
    """Equal links of total length `reach`; start: first joint `first`, the rest share `bend`."""
    start = [first] + [bend / max(links - 1, 1)] * (links - 1)
    return [reach / links] * links, start


def _document(name, bounds, obstacles, links, start, goal, **planner) -> dict:
    doc = {
        "name": name,
        "workspace": {"bounds": list(bounds)},
        "obstacles": obstacles,
        "robot": {"base": [0.0, 0.0], "links": links, "width": 0.0,
                  "joint_limits": [[-math.pi, math.pi]], "self_collision": True},
        "start": start,
        "goal": list(goal),
    }
    if planner:
        doc["planner"] = planner
    return doc


def cluttered_scene(links: int, obstacles: int = 30, seed: int = 0, reach: float = 4.0) -> dict:
    """An arm of `reach` total length at the centre of a 10 x 10 workspace among `obstacles`
    random convex polygons (smaller when there are more), from a gentle curve to the right to a
    goal up on the left. Obstacles that would invalidate the start or cover the goal are redrawn."""
    from .scenes import regular_polygon
    from ._core import ScenarioError, parse_scenario

    rng = np.random.default_rng(seed)
    link_lengths, start = _arm(links, reach, 0.3, 0.6)
    goal = (-2.4, 2.2)
    bounds = (-5.0, -5.0, 5.0, 5.0)
    radius = 0.45 * (30.0 / max(obstacles, 1)) ** 0.4
    placed: list[dict] = []
    tries = 0
    while len(placed) < obstacles and tries < 300 * max(obstacles, 1):
        tries += 1
        cx, cy = rng.uniform(-4.6, 4.6, 2)
        r = radius * rng.uniform(0.6, 1.2)
        if math.hypot(cx, cy) < r + 0.6 or math.hypot(cx - goal[0], cy - goal[1]) < r + 0.4:
            continue
        vertices = regular_polygon(cx, cy, r, int(rng.integers(3, 9)), rng.uniform(0, 2 * math.pi))
        if np.max(np.abs(vertices)) >= 4.95:
            continue
        candidate = {"name": f"O{len(placed)}", "vertices": vertices}
        # Checking every candidate against the start is quadratic; near the arm only.
        if math.hypot(cx, cy) < reach + r:
            try:
                parse_scenario(json.dumps(_document("", bounds, [candidate], link_lengths, start, goal)))
            except ScenarioError:
                continue
        placed.append(candidate)
    return _document(f"cluttered-{links}x{obstacles}-s{seed}", bounds, placed, link_lengths, start, goal)


def passage_scene(links: int, width: float, reach: float = 4.0) -> dict:
    """A wall across the workspace at x = 1.6..1.9 with one gap of `width` at y = 0; the arm starts
    curled up on the near side and its goal (3.2, 0.3) is behind the wall."""
    link_lengths, start = _arm(links, reach, 1.2, 0.6)
    h = width / 2
    wall = [
        {"name": "wall-low", "vertices": [[1.6, -4.9], [1.9, -4.9], [1.9, -h], [1.6, -h]]},
        {"name": "wall-high", "vertices": [[1.6, h], [1.9, h], [1.9, 4.9], [1.6, 4.9]]},
    ]
    return _document(f"passage-{links}-w{width:g}", (-5.0, -5.0, 5.0, 5.0), wall, link_lengths, start, (3.2, 0.3))


def horn_scene(links: int, thickness: float = 0.004) -> dict:
    """OMPL's KinematicChainBenchmark "horn" for a chain of `links` links of length 1/links, in
    scenario format: the two walls of d-1 segments each (turning by pi/d per segment, lengths
    w (1 +- pi eps), from (w, -+eps), w = 1/d, eps = log(d)/d) become thin rectangles; the start is
    OMPL's (0, pi/d, ..., pi/d) and the goal the tip of OMPL's goal configuration
    (pi - 0.001, 0, ..., 0)."""
    d = links
    w, eps = 1.0 / d, math.log(d) / d
    obstacles = []
    for side, sign in (("outer", -1.0), ("inner", 1.0)):
        x, y, theta = w, sign * eps, 0.0
        scale = w * (1.0 - sign * math.pi * eps)
        for i in range(d - 1):
            theta += math.pi / d
            xn, yn = x + math.cos(theta) * scale, y + math.sin(theta) * scale
            # The segment thickened to a rectangle of `thickness` (its outward normal side).
            nx, ny = -math.sin(theta) * thickness, math.cos(theta) * thickness
            if sign < 0:  # the outer wall grows away from the channel
                nx, ny = -nx, -ny
            quad = [[x, y], [xn, yn], [xn + nx, yn + ny], [x + nx, y + ny]]
            area = sum(quad[j][0] * quad[(j + 1) % 4][1] - quad[(j + 1) % 4][0] * quad[j][1] for j in range(4))
            if area < 0:
                quad.reverse()
            obstacles.append({"name": f"{side}-{i}", "vertices": quad})
            x, y = xn, yn
    start = [0.0] + [math.pi / d] * (d - 1)
    goal_angle = math.pi - 0.001
    # The tip of the straight goal configuration is at distance exactly the reach: pull it in by
    # a rounding error so that "within reach" holds in floating point.
    goal = ((1 - 1e-9) * math.cos(goal_angle), (1 - 1e-9) * math.sin(goal_angle))
    return _document(f"horn-{d}", (-1.1, -1.1, 1.1, 1.1), obstacles, [1.0 / d] * d, start, goal)


# --------------------------------------------------------------------------------------------
# Jobs (module-level so that they pickle for process pools and Dask)


def collision_rate(links: int, obstacles: int, evaluations: int, repeats: int = 3, seed: int = 0) -> dict:
    """Collision evaluations per second of hgaplan's checker and of the plain all-pairs Box2D loop
    on the same configurations (perturbations of the start: a mix of valid and colliding)."""
    from . import load_scenario
    from ._core import box2d_reference_collides_batch
    from .scenes import random_scene

    radius = (0.02, 0.07) if obstacles <= 30 else (0.008, 0.025)
    s = load_scenario(random_scene(seed, links, obstacles, radius=radius))
    rng = np.random.default_rng(seed)
    lo, hi = s.joint_limits[:, 0], s.joint_limits[:, 1]
    spread = 0.15 * 6 / links ** 0.5 / 2.5
    Q = np.clip(s.start + rng.normal(0.0, spread, size=(evaluations, s.dof)), lo, hi)

    def rate(fn) -> float:
        fn(Q[: min(len(Q), 200)])  # warm-up: first-touch page faults and caches
        times = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            fn(Q)
            times.append(time.perf_counter() - t0)
        return evaluations / statistics.median(times)

    ours = rate(s.collides_batch)
    reference = rate(lambda X: box2d_reference_collides_batch(s, X))
    return {
        "suite": "collision",
        "links": links,
        "obstacles": len(s.obstacles),
        "pieces": len(s.pieces),
        "colliding": float(np.mean(s.collides_batch(Q))),
        "evaluations": evaluations,
        "ours_per_second": ours,
        "reference_per_second": reference,
        "ratio": ours / reference,
    }


def run_planner(scene: dict, planner: str, seed: int, time_limit: float, threads: int = 1,
                options: Optional[dict] = None, bin_dir: Optional[str] = None, **tags: Any) -> dict:
    """Plans `scene` with one planner ("hga", "conventional" or an OMPL planner name) through its
    program, then measures the result with :func:`trajectory_metrics`. `tags` are copied into the
    record (suite, family, size, ...)."""
    record: dict[str, Any] = {**tags, "scene": scene.get("name", ""), "planner": planner, "seed": seed,
                              "time_limit": time_limit, "threads": threads}
    ours = planner in OURS
    tool = find_tool("hga_plan" if ours else "hga_ompl", bin_dir)
    if tool is None:
        record.update(success=False, error="hga_plan not found" if ours else "hga_ompl not built")
        return record
    with tempfile.TemporaryDirectory(prefix="hgaplan-bench-") as tmp:
        scenario_path, result_path = Path(tmp, "scene.json"), Path(tmp, "result.json")
        scenario_path.write_text(json.dumps(scene))
        if ours:
            cmd = [tool, "plan", str(scenario_path), "-o", str(result_path), "-q", "--mode", planner,
                   "--seed", str(seed), "--threads", str(threads), "--time-limit", str(time_limit)]
            for key, value in (options or {}).items():
                cmd += ["--" + key.replace("_", "-"), str(value)]
        else:
            cmd = [tool, str(scenario_path), "--planner", planner, "--seed", str(seed), "--time-limit",
                   str(time_limit), "-o", str(result_path), "-q"]
            for key, value in (options or {}).items():
                cmd += ["--" + key.replace("_", "-"), str(value)]
        t0 = time.perf_counter()
        try:
            proc = subprocess.run(cmd, capture_output=True, text=True, timeout=3 * time_limit + 60)
        except subprocess.TimeoutExpired:
            record.update(success=False, error="the program did not stop", wall_seconds=time.perf_counter() - t0)
            return record
        record["wall_seconds"] = time.perf_counter() - t0
        if proc.returncode not in (0, 1) or not result_path.is_file():
            record.update(success=False, error=(proc.stderr or proc.stdout).strip()[-500:] or f"exit {proc.returncode}")
            return record
        result = json.loads(result_path.read_text())
    configurations = result.get("configurations") or []
    metrics = trajectory_metrics(scene, configurations)
    metrics["invalid_motions"] = int(result.get("metrics", {}).get("invalid_motions", 0))
    timings = result.get("timings", {})
    record.update(
        success=bool(result.get("success")),
        reason=result.get("reason", ""),
        seconds=float(timings.get("total_seconds", record["wall_seconds"])),
        timings=timings,
        metrics=metrics,
        configurations=configurations,
    )
    if not ours:
        record["counts"] = result.get("counts", {})
        record["ompl_version"] = result.get("ompl_version")
    else:
        record["generations"] = result.get("metrics", {}).get("total_generations")
        record["evaluations"] = result.get("metrics", {}).get("total_evaluations")
    return record


# --------------------------------------------------------------------------------------------
# The plan of a run


def _settings(quick: bool) -> dict:
    if quick:
        return {
            "collision_links": [6, 20], "collision_obstacles": [3, 30], "evaluations": 2000, "repeats": 1,
            "example_seeds": 2, "example_limit": 1.0, "example_planners": None,
            "scaling_links": [6, 12], "scaling_seeds": 1, "scaling_limit": 1.0, "passage_width": 0.6,
            "widths": [], "obstacle_counts": [], "horn_links": [6], "horn_seeds": 1, "horn_limit": 1.0,
            "scaling_planners": ["hga", "rrtconnect"], "thread_seeds": 1, "thread_limit": 1.0,
            "hga_options": {"population": 30, "max_generations": 60},
        }
    return {
        "collision_links": [6, 20, 50, 100], "collision_obstacles": [3, 30, 300], "evaluations": 20000,
        "repeats": 3,
        "example_seeds": 20, "ours_example_seeds": 10, "example_limit": 10.0, "example_planners": None,
        "scaling_links": [6, 12, 25, 50, 100], "scaling_seeds": 2, "scaling_limit": 10.0, "passage_width": 0.6,
        "widths": [1.5, 1.0, 0.6, 0.4, 0.25], "obstacle_counts": [3, 30, 100, 300],
        "horn_links": [6, 10, 15, 20, 30], "horn_seeds": 2, "horn_limit": 10.0,
        "scaling_planners": None, "thread_seeds": 3, "thread_limit": 20.0, "hga_options": {},
    }


def _example_scenes(directory: Optional[str] = None) -> list[dict]:
    """The example scenes: `directory`, else the repository's examples/ in a source checkout,
    else the ones installed with the package."""
    from .scenario import _EXAMPLES

    if directory is None:
        repo = Path(__file__).resolve().parents[2] / "examples"
        directory = repo if repo.is_dir() else _EXAMPLES
    directory = Path(directory)
    return [json.loads(p.read_text()) for p in sorted(directory.glob("*.json"))]


def plan_jobs(settings: dict, suites: Sequence[str], have_ompl: bool, bin_dir: Optional[str]) -> list[dict]:
    """The run jobs of the planner suites (2 to 5), as kwargs of :func:`run_planner`."""
    jobs: list[dict] = []
    ompl = OMPL if have_ompl else []
    all_planners = OURS + ompl
    hga_options = settings["hga_options"]

    def add(scene, planners, seeds, limit, **tags):
        for planner in planners:
            if planner not in OURS and not have_ompl:
                continue
            n = seeds if planner not in OURS or tags.get("suite") != "examples" else settings.get("ours_example_seeds") or seeds
            first = settings.get("first_seed", 1)
            for seed in range(first, first + n):
                jobs.append({"scene": scene, "planner": planner, "seed": seed, "time_limit": limit,
                             "options": hga_options if planner in OURS else None, "bin_dir": bin_dir, **tags})

    if "examples" in suites:
        for scene in _example_scenes(settings.get("examples_dir")):
            add(scene, settings["example_planners"] or all_planners, settings["example_seeds"],
                settings["example_limit"], suite="examples", family=scene.get("name", "example"), size=0)
    scaling_planners = settings["scaling_planners"] or all_planners
    if "scaling" in suites:
        for links in settings["scaling_links"]:
            add(cluttered_scene(links), scaling_planners, settings["scaling_seeds"], settings["scaling_limit"],
                suite="scaling", family="cluttered", size=links)
            add(passage_scene(links, settings["passage_width"]), scaling_planners, settings["scaling_seeds"],
                settings["scaling_limit"], suite="scaling", family="passage", size=links)
        for width in settings["widths"]:
            add(passage_scene(12, width), scaling_planners, settings["scaling_seeds"], settings["scaling_limit"],
                suite="scaling", family="passage-width", size=width)
        for count in settings["obstacle_counts"]:
            add(cluttered_scene(12, count), scaling_planners, settings["scaling_seeds"], settings["scaling_limit"],
                suite="scaling", family="obstacles", size=count)
    if "horn" in suites:
        for links in settings["horn_links"]:
            add(horn_scene(links), scaling_planners, settings["horn_seeds"], settings["horn_limit"],
                suite="horn", family="horn", size=links)
    if "threads" in suites:
        # Scenes our planner solves, so that the times compare whole plans, not time limits.
        examples = _example_scenes(settings.get("examples_dir"))
        wanted = ["three_obstacles"] if settings["scaling_planners"] else ["three_obstacles", "two_obstacles", "u_obstacle"]
        scenes = [s for s in examples if s.get("name") in wanted] or examples[:1]
        for scene in scenes:
            for threads in (1, 2):
                for seed in range(settings.get("first_seed", 1), settings.get("first_seed", 1) + settings["thread_seeds"]):
                    jobs.append({"scene": scene, "planner": "hga", "seed": seed, "time_limit": settings["thread_limit"],
                                 "threads": threads, "options": hga_options, "bin_dir": bin_dir, "suite": "threads",
                                 "family": scene["name"], "size": threads})
    return jobs


# --------------------------------------------------------------------------------------------
# Statistics and the report


def _quantiles(values: Sequence[float]) -> tuple[float, float, float]:
    v = sorted(values)
    if not v:
        return (math.nan,) * 3
    q = np.quantile(np.asarray(v, dtype=float), [0.25, 0.5, 0.75])
    return float(q[0]), float(q[1]), float(q[2])


def summarise(runs: Sequence[dict]) -> dict:
    """Per planner: success rate, the median and quartiles of the time (a failure counts as the
    time limit: the time a user waits before knowing), and medians of the quality metrics over
    successful runs."""
    out: dict[str, Any] = {"runs": len(runs)}
    if not runs:
        return out
    ok = [r for r in runs if r.get("success")]
    out["success"] = len(ok) / len(runs)
    times = [r.get("seconds", r["time_limit"]) if r.get("success") else r["time_limit"] for r in runs]
    out["time_q"] = _quantiles(times)
    out["time_ok_q"] = _quantiles([r["seconds"] for r in ok])
    for key in ("total_joint_change", "max_joint_change", "end_effector_path_length", "min_clearance", "waypoints",
                "average_variation"):
        vals = [r["metrics"][key] for r in ok if r.get("metrics", {}).get(key) is not None]
        out[key] = statistics.median(vals) if vals else math.nan
    iks = [r["timings"]["ik_seconds"] for r in runs if "ik_seconds" in r.get("timings", {})]
    out["ik_seconds"] = statistics.median(iks) if iks else math.nan
    out["invalid"] = sum(r.get("metrics", {}).get("invalid_configurations", 0) + r.get("metrics", {}).get("invalid_motions", 0)
                         for r in runs if r.get("metrics"))
    errors = [r["error"] for r in runs if r.get("error")]
    if errors:
        out["error"] = errors[0]
    return out


def _fmt(v: Any, digits: int = 3) -> str:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "–"
    if isinstance(v, float):
        if v == 0:
            return "0"
        if abs(v) >= 1000:
            return f"{v:,.0f}"
        return f"{v:.{digits}g}"
    return str(v)


def _time_cell(s: dict) -> str:
    lo, med, hi = s.get("time_q", (math.nan,) * 3)
    return f"{_fmt(med)} [{_fmt(lo)}–{_fmt(hi)}]"


def _group(runs, *keys) -> dict:
    groups: dict = {}
    for r in runs:
        groups.setdefault(tuple(r.get(k) for k in keys), []).append(r)
    return groups


def machine_info() -> dict:
    cpu = cpu_model("unknown")
    os_name = platform.platform()
    try:
        for line in Path("/etc/os-release").read_text().splitlines():
            if line.startswith("PRETTY_NAME="):
                os_name = line.split("=", 1)[1].strip().strip('"')
    except OSError:
        pass
    load = os.getloadavg() if hasattr(os, "getloadavg") else (math.nan,) * 3
    commit = ""
    try:
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True,
                                cwd=Path(__file__).resolve().parent, timeout=10).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        pass
    return {"nproc": os.cpu_count(), "cpu": cpu, "os": os_name, "python": platform.python_version(),
            "load_average": list(load), "commit": commit}


def _plot_family(out: Path, runs: list[dict], family: str, xlabel: str, title: str, logx: bool = True) -> Optional[str]:
    try:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
    except ImportError:  # pragma: no cover - matplotlib is a dependency of the bench extra
        return None
    sel = [r for r in runs if r.get("family") == family]
    if not sel:
        return None
    fig = Figure(figsize=(10, 4))
    FigureCanvasAgg(fig)
    ax_t, ax_s = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)
    for planner, group in sorted(_group(sel, "planner").items(), key=lambda kv: list(LABELS).index(kv[0][0])):
        by_size = sorted(_group(group, "size").items())
        xs = [k[0] for k, _ in by_size]
        stats = [summarise(g) for _, g in by_size]
        med = [s["time_q"][1] for s in stats]
        lo = [s["time_q"][1] - s["time_q"][0] for s in stats]
        hi = [s["time_q"][2] - s["time_q"][1] for s in stats]
        ax_t.errorbar(xs, med, yerr=[lo, hi], marker="o", capsize=3, label=LABELS[planner[0]])
        ax_s.plot(xs, [100 * s["success"] for s in stats], marker="o", label=LABELS[planner[0]])
    for ax in (ax_t, ax_s):
        ax.set_xlabel(xlabel)
        if logx:
            ax.set_xscale("log")
        ax.grid(True, alpha=0.3)
    ax_t.set_yscale("log")
    ax_t.set_ylabel("time to solution, s (median, quartiles; failure = limit)")
    ax_s.set_ylabel("success, %")
    ax_s.set_ylim(-5, 105)
    ax_s.legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    name = f"{family}.png"
    fig.savefig(out / name, dpi=110)
    return name


def _plot_collision(out: Path, rows: list[dict]) -> Optional[str]:
    try:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
    except ImportError:  # pragma: no cover
        return None
    if not rows:
        return None
    fig = Figure(figsize=(7, 4))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    for obstacles, group in sorted(_group(rows, "obstacles_requested").items()):
        group = sorted(group, key=lambda r: r["links"])
        xs = [r["links"] for r in group]
        ax.plot(xs, [r["ours_per_second"] for r in group], marker="o", label=f"hgaplan, {obstacles[0]} obstacles")
        ax.plot(xs, [r["reference_per_second"] for r in group], marker="x", linestyle="--",
                label=f"all-pairs Box2D, {obstacles[0]} obstacles")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("links")
    ax.set_ylabel("collision evaluations / s (one thread)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "collision.png", dpi=110)
    return "collision.png"


def _planner_table(runs: list[dict], rows_key: str, row_label: str) -> list[str]:
    lines = [f"| {row_label} | planner | runs | success | time s, median [quartiles] | of which IK s | joint change rad | "
             "max joint change | EE path | min clearance | waypoints | invalid |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    order = list(LABELS)
    for (row, planner), group in sorted(_group(runs, rows_key, "planner").items(),
                                        key=lambda kv: (kv[0][0], order.index(kv[0][1]))):
        s = summarise(group)
        lines.append(f"| {_fmt(row)} | {LABELS[planner]} | {s['runs']} | {100 * s['success']:.0f}% | {_time_cell(s)} | "
                     f"{_fmt(s['ik_seconds'])} | {_fmt(s['total_joint_change'])} | {_fmt(s['max_joint_change'])} | "
                     f"{_fmt(s['end_effector_path_length'])} | {_fmt(s['min_clearance'])} | {_fmt(s['waypoints'])} | "
                     f"{s['invalid']} |")
    return lines


def _ratio(a: float, b: float) -> float:
    return a / b if b and math.isfinite(a) and math.isfinite(b) else math.nan


def _label(key: tuple) -> str:
    """(suite, family, size) -> "three_obstacles", "passage 12", ..."""
    suite, family, size = key
    return str(family) if suite in ("examples", "threads") else f"{family} {_fmt(size)}"


def verdicts(runs: list[dict], have_ompl: bool) -> list[str]:
    """The issue's targets, each with the measured figure and met / missed."""
    lines: list[str] = []
    if not have_ompl:
        return ["- OMPL planners not run: the targets against OMPL could not be measured."]
    scene_runs = [r for r in runs if r.get("suite") in ("examples", "scaling", "horn")]
    # 1. success at least that of OMPL's best planner, scene by scene.
    missed: list[str] = []
    unsolved: list[str] = []
    scenes = _group(scene_runs, "suite", "family", "size")
    for key, group in sorted(scenes.items(), key=lambda kv: str(kv[0])):
        per = {p[0]: summarise(g) for p, g in _group(group, "planner").items()}
        if "hga" not in per:
            continue
        best = max((per[p]["success"], p) for p in per if p in OMPL) if any(p in OMPL for p in per) else None
        if best and best[0] == 0 and per["hga"]["success"] == 0:
            unsolved.append(_label(key))
            continue
        if best and per["hga"]["success"] < best[0]:
            missed.append(f"{_label(key)}: hga {100 * per['hga']['success']:.0f}% vs "
                          f"{LABELS[best[1]]} {100 * best[0]:.0f}%")
    n = len([1 for g in scenes.values() if any(r["planner"] == "hga" for r in g)]) - len(unsolved)
    lines.append(f"- **Success at least OMPL's best on every scene**: {'met' if not missed else 'missed'} "
                 f"(on {n - len(missed)} of the {n} scenes that some planner solved)"
                 + ("; missed on " + "; ".join(missed) if missed else "")
                 + (f". No planner solved {', '.join(unsolved)}" if unsolved else "") + ".")

    def med_time(group, planner):
        sel = [r for r in group if r["planner"] == planner]
        return summarise(sel)["time_q"][1] if sel else math.nan

    # 2. time ratio on the examples <= 1, and <= 0.1 on the narrow passages with >= 10 links.
    parts, ok = [], True
    for (family,), group in sorted(_group([r for r in runs if r.get("suite") == "examples"], "family").items()):
        ratio = _ratio(med_time(group, "hga"), med_time(group, "rrtconnect"))
        ok &= ratio <= 1.0
        parts.append(f"{family} {_fmt(ratio)}")
    lines.append(f"- **Median time hga / RRTConnect <= 1 on the example scenes**: {'met' if ok and parts else 'missed'} "
                 f"({', '.join(parts) or 'no runs'}).")
    parts, ok = [], True
    narrow = [r for r in runs if r.get("family") in ("passage", "passage-width", "horn")
              and (r.get("family") != "passage" or r.get("size", 0) >= 10)
              and (r.get("family") != "horn" or r.get("size", 0) >= 10)]
    for (family, size), group in sorted(_group(narrow, "family", "size").items()):
        solved = {p: summarise([r for r in group if r["planner"] == p]).get("success", 0) for p in ("hga", "rrtconnect")}
        if not any(solved.values()):
            parts.append(f"{family} {_fmt(size)}: neither hga nor RRTConnect solved it")
            continue
        ratio = _ratio(med_time(group, "hga"), med_time(group, "rrtconnect"))
        ok &= ratio <= 0.1
        parts.append(f"{family} {_fmt(size)}: {_fmt(ratio)}")
    lines.append(f"- **Median time hga / RRTConnect <= 0.1 on narrow passages with >= 10 links**: "
                 f"{'met' if ok and parts else 'missed'} ({'; '.join(parts) or 'no runs'}).")

    # 3. joint change: <= RRTConnect's simplified path, and <= 50% of the conventional GA's.
    parts_r, parts_c, ok_r, ok_c = [], [], True, True
    for key, group in sorted(scenes.items(), key=lambda kv: str(kv[0])):
        per = {p[0]: summarise(g) for p, g in _group(group, "planner").items()}
        if "hga" not in per:
            continue
        h = per["hga"]["total_joint_change"]
        if "rrtconnect" in per:
            r = _ratio(h, per["rrtconnect"]["total_joint_change"])
            if math.isfinite(r):
                ok_r &= r <= 1.0
                parts_r.append(f"{_label(key)}: {_fmt(r)}")
        if "conventional" in per:
            c = _ratio(h, per["conventional"]["total_joint_change"])
            if math.isfinite(c):
                ok_c &= c <= 0.5
                parts_c.append(f"{_label(key)}: {_fmt(c)}")
    def verdict(ok: bool, parts: list) -> str:
        return ("met" if ok else "missed") if parts else "not measured: no scene where both succeeded"

    lines.append(f"- **Total joint change hga <= RRTConnect's simplified path** (ratio of medians over successful "
                 f"runs): {verdict(ok_r, parts_r)} ({'; '.join(parts_r) or '–'}).")
    lines.append(f"- **Total joint change hga <= 50% of the conventional GA's**: {verdict(ok_c, parts_c)} "
                 f"({'; '.join(parts_c) or '–'}).")
    return lines


def write_report(out: Path, runs: list[dict], collision: list[dict], info: dict, settings: dict, runner_desc: str,
                 have_ompl: bool, quick: bool, elapsed: float, report: Optional[Path] = None,
                 notes: Optional[str] = None) -> Path:
    """Writes the Markdown report (default OUT/benchmarks.md; the plots always go to OUT, linked
    relative to the report)."""
    report = Path(report) if report is not None else out / "benchmarks.md"
    report.parent.mkdir(parents=True, exist_ok=True)

    def link(png: str) -> str:
        return Path(os.path.relpath(out / png, report.parent)).as_posix()

    lines = ["# Benchmarks", ""]
    lines += [f"Generated by `python -m hgaplan bench{' --quick' if quick else ''}` in {elapsed / 60:.1f} min on "
              f"{runner_desc}.", ""]
    lines += ["## Machine", "",
              f"- CPU: {info['cpu']} ({info['nproc']} logical cores)",
              f"- OS: {info['os']}, Python {info['python']}, hgaplan commit {info['commit'] or 'unknown'}",
              f"- Load average at the start: {', '.join(_fmt(x) for x in info['load_average'])} "
              "(the machine is shared: timings are noisy; compare medians and ratios within this run)."]
    ompl_versions = sorted({r.get("ompl_version") for r in runs if r.get("ompl_version")})
    if have_ompl:
        lines.append(f"- OMPL {', '.join(ompl_versions) or '(version unknown)'} through `hga_ompl`: hgaplan's "
                     "CollisionChecker as the state validity checker and its certified check_motion as the motion "
                     "validator, a RealVectorStateSpace bounded by the joint limits, an IK goal region "
                     "(GoalLazySamples, valid damped-least-squares solutions), OMPL's PathSimplifier.")
    else:
        lines.append("- **OMPL planners not run** (`hga_ompl` not built because CMake did not find OMPL, or "
                     "`--no-ompl`): only our planners ran, so there is no OMPL comparison.")
    lines += ["", "Times are each program's own total (IK, planning and simplification for OMPL; global "
              "planner, GA and re-check for ours); a failed run counts as the time limit in the medians. "
              "Quality metrics are medians over successful runs, computed for every planner by one "
              "function (`hgaplan.bench.trajectory_metrics`) from the returned configurations; `invalid` "
              "counts configurations and motions that fail the independent re-check (motions: the certified "
              "check_motion).", ""]

    lines += ["## Targets", ""] + verdicts(runs, have_ompl) + [""]
    if notes:
        lines += [notes.strip(), ""]

    if collision:
        lines += ["## 1. Collision evaluations per second", "",
                  "One thread, the same configurations for both (perturbations of the start pose), median of "
                  f"{settings['repeats']} repeats.", "",
                  "| links | obstacles | convex pieces | colliding | hgaplan /s | all-pairs Box2D /s | ratio |",
                  "|---|---|---|---|---|---|---|"]
        for r in sorted(collision, key=lambda r: (r["links"], r["obstacles"])):
            lines.append(f"| {r['links']} | {r['obstacles']} | {r['pieces']} | {100 * r['colliding']:.0f}% | "
                         f"{r['ours_per_second']:,.0f} | {r['reference_per_second']:,.0f} | {r['ratio']:.1f}x |")
        png = _plot_collision(out, collision)
        if png:
            lines += ["", f"![collision evaluations]({link(png)})"]
        lines.append("")

    sections = [
        ("examples", "2. Example scenes", "family", "scene", None),
        ("scaling:cluttered", "3a. Scaling in links: cluttered scene (30 obstacles, total length 4)", "size", "links",
         ("cluttered", "links", True)),
        ("scaling:passage", f"3b. Scaling in links: narrow passage (gap {settings['passage_width']:g})", "size", "links",
         ("passage", "links", True)),
        ("scaling:passage-width", "3c. Narrow passage of shrinking width (12 links)", "size", "gap width",
         ("passage-width", "gap width", True)),
        ("scaling:obstacles", "3d. Obstacles from 3 to 300 (12 links)", "size", "obstacles",
         ("obstacles", "obstacles", True)),
        ("horn:horn", "4. OMPL's kinematic-chain horn", "size", "links", ("horn", "links", True)),
    ]
    for key, title, row_key, row_label, plot in sections:
        suite, _, family = key.partition(":")
        sel = [r for r in runs if r.get("suite") == suite and (not family or r.get("family") == family)]
        if not sel:
            continue
        limit = sel[0]["time_limit"]
        lines += [f"## {title}", "", f"Time limit {limit:g} s per run; seeds 1, 2, ... per planner and row (the runs "
                  "column).", ""]
        lines += _planner_table(sel, row_key, row_label)
        if plot:
            png = _plot_family(out, runs, plot[0], plot[1], title, logx=plot[2])
            if png:
                lines += ["", f"![{title}]({link(png)})"]
        failures = [r for r in sel if not r.get("success")]
        reasons = _group(failures, "planner")
        if reasons:
            lines += ["", "Typical failure reasons: " + "; ".join(
                f"{LABELS[p[0]]}: {(g[0].get('reason') or g[0].get('error') or '')[:120]}" for p, g in reasons.items())]
        lines.append("")

    threads = [r for r in runs if r.get("suite") == "threads"]
    if threads:
        lines += ["## 5. Threads (our planner, hga)", "",
                  "| scene | threads | runs | success | time s, median [quartiles] | speed-up | same trajectory as 1 thread |",
                  "|---|---|---|---|---|---|---|"]
        for (family,), group in sorted(_group(threads, "family").items()):
            one = summarise([r for r in group if r["threads"] == 1])
            for (t,), g in sorted(_group(group, "threads").items()):
                s = summarise(g)
                same = []
                for r in g:
                    ref = next((x for x in group if x["threads"] == 1 and x["seed"] == r["seed"]), None)
                    if ref is not None and "configurations" in r and "configurations" in ref:
                        same.append(r["configurations"] == ref["configurations"])
                lines.append(f"| {family} | {t} | {s['runs']} | {100 * s['success']:.0f}% | {_time_cell(s)} | "
                             f"{_fmt(_ratio(one['time_q'][1], s['time_q'][1]))} | "
                             f"{sum(same)} of {len(same)} |")
        lines += ["", "The speed-up is the ratio of the medians; on a shared 2-core machine the second thread "
                  "competes with every other process. The last column checks that the thread count does not change "
                  "the result (bit-identical configurations).", ""]

    report.write_text("\n".join(lines) + "\n")
    return report


# --------------------------------------------------------------------------------------------
# The command

SUITES = ["collision", "examples", "scaling", "horn", "threads", "general"]
#: The suites a plain run does; "general" (hgaplan.scenes.SUITE_CLASSES) is asked for by name.
DEFAULT_SUITES = ["collision", "examples", "scaling", "horn", "threads"]
#: Planners of the general suite: hga with its defaults against OMPL's best on these scenes.
GENERAL_PLANNERS = ["hga", "rrtconnect", "kpiece1", "prm", "stride"]


def general_jobs(instances: int, seeds: int, limit: float, planners: Sequence[str], have_ompl: bool,
                 bin_dir: Optional[str], classes: Optional[list[str]] = None) -> list[dict]:
    """Run jobs of the general scene suite: every class x instance x planner x seed."""
    from .scenes import general_suite

    jobs = []
    for cls, instance, scene in general_suite(instances, classes):
        for planner in planners:
            if planner not in OURS and not have_ompl:
                continue
            # "hga-tip": hga without body guidance (the tip-only global planner), for comparison.
            real, options = ("hga", {"body_guidance": "false"}) if planner == "hga-tip" else (planner, None)
            for seed in range(1, seeds + 1):
                jobs.append({"scene": scene, "planner": real, "seed": seed, "time_limit": limit, "bin_dir": bin_dir,
                             "options": options, "suite": "general", "family": cls, "size": instance,
                             "label": planner})
    return jobs


def general_report(runs: list[dict], limit: float) -> list[str]:
    """Markdown: per class and planner, successes over runs (and over instances some planner
    solved), median time of the successful runs and its spread, median total joint change."""
    classes = list(dict.fromkeys(r["family"] for r in runs))
    for r in runs:
        r.setdefault("label", r["planner"])
    planners = list(dict.fromkeys(r["label"] for r in runs))
    lines = [f"| class | instances (solved by any) | " + " | ".join(planners) + " |",
             "| --- | --- | " + " | ".join("---" for _ in planners) + " |"]
    for cls in classes:
        rows = [r for r in runs if r["family"] == cls]
        instances = sorted({r["size"] for r in rows})
        solved = sorted({r["size"] for r in rows if r.get("success")})
        cells = []
        for planner in planners:
            mine = [r for r in rows if r["label"] == planner]
            ok = [r for r in mine if r.get("success")]
            if not mine:
                cells.append("-")
                continue
            cell = f"{len(ok)}/{len(mine)}"
            if ok:
                t = sorted(r["seconds"] for r in ok)
                change = statistics.median(r["metrics"]["total_joint_change"] for r in ok)
                cell += f", {_fmt(statistics.median(t))} s (worst {_fmt(t[-1])}), dq {_fmt(change)}"
            cells.append(cell)
        lines.append(f"| {cls} | {len(instances)} ({len(solved)}) | " + " | ".join(cells) + " |")
    lines.append("")
    lines.append(f"Each cell: successful runs / runs, the median time of the successful runs and the slowest one "
                 f"(failures are not in the time; each run had {limit:g} s), and the median total joint change "
                 f"(radians) of the successful plans. 'Solved by any' counts the instances some planner solved: "
                 f"the feasibility evidence for instances not feasible by construction.")
    failures: dict[str, dict[str, int]] = {}
    for r in runs:
        if r["label"] == "hga" and not r.get("success"):
            reason = (r.get("reason") or r.get("error") or "?").split(":")[0].split(" at IG")[0]
            reason = "IGs not reached" if "IGs not reached" in reason else reason
            failures.setdefault(r["family"], {}).setdefault(reason, 0)
            failures[r["family"]][reason] += 1
    if failures:
        lines += ["", "hga's failures by class and kind:", ""]
        for cls, kinds in failures.items():
            lines.append(f"- {cls}: " + ", ".join(f"{n} {k}" for k, n in sorted(kinds.items(), key=lambda x: -x[1])))
    return lines


def main(argv: Optional[list[str]] = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m hgaplan bench", description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="bench-out", help="output directory (default: bench-out)")
    parser.add_argument("--quick", action="store_true", help="CI-sized run (well under 2 minutes on 2 cores)")
    parser.add_argument("--scheduler", default=None, help="dask.distributed scheduler address (default: local processes)")
    parser.add_argument("--workers", type=int, default=None, help="local worker processes (default: half the cores; 0 = inline)")
    parser.add_argument("--suites", "--suite", dest="suites", default=",".join(DEFAULT_SUITES),
                        help=f"comma-separated subset of {','.join(SUITES)} (default: all but general)")
    parser.add_argument("--instances", type=int, default=10, help="instances per class of the general suite")
    parser.add_argument("--classes", default=None, help="comma-separated classes of the general suite (default: all)")
    parser.add_argument("--planners", default=",".join(GENERAL_PLANNERS), help="planners of the general suite "
                        "(hga-tip: hga without body guidance)")
    parser.add_argument("--seeds", type=int, default=None, help="seeds per planner on the example scenes")
    parser.add_argument("--scaling-seeds", type=int, default=None, help="seeds per planner on the scaling and horn scenes")
    parser.add_argument("--time-limit", type=float, default=None, help="seconds per run (every planner)")
    parser.add_argument("--bin-dir", default=None, help="directory of hga_plan and hga_ompl")
    parser.add_argument("--no-ompl", action="store_true", help="run our planners only, even if hga_ompl exists")
    parser.add_argument("--ours-seeds", type=int, default=None, help="seeds for hga and conventional on the example scenes "
                        "(default: as --seeds)")
    parser.add_argument("--examples", default=None, metavar="DIR", help="directory of the example scenes "
                        "(default: the repository's examples/, or the installed ones)")
    parser.add_argument("--first-seed", type=int, default=1, help="seeds run are first, first+1, ... (to extend a run)")
    parser.add_argument("--report", default=None, help="path of the Markdown report (default: OUT/benchmarks.md)")
    parser.add_argument("--notes", default=None, help="a Markdown file inserted after the targets (the discussion)")
    parser.add_argument("--report-from", nargs="+", default=None, metavar="RUNS_JSON",
                        help="run nothing: merge these runs.json files and write the report into --out")
    args = parser.parse_args(argv)

    suites = [s.strip() for s in args.suites.split(",") if s.strip()]
    unknown = sorted(set(suites) - set(SUITES))
    if unknown:
        parser.error(f"unknown suite(s) {', '.join(unknown)}; choose from {', '.join(SUITES)}")
    settings = _settings(args.quick)
    if args.seeds is not None:
        settings["example_seeds"] = settings["ours_example_seeds"] = args.seeds
    if args.scaling_seeds is not None:
        settings["scaling_seeds"] = settings["horn_seeds"] = args.scaling_seeds
    if args.time_limit is not None:
        for key in ("example_limit", "scaling_limit", "horn_limit", "thread_limit"):
            settings[key] = args.time_limit

    settings["first_seed"] = args.first_seed
    settings["examples_dir"] = args.examples
    if args.ours_seeds is not None:
        settings["ours_example_seeds"] = args.ours_seeds

    notes = Path(args.notes).read_text() if args.notes else None
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    if suites == ["general"]:
        return _run_general(args, out)
    if args.report_from:
        docs = [json.loads(Path(p).read_text()) for p in args.report_from]
        merged = {**docs[0], "collision": [c for d in docs for c in d["collision"]], "runs": [r for d in docs for r in d["runs"]],
                  "elapsed_seconds": sum(d["elapsed_seconds"] for d in docs), "ompl": any(d["ompl"] for d in docs),
                  "runner": " and ".join(sorted({d["runner"] for d in docs})) + f" ({len(docs)} invocations merged)"}
        for d in docs[1:]:
            merged["settings"] = {**d["settings"], **{k: v for k, v in merged["settings"].items()}}
        (out / "runs.json").write_text(json.dumps(merged, indent=1, default=float))
        report = write_report(out, merged["runs"], merged["collision"], merged["machine"], merged["settings"],
                              merged["runner"], merged["ompl"], merged["quick"], merged["elapsed_seconds"], args.report, notes)
        print(f"hgaplan bench: report {report} from {len(docs)} files", file=sys.stderr)
        return 0
    have_ompl = _tools(args)
    if have_ompl is None:
        return 2
    if not have_ompl:
        why = "--no-ompl" if args.no_ompl else "hga_ompl not built (CMake did not find OMPL)"
        print(f"hgaplan bench: {why}: running our planners only", file=sys.stderr)
    info = machine_info()
    t0 = time.perf_counter()
    collision: list[dict] = []
    runs: list[dict] = []
    with Runner(scheduler=args.scheduler, workers=args.workers) as runner:
        desc = runner.describe()
        print(f"hgaplan bench: {desc}", file=sys.stderr)
        if "collision" in suites:
            jobs = [{"links": k, "obstacles": n, "evaluations": settings["evaluations"] if k <= 20 else
                     max(settings["evaluations"] // 5, 200), "repeats": settings["repeats"]}
                    for k in settings["collision_links"] for n in settings["collision_obstacles"]]
            collision = runner.map(collision_rate, jobs, progress=progress_bar("collision"))
            for job, row in zip(jobs, collision):
                row["obstacles_requested"] = job["obstacles"]
        jobs = plan_jobs(settings, suites, have_ompl, args.bin_dir)
        if jobs:
            runs = runner.map(run_planner, jobs, progress=progress_bar("planning", unit="runs"))
    elapsed = time.perf_counter() - t0
    document = {"machine": info, "settings": settings, "runner": desc, "ompl": have_ompl, "quick": args.quick,
                "elapsed_seconds": elapsed, "collision": collision, "runs": runs}
    (out / "runs.json").write_text(json.dumps(document, indent=1, default=float))
    report = write_report(out, runs, collision, info, settings, desc, have_ompl, args.quick, elapsed, args.report, notes)
    print(f"hgaplan bench: {len(runs)} planning runs, {len(collision)} collision cases in {elapsed:.0f} s; "
          f"report {report}", file=sys.stderr)
    return 0


def _tools(args) -> Optional[bool]:
    """Whether OMPL's peer is to run (hga_ompl found and not --no-ompl); None, after saying so,
    when hga_plan itself is missing."""
    if find_tool("hga_plan", args.bin_dir) is None:
        print("hgaplan bench: hga_plan not found (install the package or pass --bin-dir)", file=sys.stderr)
        return None
    return not args.no_ompl and find_tool("hga_ompl", args.bin_dir) is not None


def _general_pictures(runs: list[dict], folder: Path) -> dict:
    """One picture of a successful and one of a failed hga run per class (re-planned in process
    on the class's instance, same seed and limit), as PNGs in `folder`;
    {class: [(what, path relative to folder's parent), ...]}."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from . import load_scenario, plan
    from .plotting import plan_figure
    from .scenes import SUITE_CLASSES

    folder.mkdir(parents=True, exist_ok=True)
    pictures: dict[str, list] = {}
    for cls in dict.fromkeys(r["family"] for r in runs):
        for outcome in (True, False):
            picked = next((r for r in runs if r["family"] == cls and r.get("label", r["planner"]) == "hga"
                           and bool(r.get("success")) == outcome), None)
            if picked is None or cls not in SUITE_CLASSES:
                continue
            scenario = load_scenario(SUITE_CLASSES[cls](int(picked["size"])))
            result = plan(scenario, seed=picked["seed"], time_limit=picked["time_limit"], threads=1)
            fig = plan_figure(scenario, result, every=max(1, len(result.configurations) // 12))
            name = f"{cls}-{'success' if outcome else 'failure'}.png"
            fig.savefig(folder / name, dpi=70)
            plt.close(fig)
            pictures.setdefault(cls, []).append(("success" if outcome else f"failure: {result.reason}",
                                                 f"{folder.name}/{name}"))
    return pictures


def _general_document(doc: dict, report: Path, pictures: bool = True) -> Path:
    """Writes the general suite's report from its runs document (general.json)."""
    runs, s = doc["runs"], doc["settings"]
    info = doc["machine"]
    lines = ["# The general scene suite", "",
             f"`python -m hgaplan bench --suite general` ({len(runs)} runs in {doc['elapsed_seconds']:.0f} s, "
             f"{doc['runner']}; {info.get('cpu', '')}, {info.get('os', '')}, load average at the start "
             f"{_fmt((info.get('load_average') or [math.nan])[0], 2)}, commit {info.get('commit') or '?'}). Scenes: "
             f"`hgaplan.scenes.SUITE_CLASSES`, {s['instances']} instance(s) a class, {s['seeds']} seed(s) a "
             f"planner, {s['limit']:g} s a run; every planner uses hgaplan's collision checker and certified "
             "motion check.", ""] + general_report(runs, s["limit"])
    found = _general_pictures(runs, report.parent / report.stem) if pictures else {}  # pictures beside it
    if found:
        lines += ["", "## Typical hga plans", "",
                  "For each class, hga's first successful and first failed run of the table, planned again in "
                  "process with the same seed and limit (a run stopped by the time limit can end at another IG).", ""]
        for cls, items in found.items():
            lines.append(f"**{cls}**: " + " ".join(f"![{what}]({path})" for what, path in items))
            lines.append("")
    report.write_text("\n".join(lines) + "\n")
    return report


def _run_general(args, out: Path) -> int:
    """bench --suite general: the scene suite against OMPL, its report as OUT/general.md (or
    --report); with --report-from GENERAL_JSON, the report of an earlier run."""
    report = Path(args.report) if args.report else out / "general.md"
    if args.report_from:
        doc = json.loads(Path(args.report_from[0]).read_text())
        _general_document(doc, report)
        print(f"hgaplan bench: report {report} from {args.report_from[0]}", file=sys.stderr)
        return 0
    have_ompl = _tools(args)
    if have_ompl is None:
        return 2
    limit = args.time_limit if args.time_limit is not None else (2.0 if args.quick else 10.0)
    seeds = args.seeds or (1 if args.quick else 3)
    instances = 1 if args.quick else args.instances
    classes = [c.strip() for c in args.classes.split(",")] if args.classes else None
    planners = [p.strip() for p in args.planners.split(",") if p.strip()]
    jobs = general_jobs(instances, seeds, limit, planners, have_ompl, args.bin_dir, classes)
    t0 = time.perf_counter()
    with Runner(scheduler=args.scheduler, workers=args.workers) as runner:
        desc = runner.describe()
        runs = runner.map(run_planner, jobs, progress=progress_bar("general", unit="runs"))
    elapsed = time.perf_counter() - t0
    for r in runs:
        r.pop("configurations", None)
    doc = {"machine": machine_info(), "runner": desc, "elapsed_seconds": elapsed, "runs": runs,
           "settings": {"instances": instances, "seeds": seeds, "limit": limit, "planners": planners}}
    (out / "general.json").write_text(json.dumps(doc, indent=1, default=float))
    _general_document(doc, report, pictures=not args.quick)
    print(f"hgaplan bench: {len(runs)} general-suite runs in {elapsed:.0f} s; report {report}", file=sys.stderr)
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
