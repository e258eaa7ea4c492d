"""The benchmark's jobs: module-level functions (so that they pickle for process pools and Dask)
and the lists of their keyword arguments that a run hands to :class:`hgaplan.experiments.Runner`."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Optional, Sequence

import numpy as np

from ..experiments import median_seconds, run_plan, trajectory_metrics
from ..scenes import cluttered_scene, collision_scene, general_suite, horn_scene, passage_scene, start_perturbations

OURS = ["hga", "conventional"]
OMPL = ["rrtconnect", "kpiece1", "prm", "stride", "est"]
#: OMPL's asymptotically optimal planners (hga_ompl minimises the joint-space path length with
#: them): they use their whole time limit, so they join the general suite's quality comparison
#: when named (bitstar is a default there), not the planner suites, whose times they would fill.
OPTIMISING_OMPL = ["bitstar", "abitstar", "rrtstar"]
LABELS = {
    "hga": "hga",
    "conventional": "conventional GA",
    "rrtconnect": "RRTConnect",
    "kpiece1": "KPIECE1",
    "prm": "PRM",
    "stride": "STRIDE",
    "est": "EST",
    "bitstar": "BIT*",
    "abitstar": "ABIT*",
    "rrtstar": "RRT*",
}
SUITES = ["collision", "examples", "scaling", "horn", "threads", "general"]
#: The suites a plain run does; "general" (hgaplan.scenes.SUITE_CLASSES) is asked for by name.
DEFAULT_SUITES = ["collision", "examples", "scaling", "horn", "threads"]


def collision_rate(links: int, obstacles: int, evaluations: int, repeats: int = 3, seed: int = 0) -> dict:
    """Collision evaluations per second of hgaplan's checker and of the plain all-pairs Box2D loop
    on the same configurations (perturbations of the start: a mix of valid and colliding)."""
    from .. import load_scenario
    from .._core import box2d_reference_collides_batch

    s = load_scenario(collision_scene(links, obstacles, seed))
    Q = start_perturbations(s, evaluations, np.random.default_rng(seed))

    def rate(fn) -> float:
        # The warm-up on a few rows: first-touch page faults and caches.
        return evaluations / median_seconds(lambda: fn(Q), repeats, warmup=lambda: fn(Q[: min(len(Q), 200)]))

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
    program (:func:`hgaplan.experiments.run_plan`, the program back-end), then measures the result
    with :func:`hgaplan.experiments.trajectory_metrics`. `tags` are copied into the record (suite,
    family, size, ...)."""
    record: dict[str, Any] = {**tags, "scene": scene.get("name", ""), "planner": planner, "seed": seed,
                              "time_limit": time_limit, "threads": threads}
    ours = planner in OURS
    if ours:
        flags = {"mode": planner, "seed": seed, "threads": threads, "time_limit": time_limit, **(options or {})}
    else:
        flags = {"seed": seed, "time_limit": time_limit, **(options or {})}
    run = run_plan(scene, flags, backend="program", ompl_planner=None if ours else planner, bin_dir=bin_dir,
                   timeout=3 * time_limit + 60)
    if run.wall_seconds is not None:
        record["wall_seconds"] = run.wall_seconds
    if run.document is None:
        record.update(success=False, error=run.error)
        return record
    result = run.document
    configurations = result.get("configurations") or []
    metrics = trajectory_metrics(scene, configurations)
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
        # The same plan's path as planned (before refinement) and how it was found.
        before = result.get("chain_configurations")
        if before:
            record["before_refinement"] = trajectory_metrics(scene, before)
        record["method"] = result.get("method")
    return record


def settings(quick: bool) -> dict:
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
    from ..scenario import _EXAMPLES

    if directory is None:
        repo = Path(__file__).resolve().parents[3] / "examples"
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


#: Planners of the general suite: hga with its defaults against OMPL's best on these scenes, and an
#: optimising planner (BIT*, for the path quality; it runs to the time limit).
GENERAL_PLANNERS = ["hga", "rrtconnect", "kpiece1", "prm", "stride", "bitstar"]
#: hga's variants, for comparison: the tip-only global planner, and the route walk before the chain.
HGA_VARIANTS = {"hga-tip": {"body_guidance": False}, "hga-walk": {"walk": True}}


def general_jobs(instances: int, seeds: int, limit: float, planners: Sequence[str], have_ompl: bool,
                 bin_dir: Optional[str], classes: Optional[list[str]] = None) -> list[dict]:
    """Run jobs of the general scene suite: every class x instance x planner x seed."""
    jobs = []
    for cls, instance, scene in general_suite(instances, classes):
        for planner in planners:
            real, options = ("hga", HGA_VARIANTS[planner]) if planner in HGA_VARIANTS else (planner, None)
            if real not in OURS and not have_ompl:
                continue
            for seed in range(1, seeds + 1):
                jobs.append({"scene": scene, "planner": real, "seed": seed, "time_limit": limit, "bin_dir": bin_dir,
                             "options": options, "suite": "general", "family": cls, "size": instance,
                             "label": planner})
    return jobs
