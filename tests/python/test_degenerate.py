"""Degenerate geometry must plan or fail cleanly.

Obstacles touching the walls and each other, overlapping and nested obstacles, collinear and
repeated vertices, clockwise polygons, vertices lined up exactly, a goal on an obstacle's boundary,
an arm whose reach just equals the goal distance, a base on a wall or in a corner. Each scene goes
through load_scenario (valid, or a ScenarioError naming the field), the decomposition (checked
against shapely: convex regions with disjoint interiors that tile the free space) and a plan with a
small budget (success re-checked independently with shapely, or a failure with a reason).
"""

from __future__ import annotations

import copy
import math
import re
import time

import hgaplan
import numpy as np
import pytest
from reference import Reference
from shapely.geometry import Polygon, box
from shapely.ops import unary_union

BOUNDS = [0.0, 0.0, 10.0, 6.0]
PLAN_OPTIONS = {"threads": 2, "time_limit": 20}  # the default GA; these scenes plan in well under a second


def rect(x0, y0, x1, y1):
    return [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]


def squares(*corners):
    """Unit squares, each by its lower-left corner."""
    return [rect(x, y, x + 1, y + 1) for x, y in corners]


def scene(
    obstacles, *, base=(5.0, 3.0), links=(1.0, 1.0, 0.9), start=None, goal=(5.0, 5.5), bounds=BOUNDS, **robot
):
    start = list(start) if start is not None else [math.pi / 2] + [0.0] * (len(links) - 1)
    return {
        "workspace": {"bounds": list(bounds)},
        "obstacles": [{"name": f"O{i}", "vertices": v} for i, v in enumerate(obstacles)],
        "robot": {"base": list(base), "links": list(links), **robot},
        "start": start,
        "goal": list(goal),
    }


# Valid scenes: each must load, decompose correctly and plan or fail cleanly. The arm (base (5, 3),
# links 1, 1, 0.9, pointing up: its tip stays 0.1 below the top wall) is free in all of them.
VALID = {
    "touching-walls": scene(
        [rect(0, 0, 2, 2), rect(8, 4, 10, 6), rect(3, 5, 4, 6), [[10, 0], [10, 2], [8, 0]]], goal=(7.0, 5.0)
    ),
    # Squares meeting along an edge, then at a vertex only; then along part of an edge.
    "touching-each-other": scene(squares((1, 1), (2, 1), (3, 2), (7, 1), (7.5, 2)), goal=(7.0, 4.0)),
    "overlapping-and-nested": scene(
        [
            rect(1, 1, 3, 3),
            rect(2, 2, 4, 4),
            rect(1.5, 1.5, 2.5, 2.5),
            rect(7, 1, 9, 2),
            rect(7, 1, 9, 2),
        ],  # the last two identical
        goal=(3.0, 5.0),
    ),
    "collinear-and-repeated-vertices": scene(
        [
            [[1, 1], [1.5, 1], [2, 1], [2, 1], [2, 1.5], [2, 2], [1, 2], [1, 2], [1, 1.5]],
            [[7, 1], [8, 1], [9, 1], [9, 2], [9, 3], [8, 3], [7, 3], [7, 1]],
        ],
        goal=(7.5, 4.0),
    ),
    "clockwise": scene(
        [
            rect(1, 1, 2, 2)[::-1],
            rect(7, 4, 8, 5)[::-1],
            [[2, 4], [3, 5], [3.5, 4.2], [3, 4.5]][::-1],
        ],  # a non-convex dart, clockwise
        goal=(6.5, 5.3),
    ),
    "lined-up-vertices": scene(squares((1, 1), (3, 1), (6, 1), (8, 1), (1, 4), (8, 4)), goal=(2.5, 3.0)),
    "wall-to-wall-obstacle": scene([rect(0, 4.5, 3.5, 5), rect(6.5, 4.5, 10, 5)], goal=(5.0, 5.8)),  # a slot
    "thin-sliver": scene([[[1, 1], [4, 1], [4, 1.001]], rect(6, 1, 9, 1.0001)], goal=(3.0, 1.5)),
    "reach-equals-goal-distance": scene(
        [rect(8, 0, 10, 1)], base=(2.0, 1.0), links=(2.0, 3.0), start=[0.2, 0.3], goal=(5.0, 5.0)
    ),  # |(3, 4)| = 5 = reach
    "base-on-a-wall": scene([rect(1, 3, 2, 4)], base=(5.0, 0.0), goal=(6.0, 2.0)),
    "base-in-a-corner": scene(
        [rect(3, 3, 4, 4)], base=(0.0, 0.0), start=[math.pi / 4, 0, 0], goal=(0.5, 2.5)
    ),
    "base-on-a-wall-bar-arm": scene([rect(7, 0, 8, 2)], base=(5.0, 0.0), width=0.1, goal=(4.0, 2.0)),
    "goal-on-a-wall": scene([rect(1, 1, 2, 2)], base=(5.0, 3.5), start=[0, 0, 0], goal=(5.0, 6.0)),
    "goal-next-to-an-obstacle": scene([rect(5.5, 4, 7, 6)], goal=(5.499, 4.5)),
}

# Scenes the validator must refuse, with the field its message names.
INVALID = {
    "goal-on-an-obstacle-edge": (
        scene([rect(4, 5, 6, 6)], goal=(5.0, 5.0)),
        r"^goal: .*boundary of obstacles\[0\]",
    ),
    "goal-on-an-obstacle-vertex": (
        scene([rect(4, 5, 6, 6)], goal=(4.0, 5.0)),
        r"^goal: .*boundary of obstacles\[0\]",
    ),
    "goal-inside-overlapping-obstacles": (
        scene([rect(4, 4.5, 6, 6), rect(4.5, 4, 5.5, 5.5)], goal=(5.0, 4.2)),
        r"^goal: ",
    ),
    "goal-just-beyond-reach": (
        scene([], base=(2.0, 1.0), links=(2.0, 3.0), start=[0.2, 0.3], goal=(5.0, 5.0 + 1e-9)),
        r"^goal: .*beyond reach",
    ),
    "base-outside-the-walls": (scene([], base=(5.0, -1e-9)), r"^robot.base: .*outside"),
    "base-on-an-obstacle": (
        scene([rect(4, 2, 6, 3)], base=(5.0, 3.0), start=[math.pi / 2, 0, 0]),
        r"^(robot.base|start)",
    ),
    "start-through-a-wall": (
        scene([], base=(5.0, 0.0), start=[-math.pi / 2, 0, 0], goal=(5.0, 2.5)),
        r"^start: ",
    ),
    "start-touching-an-obstacle": (scene([rect(5, 4, 6, 5)], start=[math.pi / 2, 0, 0]), r"^start: "),
    "all-vertices-collinear": (
        scene([[[1, 1], [2, 2], [3, 3]]]),
        r"^obstacles\[0\] \(\"O0\"\): needs at least 3",
    ),
    "all-vertices-repeated": (scene([[[1, 1]] * 5]), r"^obstacles\[0\] \(\"O0\"\): needs at least 3"),
    "bow-tie": (
        scene([[[1, 1], [2, 2], [2, 1], [1, 2]]]),
        r"^obstacles\[0\] \(\"O0\"\): is self-intersecting",
    ),
    "spike": (scene([[[1, 1], [3, 1], [3, 2], [3, 3], [3, 2], [1, 2]]]), r"^obstacles\[0\] \(\"O0\"\): "),
    # Refused by the validator's relative area floor (1e-18 of the squared diagonal), with its area.
    "small-obstacle-in-a-huge-workspace": (
        scene([rect(7, 1, 8, 2)], bounds=(-1e9, -1e9, 1e9, 1e9)),
        r"^obstacles\[0\] \(\"O0\"\): has an area of 1, too small",
    ),
    "vertex-outside-the-walls": (
        scene([[[9, 1], [10.5, 1], [9, 2]]]),
        r"^obstacles\[0\] \(\"O0\"\)\.vertices\[1\]",
    ),
}


def check_decomposition(scenario, decomposition):
    """Convex regions with disjoint interiors whose areas add up to the free area (shapely)."""
    obstacles = unary_union([Polygon(v) for v in scenario.obstacles]) if scenario.obstacles else None
    walls = box(*scenario.bounds)
    free = walls.difference(obstacles) if obstacles is not None else walls
    regions = [Polygon(r) for r in decomposition.regions]
    scale = walls.area
    for i, r in enumerate(regions):
        assert r.is_valid and r.area > 0, f"region {i} is degenerate"
        assert r.convex_hull.area - r.area <= 1e-9 * scale, f"region {i} is not convex"
        assert r.difference(free).area <= 1e-9 * scale, f"region {i} leaves the free space"
    assert abs(sum(r.area for r in regions) - free.area) <= 1e-9 * scale
    union = unary_union(regions)
    assert abs(union.area - sum(r.area for r in regions)) <= 1e-9 * scale, "region interiors overlap"


def check_plan(scenario, plan):
    assert isinstance(plan.success, bool)
    configs = np.asarray(plan.configurations)
    assert configs.shape[1] == scenario.dof and np.all(np.isfinite(configs))
    np.testing.assert_array_equal(configs[0], scenario.start)
    if not plan.success:
        assert plan.reason, "a failed plan must say why"
        return
    ref = Reference(scenario)
    bad = [i for i, q in enumerate(configs) if ref.collides(q)]
    assert not bad, f"configurations {bad} collide (shapely) in a successful plan"
    assert plan.metrics["invalid_configurations"] == 0 and plan.metrics["invalid_motions"] == 0
    tip = np.asarray(ref.link_shapes(configs[-1])[-1].coords)[-1] if ref.width == 0 else None
    if tip is not None:
        assert np.linalg.norm(tip - np.asarray(scenario.goal)) <= plan.options["goal_tolerance"] * (1 + 1e-9)


@pytest.mark.parametrize("name", sorted(VALID))
def test_degenerate_scene_loads_decomposes_and_plans_or_fails_cleanly(name):
    s = hgaplan.load_scenario(copy.deepcopy(VALID[name]))
    check_decomposition(s, hgaplan.decompose(s))
    path = hgaplan.plan_global_path(s)
    assert path.found
    # Every outcome must be clean; every scene but the zero-clearance ones (see
    # test_zero_clearance_start_plans_or_says_why) must plan with one of three seeds (the GA may
    # miss an IG with one seed: the sliver scene does at seed 1).
    for seed in (1, 2, 3):
        plan = hgaplan.plan(s, seed=seed, **PLAN_OPTIONS)
        check_plan(s, plan)
        if plan.success:
            break
    if name not in ZERO_CLEARANCE:
        assert plan.success, f"{name}: {plan.reason}"


@pytest.mark.parametrize("name", sorted(INVALID))
def test_degenerate_scene_is_refused_naming_the_field(name):
    doc, message = INVALID[name]
    with pytest.raises(hgaplan.ScenarioError, match=message):
        hgaplan.load_scenario(copy.deepcopy(doc))


def test_goal_in_a_closed_pocket_fails_with_no_route():
    # Four obstacles meeting at their corners close a pocket around the goal: the validator accepts
    # the scene (the goal is free), the route does not exist, and the plan says so.
    ring = [rect(6, 1, 9, 2), rect(8, 2, 9, 5), rect(6, 4, 8, 5), rect(6, 2, 7, 4)]
    s = hgaplan.load_scenario(scene(ring, goal=(7.5, 3.0)))
    check_decomposition(s, hgaplan.decompose(s))
    assert not hgaplan.plan_global_path(s).found
    plan = hgaplan.plan(s, **PLAN_OPTIONS)
    assert not plan.success and "route" in plan.reason.lower(), plan.reason
    check_plan(s, plan)


def test_mirror_images_and_orientations_decompose_alike():
    # The same obstacles clockwise and counter-clockwise, with and without collinear extras, cut the
    # free space into regions of the same total area and count.
    ccw = VALID["lined-up-vertices"]
    cw = copy.deepcopy(ccw)
    for o in cw["obstacles"]:
        o["vertices"] = o["vertices"][::-1]
    extra = copy.deepcopy(ccw)
    for o in extra["obstacles"]:
        (x0, y0), (x1, _), _, _ = o["vertices"]
        o["vertices"].insert(1, [(x0 + x1) / 2, y0])
        o["vertices"].insert(0, list(o["vertices"][0]))
    counts = []
    for doc in (ccw, cw, extra):
        d = hgaplan.decompose(hgaplan.load_scenario(doc))
        counts.append((d.region_count, round(sum(Polygon(r).area for r in d.regions), 9)))
    assert counts[0] == counts[1] == counts[2]


# A configuration that touches a wall is valid (the walls are closed), but the certified motion
# check advances by the arm's clearance, which is then 0: no motion away from it is ever certified.
# A base on a wall makes that true of every configuration. The planner says so at once, naming the
# link and what it touches, instead of running the GA into "no valid configuration found".
# A segment arm whose base lies on a wall plans: the fixed base is left out of the motion
# certificate's wall distance (CollisionChecker::link_clearance).
BASE_ON_A_WALL = ("base-on-a-wall", "base-in-a-corner")

ZERO_CLEARANCE = {
    "base-on-a-wall-bar-arm": (VALID["base-on-a-wall-bar-arm"], "link 1 touches a wall"),
    "start-tip-on-the-top-wall": (scene([rect(1, 1, 2, 2)], links=(1.0, 1.0, 1.0), goal=(6.0, 4.5)),
                                  "link 3 touches a wall"),
}


@pytest.mark.parametrize("name", sorted(ZERO_CLEARANCE))
def test_zero_clearance_start_fails_at_once_naming_the_contact(name):
    doc, contact = ZERO_CLEARANCE[name]
    s = hgaplan.load_scenario(copy.deepcopy(doc))
    start = time.perf_counter()
    plan = hgaplan.plan(s, **PLAN_OPTIONS)
    elapsed = time.perf_counter() - start
    check_plan(s, plan)
    assert not plan.success
    assert plan.reason.startswith("start: " + contact + " (zero clearance)"), plan.reason
    assert "collision_check" in plan.reason
    assert plan.per_goal == [] and len(plan.configurations) == 1
    assert elapsed < 5.0  # no GA run at all (a hang guard, not a speed claim)
    # The paper's configuration check plans from it; the motions it leaves are re-checked.
    loose = hgaplan.plan(s, **{**PLAN_OPTIONS, "collision_check": "configuration"})
    assert "zero clearance" not in loose.reason


@pytest.mark.parametrize("name", BASE_ON_A_WALL)
def test_segment_arm_with_its_base_on_a_wall_plans(name):
    s = hgaplan.load_scenario(copy.deepcopy(VALID[name]))
    assert s.clearance(s.start) == 0.0  # the base touches the wall
    plan = hgaplan.plan(s, **PLAN_OPTIONS)
    check_plan(s, plan)
    assert plan.success, plan.reason


def test_zero_clearance_start_with_a_little_room_plans():
    # The same arm 0.1 below the wall plans: the failure above is the zero clearance alone.
    doc = copy.deepcopy(ZERO_CLEARANCE["start-tip-on-the-top-wall"][0])
    doc["robot"]["links"] = [1.0, 1.0, 0.9]
    s = hgaplan.load_scenario(doc)
    plan = hgaplan.plan(s, **PLAN_OPTIONS)
    check_plan(s, plan)
    assert plan.success, plan.reason
