"""Refinement (hgaplan.refine and the planner's refine option) and the direct connections, checked
independently: every refined path re-checked with numpy kinematics and shapely at fine resolution,
never longer than its input in total joint change, the start kept, goal_configuration kept,
deterministic, a straight path left straight, bad input refused naming the row."""

from __future__ import annotations

import json

import numpy as np
import pytest
from reference import Path, forward
from test_planner import recheck

import hgaplan
from hgaplan.scenes import SUITE_CLASSES


def l1(configs) -> float:
    return float(np.abs(np.diff(np.asarray(configs), axis=0)).sum())


@pytest.mark.parametrize("name, seed", [("three_obstacles", 1), ("two_obstacles", 1), ("u_obstacle", 3),
                                        ("narrow_passage", 1)])
def test_refined_plans_are_valid_shorter_and_keep_their_ends(name, seed):
    s = hgaplan.load_scenario(hgaplan.example_path(name))
    raw = hgaplan.plan(s, seed=seed, refine=False, direct=False)
    assert raw.success
    np.testing.assert_array_equal(raw.configurations, raw.chain_configurations)
    refined = hgaplan.plan(s, seed=seed, direct=False)
    assert refined.success and refined.refinement["ran"]
    np.testing.assert_array_equal(refined.chain_configurations, raw.chain_configurations)
    assert recheck(s, refined) == (0, 0)
    np.testing.assert_array_equal(refined.configurations[0], s.start)
    tip = forward(s.base, s.links, refined.configurations[-1])[-1]
    assert np.linalg.norm(tip - s.goal) <= refined.options["goal_tolerance"]
    before, after = refined.metrics["before_refinement"], refined.metrics
    assert after["total_joint_change"] <= before["total_joint_change"] * (1 + 1e-12)
    assert before["total_joint_change"] == pytest.approx(l1(raw.configurations))
    assert after["total_joint_change"] == pytest.approx(l1(refined.configurations))
    assert after["joint_path_length"] == pytest.approx(
        float(np.linalg.norm(np.diff(refined.configurations, axis=0), axis=1).sum()))
    assert before["waypoints"] == len(raw.configurations)


def test_refine_any_path_keeps_goal_configuration_and_is_deterministic():
    s = hgaplan.load_scenario(hgaplan.example_path("three_obstacles"))
    path = hgaplan.plan(s, seed=1, refine=False, direct=False).configurations
    doc = json.loads(s.to_json())
    doc["goal_configuration"] = list(path[-1])
    with_posture = hgaplan.load_scenario(doc)
    a = hgaplan.refine(with_posture, path, seed=4)
    b = hgaplan.refine(with_posture, path, seed=4)
    np.testing.assert_array_equal(a.configurations, b.configurations)
    np.testing.assert_array_equal(a.configurations[0], path[0])
    np.testing.assert_array_equal(a.configurations[-1], path[-1])  # goal_configuration: the end stays
    assert a.after["total_joint_change"] <= a.before["total_joint_change"] * (1 + 1e-12)
    assert recheck(with_posture, Path(a.configurations)) == (0, 0)
    # A point goal lets the last posture move along the goal: never longer than keeping it.
    free = hgaplan.refine(s, path, seed=4)
    assert free.after["total_joint_change"] <= a.after["total_joint_change"] * (1 + 1e-12)
    assert recheck(s, Path(free.configurations)) == (0, 0)


def test_a_straight_path_stays_straight():
    s = hgaplan.load_scenario(hgaplan.example_path("three_obstacles"))
    q0 = s.start
    q1 = q0 + np.array([0.3, -0.2, 0.1, 0.0, 0.1, -0.1])
    assert not s.collides(q1)
    rows = np.linspace(q0, q1, 9)
    r = hgaplan.refine(s, rows, keep_end=True)
    np.testing.assert_array_equal(r.configurations, np.array([q0, q1]))
    assert r.after["total_joint_change"] == pytest.approx(l1(rows), rel=1e-12)


def test_refine_refuses_bad_paths_naming_the_row():
    s = hgaplan.load_scenario(hgaplan.example_path("three_obstacles"))
    with pytest.raises(hgaplan.ScenarioError, match=r"configurations: expected rows of 6"):
        hgaplan.refine(s, np.zeros((3, 5)))
    with pytest.raises(hgaplan.ScenarioError, match=r"configurations: expected an \(n, 6\) array"):
        hgaplan.refine(s, np.zeros(6))
    with pytest.raises(hgaplan.ScenarioError, match=r"configurations\[1\]\[2\]: not a finite number"):
        hgaplan.refine(s, np.array([s.start, [0, 0, np.nan, 0, 0, 0]]))
    jump = np.array([s.start, s.start + np.pi / 2])
    with pytest.raises(hgaplan.ScenarioError, match=r"configurations\[(0\] to \[1\]|1\]): "):
        hgaplan.refine(s, jump)
    with pytest.raises(hgaplan.ScenarioError, match="time_limit"):
        hgaplan.refine(s, np.array([s.start]), time_limit=0)
    with pytest.raises(hgaplan.ScenarioError, match="goal_tolerance"):
        hgaplan.refine(s, np.array([s.start]), goal_tolerance=-1)


def test_refinement_options_are_validated_and_reported():
    s = hgaplan.load_scenario(hgaplan.example_path("three_obstacles"))
    with pytest.raises(hgaplan.ScenarioError, match="planner.refine_time"):
        hgaplan.plan(s, refine_time=0)
    p = hgaplan.plan(s, seed=1, refine=False)
    assert not p.refinement["ran"] and p.timings["refine_seconds"] == 0
    doc = json.loads(p.to_json())
    for key in ("method", "chain_configurations", "connection_rows", "refinement"):
        assert key in doc
    assert doc["metrics"]["before_refinement"]["waypoints"] == len(doc["chain_configurations"])


def test_direct_connection_plans_in_free_space_and_gives_way_behind_a_wall():
    free = {"name": "free", "workspace": {"bounds": [-5, -5, 5, 5]}, "obstacles": [],
            "robot": {"links": [1, 1, 1, 1]}, "start": [0, 0, 0, 0], "goal": [-1.0, 2.5]}
    s = hgaplan.load_scenario(free)
    p = hgaplan.plan(s, seed=1)
    assert p.success and p.method == "direct" and len(p.chain_configurations) in (2, 3)
    assert len(p.intermediate_goals) == 0 and p.timings["global_seconds"] == 0
    assert recheck(s, p) == (0, 0)
    path = hgaplan._core._direct_connection(s, s.start, 1, 0.02, False)
    assert path is not None and recheck(s, Path(path)) == (0, 0)
    # An S-bend corridor the 20-link body must follow through both bends: no one or two straight
    # joint-space motions get there, so the chain along the route plans it.
    bend = hgaplan.load_scenario(SUITE_CLASSES["s-bend"](0))
    assert hgaplan._core._direct_connection(bend, bend.start, 1, 0.02 * min(bend.links), False) is None
    q = hgaplan.plan(bend, seed=1, time_limit=30)
    assert q.success, q.reason
    assert q.method == "chain" and len(q.intermediate_goals) > 0
    assert recheck(bend, q) == (0, 0)


@pytest.mark.parametrize("instance", [0, 3, 5])
def test_the_door_class_has_its_stated_optimum_and_the_planner_finds_it(instance):
    from hgaplan.scenes import door_optimum, door_scene

    doc = door_scene(instance)
    s = hgaplan.load_scenario(doc)
    optimum = door_optimum(instance)
    # The construction: the start and the goal posture differ in one or two joints above the
    # wall, and the straight motion between them is free (shapely, fine samples).
    start = np.asarray(doc["start"])
    posture = np.asarray(doc["goal_configuration"]) if "goal_configuration" in doc else None
    if posture is not None:
        assert l1([start, posture]) == pytest.approx(optimum, rel=1e-12)
        assert np.count_nonzero(posture - start) in (1, 2)
        assert recheck(s, Path([start, posture])) == (0, 0)
    p = hgaplan.plan(s, seed=1)
    assert p.success and recheck(s, p) == (0, 0)
    # With a goal_configuration nothing is shorter than the straight motion; a point goal may
    # be reached by another posture for less.
    assert p.metrics["total_joint_change"] <= 1.1 * optimum
    if posture is not None:
        assert p.metrics["total_joint_change"] >= optimum * (1 - 1e-12)
    # The paper's chain alone wanders (it is 3 to 16 times the optimum on this class), and
    # refinement alone brings it back.
    chain = hgaplan.plan(s, seed=1, direct=False, refine=False)
    refined = hgaplan.refine(s, chain.configurations)
    assert refined.after["total_joint_change"] <= min(1.1 * optimum, chain.metrics["total_joint_change"])
    if posture is not None:
        assert chain.metrics["total_joint_change"] > 1.1 * optimum


def test_plan_many_gives_the_plans_separate_calls_give():
    s = hgaplan.load_scenario(SUITE_CLASSES["clutter-6"](2))
    doc = json.loads(s.to_json())
    goals = [[-2.5, 1.0], [1.5, -2.5], [2.0, 2.0], list(s.goal)]
    many = hgaplan.plan_many(s, goals, seed=2)
    assert len(many) == len(goals)
    for plan, goal in zip(many, goals):
        alone = hgaplan.plan({**doc, "goal": goal}, seed=2)
        np.testing.assert_array_equal(plan.configurations, alone.configurations)
        np.testing.assert_array_equal(plan.chain_configurations, alone.chain_configurations)
        assert plan.success == alone.success and plan.reason == alone.reason
        if plan.success:
            assert recheck(hgaplan.load_scenario({**doc, "goal": goal}), plan) == (0, 0)
    # Goals side by side on both cores give the plans of one thread.
    for plan, one in zip(many, hgaplan.plan_many(s, goals, seed=2, threads=1)):
        np.testing.assert_array_equal(plan.configurations, one.configurations)
    # A reusable planner, and goals given with their postures.
    posture = many[0].configurations[-1].tolist()
    again = hgaplan.planner(seed=2).plan_many(s, [{"goal": goals[0], "goal_configuration": posture}])
    np.testing.assert_array_equal(again[0].configurations[-1], posture)
    # A bad goal is named before anything is planned.
    with pytest.raises(hgaplan.ScenarioError, match=r"goals\[1\]: goal: \[100, 100\] is outside the workspace"):
        hgaplan.plan_many(s, [goals[0], [100, 100]])
    with pytest.raises(hgaplan.ScenarioError, match=r"goals\[0\]: unknown key \"goals\""):
        hgaplan.plan_many(s, [{"goals": [0, 0]}])
    with pytest.raises(hgaplan.ScenarioError, match=r"goals\[0\]: expected a point \[x, y\], got 3"):
        hgaplan.plan_many(s, [[0, 1, 2]])


def test_a_second_start_finds_a_shorter_class_on_clutter_at_six_links():
    # clutter-6 instance 2: the chain's path refines to 20.9 rad by shortcuts alone (its class
    # goes round the far side); the refiner's tree from the start to the goal postures finds a
    # class that refines to about 12.5 (beyond the paper, RefineOptions::reroute_max_joints).
    doc = SUITE_CLASSES["clutter-6"](2)
    s = hgaplan.load_scenario(doc)
    raw = hgaplan.plan(s, seed=1, refine=False, threads=1)
    assert raw.success
    a = hgaplan.refine(s, raw.configurations, seed=1)
    assert a.after["total_joint_change"] < 15.0
    assert recheck(s, Path(a.configurations)) == (0, 0)
    np.testing.assert_array_equal(a.configurations[0], s.start)
    tip = forward(s.base, s.links, a.configurations[-1])[-1]
    assert np.linalg.norm(tip - s.goal) <= 0.02 * float(np.min(s.links))
    b = hgaplan.refine(s, raw.configurations, seed=1)
    np.testing.assert_array_equal(a.configurations, b.configurations)
