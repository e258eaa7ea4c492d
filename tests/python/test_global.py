"""The global path planner (issue 3) against independent references: shapely for the free space
(bounds minus the union of the obstacles), brute force for the optimised route."""

from __future__ import annotations

import json
import math
import os
import shutil
import subprocess
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st
from shapely.geometry import LineString, Point, Polygon, box
from shapely.ops import unary_union

from conftest import scaled_examples

import hgaplan

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "three_obstacles.json"
PAPER_BOUNDS = (-7.0, -1.0, 7.0, 7.0)


def rect(x0, y0, x1, y1):
    return [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]


def free_space(bounds, obstacles):
    obstacle_union = unary_union([Polygon(o) for o in obstacles]) if obstacles else Polygon()
    return box(*bounds).difference(obstacle_union), obstacle_union


def n_components(geom) -> int:
    if geom.is_empty:
        return 0
    return len(geom.geoms) if hasattr(geom, "geoms") else 1


def graph_components(d) -> int:
    parent = list(range(d.region_count))

    def find(x):
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    for a, b, _ in d.edges:
        parent[find(a)] = find(b)
    return len({find(r) for r in range(d.region_count)})


def check_decomposition(bounds, obstacles, d):
    """Every invariant of the issue, against shapely."""
    free, obstacle_union = free_space(bounds, obstacles)
    scale = math.hypot(bounds[2] - bounds[0], bounds[3] - bounds[1])
    total = (bounds[2] - bounds[0]) * (bounds[3] - bounds[1])
    regions = [Polygon(r) for r in d.regions]
    for r, poly in zip(d.regions, regions):
        r = np.asarray(r)
        assert r.shape[1] == 2 and len(r) >= 3
        # Exactly, in rationals: a region can be a sliver 1e-15 wide (two free links passing a
        # nearly vertical obstacle edge's ends), whose area rounds to 0 in doubles.
        xs, ys = [Fraction(float(v)) for v in r[:, 0]], [Fraction(float(v)) for v in r[:, 1]]
        signed = sum(xs[i] * ys[i - len(xs) + 1] - xs[i - len(xs) + 1] * ys[i] for i in range(len(xs)))
        assert signed > 0, "regions are counter-clockwise"
        assert poly.is_valid
        assert poly.convex_hull.area - poly.area <= 1e-12 * total, "regions are convex"
    area_sum = sum(p.area for p in regions)
    # Areas add up to the free area, interiors are disjoint, and together they are the free space.
    assert area_sum == pytest.approx(free.area, rel=1e-9, abs=1e-12 * total)
    covered = unary_union(regions) if regions else Polygon()
    assert covered.area == pytest.approx(area_sum, rel=1e-9, abs=1e-12 * total)
    assert covered.symmetric_difference(free).area <= 1e-9 * total
    links = np.asarray(d.free_links).reshape(-1, 2, 2)
    edges = np.asarray(d.edges).reshape(-1, 3)
    assert len(edges) == len(links)
    shrunk = obstacle_union.buffer(-1e-7 * scale) if not obstacle_union.is_empty else obstacle_union
    for i, ((p, q), (a, b, link)) in enumerate(zip(links, edges)):
        assert link == i
        assert 0 <= a < len(regions) and 0 <= b < len(regions) and a != b
        line = LineString([p, q])
        assert line.length > 0
        assert not line.intersects(shrunk), "a free link enters an obstacle"
        assert free.buffer(1e-9 * scale).covers(line)
        for r in (a, b):  # the link lies on the boundary of both regions it separates
            assert regions[r].boundary.buffer(1e-9 * scale).covers(line)
    # No obstacle is left as a hole inside a region: every vertex of the free space's boundary
    # (however small its obstacle) is a region vertex.
    region_vertices = {tuple(p) for r in d.regions for p in np.asarray(r)}
    rings = [free] if free.geom_type == "Polygon" else list(free.geoms) if not free.is_empty else []
    for poly in rings:
        for ring in [poly.exterior, *poly.interiors]:
            pts = np.asarray(ring.coords)[:-1]
            for i, p in enumerate(pts):
                a, b = pts[i - 1] - p, pts[(i + 1) % len(pts)] - p
                turn = abs(a[0] * b[1] - a[1] * b[0]) / (np.linalg.norm(a) * np.linalg.norm(b))
                on_wall = p[0] in (bounds[0], bounds[2]) or p[1] in (bounds[1], bounds[3])
                if not on_wall and turn > 1e-9:  # GEOS and CGAL may differ on wall and collinear points
                    assert min(math.dist(p, q) for q in region_vertices) <= 1e-9 * scale
    # G is connected exactly when the free space is (component for component).
    assert graph_components(d) == n_components(free)


def check_route(bounds, obstacles, d, route, start, goal):
    _, obstacle_union = free_space(bounds, obstacles)
    scale = math.hypot(bounds[2] - bounds[0], bounds[3] - bounds[1])
    pts = np.asarray(route.points)
    assert pts.shape == (len(route.links) + 2, 2)
    assert np.array_equal(pts[0], start) and np.array_equal(pts[-1], goal)
    assert route.length == pytest.approx(np.linalg.norm(np.diff(pts, axis=0), axis=1).sum(), rel=1e-12)
    if not obstacle_union.is_empty:
        assert not LineString(pts).intersects(obstacle_union.buffer(-1e-7 * scale)), "the route enters an obstacle"
    links = np.asarray(d.free_links)
    for k, link in enumerate(route.links):
        assert LineString(links[link]).distance(Point(pts[k + 1])) <= 1e-9 * scale


def paper_scenes():
    u_shape = [[-2, 1], [2, 1], [2, 4], [1, 4], [1, 2], [-1, 2], [-1, 4], [-2, 4]]
    return {
        "three": [rect(-5, 2, -3, 4), [[-1, 3], [1, 3], [0, 5.5]], rect(2, 1, 4, 3)],
        "u_shape": [u_shape],
        "touching": [rect(0, 0, 1, 1), rect(1, 0, 2, 1), rect(2, 1, 3, 2)],
        "overlapping": [rect(0, 0, 2, 2), rect(1, 1, 3, 3), [[1.5, -0.5], [2.5, 0.5], [0.5, 0.5]]],
        "walls": [rect(0, -1, 1, 0), rect(6, 5, 7, 7), [[-7, 2], [-6, 3], [-7, 4]]],
        "collinear": [[[0, 0], [1, 0], [2, 0], [2, 1], [2, 2], [1, 2], [0, 2], [0, 1]]],
        "aligned": [rect(-4, 0, -3, 1), rect(-1, 0, 0, 1), rect(2, 0, 3, 1), rect(-1, 3, 0, 4)],
        "barrier": [rect(-7, 3, 7, 3.5), rect(-2, 0, -1, 1)],
        "pocket": [rect(-3, 0, 3, 1), rect(-3, 4, 3, 5), rect(-3, 0, -2, 5), rect(2, 0, 3, 5)],
        "checkerboard": [rect(0, 0, 1, 1), rect(1, 1, 2, 2), rect(0, 2, 1, 3), rect(2, 0, 3, 1), rect(2, 2, 3, 3)],
        "slit": [[[-3, 0], [3, 0], [3, 6], [-3, 6], [-3, 3.001], [-2, 3.001], [-2, 5], [2, 5], [2, 1], [-2, 1],
                  [-2, 2.999], [-3, 2.999]]],
        "tiny_far": [rect(5, 5, 5 + 1e-9, 5 + 1e-9), rect(-6, 0, -5, 1)],
    }


@pytest.mark.parametrize("name", sorted(paper_scenes()))
def test_paper_like_scenes(name):
    obstacles = paper_scenes()[name]
    d = hgaplan.decompose(PAPER_BOUNDS, obstacles)
    check_decomposition(PAPER_BOUNDS, obstacles, d)


def test_route_through_a_narrow_slit():
    obstacles = paper_scenes()["slit"]
    d = hgaplan.decompose(PAPER_BOUNDS, obstacles)
    route = hgaplan.find_route(d, (0, 3), (-6, 6), "optimised")
    assert route is not None
    check_route(PAPER_BOUNDS, obstacles, d, route, (0, 3), (-6, 6))
    assert np.any(np.abs(route.points[:, 0] + 3) < 1e-12)  # it crosses the slit's mouth at x = -3


def test_example_scenario_and_routes():
    scenario = hgaplan.load_scenario(str(EXAMPLE))
    d = hgaplan.decompose(scenario)
    check_decomposition(scenario.bounds, scenario.obstacles, d)
    start = scenario.forward(scenario.start)[-1]
    mid = hgaplan.find_route(d, start, scenario.goal, "midpoint")
    opt = hgaplan.find_route(d, start, scenario.goal, "optimised")
    assert mid is not None and opt is not None
    check_route(scenario.bounds, scenario.obstacles, d, mid, start, scenario.goal)
    check_route(scenario.bounds, scenario.obstacles, d, opt, start, scenario.goal)
    assert opt.links == mid.links
    assert opt.length <= mid.length
    # The midpoint route goes through the links' midpoints.
    links = d.free_links
    assert np.allclose(mid.points[1:-1], links[mid.links].mean(axis=1))
    path = hgaplan.plan_global_path(scenario)
    assert path.found and path.route.links == mid.links
    assert path.start_region == d.locate(start) and path.goal_region == d.locate(scenario.goal)
    igs = path.intermediate_goals
    assert np.array_equal(igs[-1], scenario.goal)
    steps = np.linalg.norm(np.diff(np.vstack([start, igs]), axis=0), axis=1)
    spacing = 0.5 * np.mean(scenario.links)
    assert steps.max() <= spacing + 1e-9
    free, _ = free_space(scenario.bounds, scenario.obstacles)
    assert all(free.buffer(1e-9).covers(Point(p)) for p in igs)


def test_optimised_route_is_the_optimum_over_crossings():
    obstacles = [rect(-2, 1, 2, 6), rect(3, -1, 4, 3)]
    d = hgaplan.decompose(PAPER_BOUNDS, obstacles)
    start, goal = np.array([-5.0, 5.0]), np.array([6.0, 0.0])
    margin = 0.1
    opt = hgaplan.find_route(d, start, goal, "optimised", margin)
    mid = hgaplan.find_route(d, start, goal, "midpoint")
    assert opt.links == mid.links and opt.length <= mid.length
    links = d.free_links[opt.links]
    rng = np.random.default_rng(0)
    for _ in range(300):  # no feasible set of crossings is shorter
        t = rng.uniform(margin, 1 - margin, size=len(links))
        pts = np.vstack([start, links[:, 0] + t[:, None] * (links[:, 1] - links[:, 0]), goal])
        assert opt.length <= np.linalg.norm(np.diff(pts, axis=0), axis=1).sum() + 1e-12
    for k, p in enumerate(opt.points[1:-1]):  # crossings keep the margin from the links' ends
        a, b = links[k]
        t = np.dot(p - a, b - a) / np.dot(b - a, b - a)
        assert margin - 1e-9 <= t <= 1 - margin + 1e-9


def test_no_route_is_not_an_error():
    obstacles = paper_scenes()["pocket"]
    d = hgaplan.decompose(PAPER_BOUNDS, obstacles)
    assert hgaplan.find_route(d, (0, 2.5), (5, 6)) is None
    assert hgaplan.find_route(d, (0, 0.5), (5, 6)) is None  # start inside an obstacle
    path = hgaplan.plan_global_path(PAPER_BOUNDS, obstacles, (0, 2.5), (5, 6), 0.5)
    assert not path.found and path.route is None and path.intermediate_goals.shape == (0, 2)
    assert path.start_region >= 0 and path.goal_region >= 0


def test_bad_input_raises_scenario_error():
    with pytest.raises(hgaplan.ScenarioError, match=r"obstacles\[1\]"):
        hgaplan.decompose(PAPER_BOUNDS, [rect(0, 0, 1, 1), [[0, 0], [1, 1], [1, 0], [0, 1]]])
    with pytest.raises(ValueError):
        hgaplan.decompose(PAPER_BOUNDS, [[[0, 0], [1, 1]]])
    d = hgaplan.decompose(PAPER_BOUNDS, [])
    with pytest.raises(hgaplan.ScenarioError, match="route"):
        hgaplan.find_route(d, (0, 0), (1, 1), "sideways")
    with pytest.raises(hgaplan.ScenarioError, match="ig_spacing"):
        hgaplan.intermediate_goals(np.array([[0.0, 0.0], [1.0, 0.0]]), 0.0)


def test_intermediate_goals_resample_by_arc_length():
    igs = hgaplan.intermediate_goals(np.array([[0.0, 0.0], [3.0, 0.0], [3.0, 4.0]]), 1.0)
    assert igs.shape == (7, 2)
    assert np.allclose(igs, [[1, 0], [2, 0], [3, 0], [3, 1], [3, 2], [3, 3], [3, 4]])
    d = hgaplan.decompose(PAPER_BOUNDS, paper_scenes()["three"])
    route = hgaplan.find_route(d, (-6, 0), (6, 6), "optimised")
    from_route = hgaplan.intermediate_goals(route, 0.3)
    assert np.array_equal(from_route, hgaplan.intermediate_goals(route.points, 0.3))
    assert np.array_equal(from_route[-1], [6, 6])
    steps = np.linalg.norm(np.diff(np.vstack([[-6, 0], from_route]), axis=0), axis=1)
    assert steps.max() <= 0.3 + 1e-12  # equal arc-length steps; chords across a bend are shorter


# --- property-based: random scenes with exact touching, overlaps and alignments -----------------

GRID_BOUNDS = (0.0, 0.0, 12.0, 9.0)


@st.composite
def grid_scene(draw):
    """Obstacles on an integer (or half-integer) grid: touching, overlapping, collinear and
    exactly aligned vertices and wall contacts all happen often."""
    n = draw(st.integers(1, 9))
    obstacles = []
    for _ in range(n):
        kind = draw(st.sampled_from(["rect", "tri", "l"]))
        x = draw(st.integers(0, 22)) / 2
        y = draw(st.integers(0, 16)) / 2
        w = draw(st.integers(1, 6)) / 2
        h = draw(st.integers(1, 6)) / 2
        x1, y1 = min(x + w, GRID_BOUNDS[2]), min(y + h, GRID_BOUNDS[3])
        if x1 <= x or y1 <= y:
            continue
        if kind == "rect":
            obstacles.append(rect(x, y, x1, y1))
        elif kind == "tri":
            obstacles.append([[x, y], [x1, y], [x, y1]] if draw(st.booleans()) else [[x, y1], [x1, y1], [x1, y]])
        else:
            mx, my = (x + x1) / 2, (y + y1) / 2
            obstacles.append([[x, y], [x1, y], [x1, my], [mx, my], [mx, y1], [x, y1]])
    return obstacles


@st.composite
def float_scene(draw):
    """Convex and star-shaped (non-convex) polygons at arbitrary positions, possibly overlapping."""
    n = draw(st.integers(1, 8))
    obstacles = []
    for _ in range(n):
        cx = draw(st.floats(1.0, 11.0))
        cy = draw(st.floats(1.0, 8.0))
        k = draw(st.integers(3, 9))
        r = draw(st.floats(0.2, 1.0))
        phase = draw(st.floats(0, 2 * math.pi))
        jag = draw(st.lists(st.floats(0.35, 1.0), min_size=k, max_size=k))
        convex = draw(st.booleans())
        pts = [[cx + r * (1 if convex else jag[i]) * math.cos(phase + 2 * math.pi * i / k),
                cy + r * (1 if convex else jag[i]) * math.sin(phase + 2 * math.pi * i / k)] for i in range(k)]
        obstacles.append(pts[::-1] if draw(st.booleans()) else pts)
    return obstacles


@settings(max_examples=scaled_examples(60), deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(grid_scene())
def test_random_grid_scenes(obstacles):
    d, stats = hgaplan._core.decompose_with_stats(GRID_BOUNDS, obstacles)
    check_decomposition(GRID_BOUNDS, obstacles, d)
    assert stats["unresolved_corners"] == 0
    assert stats["paper_links"] + stats["repair_links"] == d.link_count


@settings(max_examples=scaled_examples(60), deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(float_scene(), st.tuples(st.floats(0, 12), st.floats(0, 9)), st.tuples(st.floats(0, 12), st.floats(0, 9)))
# Found by hypothesis: the heptagon's left edge is vertical to 2e-15, and the free links from its
# two ends to the top wall bound a convex region of area about 1e-15.
@example(obstacles=[[[9.45506105544409, 7.0], [9.283725927292462, 7.35578105959132],
                     [8.898739388935434, 7.4436517246993645], [8.590004156050059, 7.197443592262864],
                     [8.590004156050057, 6.802556407737136], [8.898739388935434, 6.5563482753006355],
                     [9.283725927292462, 6.64421894040868]]], start=(0.0, 0.0), goal=(0.0, 0.0))
def test_random_float_scenes_and_routes(obstacles, start, goal):
    d = hgaplan.decompose(GRID_BOUNDS, obstacles)
    check_decomposition(GRID_BOUNDS, obstacles, d)
    start, goal = np.array(start), np.array(goal)
    free, _ = free_space(GRID_BOUNDS, obstacles)
    mid = hgaplan.find_route(d, start, goal, "midpoint")
    opt = hgaplan.find_route(d, start, goal, "optimised")
    assert (mid is None) == (opt is None)
    # A route exists exactly when start and goal are in one free component.
    components = free.geoms if hasattr(free, "geoms") else [free]
    same = any(g.covers(Point(start)) and g.covers(Point(goal)) for g in components)
    assert (mid is not None) == same
    if mid is not None:
        check_route(GRID_BOUNDS, obstacles, d, mid, start, goal)
        check_route(GRID_BOUNDS, obstacles, d, opt, start, goal)
        assert opt.links == mid.links and opt.length <= mid.length


# --- CLI and plotting ----------------------------------------------------------------------------


def _hga_plan():
    exe = os.environ.get("HGA_PLAN") or shutil.which("hga_plan")
    return exe


@pytest.mark.skipif(_hga_plan() is None, reason="hga_plan is not on PATH")
def test_cli_decompose_writes_the_issue_keys(tmp_path):
    out = tmp_path / "d.json"
    proc = subprocess.run([_hga_plan(), "decompose", str(EXAMPLE), "-o", str(out)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    doc = json.loads(out.read_text())
    for key in ("free_links", "regions", "edges", "start_region", "goal_region", "route", "intermediate_goals"):
        assert key in doc
    scenario = hgaplan.load_scenario(str(EXAMPLE))
    d = hgaplan.decompose(scenario)
    assert np.array_equal(np.asarray(doc["free_links"]), d.free_links)
    assert doc["edges"] == d.edges.tolist()
    assert doc["intermediate_goals"][-1] == list(scenario.goal)
    bad = subprocess.run([_hga_plan(), "decompose", str(EXAMPLE), "--route", "sideways"], capture_output=True, text=True)
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1


def test_plotting_draws_figures_2_to_4(tmp_path):
    pytest.importorskip("matplotlib")
    from hgaplan import plotting

    scenario = hgaplan.load_scenario(str(EXAMPLE))
    fig = plotting.global_path_figure(scenario, kind="optimised")
    fig.savefig(tmp_path / "gpp.png", dpi=60)
    assert (tmp_path / "gpp.png").stat().st_size > 1000
    pocket = (PAPER_BOUNDS, paper_scenes()["pocket"])
    path = hgaplan.plan_global_path(PAPER_BOUNDS, pocket[1], (0, 2.5), (5, 6), 0.5)
    fig = plotting.global_path_figure(pocket, path)  # no route: still a figure
    fig.savefig(tmp_path / "none.png", dpi=60)
