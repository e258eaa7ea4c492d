"""seed_from_start: IG_1 of a long arm seeded from the start configuration (our extension)."""

import json

import numpy as np
from reference import Reference
from scenes import random_scene

import hgaplan


def long_arm():
    # 30 links among a few obstacles: a random 30-link chain almost always crosses itself.
    return random_scene(21, 30, 6)


def test_option_round_trips_and_defaults_to_the_paper():
    s = hgaplan.load_scenario(long_arm())
    assert json.loads(s.options_json)["seed_from_start"] is False
    s = hgaplan.load_scenario(long_arm(), seed_from_start=True)
    assert json.loads(s.options_json)["seed_from_start"] is True


def test_a_long_arm_passes_its_first_goal_only_when_seeded_from_the_start():
    doc = long_arm()
    s = hgaplan.load_scenario(doc)
    tip = s.forward(s.start)[-1]
    # A goal a short way from the start's tip, still in free space.
    doc["goal"] = (tip + np.array([-0.4, 0.3])).tolist()
    options = dict(max_generations=150, time_limit=20, seed=1)
    random_start = hgaplan.plan(doc, **options)
    seeded = hgaplan.plan(doc, seed_from_start=True, **options)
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
