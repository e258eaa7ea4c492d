"""Collision checks per second, old (before issue 11) against new in the same run.

    python benchmarks/bench_collision.py [--links 6 20 50 100] [--obstacles 3 30 300]
        [--evaluations N] [--motions M] [--repeats R] [--skip-configurations] [--skip-motions]

Configuration checks: hgaplan's checker as it is (``collides_batch``) against the checker as it
was before issue 11 (``_core.collides_reference_batch``) on the same configurations (the report's
scenes and perturbations of the start pose: a mix of valid and colliding). Beside them: the other
early-out order (self-collision before obstacles, ``collides_order_batch``), 2 threads
(``collides_batch_threads``), the ns per link-piece pair, a plain segment-crossing test, and
whether all of them gave the same answers. There is no batch (SoA) path yet, so no scalar-vs-
batch column.

Certified motion checks, three families from a valid pose q0 near the start: "step", q1 = q0
plus a damped-least-squares step that moves the tip by the planner's default IG spacing (half
the mean link length) toward a random point; "mutated", the same plus GeneticSolver's mutation
(each joint with probability 0.05 at the base to 0.3 at the tip, by N(0, sigma), sigma
log-uniform between the step that moves the tip by one goal tolerance and 0.15 rad); "random",
q1 = q0 + N(0, 1/sqrt(k)) per joint (long sweeps, many of them colliding). Every q1 is a valid
configuration (the GA checks that first). As the GA does, the motions of a row share one
prepare_motion_start(q0); "no start" is the new check without it (as OMPL's motion validator and
the planner's re-check call it). Queries per motion count distance queries and probes; "sharper
/ looser" counts motions the new check frees and the old rejected, and the other way round.

Each row's functions run in turn within every repeat and the figures are medians, so a shared
machine's load falls on old and new alike: compare ratios within a run.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # numpy's BLAS threads would spin beside the timed loops

import argparse

import numpy as np

import hgaplan
from hgaplan import _core
from hgaplan.experiments import median_seconds, paired_medians
from hgaplan.scenes import collision_scene, start_perturbations


def scene(links: int, obstacles: int, seed: int = 0):
    # The benchmark report's scenes (hgaplan.bench.collision_rate).
    return hgaplan.load_scenario(collision_scene(links, obstacles, seed))


def dls_step(s, q: np.ndarray, target: np.ndarray, damping: float = 1e-3) -> np.ndarray:
    p = s.forward(q)
    lengths = np.diff(p, axis=0)
    # d tip / d q_i = sum over links j >= i of the rotated link vector.
    J = np.stack([-np.cumsum(lengths[::-1, 1])[::-1], np.cumsum(lengths[::-1, 0])[::-1]])
    e = target - p[-1]
    return q + J.T @ np.linalg.solve(J @ J.T + damping ** 2 * np.eye(2), e)


def motions(s, n: int, rng, kind: str):
    """q0 (a valid pose near the start) and n one-IG-step targets, each valid as a configuration
    (the GA checks the configuration before the motion)."""
    lo, hi = s.joint_limits[:, 0], s.joint_limits[:, 1]
    q0 = s.start
    spacing = 0.5 * float(np.mean(s.links))
    k = s.dof
    rates = 0.05 + (0.3 - 0.05) * np.arange(k) / max(1, k - 1)
    links = np.linalg.norm(np.diff(s.forward(s.start), axis=0), axis=1)
    rest = np.cumsum(links[::-1])[::-1]
    min_steps = np.minimum(0.15, 0.02 * links.min() / rest)
    tip = s.forward(q0)[-1]
    out = []
    tries = 0
    while len(out) < n and tries < 50 * n:
        tries += 1
        if kind == "random":
            q1 = np.clip(q0 + rng.normal(0.0, 1.0 / np.sqrt(k), k), lo, hi)
            if not s.collides(q1):
                out.append(q1)
            continue
        angle = rng.uniform(0, 2 * np.pi)
        q1 = dls_step(s, q0, tip + spacing * np.array([np.cos(angle), np.sin(angle)]))
        if kind == "mutated":
            # GeneticSolver's mutation: sigma log-uniform between the step that moves the tip by
            # one goal tolerance (2% of the shortest link) and 0.15 rad.
            mask = rng.random(k) < rates
            sigma = 0.15 * (min_steps / 0.15) ** rng.random(k)
            q1 = q1 + mask * sigma * rng.normal(0.0, 1.0, k)
        q1 = np.clip(q1, lo, hi)
        if not s.collides(q1):
            out.append(q1)
    return q0, np.array(out).reshape(-1, k)


def plain_segment_ns(n: int = 2_000_000) -> float:
    rng = np.random.default_rng(0)
    seg = rng.uniform(-1, 1, size=(n, 8))
    t = median_seconds(lambda: _core.plain_segment_tests(seg), 3)
    return 1e9 * t / n


def configuration_rows(links, obstacles, evaluations, repeats, seg_ns):
    print(f"\nConfiguration checks, one thread unless said (plain segment-crossing test: {seg_ns:.1f} ns)")
    print(f"{'links':>5}{'obst':>6}{'pieces':>7}{'colliding':>10}{'old /s':>12}{'new /s':>12}{'new/old':>8}"
          f"{'self 1st /s':>12}{'2 thr /s':>12}{'ns/pair old':>12}{'ns/pair new':>12}{'same':>5}")
    rows = []
    for k in links:
        for o in obstacles:
            s = scene(k, o)
            n = max(2000, evaluations * 6 // k)
            Q = start_perturbations(s, n, np.random.default_rng(0))
            new = s.collides_batch(Q)
            same = bool(np.array_equal(new, _core.collides_reference_batch(s, Q))
                        and np.array_equal(new, _core.collides_order_batch(s, Q, True))
                        and np.array_equal(new, _core.collides_batch_threads(s, Q, 2)))
            t_old, t_new, t_self, t_two = paired_medians(
                [lambda: _core.collides_reference_batch(s, Q), lambda: s.collides_batch(Q),
                 lambda: _core.collides_order_batch(s, Q, True),
                 lambda: _core.collides_batch_threads(s, Q, 2)], repeats)
            pairs = k * len(s.pieces)
            r_new, r_old = n / t_new, n / t_old
            rows.append(dict(links=k, obstacles=len(s.obstacles), pieces=len(s.pieces),
                             colliding=float(new.mean()), old=r_old, new=r_new, self_first=n / t_self, two_threads=n / t_two, same=same))
            print(f"{k:>5}{len(s.obstacles):>6}{len(s.pieces):>7}{new.mean():>10.0%}{r_old:>12,.0f}"
                  f"{r_new:>12,.0f}{r_new / r_old:>7.1f}x{n / t_self:>12,.0f}{n / t_two:>12,.0f}"
                  f"{1e9 / (r_old * pairs):>12.2f}"
                  f"{1e9 / (r_new * pairs):>12.2f}{'yes' if same else 'NO':>5}")
    return rows


def motion_rows(links, obstacles, count, repeats, kinds=("step", "mutated", "random")):
    print("\nCertified motion checks of one IG step, one thread (shared prepare_motion_start)")
    print(f"{'links':>5}{'obst':>6}{'kind':>9}{'free':>6}{'old /s':>11}{'new /s':>11}{'new/old':>9}"
          f"{'q/motion old':>14}{'q/motion new':>14}{'us/q old':>10}{'us/q new':>10}{'no start':>11}  sharper / looser")
    rows = []
    for k in links:
        for o in obstacles:
            s = scene(k, o)
            for kind in kinds:
                q0, Q1 = motions(s, count, np.random.default_rng(1), kind)
                if len(Q1) < 10:
                    print(f"{k:>5}{len(s.obstacles):>6}{kind:>9}  (fewer than 10 valid targets: skipped)")
                    continue
                st_new, q_new = _core.check_motions_batch(s, q0, Q1)
                st_old, q_old = _core.check_motions_batch(s, q0, Q1, reference=True)
                t_old, t_new, t_alone = paired_medians(
                    [lambda: _core.check_motions_batch(s, q0, Q1, reference=True),
                     lambda: _core.check_motions_batch(s, q0, Q1),
                     lambda: _core.check_motions_batch(s, q0, Q1, shared_start=False)], repeats)
                n = len(Q1)
                sharper = int(np.sum((st_new == 0) & (st_old != 0)))
                worse = int(np.sum((st_new != 0) & (st_old == 0)))
                row = dict(links=k, obstacles=len(s.obstacles), kind=kind, motions=n,
                           free=float(np.mean(st_new == 0)), old=n / t_old, new=n / t_new, no_start=n / t_alone,
                           queries_old=float(q_old.mean()), queries_new=float(q_new.mean()),
                           us_per_query_old=1e6 * t_old / max(1, q_old.sum()),
                           us_per_query_new=1e6 * t_new / max(1, q_new.sum()), sharper=sharper, worse=worse)
                rows.append(row)
                per_query_new = f"{row['us_per_query_new']:.3f}" if row["queries_new"] >= 0.5 else "-"
                print(f"{k:>5}{len(s.obstacles):>6}{row['kind']:>9}{row['free']:>6.0%}{row['old']:>11,.0f}"
                      f"{row['new']:>11,.0f}{row['new'] / row['old']:>8.1f}x{row['queries_old']:>14.1f}"
                      f"{row['queries_new']:>14.1f}{row['us_per_query_old']:>10.3f}"
                      f"{per_query_new:>10}{row['no_start']:>11,.0f}"
                      f"{sharper:>7} / {worse}")
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--links", type=int, nargs="+", default=[6, 20, 50, 100])
    parser.add_argument("--obstacles", type=int, nargs="+", default=[3, 30, 300])
    parser.add_argument("--evaluations", type=int, default=100_000,
                        help="configurations at 6 links (fewer for longer arms)")
    parser.add_argument("--motions", type=int, default=300, help="motions per row")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--skip-configurations", action="store_true")
    parser.add_argument("--skip-motions", action="store_true")
    args = parser.parse_args()
    seg_ns = plain_segment_ns()
    if not args.skip_configurations:
        configuration_rows(args.links, args.obstacles, args.evaluations, args.repeats, seg_ns)
    if not args.skip_motions:
        motion_rows(args.links, args.obstacles, args.motions, args.repeats)


if __name__ == "__main__":
    main()
