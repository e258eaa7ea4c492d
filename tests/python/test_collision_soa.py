"""Scenario.collides_soa, the structure-of-arrays batch check (issue 22), against the scalar checker:
the same answers bit for bit on random postures and on postures in and near contact."""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scenes import random_scene
from test_collision import first_contact

import hgaplan
from hgaplan import _core

SCENES = {
    (links, obstacles, width): hgaplan.load_scenario(random_scene(links + obstacles, links, obstacles, width=width))
    for links, obstacles, width in [(6, 3, 0.0), (13, 30, 0.0), (50, 30, 0.0), (100, 30, 0.0), (24, 12, 0.08)]
}


def boundary_postures(s, rng, wanted):
    """Postures on the free/colliding boundary (bisection along random joint-space lines to the
    last bit), and 1e-14 to 1e-8 of the line away on either side: contacts and near misses."""
    k = s.dof
    lo, hi = s.joint_limits[:, 0], s.joint_limits[:, 1]
    out = []
    for tries in range(2000):
        if len(out) >= 10 * wanted:
            break
        q0 = s.start
        q1 = np.clip(q0 + rng.normal(0, (1.0 + tries % 4) / np.sqrt(k), k), lo, hi)
        if s.collides(q0) or not s.collides(q1):
            continue
        a, b = first_contact(s, q0, q1)
        for off in (0.0, 1e-14, 1e-12, 1e-10, 1e-8):
            out += [q0 + (a - off) * (q1 - q0), q0 + (b + off) * (q1 - q0)]
    return np.array(out).reshape(-1, k)


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scene=st.sampled_from(sorted(SCENES)), seed=st.integers(0, 2**32 - 1),
       count=st.integers(1, 70), spread=st.sampled_from([0.05, 0.5, 3.0]))
def test_collides_soa_gives_the_scalar_answers(scene, seed, count, spread):
    s = SCENES[scene]
    rng = np.random.default_rng(seed)
    lo, hi = s.joint_limits[:, 0], s.joint_limits[:, 1]
    Q = s.start + rng.normal(0, spread / np.sqrt(s.dof), size=(count, s.dof))
    Q[rng.random(count) < 0.1, 0] = hi[0] + 0.1  # some outside the limits
    Q = np.clip(Q, lo - 0.2, hi + 0.2)
    expected = _core.collides_reference_batch(s, Q)
    np.testing.assert_array_equal(s.collides_soa(np.ascontiguousarray(Q.T)), expected)
    np.testing.assert_array_equal(s.collides_soa(Q.T), expected)  # a strided view is copied
    np.testing.assert_array_equal(s.collides_batch(Q), expected)


@pytest.mark.parametrize("scene", sorted(SCENES))
def test_collides_soa_on_contacts_and_near_misses(scene):
    s = SCENES[scene]
    Q = boundary_postures(s, np.random.default_rng(sum(scene[:2])), 20)
    assert len(Q) == 200
    expected = np.array([bool(s.check(q)) for q in Q])
    assert expected.any() and not expected.all()
    np.testing.assert_array_equal(_core.collides_reference_batch(s, Q), expected)
    np.testing.assert_array_equal(s.collides_soa(np.ascontiguousarray(Q.T)), expected)


def test_collides_soa_names_the_argument_and_the_shape():
    s = SCENES[(6, 3, 0.0)]
    with pytest.raises(hgaplan.ScenarioError, match=r"Q_soa: needs shape \(k, N\) = \(6, N\).*got shape \(5, 6\)"):
        s.collides_soa(np.zeros((5, 6)))
    with pytest.raises(hgaplan.ScenarioError, match=r"Q_soa: .*got shape \(6,\)"):
        s.collides_soa(np.zeros(6))
    assert s.collides_soa(np.zeros((6, 0))).shape == (0,)
