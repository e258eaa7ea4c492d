"""End to end: hgaplan.plan on the examples, every configuration and every motion re-checked
independently (numpy forward kinematics and shapely, at fine resolution); determinism; the
progress callback, the GIL, Ctrl-C; the CLI's document and exit codes; plots and the GIF."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import threading
import time

import numpy as np
import pytest
from reference import Reference, forward, invalid_rows, motion_samples, recheck

import hgaplan

# (example, seed): each plans successfully with hga at that seed. The GA is stochastic: at some
# seeds an IG is not reached within max_generations (a clean failure, tested separately).
EXAMPLES = [("three_obstacles", 1), ("two_obstacles", 1), ("three_link_40", 2), ("u_obstacle", 3),
            ("narrow_passage", 1)]


@pytest.mark.parametrize("name, seed", EXAMPLES)
def test_examples_plan_and_pass_an_independent_recheck(name, seed):
    s = hgaplan.load_scenario(hgaplan.example_path(name))
    plan = hgaplan.plan(s, seed=seed)
    assert plan.success, plan.reason
    assert plan.reason == ""
    # The chain as planned: one row per IG reached, then the rows of a direct connection if one
    # ended it; the path to follow (refined) starts at the start and ends on the goal.
    n = len(plan.intermediate_goals)
    chain = plan.chain_configurations
    assert chain.shape == (n + 1 + plan.connection_rows, s.dof)
    # Found by the walk of the tip's route or by the chain, either ended by a direct connection or not.
    way = "walk" if plan.method.startswith("walk") else "chain"
    assert plan.method == ("direct" if n == 0 else way + ("+direct" if plan.connection_rows else ""))
    np.testing.assert_array_equal(plan.configurations[0], s.start)
    np.testing.assert_array_equal(chain[0], s.start)
    assert len(plan.per_goal) == n and all(g["reached"] for g in plan.per_goal)
    tolerance = plan.options["goal_tolerance"]
    assert tolerance == pytest.approx(0.02 * float(np.min(s.links)))
    for q, ig in zip(chain[1:], plan.intermediate_goals):
        assert np.linalg.norm(forward(s.base, s.links, q)[-1] - ig) <= tolerance + 1e-12
    if plan.connection_rows == 0:
        np.testing.assert_allclose(plan.intermediate_goals[-1], s.goal, atol=1e-9)
    for path in (chain, plan.configurations):
        assert np.linalg.norm(forward(s.base, s.links, path[-1])[-1] - s.goal) <= tolerance + 1e-12
    assert recheck(s, plan) == (0, 0)
    assert recheck(s, Rows(chain)) == (0, 0)
    m = plan.metrics
    assert m["invalid_configurations"] == 0 and m["invalid_motions"] == 0
    assert m["min_clearance"] > 0
    assert len(m["link_variation"]) == s.dof
    # The paper's average link variation, recomputed from the configurations.
    headings = np.cumsum(plan.configurations, axis=1)
    np.testing.assert_allclose(m["link_variation"], np.abs(np.diff(headings, axis=0)).mean(axis=0), rtol=1e-12)
    assert m["max_joint_change"] == pytest.approx(np.abs(np.diff(plan.configurations, axis=0)).max())
    assert m["total_joint_change"] <= m["before_refinement"]["total_joint_change"] * (1 + 1e-12)


class Rows:
    """Rows of configurations as recheck() takes a plan."""

    def __init__(self, configurations):
        self.configurations = np.asarray(configurations)


def test_the_recheck_catches_a_bad_motion():
    # The reference must be able to fail: a straight motion through an obstacle.
    s = hgaplan.load_scenario(hgaplan.example_path("two_obstacles"))
    ref = Reference(s)
    rng = np.random.default_rng(3)
    found = 0
    for _ in range(200):
        a = np.clip(s.start + rng.normal(0, 1.0, s.dof), s.joint_limits[:, 0], s.joint_limits[:, 1])
        b = np.clip(s.start + rng.normal(0, 1.0, s.dof), s.joint_limits[:, 0], s.joint_limits[:, 1])
        if ref.collides(a) or ref.collides(b):
            continue
        if invalid_rows(ref, s, motion_samples(s, a, b, 0.01)).any():
            found += 1
    assert found > 0


def test_threads_do_not_change_the_result_and_seeds_do():
    s = hgaplan.load_scenario(hgaplan.example_path("three_obstacles"))
    one = hgaplan.plan(s, threads=1)
    two = hgaplan.plan(s, threads=2)
    again = hgaplan.plan(s, threads=1)
    np.testing.assert_array_equal(one.configurations, two.configurations)
    np.testing.assert_array_equal(one.configurations, again.configurations)
    assert [g["generations"] for g in one.per_goal] == [g["generations"] for g in two.per_goal]
    # The hga reaches every IG of this scene with the first tier of its initial population (the
    # kept posture moved onto the IG: no random draw), so seeds show in the conventional GA.
    first = hgaplan.plan(s, mode="conventional")
    other = hgaplan.plan(s, mode="conventional", seed=12345)
    assert not np.array_equal(first.configurations, other.configurations) or len(first.configurations) != len(
        other.configurations)
    assert other.options["seed"] == 12345


@pytest.mark.parametrize("name", ["three_link_40", "u_obstacle"])
def test_any_outcome_is_reported_truthfully(name):
    # Default seeds, where an IG may be missed: the counts and the reason must still be right.
    s = hgaplan.load_scenario(hgaplan.example_path(name))
    plan = hgaplan.plan(s)
    m = plan.metrics
    assert recheck(s, plan) == (m["invalid_configurations"], m["invalid_motions"])
    reached = sum(g["reached"] for g in plan.per_goal)
    assert m["goals_reached"] == reached
    assert plan.success == (reached == len(plan.intermediate_goals) and m["invalid_configurations"] == 0
                            and m["invalid_motions"] == 0)
    assert (plan.reason == "") == plan.success


def test_conventional_mode_and_options_by_keyword():
    s = hgaplan.load_scenario(hgaplan.example_path("three_link_40"))
    plan = hgaplan.plan(s, mode="conventional", population=80, goal_tolerance=None)
    assert plan.options["mode"] == "conventional"
    assert plan.options["population"] == 80
    # Success or not, the reported counts agree with the independent re-check.
    m = plan.metrics
    assert recheck(s, plan) == (m["invalid_configurations"], m["invalid_motions"])
    assert plan.success == (m["goals_reached"] == len(plan.intermediate_goals) and m["invalid_motions"] == 0
                            and m["invalid_configurations"] == 0)


def test_bad_options_raise_scenario_error_naming_the_field():
    s = hgaplan.load_scenario(hgaplan.example_path("three_link_40"))
    with pytest.raises(hgaplan.ScenarioError, match="planner.population"):
        hgaplan.plan(s, population=1)
    with pytest.raises(ValueError, match="planner.frobnicate|frobnicate"):
        hgaplan.plan(s, frobnicate=3)
    # Values JSON cannot hold are named too (NaN used to read as "malformed JSON").
    for key, value in [("time_limit", float("nan")), ("mutation_step", float("inf")), ("population", {1, 2})]:
        with pytest.raises(hgaplan.ScenarioError, match=f"planner.{key}"):
            hgaplan.plan(s, **{key: value})
        with pytest.raises(hgaplan.ScenarioError, match=f"planner.{key}"):
            hgaplan.planner(**{key: value})


def test_progress_is_called_on_the_calling_thread_and_may_stop_the_plan():
    s = hgaplan.load_scenario(hgaplan.example_path("three_link_40"))
    caller = threading.get_ident()
    events = []

    def progress(event):
        assert threading.get_ident() == caller
        events.append(event)

    # The chain alone (no direct connection that ends it early): one goal_finished per IG.
    plan = hgaplan.plan(s, progress=progress, seed=2, direct=False)
    assert plan.success
    kinds = [e["event"] for e in events]
    assert kinds[0] == "global_done" and kinds[-1] == "verified"
    assert kinds.count("goal_finished") == len(plan.intermediate_goals)
    assert events[0]["goal_count"] == len(plan.intermediate_goals)

    class Stop(Exception):
        pass

    def stop(event):
        if event["event"] == "goal_finished" and event["goal_index"] == 2:
            raise Stop()

    with pytest.raises(Stop):
        hgaplan.plan(s, progress=stop, direct=False)


def test_the_gil_is_released_while_planning():
    s = hgaplan.load_scenario(hgaplan.example_path("two_obstacles"))
    ticks = []
    done = threading.Event()

    def ticker():
        while not done.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.002)

    t = threading.Thread(target=ticker)
    t.start()
    start = time.perf_counter()
    plan = hgaplan.plan(s)
    elapsed = time.perf_counter() - start
    done.set()
    t.join()
    assert plan.success
    # Without a released GIL the ticker could not run while C++ plans.
    assert len(ticks) > 0.2 * elapsed / 0.002


def test_plans_in_two_threads_match_plans_one_at_a_time():
    a = hgaplan.load_scenario(hgaplan.example_path("three_link_40"))
    b = hgaplan.load_scenario(hgaplan.example_path("u_obstacle"))
    alone = [hgaplan.plan(a), hgaplan.plan(b)]  # success or not, the same answer
    results = [None, None]

    def run(i, s):
        results[i] = hgaplan.plan(s)

    threads = [threading.Thread(target=run, args=(0, a)), threading.Thread(target=run, args=(1, b))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for x, y in zip(alone, results):
        np.testing.assert_array_equal(x.configurations, y.configurations)
    # One Planner shared by two threads: calls are serialised and give the same answers.
    planner = hgaplan.planner(threads=2)
    shared = [None, None]
    threads = [threading.Thread(target=lambda i=i, s=s: shared.__setitem__(i, planner.plan(s)))
               for i, s in enumerate((a, a))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    np.testing.assert_array_equal(shared[0].configurations, shared[1].configurations)


@pytest.mark.skipif(os.name != "posix", reason="SIGINT to self")
def test_ctrl_c_stops_a_long_plan_promptly():
    s = hgaplan.load_scenario(hgaplan.example_path("two_obstacles"))
    # An unreachable tolerance (under the paper's random seeding: moved copies could reach it) and
    # many generations: this plan would run for minutes.
    timer = threading.Timer(0.3, os.kill, args=(os.getpid(), signal.SIGINT))
    # pytest started with SIGINT ignored (a background job) would never raise KeyboardInterrupt.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    start = time.perf_counter()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            hgaplan.plan(s, goal_tolerance=1e-12, max_generations=10**7, population=400, seed_from_start=False,
                         shift_inherited=False, walk=False)
    finally:
        elapsed = time.perf_counter() - start
        timer.cancel()
        signal.signal(signal.SIGINT, previous)
    assert elapsed < 0.3 + 0.7


def test_time_limit_ends_the_plan_with_a_partial_result():
    s = hgaplan.load_scenario(hgaplan.example_path("two_obstacles"))
    plan = hgaplan.plan(s, time_limit=0.05, goal_tolerance=1e-12, seed_from_start=False, shift_inherited=False,
                        walk=False)  # the walk's fits would reach even 1e-12: the GA is what is limited
    assert not plan.success
    assert "time limit" in plan.reason
    assert len(plan.configurations) == len(plan.per_goal) + 1


def _hga_plan():
    exe = shutil.which("hga_plan")
    if exe is None:
        pytest.skip("hga_plan is not on PATH")
    return exe


def _without_timings(doc):
    doc = dict(doc)
    doc.pop("timings")
    for g in doc["per_goal"]:
        g.pop("seconds")
    doc["metrics"].pop("evaluations_per_second")
    return doc


def test_to_json_is_the_document_the_cli_writes(tmp_path):
    exe = _hga_plan()
    path = hgaplan.example_path("three_link_40")
    plan = hgaplan.plan(path, seed=4)
    out = tmp_path / "result.json"
    r = subprocess.run([exe, "plan", str(path), "--seed", "4", "-q", "-o", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "plan: success" in r.stdout
    cli = json.loads(out.read_text())
    ours = json.loads(plan.to_json())
    assert list(ours) == ["success", "status", "reason", "method", "configurations", "chain_configurations",
                          "connection_rows", "intermediate_goals", "route", "free_links", "per_goal", "metrics",
                          "refinement", "timings", "options"]
    assert list(cli) == list(ours)
    assert _without_timings(cli) == _without_timings(ours)


def test_cli_exit_codes(tmp_path):
    exe = _hga_plan()
    good = hgaplan.example_path("three_link_40")
    assert subprocess.run([exe, "plan", str(good), "-q", "--seed", "2"], capture_output=True).returncode == 0
    walled = tmp_path / "walled.json"
    walled.write_text(json.dumps({
        "name": "walled-off", "workspace": {"bounds": [-5, -1, 5, 5]},
        "obstacles": [{"name": "wall", "vertices": [[-5, 2.0], [5, 2.0], [5, 2.3], [-5, 2.3]]}],
        "robot": {"base": [0, 0], "links": [0.6] * 6}, "start": [0] * 6, "goal": [0.0, 3.0]}))
    out = tmp_path / "failed.json"
    r = subprocess.run([exe, "plan", str(walled), "-q", "-o", str(out)], capture_output=True, text=True)
    assert r.returncode == 1
    doc = json.loads(out.read_text())
    assert doc["success"] is False and doc["reason"].startswith("no route")
    r = subprocess.run([exe, "plan", str(good), "--population", "1"], capture_output=True, text=True)
    assert r.returncode == 2
    assert "planner.population" in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert subprocess.run([exe, "plan", str(tmp_path / "missing.json")], capture_output=True).returncode == 2


def test_trajectory_picture_and_gif(tmp_path):
    pytest.importorskip("matplotlib")
    from PIL import Image

    from hgaplan import plotting

    s = hgaplan.load_scenario(hgaplan.example_path("three_link_40"))
    plan = hgaplan.plan(s)
    png = tmp_path / "plan.png"
    plotting.save_plan_figure(s, plan, png)
    assert png.stat().st_size > 10_000
    frames = plotting.interpolate_plan(plan, 3)
    assert frames.shape == (3 * (len(plan.configurations) - 1) + 1, s.dof)
    np.testing.assert_array_equal(frames[0], plan.configurations[0])
    np.testing.assert_array_equal(frames[-1], plan.configurations[-1])
    gif = tmp_path / "plan.gif"
    small = {k: (getattr(plan, k)) for k in ("configurations", "route", "intermediate_goals")}
    small["configurations"] = plan.chain_configurations[:6]
    n = plotting.save_plan_animation(s, small, gif, frames_per_motion=2, dpi=40)
    assert n == 2 * 5 + 1
    with Image.open(gif) as im:
        assert im.format == "GIF"
        assert im.n_frames == n
    # A result document works as well as a Plan.
    fig = plotting.plan_figure(s, json.loads(plan.to_json()))
    assert fig.axes


def test_repr_tells_the_outcome_the_igs_and_the_time():
    s = hgaplan.load_scenario(hgaplan.example_path("three_link_40"))
    plan = hgaplan.plan(s, seed=2)
    n = len(plan.intermediate_goals)
    text = repr(plan)
    assert text.startswith(f"Plan(success=True, {n} of {n} IGs reached, {len(plan.configurations)} configurations, ")
    seconds = float(text.rsplit(", ", 1)[1].removesuffix(" s)"))
    assert seconds == pytest.approx(plan.timings["total_seconds"], rel=5e-3)
    failed = hgaplan.plan(s, time_limit=1e-9)
    assert repr(failed).startswith(f"Plan(success=False, reason={failed.reason!r}, "
                                   f"0 of {len(failed.intermediate_goals)} IGs reached, 1 configuration, ")


def test_the_picture_has_a_legend_and_the_animation_titles_name_the_ig():
    pytest.importorskip("matplotlib")
    from hgaplan import plotting

    # The chain as planned, whose rows are on the IGs (a refined path's titles count motions).
    s = hgaplan.load_scenario(hgaplan.example_path("three_link_40"), direct=False, refine=False)
    plan = hgaplan.plan(s, seed=2)
    n = len(plan.intermediate_goals)
    fig = plotting.plan_figure(s, plan)
    ax = fig.axes[0]
    legend = fig.legends[0] if fig.legends else ax.get_legend()
    labels = [t.get_text() for t in legend.get_texts()]
    assert labels[:2] == ["start pose", "final pose"]
    assert {"end-effector trace", "route", f"intermediate goals ({n})", "goal"} <= set(labels)
    ms = f"{plan.timings['total_seconds'] * 1000:.3g} ms"
    assert ax.get_title() == f"three_link_40: success, {n} of {n} IGs reached, {n + 1} configurations, {ms}"
    titles = plotting.animation_titles(s, plan, frames_per_motion=2)
    assert len(titles) == 2 * n + 1
    assert titles[0] == f"three_link_40: start pose, moving to IG 1 of {n}, planned in {ms}"
    assert titles[2 * 3 + 1].startswith(f"three_link_40: moving to IG 4 of {n},")  # on the motion from q3 to q4
    assert titles[-1].startswith(f"three_link_40: final pose, {n} of {n} IGs,")


def test_measure_trajectory_is_the_planners_own_recheck():
    # One C++ function measures hga's plans (Plan.metrics) and, through this binding, any
    # trajectory the benchmarks hand it (OMPL's paths): the same numbers for the same rows.
    s = hgaplan.load_scenario(hgaplan.example_path("three_obstacles"))
    plan = hgaplan.plan(s, seed=2)
    m = hgaplan._core.measure_trajectory(s, plan.configurations)
    for key in ("total_joint_change", "max_joint_change", "average_variation", "end_effector_path_length",
                "min_clearance", "invalid_configurations", "invalid_motions"):
        assert m[key] == plan.metrics[key], key
    np.testing.assert_array_equal(m["link_variation"], plan.metrics["link_variation"])
    assert m["waypoints"] == len(plan.configurations)
    # A jump through an obstacle is an invalid motion; rows of the wrong width are an error.
    jump = np.array([plan.configurations[0], plan.configurations[0] + np.pi / 2])
    assert hgaplan._core.measure_trajectory(s, jump)["invalid_motions"] + \
        hgaplan._core.measure_trajectory(s, jump)["invalid_configurations"] >= 1
    with pytest.raises(hgaplan.ScenarioError, match="configurations"):
        hgaplan._core.measure_trajectory(s, plan.configurations[:, :3])


def test_plan_status_names_how_a_plan_ended():
    s = hgaplan.load_scenario(hgaplan.example_path("three_obstacles"))
    plan = hgaplan.plan(s, seed=1)
    assert plan.status == hgaplan.PlanStatus.success and plan.success
    assert json.loads(plan.to_json())["status"] == "success"
    limited = hgaplan.plan(s, seed=1, time_limit=1e-6)
    assert limited.status == hgaplan.PlanStatus.time_limit and not limited.success
    assert json.loads(limited.to_json())["status"] == "time_limit"
