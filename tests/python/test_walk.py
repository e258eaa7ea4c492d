"""The route walk (hgaplan/connect/walk.hpp, PlannerOptions::walk, off by default) in whole plans: where it plans,
every row is on its IG and the plan passes shapely's re-check, the same for 1 and 2 threads and
without a GA; where it gives up, the chain plans from the start; off, the chain plans."""

from __future__ import annotations

import numpy as np
import pytest
from reference import forward, recheck

import hgaplan
from hgaplan.scenes import SUITE_CLASSES


def _gap(instance):
    return hgaplan.load_scenario(SUITE_CLASSES["gap"](instance))


@pytest.mark.parametrize("instance", [5, 9])
def test_the_walk_plans_through_a_gap_and_passes_shapely(instance):
    # A wall with a gap between the arm and its goal: the first direct try fails, the tip's route
    # through the gap is walked with the body fitted along it.
    s = _gap(instance)
    plan = hgaplan.plan(s, seed=1, threads=1, walk=True)
    assert plan.success, plan.reason
    assert plan.method.startswith("walk"), plan.method
    assert plan.metrics["total_evaluations"] == 0
    assert all(g["generations"] == 0 and g["reached"] for g in plan.per_goal)
    chain = np.asarray(plan.chain_configurations)
    assert len(chain) == len(plan.per_goal) + 1 + plan.connection_rows
    tolerance = plan.options["goal_tolerance"]
    for q, ig in zip(chain[1:], plan.intermediate_goals):
        assert np.linalg.norm(forward(s.base, s.links, q)[-1] - ig) <= tolerance + 1e-12
    assert recheck(s, plan) == (0, 0)
    two = hgaplan.plan(s, seed=1, threads=2, walk=True)
    np.testing.assert_array_equal(two.configurations, plan.configurations)


def test_off_the_chain_plans_the_same_scene():
    s = _gap(5)
    plan = hgaplan.plan(s, seed=1, threads=1)  # off by default
    assert plan.success, plan.reason
    assert plan.method.startswith("chain")
    assert plan.metrics["total_evaluations"] > 0
    assert recheck(s, plan) == (0, 0)


def test_where_the_walk_gives_up_the_chain_plans_from_the_start():
    # The horn: the tip's route runs into a narrowing channel where no posture fitted along it or
    # near the last one is reached by a free motion; the body-guided chain plans instead.
    s = hgaplan.load_scenario(SUITE_CLASSES["horn"](0))
    plan = hgaplan.plan(s, seed=1, threads=1, walk=True)
    assert plan.success, plan.reason
    assert plan.method.startswith("chain"), plan.method
    assert recheck(s, plan) == (0, 0)
    # The walk's rows are dropped: the chain starts at the start, its rows on the body's IGs.
    off = hgaplan.plan(s, seed=1, threads=1, walk=False)
    np.testing.assert_array_equal(off.intermediate_goals, plan.intermediate_goals)


def test_the_conventional_ga_never_walks():
    s = _gap(5)
    plan = hgaplan.plan(s, seed=1, threads=1, mode="conventional", walk=True)
    assert not plan.method.startswith("walk")
