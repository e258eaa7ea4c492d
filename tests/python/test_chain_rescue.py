"""When the greedy chain of the paper gets stuck: backtracking (re-solving earlier IGs), goal
postures (chains planned back from postures on the goal), and a goal configuration the plan must
end on; every rescued plan re-checked with shapely and the same for any thread count."""

from __future__ import annotations

import json

import numpy as np
import pytest
from reference import forward, recheck

import hgaplan


def test_backtracking_lets_a_greedy_chain_out_of_a_dead_end():
    # u_obstacle at seed 7: the single greedy pass (the paper's) leaves IG 13 unreached, its best
    # chain posture has no valid motion on; re-solving the previous IG from a fresh population
    # finds one that has (three backtracking steps, measured). Without body guidance: with it the
    # single pass gets through (it is the greedy tip-only chain that needs this). Without goal
    # postures, which would rescue the single pass by planning back from the goal.
    s = hgaplan.load_scenario(hgaplan.example_path("u_obstacle"), body_guidance=False, goal_postures=0,
                              direct=False, refine=False)
    single = hgaplan.plan(s, seed=7, backtracks=0)
    assert not single.success and single.metrics["backtracks"] == 0
    plan = hgaplan.plan(s, seed=7)
    assert plan.success, plan.reason
    assert 1 <= plan.metrics["backtracks"] <= plan.options["backtracks"]
    # Undone attempts still count: the work is all in per_goal and the totals.
    assert plan.metrics["total_generations"] == sum(g["generations"] for g in plan.per_goal)
    assert plan.metrics["total_generations"] > single.metrics["total_generations"]
    assert len(plan.configurations) == len(plan.intermediate_goals) + 1
    assert recheck(s, plan) == (0, 0)
    # Deterministic for any thread count, backtracking included.
    np.testing.assert_array_equal(plan.configurations, hgaplan.plan(s, seed=7, threads=2).configurations)


def test_a_backtracking_cascade_that_runs_out_puts_the_chain_back():
    # u_obstacle at seed 7 needs three steps (above); with a budget of one or two the cascade
    # runs out, and the plan is the single pass's, configuration for configuration, with the
    # cascade's work counted on top. Without body guidance or goal postures, as above.
    s = hgaplan.load_scenario(hgaplan.example_path("u_obstacle"), body_guidance=False, goal_postures=0,
                              direct=False, refine=False)
    single = hgaplan.plan(s, seed=7, backtracks=0)
    for budget in (1, 2):
        plan = hgaplan.plan(s, seed=7, backtracks=budget)
        assert plan.metrics["backtracks"] == budget
        assert not plan.success and plan.reason == single.reason
        np.testing.assert_array_equal(plan.configurations, single.configurations)
        assert plan.metrics["total_generations"] == sum(g["generations"] for g in plan.per_goal)
        assert plan.metrics["total_generations"] > single.metrics["total_generations"]


def test_the_backtracking_budget_is_validated():
    s = hgaplan.load_scenario(hgaplan.example_path("narrow_passage"))
    with pytest.raises(hgaplan.ScenarioError, match="planner.backtracks"):
        hgaplan.plan(s, backtracks=-1)


def test_goal_postures_rescue_a_greedy_chain_and_the_plan_rechecks():
    # u_obstacle at seed 7, tip-only and without backtracking: the greedy chain stops at IG 13.
    # With goal postures (the default) chains planned back from postures on the goal meet it by
    # one certified motion; the plan's IGs are then those of its rows, and it re-checks with
    # shapely. Deterministic for any thread count.
    s = hgaplan.load_scenario(hgaplan.example_path("u_obstacle"), body_guidance=False, backtracks=0,
                              direct=False, refine=False)
    single = hgaplan.plan(s, seed=7, goal_postures=0)
    assert single.status == hgaplan.PlanStatus.goals_not_reached
    plan = hgaplan.plan(s, seed=7)
    assert plan.success, plan.reason
    assert len(plan.configurations) == len(plan.intermediate_goals) + 1
    np.testing.assert_allclose(plan.intermediate_goals[-1], s.goal)
    tips = np.array([forward(s.base, s.links, q)[-1] for q in plan.configurations[1:]])
    assert np.all(np.linalg.norm(tips - plan.intermediate_goals, axis=1) <= plan.options["goal_tolerance"] + 1e-12)
    assert recheck(s, plan) == (0, 0)
    np.testing.assert_array_equal(plan.configurations, hgaplan.plan(s, seed=7, threads=2).configurations)


def test_a_goal_configuration_is_where_the_plan_ends():
    # The conventional GA's final posture, far from the hga's in some joint: the hga's plan must
    # now end on it exactly, every motion certified (shapely re-check).
    s = hgaplan.load_scenario(hgaplan.example_path("three_obstacles"))
    assert s.goal_configuration is None
    free = hgaplan.plan(s, seed=3)
    posture = hgaplan.plan(s, seed=5, mode="conventional").configurations[-1]
    # (the chain's end: refinement's second start may end the refined path near it already)
    assert np.abs(posture - free.chain_configurations[-1]).max() > 1.0
    doc = json.loads(s.to_json())
    doc["goal_configuration"] = posture.tolist()
    s2 = hgaplan.load_scenario(doc)
    np.testing.assert_array_equal(s2.goal_configuration, posture)
    assert json.loads(s2.to_json())["goal_configuration"] == posture.tolist()
    plan = hgaplan.plan(s2, seed=3)
    assert plan.success, plan.reason
    np.testing.assert_array_equal(plan.configurations[-1], posture)
    assert recheck(s2, plan) == (0, 0)
    # Also in conventional mode and with goal_postures 0: the posture is part of the problem.
    assert np.array_equal(hgaplan.plan(s2, seed=3, goal_postures=0).configurations[-1], posture)


@pytest.mark.parametrize("value, message", [
    ([0.0] * 5, "goal_configuration: has 5 joint angles, the robot has 6"),
    ([0.0] * 6, "goal_configuration: its end effector is at"),
    ([0.0, 0.0, 0.0, 0.0, 0.0, float("nan")], r"goal_configuration\[5\]"),
])
def test_a_bad_goal_configuration_is_named(value, message):
    doc = json.loads(hgaplan.load_scenario(hgaplan.example_path("three_obstacles")).to_json())
    doc["goal_configuration"] = value
    with pytest.raises(hgaplan.ScenarioError, match=message):
        hgaplan.load_scenario(doc)
