"""Limits, cancellation and concurrency of hgaplan.plan.

- time_limit ends a plan with a clear "time limit" failure and the partial result, on time;
- the stress scene (200 links, 500 obstacles) plans or fails cleanly within its limit, with bounded
  peak memory, measured in a subprocess (benchmarks/bench_stress.py runs the long variant);
- Ctrl-C (SIGINT to a subprocess running hgaplan.plan) raises KeyboardInterrupt promptly;
- several plans at once from Python threads give exactly the results they give one at a time.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import hgaplan
import numpy as np
import pytest

DATA = Path(__file__).resolve().parents[1] / "data"
STRESS = DATA / "stress_200x500.json"

# Slack for a time limit: the limit is checked between generations and the re-check of the partial
# trajectory runs after it. Generous because CI machines are shared.
LIMIT_SLACK = 1.0


def _child(code: str, *args: str, timeout: float = 120) -> dict:
    """Runs `code` in a fresh interpreter; its last stdout line is a JSON report."""
    proc = subprocess.run(
        [sys.executable, "-c", code, *args], capture_output=True, text=True, timeout=timeout, check=False
    )
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize("limit", [0.05, 0.5])
def test_time_limit_is_kept_and_reported(limit):
    s = hgaplan.load_scenario(hgaplan.example_path("three_obstacles"))
    start = time.perf_counter()
    # An unreachable tolerance: without the limit this plan would run 600 generations per IG.
    # (Only for the paper's random seeding: a chromosome moved by approach_target can get there.)
    plan = hgaplan.plan(s, time_limit=limit, goal_tolerance=1e-300, threads=1, seed_from_start=False,
                        shift_inherited=False, body_guidance=False)
    elapsed = time.perf_counter() - start
    assert not plan.success and "time limit" in plan.reason, plan.reason
    assert elapsed < limit + LIMIT_SLACK
    assert plan.timings["total_seconds"] >= limit * 0.99
    # The partial result: the start, then one configuration per IG tried, each re-checked.
    configs = np.asarray(plan.configurations)
    np.testing.assert_array_equal(configs[0], s.start)
    assert len(configs) == len(plan.per_goal) + 1
    assert not any(g["reached"] for g in plan.per_goal)
    assert len(plan.intermediate_goals) > 0 and len(plan.route) >= 2
    assert json.loads(plan.to_json())["reason"] == plan.reason


def test_time_limit_that_is_not_reached_changes_nothing():
    s = hgaplan.load_scenario(hgaplan.example_path("two_obstacles"))
    free, limited = hgaplan.plan(s), hgaplan.plan(s, time_limit=600)
    assert free.success and limited.success
    np.testing.assert_array_equal(free.configurations, limited.configurations)


def test_time_limit_from_the_cli(tmp_path):
    exe = hgaplan_cli()
    out = tmp_path / "plan.json"
    start = time.perf_counter()
    proc = subprocess.run(
        [
            exe,
            "plan",
            str(hgaplan.example_path("three_obstacles")),
            "-q",
            "-o",
            str(out),
            "--time-limit",
            "0.2",
            "--goal-tolerance",
            "1e-12",
            # The paper's random seeding: a chromosome moved by approach_target can reach 1e-12.
            "--seed-from-start",
            "false",
            "--shift-inherited",
            "false",
            # The walk's fits put the tip on an IG to the last bit: the GA's chain is what is timed.
            "--walk",
            "false",
        ],
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    assert time.perf_counter() - start < 0.2 + LIMIT_SLACK + 1.0  # + process start-up
    assert proc.returncode == 1, proc.stderr
    doc = json.loads(out.read_text())
    assert doc["success"] is False and "time limit" in doc["reason"]
    assert len(doc["configurations"]) == len(doc["per_goal"]) + 1


def test_time_limit_bounds_the_recheck_too(tmp_path):
    # A 1000-link arm, IG 1 not reached within 20 generations: the best (invalid) configuration is
    # kept and the motion to it re-checked. The whole plan must still end near its limit. (Found here:
    # the re-check of that one motion once took 140 s after a 3 s limit.)
    doc = {
        "workspace": {"bounds": [-10, -10, 10, 10]},
        "obstacles": [{"vertices": [[3, 3], [4, 3], [4, 4], [3, 4]]}],
        "robot": {"base": [0, 0], "links": [0.005] * 1000},
        "start": [0.0] * 1000,
        "goal": [2, 2],
    }
    scene = tmp_path / "k1000.json"
    scene.write_text(json.dumps(doc))
    limit = 1.0
    try:
        proc = subprocess.run(
            [
                hgaplan_cli(),
                "plan",
                str(scene),
                "-q",
                "-o",
                str(tmp_path / "p.json"),
                "--max-generations",
                "20",
                # The chain's failure is the case: a direct connection (a swing of the base and
                # one bend of the others, issue 22) plans this scene at once.
                "--direct",
                "false",
                "--time-limit",
                str(limit),
            ],
            capture_output=True,
            text=True,
            timeout=limit + LIMIT_SLACK + 4.0,
            check=False,
        )
    except subprocess.TimeoutExpired:
        pytest.fail(f"a plan with time_limit {limit} s was still running after {limit + LIMIT_SLACK + 4.0} s")
    assert proc.returncode == 1, proc.stderr


def hgaplan_cli() -> str:
    import shutil

    exe = os.environ.get("HGA_PLAN") or shutil.which("hga_plan")
    if exe is None:
        pytest.skip("hga_plan is not on PATH")
    return exe


STRESS_CHILD = r"""
import json, sys, time
import hgaplan
from hgaplan.experiments import peak_rss_mb
doc = json.load(open(sys.argv[1]))
t = time.perf_counter()
plan = hgaplan.plan(doc, time_limit=float(sys.argv[2]), threads=int(sys.argv[3]))
wall = time.perf_counter() - t
print(json.dumps({"wall": wall, "success": plan.success, "reason": plan.reason, "goals": len(plan.intermediate_goals),
                  "rows": len(plan.configurations), "per_goal": len(plan.per_goal), "timings": plan.timings,
                  "peak_rss_mb": peak_rss_mb()}))
"""


def test_stress_scene_plans_or_fails_cleanly_within_its_limit():
    doc = json.loads(STRESS.read_text())
    assert len(doc["robot"]["links"]) == 200 and len(doc["obstacles"]) == 500
    limit = 2.0
    report = _child(STRESS_CHILD, str(STRESS), str(limit), "2")
    print(f"stress 200x500: {report}")  # shown with -s / -rP: the numbers for the README
    # Success, or a clean failure: the time limit, or an IG not reached within max_generations.
    assert report["success"] or report["reason"], report
    assert report["wall"] < limit + LIMIT_SLACK
    assert report["rows"] == report["per_goal"] + 1
    # Bounded memory: the scene, 236 IGs and a population of 100 x 200 genes need a few tens of MiB.
    assert report["peak_rss_mb"] < 512


SIGINT_CHILD = r"""
import json, signal, sys, time
import hgaplan
# A process started with SIGINT ignored (a background job of a non-interactive shell) gets no
# KeyboardInterrupt from Python unless the default handler is put back.
signal.signal(signal.SIGINT, signal.default_int_handler)
s = hgaplan.load_scenario(hgaplan.example_path("two_obstacles"))
started = False
def progress(p):
    global started
    if not started:
        started = True
        print("planning", flush=True)
try:
    # An unreachable tolerance under the paper's random seeding (moved copies could reach it).
    hgaplan.plan(s, progress=progress, goal_tolerance=1e-12, max_generations=10**7, population=400,
                 threads=int(sys.argv[1]), seed_from_start=False, shift_inherited=False, walk=False)
    print(json.dumps({"interrupted": False}))
except KeyboardInterrupt:
    print(json.dumps({"interrupted": True, "caught_at": time.time()}), flush=True)
"""


@pytest.mark.skipif(os.name != "posix", reason="POSIX signals")
@pytest.mark.parametrize("threads", [1, 2])
def test_sigint_to_a_planning_process_raises_keyboard_interrupt_promptly(threads):
    proc = subprocess.Popen(
        [sys.executable, "-c", SIGINT_CHILD, str(threads)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert proc.stdout.readline().strip() == "planning"
        time.sleep(0.2)  # well inside the GA
        assert proc.poll() is None, "the plan ended before the signal"
        sent = time.time()
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=10)
        ended = time.time()
    finally:
        proc.kill()
        proc.communicate()  # closes the pipes, also after a timeout
    assert proc.returncode == 0, err
    report = json.loads(out.strip().splitlines()[-1])
    assert report["interrupted"], "the plan ended without KeyboardInterrupt"
    latency = report["caught_at"] - sent
    print(
        f"SIGINT -> KeyboardInterrupt in {latency * 1000:.1f} ms (process gone after {(ended - sent) * 1000:.0f} ms)"
    )
    assert latency < 0.25


def _scenes():
    return [
        hgaplan.load_scenario(hgaplan.example_path(n))
        for n in ("two_obstacles", "three_link_40", "u_obstacle")
    ]


def test_concurrent_plans_from_threads_match_sequential_ones():
    scenes = _scenes()
    # Each job: a scene and options, a mix of seeds, modes and worker counts.
    # Small budgets keep this quick; equality, not success, is the point.
    jobs = [
        (
            scenes[i % 3],
            {
                "seed": 1 + i,
                "threads": 1 + i % 2,
                "mode": "conventional" if i >= 3 else "hga",
                "population": 40,
                "max_generations": 150,
            },
        )
        for i in range(6)
    ]
    alone = [hgaplan.plan(s, **o) for s, o in jobs]
    together: list = [None] * len(jobs)
    errors: list = []

    def run(i):
        try:
            together[i] = hgaplan.plan(jobs[i][0], **jobs[i][1])
        except BaseException as e:  # noqa: BLE001 - reported below
            errors.append(e)

    threads = [threading.Thread(target=run, args=(i,)) for i in range(len(jobs))]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=300)
    assert not errors, errors
    for a, b in zip(alone, together):
        assert a.success == b.success and a.reason == b.reason
        np.testing.assert_array_equal(a.configurations, b.configurations)
        assert [g["generations"] for g in a.per_goal] == [g["generations"] for g in b.per_goal]
        assert a.metrics["total_evaluations"] == b.metrics["total_evaluations"]


def test_one_planner_from_several_threads_is_serialised_and_deterministic():
    s = _scenes()[0]
    planner = hgaplan.planner(threads=2, seed=5, population=40, max_generations=150)
    expected = planner.plan(s)
    results: list = [None] * 4
    threads = [threading.Thread(target=lambda i=i: results.__setitem__(i, planner.plan(s))) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=300)
    for r in results:
        np.testing.assert_array_equal(r.configurations, expected.configurations)
