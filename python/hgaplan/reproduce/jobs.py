"""The reproduction's jobs: :func:`run_one` plans one example in this process (module-level, so that
it pickles for the runner's process pool), the comparison and sweep job lists, and :func:`run_all`."""

from __future__ import annotations

from ..experiments import Runner, progress_bar, run_plan
from .settings import CHECKS, MODES, PAPER_SEEDING, Settings


def run_one(example: str, experiment: str, options: dict, keep: bool = False) -> dict:
    """Plans one example with the given planner options (single-threaded, which gives the result
    of any thread count); returns a summary of the run (and the whole result document when
    ``keep``)."""
    from .. import example_path

    run = run_plan(example_path(example), {"threads": 1, **options})
    if run.document is None:
        raise RuntimeError(f"{example}: {run.error}")
    doc, wall = run.document, run.wall_seconds
    m = doc.get("metrics", {})
    per_goal = doc.get("per_goal", [])
    summary = {
        "example": example,
        "experiment": experiment,
        "mode": doc["options"].get("mode", options.get("mode")),
        "check": doc["options"].get("collision_check", options.get("collision_check")),
        "seed": doc["options"].get("seed"),
        "population": doc["options"].get("population"),
        "inherit_fraction": doc["options"].get("inherit_fraction"),
        "smoothness_weight": doc["options"].get("smoothness_weight"),
        "max_generations": doc["options"].get("max_generations"),
        "success": bool(doc.get("success")),
        "reason": doc.get("reason") or "",
        "goal_count": len(doc.get("intermediate_goals") or []),
        "generations": [int(g["generations"]) for g in per_goal],
        "reached": [bool(g["reached"]) for g in per_goal],
        "link_variation": list(m.get("link_variation") or []),
        "average_variation": m.get("average_variation"),
        "total_joint_change": m.get("total_joint_change"),
        "max_joint_change": m.get("max_joint_change"),
        "end_effector_path_length": m.get("end_effector_path_length"),
        "min_clearance": m.get("min_clearance"),
        "invalid_configurations": int(m.get("invalid_configurations") or 0),
        "invalid_motions": int(m.get("invalid_motions") or 0),
        "evaluations": m.get("total_evaluations"),
        "seconds": (doc.get("timings") or {}).get("total_seconds", wall),
        "wall_seconds": wall,
    }
    if keep:
        summary["document"] = doc
    return summary


def run_all(jobs: list[dict], workers: int, label: str) -> list[dict]:
    """Runs :func:`run_one` for every job on ``workers`` processes, with a progress bar."""
    progress = progress_bar(label, len(jobs), unit="plans")
    with Runner(workers=workers) as runner:
        results = runner.map(run_one, jobs, progress=progress)
    progress.close()
    return results


def _base_options(s: Settings) -> dict:
    opts = {"time_limit": s.time_limit, **PAPER_SEEDING}
    if s.population is not None:
        opts["population"] = s.population
    return opts


def comparison_jobs(s: Settings) -> list[dict]:
    """hga vs conventional, both collision checks, seeds 1..N on every example."""
    jobs = []
    motion = s.examples if s.motion_examples is None else s.motion_examples
    for example in s.examples:
        for check in CHECKS:
            if check == "motion" and example not in motion:
                continue
            n = s.seeds
            if check == "motion" and example in s.heavy and s.heavy_seeds:
                n = min(n, s.heavy_seeds)
            for mode in MODES:
                for seed in range(1, n + 1):
                    jobs.append({"example": example, "experiment": "comparison", "keep": seed == 1,
                                 "options": {**_base_options(s), "mode": mode, "collision_check": check, "seed": seed}})
    return jobs


def sweep_jobs(s: Settings) -> list[dict]:
    """Population (hga, the convergence example), inherit_fraction (hga) and smoothness_weight
    (both modes), with the paper's configuration check, seeds 1..sweep_seeds."""
    jobs = []
    base = {"time_limit": s.time_limit, "collision_check": "configuration", **PAPER_SEEDING}
    for pop in s.populations:
        for seed in range(1, s.sweep_seeds + 1):
            jobs.append({"example": s.convergence_example, "experiment": "population",
                         "options": {**base, "mode": "hga", "population": pop, "seed": seed}})
    for example in s.sweep_examples:
        for fraction in s.inherit_fractions:
            for seed in range(1, s.sweep_seeds + 1):
                jobs.append({"example": example, "experiment": "inherit",
                             "options": {**_base_options(s), **base, "mode": "hga", "inherit_fraction": fraction,
                                         "seed": seed}})
        for weight in s.smoothness_weights:
            for mode in MODES:
                for seed in range(1, s.sweep_seeds + 1):
                    jobs.append({"example": example, "experiment": "smoothness",
                                 "options": {**_base_options(s), **base, "mode": mode, "smoothness_weight": weight,
                                             "seed": seed}})
    return jobs
