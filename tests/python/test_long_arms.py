"""The long-arm classes (hgaplan.scenes.long_arms): feasible by construction, and planned."""

import json

import numpy as np
import pytest
from reference import Path, recheck

import hgaplan
from hgaplan._core import check_motion
from hgaplan.scenes import LONG_ARM_CLASSES, long_arm_witness, long_corridor_scene, long_posts_scene


def _certified(scenario, path) -> bool:
    return all(check_motion(scenario, a, b, max_queries=2_000_000)["status"] == "free" for a, b in zip(path[:-1], path[1:]))


@pytest.mark.parametrize("kind, make, links", [("posts", long_posts_scene, 60), ("corridor", long_corridor_scene, 40)])
def test_a_long_arm_scene_has_its_witness_and_is_planned(kind, make, links):
    # The classes' generators at fewer links (shapely's check of a 200-link swing takes a minute).
    doc = make(0, links)
    s = hgaplan.load_scenario(doc)
    assert s.dof == links
    witness = long_arm_witness(kind, 0, links)
    np.testing.assert_allclose(witness[0], s.start)
    assert np.linalg.norm(s.forward(witness[-1])[-1] - s.goal) < 1e-9
    # The construction's certificate, and shapely's sampled check of the witness.
    assert _certified(s, witness)
    assert recheck(s, Path(witness), resolution=0.2 * float(s.links[0])) == (0, 0)
    plans = [hgaplan.plan(doc, seed=1, time_limit=30, threads=t) for t in (1, 2)]
    assert plans[0].success, plans[0].reason
    np.testing.assert_array_equal(plans[0].configurations, plans[1].configurations)
    assert recheck(s, plans[0], resolution=0.2 * float(s.links[0])) == (0, 0)


def test_the_classes_and_the_size_limit():
    assert set(LONG_ARM_CLASSES) == {"posts-200", "posts-500", "posts-1500", "corridor-200"}
    doc = long_posts_scene(0, 200)
    # 2000 links load (the limit), 2001 do not; the scene is made for the limit's arm as well.
    big = {**doc, "obstacles": [], "robot": {**doc["robot"], "links": [10.0 / 2000] * 2000}, "start": [0.0] * 2000}
    big["goal"] = [9.0, 0.0]
    assert hgaplan.load_scenario(json.dumps(big)).dof == 2000
    too_big = {**big, "robot": {**big["robot"], "links": [10.0 / 2001] * 2001}, "start": [0.0] * 2001}
    with pytest.raises(hgaplan.ScenarioError, match=r"robot.links: has 2001 entries, at most 2000"):
        hgaplan.load_scenario(json.dumps(too_big))
    with pytest.raises(ValueError, match="unknown long-arm kind"):
        long_arm_witness("spiral", 0, 200)


def test_a_long_arms_swing_is_one_direct_connection():
    # posts-1200-0: the witness's two swings are one straight motion too; the direct connection's
    # budgets grow with the arm, so it finds one, where the chain would need about 4000 IGs.
    doc = long_posts_scene(0, 1200)
    s = hgaplan.load_scenario(doc)
    plan = hgaplan.plan(doc, seed=1, threads=1, time_limit=30)
    assert plan.success and plan.method == "direct", plan.reason
    Q = plan.configurations
    assert len(Q) <= 3
    # Shapely's check of the configurations (a sampled check of a 1200-link swing would take
    # minutes), the certified check of the motions with a budget far above the planner's.
    assert recheck(s, Path(Q[[0, -1]]), resolution=1.0)[0] == 0
    assert _certified(s, Q)


def test_a_crumpled_arm_straightens_along_its_corridor_in_certified_pieces():
    # corridor-200-7: the chain stalled by IG 8 (its first answers pressed the body onto a wall);
    # the goal posture with the wave's angles scaled down (the straightening swing) is one
    # straight motion, which the check certifies in pieces where the whole motion needs 30 times
    # the one motion's budget. The same plan for 1 and 2 threads, every piece certified.
    doc = long_corridor_scene(7, 200)
    s = hgaplan.load_scenario(doc)
    plans = [hgaplan.plan(doc, seed=1, time_limit=10, threads=t) for t in (1, 2)]
    plan = plans[0]
    assert plan.success and plan.method == "direct", plan.reason
    np.testing.assert_array_equal(plans[0].configurations, plans[1].configurations)
    Q = plan.configurations
    assert 3 <= len(Q) <= 65
    # The pieces lie on one line in joint space, in order.
    d = Q[-1] - Q[0]
    t = (Q - Q[0]) @ d / (d @ d)
    np.testing.assert_allclose(Q, Q[0] + np.outer(t, d), atol=1e-9)
    assert np.all(np.diff(t) > 0)
    assert all(check_motion(s, a, b, max_queries=20 * 200)["status"] == "free" for a, b in zip(Q[:-1], Q[1:]))
    assert recheck(s, Path(Q), resolution=1.0)[0] == 0


@pytest.mark.parametrize("make, instance, links", [(long_posts_scene, 7, 200), (long_posts_scene, 2, 500),
                                                    (long_corridor_scene, 0, 200)])
def test_a_long_arms_plan_is_the_same_on_one_thread_and_two(make, instance, links):
    # Issue 22, both cores: the direct connection's goal postures and pieces and the re-check's
    # pieces run on the threads; the plan, its metrics and its document are those of one thread.
    # posts-200-7 and posts-500-2: one straight motion whose four quarters are certified whole
    # (one row, re-checked in the same quarters); corridor-200-0: the quarters split again.
    doc = make(instance, links)
    s = hgaplan.load_scenario(doc)
    plans = [hgaplan.plan(doc, seed=1, time_limit=30, threads=t) for t in (1, 2)]
    assert plans[0].success and plans[0].method == "direct", plans[0].reason
    np.testing.assert_array_equal(plans[0].configurations, plans[1].configurations)

    def timeless(plan):
        out = json.loads(plan.to_json())
        out.pop("timings")
        out["metrics"].pop("evaluations_per_second")
        out["options"].pop("threads")
        return out

    assert timeless(plans[0]) == timeless(plans[1])
    Q = plans[0].configurations
    assert plans[0].metrics["invalid_motions"] == 0 and plans[0].metrics["invalid_configurations"] == 0
    if make is long_posts_scene:
        assert len(Q) == 2
        quarters = [Q[0] + t * (Q[1] - Q[0]) for t in (0.0, 0.25, 0.5, 0.75, 1.0)]
        assert _certified(s, quarters)
    else:
        assert len(Q) > 5
        assert _certified(s, Q)


def test_a_long_arm_stuck_on_every_route_retracts_near_its_base_first():
    # posts-100-6: the chains on both body routes stall at the post right of the gap the goal lies
    # beyond (seeds 1 to 5 failed with 60 s before the retraction). The arm first plans its tip to
    # 0.15 of the reach from the base toward the goal, coiling up where the space is open, and
    # from there to the goal. The retraction starts after the routes' shares (three quarters of
    # the limit) and has an eighth: 2 s here for what takes about 0.3 s alone, so that a loaded
    # machine still plans it.
    from hgaplan.scenes import posts_scene

    doc = posts_scene(6)
    s = hgaplan.load_scenario(doc)
    plan = hgaplan.plan(doc, seed=1, threads=1, time_limit=16)
    assert plan.success, plan.reason
    goal = np.asarray(s.goal)
    via = 0.15 * float(np.sum(s.links)) * goal / np.linalg.norm(goal)
    tips = np.array([s.forward(q)[-1] for q in plan.chain_configurations])
    assert np.min(np.linalg.norm(tips - via, axis=1)) < 0.05 * float(s.links[0])
    assert np.linalg.norm(tips[-1] - goal) <= plan.options["goal_tolerance"] + 1e-12
    assert recheck(s, plan, resolution=0.2 * float(s.links[0])) == (0, 0)
