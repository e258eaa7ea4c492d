"""Timed trajectories (hgaplan.timing, Plan.timed, python -m hgaplan retime), checked against
independent references: the limits by finite differences of the sampled positions, the chords
between samples by shapely at fine resolution (test_planner's re-check), a straight motion's
duration by the closed-form time-optimal bang-bang (or bang-coast-bang) law.

Tolerances: a finite-difference velocity is the mean of the motion's velocity over one period,
so it is within the limit up to rounding (relative 1e-9); a second difference is a weighted
mean of the acceleration over two periods, within the limit up to rounding and the difference's
cancellation (relative 1e-9 plus 8 eps max|q| / period^2); a central difference differs from
the sampled velocity by at most max_acceleration x period / 2.
"""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
from reference import Reference
from test_planner import invalid_rows, motion_samples

import hgaplan
from hgaplan import _core
from hgaplan._extras import MissingExtra
from hgaplan.timing import TimedTrajectory, from_dict, retime
from hgaplan.timing.path import BlendedPath, initial_radii

pytest.importorskip("toppra", reason="toppra is not installed (pip install 'hgaplan[timing]')")

V = np.array([1.0, 1.2, 1.5, 2.0, 2.5, 3.0])  # rad/s, per joint
A = np.array([2.0, 2.0, 3.0, 4.0, 5.0, 6.0])  # rad/s^2
EPS = np.finfo(float).eps


@pytest.fixture(scope="module")
def timed(plan, scene):
    return plan.timed(scene, max_velocity=V, max_acceleration=A)


def check_limits(t: TimedTrajectory, v, a):
    q, dt = t.positions, t.sample_period
    v, a = np.broadcast_to(v, q.shape[1]), np.broadcast_to(a, q.shape[1])
    fd_v = np.diff(q, axis=0) / dt
    assert (np.abs(fd_v) <= v * (1 + 1e-9)).all(), np.max(np.abs(fd_v) / v)
    fd_a = np.diff(q, 2, axis=0) / dt**2
    rounding = 8 * EPS * np.abs(q).max() / dt**2
    assert (np.abs(fd_a) <= a * (1 + 1e-9) + rounding).all(), np.max(np.abs(fd_a) / a)
    # The reported velocities and accelerations are within the limits and agree with the positions.
    assert (np.abs(t.velocities) <= v * (1 + 1e-9)).all() and (np.abs(t.accelerations) <= a * (1 + 1e-9)).all()
    central = (q[2:] - q[:-2]) / (2 * dt)
    assert (np.abs(central - t.velocities[1:-1]) <= a * dt / 2 + 1e-9).all()
    assert np.all(t.velocities[0] == 0) and np.all(t.velocities[-1] == 0)


def check_times_and_ends(t: TimedTrajectory, path):
    assert t.times[0] == 0 and (np.diff(t.times) > 0).all()
    np.testing.assert_allclose(np.diff(t.times), t.sample_period, rtol=1e-12)
    assert t.duration == t.times[-1] and len(t.positions) == len(t.velocities) == len(t.accelerations) == t.samples
    np.testing.assert_array_equal(t.positions[0], path[0])
    np.testing.assert_array_equal(t.positions[-1], path[-1])


def invalid_chords(scenario, positions) -> int:
    """Chords between consecutive samples that shapely finds in collision (sampled so finely that
    no point of the arm moves more than 1% of the shortest link between two checks)."""
    ref = Reference(scenario)
    resolution = 0.01 * float(np.min(scenario.links))
    pieces = [motion_samples(scenario, a, b, resolution) for a, b in zip(positions[:-1], positions[1:])]
    owner = np.concatenate([np.full(len(p), i) for i, p in enumerate(pieces)])
    bad = invalid_rows(ref, scenario, np.vstack(pieces))
    return len(np.unique(owner[bad]))


def test_the_limits_hold_at_every_sample(timed):
    check_limits(timed, V, A)
    assert timed.max_velocity.tolist() == V.tolist() and timed.max_acceleration.tolist() == A.tolist()


def test_times_increase_from_zero_and_the_ends_are_the_paths(timed, plan):
    check_times_and_ends(timed, np.asarray(plan.configurations))
    assert timed.corners == len(plan.configurations) - 2 and timed.chords == timed.samples - 1


def test_every_chord_between_samples_is_collision_free(timed, scene):
    assert invalid_chords(scene, timed.positions) == 0
    assert all(_core.check_motion(scene, a, b)["status"] == "free"
               for a, b in zip(timed.positions[:-1:25], timed.positions[1::25]))


def test_timing_is_deterministic(plan, scene, timed):
    again = plan.timed(scene, max_velocity=V, max_acceleration=A)
    np.testing.assert_array_equal(again.positions, timed.positions)
    np.testing.assert_array_equal(again.accelerations, timed.accelerations)


def straight_time(length, v, a):
    """Closed-form time-optimal rest-to-rest time along a straight line: speed V and acceleration
    Acc along it are the tightest joint's."""
    return 2 * np.sqrt(length / a) if length < v * v / a else length / v + v / a


OPEN_SCENE = {"name": "open", "workspace": {"bounds": [-8, -8, 8, 8]}, "robot": {"links": [1] * 6},
              "start": [0.3, 0.1, 0.1, 0.1, 0.1, 0.1], "goal": [-3.5, 4.0]}


@pytest.mark.parametrize("distance", [0.05, 2.0])
def test_a_straight_path_is_timed_as_a_straight_path(distance):
    scene = hgaplan.load_scenario(OPEN_SCENE)
    start = np.asarray(scene.start)
    direction = np.array([0.3, -0.2, 0.1, 0.4, -0.1, 0.2])
    end = start + distance * direction / np.linalg.norm(direction)
    assert _core.check_motion(scene, start, end)["status"] == "free"
    t = retime(scene, [start, end], max_velocity=V, max_acceleration=A)
    check_limits(t, V, A)
    check_times_and_ends(t, [start, end])
    # Every sample lies on the segment, in order.
    u = (end - start) / np.linalg.norm(end - start)
    along = (t.positions - start) @ u
    np.testing.assert_allclose(t.positions, start + along[:, None] * u, rtol=0, atol=1e-12)
    assert (np.diff(along) >= -1e-15).all()
    unit = np.abs(u)
    optimum = straight_time(np.linalg.norm(end - start), np.min(V / unit), np.min(A / unit))
    assert optimum - 1e-9 <= t.duration <= optimum / 0.99 + t.sample_period + 1e-9
    assert t.corners == 0 and t.stops == ()


# A two-link arm whose straight L-shaped path hugs the tip of a C-space obstacle: the blend at its
# corner cuts into it, a tighter one does not.
CORNER_SCENE = {"name": "corner", "workspace": {"bounds": [-3, -3, 3, 3]},
                "obstacles": [{"name": "post", "vertices": [[1.3, 0.9], [1.5, 0.9], [1.5, 1.1], [1.3, 1.1]]}],
                "robot": {"links": [1, 1], "joint_limits": [[-3.1416, 3.1416]], "max_velocity": 1.0,
                          "max_acceleration": [2.0, 3.0]},
                "start": [0.4, 1.32], "goal": [0, 1.5]}
CORNER_PATH = np.array([[0.4, 1.32], [-0.1, 1.32], [-0.1, 0.52]])


def test_a_blend_that_collides_is_tightened_until_its_chords_are_free():
    s = hgaplan.load_scenario(CORNER_SCENE)
    # The fallback is needed: shapely finds the first blend in collision.
    ref = Reference(s)
    first = BlendedPath(CORNER_PATH, initial_radii(CORNER_PATH))
    assert invalid_rows(ref, s, first(np.linspace(0, first.length, 2000))).any()
    t = retime(s, CORNER_PATH)
    assert t.tightened == 1 and t.stops == () and t.blended == 1
    check_limits(t, [1.0, 1.0], [2.0, 3.0])
    check_times_and_ends(t, CORNER_PATH)
    assert invalid_chords(s, t.positions) == 0


def test_a_corner_that_stays_in_collision_becomes_a_stop_on_the_exact_polyline(monkeypatch):
    import hgaplan.timing.certify as certify

    monkeypatch.setattr(certify, "MAX_TIGHTENINGS", 0)  # the first failure is the last resort
    s = hgaplan.load_scenario(CORNER_SCENE)
    t = retime(s, CORNER_PATH)
    assert t.stops == (1,) and t.blended == 0 and t.tightened == 1
    at = np.flatnonzero((t.positions == CORNER_PATH[1]).all(axis=1))
    assert len(at) == 1 and np.all(t.velocities[at[0]] == 0)
    # Every sample lies on one of the two straight motions.
    on_first = np.isclose(t.positions[:, 1], 1.32, rtol=0, atol=1e-12)
    on_second = np.isclose(t.positions[:, 0], -0.1, rtol=0, atol=1e-12)
    assert (on_first | on_second).all()
    check_limits(t, [1.0, 1.0], [2.0, 3.0])
    assert invalid_chords(s, t.positions) == 0


def test_the_blended_path_is_smooth_and_each_blend_stays_in_its_corners_triangle():
    rng = np.random.default_rng(0)
    w = np.cumsum(rng.normal(0, 1, (7, 4)), axis=0)
    radii = initial_radii(w)
    path = BlendedPath(w, radii)
    # Derivatives against central differences of the positions; continuity across the pieces (C2).
    s, h = np.linspace(1e-3, path.length - 1e-3, 3000), 1e-5
    np.testing.assert_allclose(path(s, 1), (path(s + h) - path(s - h)) / (2 * h), rtol=0, atol=1e-8)
    np.testing.assert_allclose(path(s, 2), (path(s + h) - 2 * path(s) + path(s - h)) / h**2, rtol=0, atol=1e-3)
    joins = path.breaks[1:-1]
    for order in (0, 1, 2):
        np.testing.assert_allclose(path(joins - 1e-10, order), path(joins + 1e-10, order), rtol=0, atol=1e-7)
    # Unit speed on the straight pieces, which lie on the waypoints' motions.
    assert np.allclose(np.linalg.norm(path(s[~path.is_blend[np.searchsorted(path.breaks, s) - 1]], 1), axis=1), 1)
    for j, s0, s1 in path.blend_intervals():
        corner = np.stack([w[j] - radii[j] * (w[j] - w[j - 1]) / np.linalg.norm(w[j] - w[j - 1]), w[j],
                           w[j] + radii[j] * (w[j + 1] - w[j]) / np.linalg.norm(w[j + 1] - w[j])])
        q = path(np.linspace(s0, s1, 50))
        # Barycentric weights of each point in the triangle (least squares with the weights summing to 1).
        system = np.vstack([corner.T, np.ones(3)])
        weights, *_ = np.linalg.lstsq(system, np.vstack([q.T, np.ones(len(q))]), rcond=None)
        np.testing.assert_allclose(system @ weights, np.vstack([q.T, np.ones(len(q))]), rtol=0, atol=1e-12)
        assert (weights >= -1e-12).all()


def test_a_path_that_turns_back_stops_where_it_turns():
    s = hgaplan.load_scenario(OPEN_SCENE)
    start = np.asarray(s.start)
    there = start + np.array([0.4, 0.2, 0, 0, 0, 0])
    back = start + np.array([0.1, 0.1, 0.02, 0, 0, 0])
    t = retime(s, [start, there, back], 1.0, 2.0)
    assert t.stops == (1,) and t.reversals == 1 and t.tightened == 0 and t.blended == 0
    at = np.flatnonzero((t.positions == there).all(axis=1))
    assert len(at) == 1 and np.all(t.velocities[at[0]] == 0)
    check_limits(t, 1.0, 2.0)


def random_walk(scene, seed: int, steps: int) -> np.ndarray:
    """A path of random certified straight motions from the start (corners of every sharpness)."""
    rng = np.random.default_rng(seed)
    path = [np.asarray(scene.start)]
    while len(path) <= steps:
        q = path[-1] + rng.normal(0, 0.25, scene.dof)
        if not scene.collides(q) and _core.check_motion(scene, path[-1], q)["status"] == "free":
            path.append(q)
    return np.asarray(path)


@pytest.mark.parametrize("seed", [1, 2])
def test_any_certified_path_is_timed_within_the_limits_and_certified(scene, seed):
    path = random_walk(scene, seed, 8)
    t = retime(scene, path, max_velocity=V, max_acceleration=A, sample_period=0.02)
    check_limits(t, V, A)
    check_times_and_ends(t, path)
    assert invalid_chords(scene, t.positions) == 0
    assert t.corners == 7 and t.blended + len(t.stops) == 7


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"max_velocity": 0.0}, r"^max_velocity: the velocity limit of every joint must be a finite number > 0, got 0$"),
        ({"max_velocity": [1, 1, -1, 1, 1, 1]}, r"^max_velocity\[2\]: joint 3's velocity limit must be a finite number > 0, got -1$"),
        ({"max_velocity": [1, 1, 1, 1, np.nan, 1]}, r"^max_velocity\[4\]: joint 5's velocity limit .* got nan$"),
        ({"max_acceleration": np.inf}, r"^max_acceleration: the acceleration limit of every joint .* got inf$"),
        ({"max_acceleration": [1, 2, 3, 4]}, r"^max_acceleration: expected 1 or 6 values, got 4$"),
        ({"max_acceleration": "fast"}, r"^max_acceleration: expected a number or one number per joint"),
        ({"max_velocity": [1, 1, "x", 1, 1, 1]}, r"^max_velocity\[2\]: joint 3's velocity limit must be a number"),
        ({"sample_period": 0}, r"^sample_period: must be a finite number of seconds > 0, got 0$"),
        ({"sample_period": 1e-9}, r"^sample_period: 1e-09 s would take more than"),
    ],
    ids=["zero", "negative", "nan", "infinity", "wrong-count", "wrong-type", "wrong-type-item", "zero-period",
         "tiny-period"],
)
def test_bad_limits_are_refused_naming_the_field(scene, plan, kwargs, message):
    limits = {"max_velocity": V, "max_acceleration": A, **kwargs}
    with pytest.raises(hgaplan.ScenarioError, match=message):
        retime(scene, plan.configurations, **limits)


def test_no_limits_at_all_is_a_clear_error(scene, plan):
    with pytest.raises(hgaplan.ScenarioError, match=r"^max_velocity: no joint velocity limit: give max_velocity="):
        plan.timed(scene)
    with pytest.raises(hgaplan.ScenarioError, match=r"^max_acceleration: no joint acceleration limit"):
        plan.timed(scene, max_velocity=1.0)


def test_plan_timed_uses_the_plans_scenario_and_the_robots_limits():
    doc = json.loads(hgaplan.example_path("three_obstacles").read_text())
    doc["robot"].update(max_velocity=1.5, max_acceleration=list(A))
    s = hgaplan.load_scenario(doc)
    for p in (hgaplan.plan(s, seed=1, threads=1), hgaplan.planner(seed=1).plan(s)):
        t = p.timed()
        assert t.max_velocity.tolist() == [1.5] * 6 and t.max_acceleration.tolist() == A.tolist()
        check_limits(t, 1.5, A)
        assert t.plan["configurations"] == p.configurations.tolist()
    orphan = _core._plan(s)  # the core's own entry point: nothing remembers its scenario
    with pytest.raises(hgaplan.ScenarioError, match=r"^scenario: this Plan was not made by hgaplan.plan"):
        orphan.timed()
    assert orphan.timed(s).duration > 0


def test_an_uncertified_path_is_refused_naming_the_motion(scene):
    start = np.asarray(scene.start)
    through = start.copy()
    through[0] = 1.2  # the arm swept through obstacle B on the way
    assert scene.collides(through)
    with pytest.raises(hgaplan.ScenarioError, match=r"^configurations\[1\]: configuration 2 is not valid: "):
        retime(scene, [start, through], 1.0, 1.0)
    far = start + np.array([3.0, 0, 0, 0, 0, 0])
    if not scene.collides(far):
        with pytest.raises(hgaplan.ScenarioError, match=r"^configurations\[0\] to \[1\]: the straight motion from "
                                                        r"configuration 1 to 2 does not pass the certified motion check"):
            retime(scene, [start, far], 1.0, 1.0)
    with pytest.raises(hgaplan.ScenarioError, match=r"^configurations: expected rows of 6 joint angles"):
        retime(scene, [[0.0, 0.0]], 1.0, 1.0)


def test_one_configuration_is_a_single_sample(scene):
    t = retime(scene, [scene.start, scene.start], 1.0, 1.0)
    assert t.samples == 1 and t.duration == 0 and t.positions.tolist() == [list(scene.start)]


def test_the_document_round_trips(timed):
    again = from_dict(json.loads(timed.to_json()), dof=6)
    for key in ("times", "positions", "velocities", "accelerations", "max_velocity", "waypoints"):
        np.testing.assert_array_equal(getattr(again, key), getattr(timed, key))
    assert (again.corners, again.blended, again.stops, again.chords) == (timed.corners, timed.blended, timed.stops,
                                                                          timed.chords)
    assert again.plan["success"] is True
    with pytest.raises(hgaplan.ScenarioError, match=r"timed: times must start at 0 and increase strictly"):
        from_dict({**timed.to_dict(), "times": [0.0] + timed.times[:-1].tolist()[::-1]})


def test_the_retime_command_writes_the_timed_trajectory(plan, tmp_path):
    plan_file = tmp_path / "plan.json"
    plan_file.write_text(plan.to_json())
    out = tmp_path / "timed.json"
    cmd = [sys.executable, "-m", "hgaplan", "retime", str(hgaplan.example_path("three_obstacles")), str(plan_file),
           "-o", str(out), "--max-velocity", *map(str, V), "--max-acceleration", "2"]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("timed: ") and "chords certified" in r.stdout
    doc = json.loads(out.read_text())
    assert doc["max_velocity"] == V.tolist() and doc["max_acceleration"] == [2.0] * 6 and doc["sample_period"] == 0.01
    t = from_dict(doc, dof=6)
    check_limits(t, V, 2.0)
    check_times_and_ends(t, np.asarray(plan.configurations))
    assert doc["plan"]["configurations"] == json.loads(plan.to_json())["configurations"]
    r = subprocess.run(cmd[:-2] + ["--max-acceleration", "0"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 2
    assert r.stderr.strip() == ("hgaplan: error: max_acceleration: the acceleration limit of every joint must be a "
                                "finite number > 0, got 0")


def test_without_toppra_timing_says_what_to_install_and_the_rest_works(scene, plan, monkeypatch):
    monkeypatch.setitem(sys.modules, "toppra", None)  # import toppra now raises ImportError
    with pytest.raises(MissingExtra, match=r"needs toppra, which is not installed for this Python 3\.\d+: "
                                           r"pip install 'hgaplan\[timing\]' \(toppra .* wheels for CPython 3.11 and 3.13"):
        plan.timed(scene, max_velocity=1.0, max_acceleration=1.0)
    assert isinstance(MissingExtra("x"), ImportError)
    assert hgaplan.plan(scene, seed=1, threads=1).success  # planning does not need it
    code = "import sys, hgaplan; hgaplan.plan(hgaplan.example_path(), threads=1); print('toppra' in sys.modules)"
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert r.stdout.strip() == "False", r.stderr
