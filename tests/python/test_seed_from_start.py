"""seed_from_start and shift_inherited: the hga's seeding beyond the paper's Step 0 (our extensions,
both on by default; both false is the paper's random IG_1 and plain inherited copies)."""

import json

import numpy as np
import pytest
from reference import Reference
from scenes import random_scene

import hgaplan


def long_arm():
    # 30 links among a few obstacles: a random 30-link chain almost always crosses itself.
    return random_scene(21, 30, 6)


@pytest.mark.parametrize("option", ["seed_from_start", "shift_inherited"])
def test_option_round_trips_and_defaults_on(option):
    s = hgaplan.load_scenario(long_arm())
    assert json.loads(s.options_json)[option] is True
    s = hgaplan.load_scenario(long_arm(), **{option: False})
    assert json.loads(s.options_json)[option] is False
    with pytest.raises(hgaplan.ScenarioError, match=f"planner.{option}"):
        hgaplan.load_scenario(long_arm(), **{option: 1})


def test_a_long_arm_passes_its_first_goal_only_when_seeded_from_the_start():
    doc = long_arm()
    s = hgaplan.load_scenario(doc)
    tip = s.forward(s.start)[-1]
    # A goal a short way from the start's tip, still in free space.
    doc["goal"] = (tip + np.array([-0.4, 0.3])).tolist()
    # Body guidance off: its fitted seeds start from the start configuration too; goal postures
    # off: they would reach IG 1 from the goal side; direct connections off: one straight motion
    # would reach the goal at once.
    options = dict(max_generations=150, time_limit=20, seed=1, body_guidance=False, goal_postures=0, direct=False)
    random_start = hgaplan.plan(doc, seed_from_start=False, **options)
    seeded = hgaplan.plan(doc, **options)
    assert not random_start.per_goal[0]["reached"]
    assert seeded.per_goal[0]["reached"]
    assert seeded.success, seeded.reason
    ref = Reference(hgaplan.load_scenario(doc))
    assert not any(ref.collides(q) for q in seeded.configurations)


def test_seeding_is_deterministic_across_threads():
    doc = long_arm()
    s = hgaplan.load_scenario(doc)
    doc["goal"] = (s.forward(s.start)[-1] + np.array([-0.4, 0.3])).tolist()
    a = hgaplan.plan(doc, seed_from_start=True, max_generations=100, threads=1)
    b = hgaplan.plan(doc, seed_from_start=True, max_generations=100, threads=2)
    np.testing.assert_array_equal(a.configurations, b.configurations)


def test_shifted_copies_cut_the_generations_per_goal():
    # The 40-IG three-link example: the paper's plain inherited copies sit one IG spacing from
    # the next goal and need about 9 generations per IG (measured); copies moved by damped least
    # squares start on it and need well under one. Without body guidance, whose fitted seeds
    # start on the IG too; without the walk, which reaches the IGs without a GA.
    s = hgaplan.load_scenario(hgaplan.example_path("three_link_40"), body_guidance=False, walk=False)
    def generations(**options):
        plans = [hgaplan.plan(s, seed=seed, **options) for seed in (1, 2, 3)]
        assert all(p.success for p in plans), [p.reason for p in plans]
        return np.mean([g["generations"] for p in plans for g in p.per_goal])
    plain = generations(shift_inherited=False)
    shifted = generations()
    assert shifted < 0.25 * plain, (shifted, plain)
    # The moved copies are scored like any chromosome: every motion was re-checked valid.
    plan = hgaplan.plan(s, seed=1)
    assert plan.metrics["invalid_motions"] == 0 and plan.metrics["invalid_configurations"] == 0


def test_approach_rate_moves_offspring_onto_the_goal_in_both_modes():
    # Conventional three_obstacles: a random population per IG needs about 40 generations per IG
    # with the paper's operators (measured, 7 seeds); offspring moved onto the IG need a few.
    s = hgaplan.load_scenario(hgaplan.example_path("three_obstacles"))
    def generations(**options):
        plans = [hgaplan.plan(s, mode="conventional", backtracks=0, seed=seed, **options) for seed in (1, 2)]
        return np.mean([g["generations"] for p in plans for g in p.per_goal])
    assert generations(approach_rate=0.3) < 0.25 * generations()
    one = hgaplan.plan(s, approach_rate=0.2, mode="conventional", threads=1)
    two = hgaplan.plan(s, approach_rate=0.2, mode="conventional", threads=2)
    np.testing.assert_array_equal(one.configurations, two.configurations)
    assert one.options["approach_rate"] == 0.2
    with pytest.raises(hgaplan.ScenarioError, match="planner.approach_rate"):
        hgaplan.plan(s, approach_rate=1.5)
