"""Forward kinematics against an independent numpy implementation."""

import numpy as np
import pytest
from reference import forward
from scenes import example, random_scene

import hgaplan


@pytest.mark.parametrize("doc", [example(), random_scene(3, 20, 0)], ids=["six-links", "twenty-links"])
def test_forward_matches_numpy_on_random_configurations(doc):
    s = hgaplan.load_scenario(doc)
    rng = np.random.default_rng(42)
    Q = rng.uniform(-np.pi, np.pi, size=(500, s.dof))
    batch = s.forward_batch(Q)
    assert batch.shape == (500, s.dof + 1, 2)
    for q, got in zip(Q, batch):
        want = forward(s.base, s.links, q)
        np.testing.assert_allclose(s.forward(q), want, rtol=0, atol=1e-12)
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)


def test_forward_rejects_wrong_sizes_with_scenario_error():
    s = hgaplan.load_scenario(example())
    with pytest.raises(hgaplan.ScenarioError, match="has 5 joint angles, the robot has 6"):
        s.forward(np.zeros(5))
    with pytest.raises(hgaplan.ScenarioError, match="has 3 columns"):
        s.forward_batch(np.zeros((4, 3)))
