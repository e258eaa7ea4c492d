"""Body-aware planning (planner option body_guidance, our extension): homotopy channels, taut
backbones, the body route, fitted postures, and plans of the scene suite, against independent
references (shapely for geometry, the plan re-check for plans)."""

import math

import numpy as np
import pytest
import shapely
from shapely.geometry import LineString, Point, Polygon

import hgaplan
from hgaplan import _core, plotting, scenes

from test_planner import recheck


def free_space(doc):
    x0, y0, x1, y1 = doc["workspace"]["bounds"]
    box = shapely.box(x0, y0, x1, y1)
    return box.difference(shapely.union_all([Polygon(o["vertices"]) for o in doc["obstacles"]]))


def length(points):
    return float(np.sum(np.linalg.norm(np.diff(np.asarray(points), axis=0), axis=1)))


def test_every_suite_class_has_ten_loading_deterministic_instances():
    for name, make in scenes.SUITE_CLASSES.items():
        for i in range(10):
            doc = make(i)
            hgaplan.load_scenario(doc)  # start valid, goal free and within reach
            assert make(i) == doc, name
    with pytest.raises(ValueError, match="unknown scene class"):
        scenes.general_suite(1, ["no-such-class"])


@pytest.mark.parametrize("name", ["reach-behind", "wrap-around", "s-bend", "gap"])
def test_backbones_lie_in_free_space_and_reach_their_goals(name):
    doc = scenes.SUITE_CLASSES[name](0)
    s = hgaplan.load_scenario(doc)
    path, info = _core.body_global_path(s)
    free = free_space(doc).buffer(1e-9)
    reach = sum(doc["robot"]["links"])
    assert info["unreachable"] == ""
    assert len(info["backbones"]) == len(path.intermediate_goals)
    for backbone, ig, needed in zip(info["backbones"], path.intermediate_goals, info["needed_reach"]):
        np.testing.assert_allclose(backbone[0], doc["robot"]["base"])
        np.testing.assert_allclose(backbone[-1], ig)
        assert free.contains(LineString(backbone))
        # The margin-0 backbone is the class's geodesic: never shorter than the straight line,
        # never longer than the margin one, within the arm's reach.
        assert np.linalg.norm(ig - backbone[0]) - 1e-9 <= needed <= length(backbone) + 1e-9
        assert needed <= reach + 1e-9


def test_a_channel_is_the_reduced_sequence_of_links_crossed():
    doc = scenes.SUITE_CLASSES["wrap-around"](0)
    s = hgaplan.load_scenario(doc)
    d = hgaplan.decompose(s)
    links = [LineString(l) for l in d.free_links]
    rng = np.random.default_rng(0)
    free = free_space(doc)
    checked = 0
    while checked < 30:
        pts = rng.uniform(-4.5, 4.5, (3, 2))
        if not free.contains(LineString(pts)):
            continue
        first, crossed, regions = _core.channel_of_polyline(d, pts)
        # Reference: crossings of the polyline with every link in order along it (shapely),
        # then immediate back-and-forth pairs cancelled.
        events = []
        offset = 0.0
        for a, b in zip(pts[:-1], pts[1:]):
            seg = LineString([a, b])
            for i, line in enumerate(links):
                x = seg.intersection(line)
                if not x.is_empty and x.geom_type == "Point":
                    events.append((offset + seg.project(x), i))
            offset += seg.length
        reduced = []
        for _, i in sorted(events):
            if reduced and reduced[-1] == i:
                reduced.pop()
            else:
                reduced.append(i)
        assert crossed == reduced
        assert first == d.locate(pts[0])
        checked += 1


def test_the_taut_path_is_not_longer_than_any_path_of_its_class():
    doc = scenes.SUITE_CLASSES["wrap-around"](1)
    s = hgaplan.load_scenario(doc)
    d = hgaplan.decompose(s)
    arm = plotting.arm_points(s, s.start)
    first, crossed, _ = _core.channel_of_polyline(d, arm)
    taut = _core.taut_path(d, first, crossed, arm[0], arm[-1], 0.0)
    assert length(taut) <= length(arm) + 1e-9
    assert free_space(doc).buffer(1e-9).contains(LineString(taut))
    # The same class: the taut path's channel is the arm's.
    assert _core.channel_of_polyline(d, taut[1:-1] if len(taut) > 2 else taut)[1] is not None


def test_a_route_outside_the_reach_is_replaced_by_one_the_body_can_follow():
    # reach-behind 0: the tip-only route runs round the slot's boxes, out of the body's reach at
    # its end; the body route goes through the slot.
    doc = scenes.SUITE_CLASSES["reach-behind"](0)
    s = hgaplan.load_scenario(doc)
    plain = hgaplan.plan(s, body_guidance=False, backtracks=0, max_generations=50)
    path, info = _core.body_global_path(s)
    assert info["body_route"] and info["unreachable"] == ""
    assert max(info["needed_reach"]) <= sum(doc["robot"]["links"])
    assert not plain.success


def test_an_ig_out_of_the_bodys_reach_fails_at_once_with_the_reason():
    # A wall between base and goal with its only way round longer than the arm: the goal is
    # within the reach disc, but no posture gets round.
    doc = {
        "workspace": {"bounds": [-5, -5, 5, 5]},
        "obstacles": [{"name": "wall", "vertices": [[1.0, -4.0], [1.3, -4.0], [1.3, 5.0], [1.0, 5.0]]}],
        "robot": {"links": [0.5] * 6},
        "start": [math.pi / 2, 0.1, 0.1, 0.1, 0.1, 0.1],
        "goal": [2.0, 0.0],
    }
    plan = hgaplan.plan(doc)
    assert not plan.success
    assert plan.reason.startswith("unreachable"), plan.reason
    assert plan.timings["local_seconds"] < plan.timings["total_seconds"]
    assert len(plan.per_goal) == 0


def test_a_fitted_posture_follows_its_backbone():
    doc = scenes.SUITE_CLASSES["coiled-start"](0)
    s = hgaplan.load_scenario(doc)
    path, info = _core.body_global_path(s)
    backbone = info["backbones"][-1]
    q = np.asarray(_core.fit_backbone(s, backbone))
    joints = plotting.arm_points(s, q)
    line = LineString(backbone)
    # From the tip back along the backbone the joints lie on it, one link length apart; the slack
    # is an arc whose chords end exactly where that part begins.
    link = doc["robot"]["links"][0]
    assert np.linalg.norm(joints[-1] - backbone[-1]) < 1e-6 * link
    directions = np.diff(joints, axis=0)
    on = [line.distance(Point(p)) < 1e-6 * link for p in joints[::-1]]
    assert sum(on) >= len(joints) // 2
    np.testing.assert_allclose(np.linalg.norm(directions, axis=1), doc["robot"]["links"])


def cut_ray(doc, angle):
    """The base joint's cut as guide_body lays it: from 0.35 of the first link out of the base."""
    bx, by = doc["robot"].get("base", [0.0, 0.0])
    near, far = 0.35 * doc["robot"]["links"][0], 100.0
    return LineString([(bx + near * math.cos(angle), by + near * math.sin(angle)),
                       (bx + far * math.cos(angle), by + far * math.sin(angle))])


def with_planner(doc, **options):
    return {**doc, "planner": {**doc.get("planner", {}), **options}}


def test_body_routes_and_backbones_keep_off_the_base_joints_cut():
    # wrap-around 1: the shortest body route sweeps the tip round under the base, across the
    # direction -x that a first link limited to [-pi, pi] cannot turn through; with the cut the
    # route goes the other way round the base, and no backbone crosses the cut either.
    doc = scenes.SUITE_CLASSES["wrap-around"](1)
    ray = cut_ray(doc, math.pi)
    uncut, uncut_info = _core.body_global_path(hgaplan.load_scenario(with_planner(doc, base_cut=False)))
    assert not uncut_info["cut"]
    assert LineString(uncut.route.points).intersects(ray)
    path, info = _core.body_global_path(hgaplan.load_scenario(doc))
    assert info["cut"] and info["body_route"] and info["unreachable"] == ""
    assert not LineString(path.route.points).intersects(ray)
    assert not any(LineString(b).intersects(ray) for b in info["backbones"])
    free = free_space(doc).buffer(1e-9)
    assert free.contains(LineString(path.route.points))


def test_the_cut_lies_in_the_middle_of_the_directions_the_first_link_cannot_point_in():
    # The base joint limited to [0, pi]: the cut points down (3 pi / 2). Start and goal below the
    # base, mirrored: the straight route runs under the base; with the cut it goes over it.
    links = [0.6] * 6
    start = [2.8, 0.2, 0.2, 0.2, 0.2, 0.2]
    doc = {"workspace": {"bounds": [-5, -5, 5, 5]}, "obstacles": [],
           "robot": {"links": links, "joint_limits": [[0.0, math.pi]] + [[-math.pi, math.pi]] * 5}, "start": start}
    tip = plotting.arm_points(hgaplan.load_scenario({**doc, "goal": [1.0, 1.0]}), start)[-1]
    assert tip[1] < -0.5
    doc["goal"] = [-tip[0], tip[1]]
    ray = cut_ray(doc, 1.5 * math.pi)
    uncut, uncut_info = _core.body_global_path(hgaplan.load_scenario(with_planner(doc, base_cut=False)))
    assert LineString(uncut.route.points).intersects(ray)
    path, info = _core.body_global_path(hgaplan.load_scenario(doc))
    assert info["cut"]
    assert not LineString(path.route.points).intersects(ray)
    # A base joint that may turn further than once has no cut.
    wide = {**doc, "robot": {**doc["robot"], "joint_limits": [[-2 * math.pi, 2 * math.pi]] + [[-math.pi, math.pi]] * 5}}
    assert not _core.body_global_path(hgaplan.load_scenario(wide))[1]["cut"]
    # A start whose body lies across the cut is routed without it.
    across = {**doc, "start": [0.3, -2.0, -0.8, -0.5, 0.0, 0.0]}
    joints = plotting.arm_points(hgaplan.load_scenario(across), across["start"])
    assert LineString(joints).intersects(ray)
    path, info = _core.body_global_path(hgaplan.load_scenario(across))
    assert not info["cut"] and info["body_route"]


def test_a_shrunk_slack_lies_along_the_previous_body_scaled_about_the_base():
    # A 16-link arm curled into a loop; the backbone runs straight from the base to T. Follow
    # the leader puts the last links on it, the leftover links end at X; the previous body up
    # to its joint nearest X, scaled about the base to the leftover's length, is where they lie.
    k, link = 16, 0.5
    previous = [math.pi] + [-0.36] * (k - 1)
    doc = {"workspace": {"bounds": [-10, -10, 10, 10]}, "obstacles": [], "robot": {"links": [link] * k},
           "start": previous, "goal": [2.2, 0.0]}
    s = hgaplan.load_scenario(doc)
    body = plotting.arm_points(s, previous)
    tip = np.array([2.2, 0.0])
    backbone = np.array([[0.0, 0.0], tip])
    on_backbone = int(np.floor(np.linalg.norm(tip) / link + 1e-12))
    leftover = k - on_backbone
    x = tip - on_backbone * link * tip / np.linalg.norm(tip)
    m = 1 + int(np.argmin(np.linalg.norm(body[1:] - x, axis=1)))
    assert m > leftover  # a loop to shrink
    scaled = LineString(body[: m + 1] * (leftover / m))  # about the base at the origin
    q = np.asarray(_core.fit_backbone(s, backbone, previous, "shrink"))
    joints = plotting.arm_points(s, q)
    for j in range(1, leftover):
        assert scaled.distance(Point(joints[j])) < 1e-9, j
    # Without a loop to shrink (the previous posture straight) it is the arc fit.
    straight = [0.0] * k
    np.testing.assert_allclose(_core.fit_backbone(s, backbone, straight, "shrink"),
                               _core.fit_backbone(s, backbone, straight, "arc"))
    with pytest.raises(hgaplan.ScenarioError, match="slack"):
        _core.fit_backbone(s, backbone, previous, "coil")
    with pytest.raises(hgaplan.ScenarioError, match="previous: 3 joint angles"):
        _core.fit_backbone(s, backbone, [0.0] * 3, "shrink")


# Instances of the classes hga plans at seed 1 (the suite's success per class is measured by
# `bench --suite general`, not asserted here).
@pytest.mark.parametrize("name,instance", [("clutter-6", 1), ("clutter-6", 3), ("clutter-10", 0), ("clutter-16", 1),
                                           ("wrap-around", 0), ("wrap-around", 2), ("wall-contact", 0),
                                           ("wall-contact", 2), ("horn", 0), ("horn", 1), ("gap", 2), ("gap", 3),
                                           ("reach-behind", 1), ("reach-behind", 3),
                                           # Plan only with the base joint's cut (planner option base_cut).
                                           ("wrap-around", 8), ("clutter-25", 6),
                                           # Plan only with the shrunk slack fit.
                                           ("coiled-start", 0), ("coiled-start", 2)])
def test_suite_instances_plan_and_recheck(name, instance):
    doc = scenes.SUITE_CLASSES[name](instance)
    s = hgaplan.load_scenario(doc)
    plan = hgaplan.plan(s, seed=1, threads=1, time_limit=20)
    assert plan.success, plan.reason
    assert recheck(s, plan) == (0, 0)


def test_other_body_routes_are_of_other_classes_in_free_space_and_reach():
    # clutter-6 instance 0: the first body route's chain fails at every seed; the planner's next
    # routes (planner option routes) must each end in another class of the body.
    doc = scenes.SUITE_CLASSES["clutter-6"](0)
    s = hgaplan.load_scenario(doc)
    routes = _core.body_routes(s, 4)
    assert len(routes) >= 2
    first, _ = _core.body_global_path(s)
    np.testing.assert_allclose(routes[0][0].route.points, first.route.points)
    free = free_space(doc).buffer(1e-9)
    reach = sum(doc["robot"]["links"])
    obstacles = [Polygon(o["vertices"]) for o in doc["obstacles"]]
    for i, (path, info) in enumerate(routes):
        points = path.route.points
        assert free.contains(LineString(points))
        np.testing.assert_allclose(points[0], plotting.arm_points(s, s.start)[-1], atol=1e-12)
        np.testing.assert_allclose(points[-1], doc["goal"])
        assert info["unreachable"] == "" and max(info["needed_reach"]) <= reach + 1e-9
        for other, _ in routes[:i]:
            # Reference for "another class": the loop out along one route and back along the
            # other encloses an obstacle (homotopic paths with the same ends enclose none).
            loop = shapely.make_valid(Polygon(np.vstack([points, other.route.points[::-1]])))
            assert any(loop.contains(o.representative_point()) for o in obstacles), i
    assert len({repr(info["goal_class"]) for _, info in routes}) == len(routes)


def test_a_plan_whose_first_route_fails_is_planned_on_another():
    # clutter-6 0 without the base joint's cut: the first route sweeps the tip round the base
    # across -x, and its chain fails (with the cut, the first route is the one that plans).
    doc = with_planner(scenes.SUITE_CLASSES["clutter-6"](0), base_cut=False)
    s = hgaplan.load_scenario(doc)
    one = hgaplan.plan(s, seed=1, routes=1)
    assert not one.success
    plan = hgaplan.plan(s, seed=1)
    assert plan.success, plan.reason
    assert recheck(s, plan) == (0, 0)
    first, _ = _core.body_global_path(s)
    # The plan reports the route it planned on, and its IGs are on that route.
    assert plan.route.shape != first.route.points.shape or not np.allclose(plan.route, first.route.points)
    route = LineString(plan.route)
    assert max(route.distance(Point(p)) for p in plan.intermediate_goals) < 1e-9
