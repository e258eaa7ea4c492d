"""Collision and clearance against shapely, on several scenes, near contact and at other scales."""

import numpy as np
import pytest
from reference import Reference, scaled
from scenes import example, random_scene

import hgaplan

SCENES = {
    "three-obstacles": example(),
    "twenty-links-thirty-obstacles": random_scene(5, 20, 30),
    "bars-among-l-shapes": random_scene(8, 8, 12, width=0.15, nonconvex=True),
    "many-pieces": random_scene(13, 6, 60, nonconvex=True),
}


def configurations(s, n, rng):
    """Half uniform over the limits, half perturbations of the start: both colliding and free."""
    lo, hi = s.joint_limits[:, 0], s.joint_limits[:, 1]
    uniform = rng.uniform(lo, hi, size=(n // 2, s.dof))
    near = np.clip(s.start + rng.normal(0, 0.35, size=(n - n // 2, s.dof)), lo, hi)
    return np.vstack([uniform, near])


@pytest.mark.parametrize("name", SCENES)
def test_collides_and_clearance_agree_with_shapely(name):
    s = hgaplan.load_scenario(SCENES[name])
    ref = Reference(s)
    rng = np.random.default_rng(1)
    Q = configurations(s, 1500, rng)
    hits = s.collides_batch(Q)
    clear = s.clearance_batch(Q)
    for q, hit, c in zip(Q, hits, clear):
        assert hit == ref.collides(q), (q.tolist(), s.check(q).reason)
        assert c == pytest.approx(ref.clearance(q), abs=1e-9)
    # The sample is informative: neither almost all free nor almost all colliding.
    assert 0.1 < hits.mean() < 0.95


@pytest.mark.parametrize("factor", [0.01, 100.0])
@pytest.mark.parametrize("name", ["three-obstacles", "bars-among-l-shapes"])
def test_scaled_scenes_give_the_same_answers(name, factor):
    unit = hgaplan.load_scenario(SCENES[name])
    big = hgaplan.load_scenario(scaled(SCENES[name], factor))
    ref = Reference(big)
    Q = configurations(unit, 600, np.random.default_rng(2))
    np.testing.assert_array_equal(unit.collides_batch(Q), big.collides_batch(Q))
    np.testing.assert_allclose(big.clearance_batch(Q), unit.clearance_batch(Q) * factor, rtol=1e-9, atol=1e-12 * factor)
    for q in Q[:200]:
        assert big.collides(q) == ref.collides(q)


def boundary_pairs(s, rng, count, delta):
    """Configurations just before and just after first contact along random joint-space segments."""
    pairs = []
    lo, hi = s.joint_limits[:, 0], s.joint_limits[:, 1]
    while len(pairs) < count:
        a = s.start
        b = np.clip(s.start + rng.normal(0, 0.8, s.dof), lo, hi)
        if not s.collides(b):
            continue
        t0, t1 = 0.0, 1.0  # free at t0, colliding at t1
        for _ in range(60):
            mid = 0.5 * (t0 + t1)
            if s.collides(a + mid * (b - a)):
                t1 = mid
            else:
                t0 = mid
        step = delta / np.linalg.norm(b - a)
        pairs.append((a + (t0 - step) * (b - a), a + (t1 + step) * (b - a)))
    return pairs


@pytest.mark.parametrize("factor", [1.0, 0.01, 100.0])
def test_near_contact_is_decided_like_shapely(factor):
    doc = scaled(SCENES["three-obstacles"], factor)
    s = hgaplan.load_scenario(doc)
    ref = Reference(s)
    for free, hit in boundary_pairs(s, np.random.default_rng(4), 40, 1e-7):
        assert not s.collides(free) and not ref.collides(free)
        assert s.collides(hit) and ref.collides(hit)
        # Just before contact the clearance is tiny but positive, and shapely agrees on it.
        assert 0 < s.clearance(free) < 1e-5 * factor
        assert s.clearance(free) == pytest.approx(ref.clearance(free), rel=1e-3, abs=1e-12 * factor)


def test_check_names_what_is_hit():
    s = hgaplan.load_scenario(SCENES["three-obstacles"])
    contact = s.check(np.zeros(6))
    assert not contact and contact.kind == "none"
    down = np.array([-np.pi / 2, 0, 0, 0, 0, 0])
    contact = s.check(down)
    assert contact and contact.kind == "wall" and contact.link == 1
    assert contact.reason == "link 2 leaves the workspace bounds"
    folded = np.array([0.0, 3.0, 3.0, 0.0, 0.0, 0.0])
    assert s.check(folded).kind == "self"
    over = np.full(6, 3.5)
    assert s.check(over).kind == "limits"
