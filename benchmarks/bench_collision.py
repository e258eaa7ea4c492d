"""Collision evaluations per second, single thread: hgaplan's checker next to a plain loop of
Box2D overlap tests over all pairs (no broadphase, no early exit), in the same run.

    python benchmarks/bench_collision.py [--evaluations N] [--repeats R]

Prints medians over the repeats and the ratio; both sides compute forward kinematics.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

import hgaplan
from hgaplan import _core
from hgaplan.scenes import hexagon_scene, random_scene


def samples(scenario, n, rng, spread):
    """Perturbations of the start pose, clipped to the limits: a mix of valid and colliding poses."""
    lo, hi = scenario.joint_limits[:, 0], scenario.joint_limits[:, 1]
    return np.clip(scenario.start + rng.normal(0.0, spread, size=(n, scenario.dof)), lo, hi)


def median_rate(fn, Q, repeats):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn(Q)
        times.append(time.perf_counter() - t0)
    return len(Q) / statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--evaluations", type=int, default=200_000)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    cases = [
        ("6 links, 3 hexagons", hexagon_scene(), 0.15),
        ("20 links, 30 obstacles", random_scene(1, 20, 30), 0.12),
        ("100 links, 100 obstacles", random_scene(2, 100, 100, radius=(0.01, 0.03)), 0.02),
    ]
    print(f"{'scene':<26}{'pieces':>7}{'colliding':>10}{'hgaplan /s':>14}{'box2d all-pairs /s':>20}{'ratio':>8}")
    for name, doc, spread in cases:
        s = hgaplan.load_scenario(doc)
        n = args.evaluations if s.dof <= 20 else args.evaluations // 10
        Q = samples(s, n, np.random.default_rng(0), spread)
        colliding = s.collides_batch(Q).mean()
        ours = median_rate(s.collides_batch, Q, args.repeats)
        ref = median_rate(lambda X: _core.box2d_reference_collides_batch(s, X), Q, args.repeats)
        print(f"{name:<26}{len(s.pieces):>7}{colliding:>10.0%}{ours:>14,.0f}{ref:>20,.0f}{ours / ref:>7.1f}x")


if __name__ == "__main__":
    main()
