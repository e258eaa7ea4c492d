"""Collision checks per second, old (before issue 11) against new in the same run.

    python benchmarks/bench_collision.py [--links 6 20 50 100] [--obstacles 3 30 300]
        [--evaluations N] [--motions M] [--repeats R] [--kinds step mutated random]
        [--skip-configurations] [--skip-motions] [--targets] [--base DIR]

--targets prints only issue 22's figures: configuration checks per second at 100 links among 30
obstacles, scalar (Scenario.collides_batch: collides() per row) against the SoA batch
(Scenario.collides_soa: CollisionChecker::collides_batch, one call, one thread), and certified
motions per second at 50 links among 30 obstacles (the step and mutated families below), each a
median over --repeats. With --base DIR (a directory holding another build's hgaplan package, e.g.
a copy of site-packages/hgaplan made at the base commit) every repeat measures both builds, each
in its own process, in turn (base first on even repeats, this build first on odd ones), and the
ratios this/base are printed: the load of a shared machine falls on both alike. These figures are
per CPU second of the process (time.process_time; the checks run on one thread), not per wall second: on a machine with
more runnable threads than cores that is what the check costs, not how long it waited for a core.

Configuration checks, on the same configurations (the report's scenes and perturbations of the
start pose: a mix of valid and colliding): "old" is the checker as it was before issue 11
(``_core.collides_reference_batch``); "exact" the exact path of today's checker, forward_into's
positions and the broadphases (``collides_order_batch(..., False)``, what collides() was before
the filter); "new" collides() per configuration (the filter, exact path for what it cannot
decide); "batch" CollisionChecker::collides_batch on blocks of 256 configurations stored one
row per joint, as a GA population would be (``_core.collides_soa_blocks``, the blocks prepared
outside the timing); then new and batch on 2 threads. Beside them the ns per link-piece pair, a
plain segment-crossing test, and whether all of them gave the same answers.

Certified motion checks, three families from a valid pose q0 near the start: "step", q1 = q0
plus a damped-least-squares step that moves the tip by the planner's default IG spacing (half
the mean link length) toward a random point; "mutated", the same plus GeneticSolver's mutation
(each joint with probability 0.05 at the base to 0.3 at the tip, by N(0, sigma), sigma
log-uniform between the step that moves the tip by one goal tolerance and 0.15 rad); "random",
q1 = q0 + N(0, 1/sqrt(k)) per joint (long sweeps, many of them colliding). Every q1 is a valid
configuration (the GA checks that first). As the GA does, the motions of a row share one
prepare_motion_start(q0). "old" is the check before issue 11, "plain" today's check without
its directional step (MotionCheckOptions::directional = false), "new" with it, "no start" new
without the prepared start (as OMPL's motion validator and the planner's re-check call it).
Queries per motion count distance queries and probes; "freed" counts motions the new check
frees and the old (/ plain) rejected, "lost" the other way round.

Each row's functions run in turn within every repeat and the figures are medians, so a shared
machine's load falls on old and new alike: compare ratios within a run.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # numpy's BLAS threads would spin beside the timed loops

import argparse
import json
import statistics
import subprocess
import sys
import time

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


def soa_blocks(Q: np.ndarray, block: int = 256) -> np.ndarray:
    """Q (n, k) as (blocks, k, block), one row per joint; the last block padded with copies of
    the last configuration (their answers are dropped)."""
    n, k = Q.shape
    nb = -(-n // block)
    padded = np.vstack([Q, np.repeat(Q[-1:], nb * block - n, axis=0)])
    return np.ascontiguousarray(padded.reshape(nb, block, k).transpose(0, 2, 1))


def configuration_rows(links, obstacles, evaluations, repeats, seg_ns):
    print(f"\nConfiguration checks, one thread unless said (plain segment-crossing test: {seg_ns:.1f} ns)")
    print(f"{'links':>5}{'obst':>6}{'pieces':>7}{'colliding':>10}{'old /s':>11}{'exact /s':>11}{'new /s':>11}"
          f"{'batch /s':>11}{'new/exact':>10}{'batch/new':>10}{'new 2thr':>11}{'batch 2thr':>11}"
          f"{'ns/pair old':>12}{'new':>6}{'batch':>6}{'same':>5}")
    rows = []
    for k in links:
        for o in obstacles:
            s = scene(k, o)
            n = max(2000, evaluations * 6 // k)
            Q = start_perturbations(s, n, np.random.default_rng(0))
            blocks = soa_blocks(Q)
            new = s.collides_batch(Q)
            same = bool(np.array_equal(new, _core.collides_reference_batch(s, Q))
                        and np.array_equal(new, _core.collides_order_batch(s, Q, False))
                        and np.array_equal(new, _core.collides_soa_blocks(s, blocks)[:n].astype(bool))
                        and np.array_equal(new, _core.collides_soa_blocks(s, blocks, 2)[:n].astype(bool))
                        and np.array_equal(new, _core.collides_batch_threads(s, Q, 2)))
            t_old, t_exact, t_new, t_batch, t_new2, t_batch2 = paired_medians(
                [lambda: _core.collides_reference_batch(s, Q), lambda: _core.collides_order_batch(s, Q, False),
                 lambda: s.collides_batch(Q), lambda: _core.collides_soa_blocks(s, blocks),
                 lambda: _core.collides_batch_threads(s, Q, 2), lambda: _core.collides_soa_blocks(s, blocks, 2)],
                repeats)
            nb = blocks.shape[0] * blocks.shape[2]  # the batch also checks the padding
            r = dict(old=n / t_old, exact=n / t_exact, new=n / t_new, batch=nb / t_batch,
                     new_two_threads=n / t_new2, batch_two_threads=nb / t_batch2)
            pairs = k * len(s.pieces)
            rows.append(dict(links=k, obstacles=len(s.obstacles), pieces=len(s.pieces),
                             colliding=float(new.mean()), same=same, **r))
            print(f"{k:>5}{len(s.obstacles):>6}{len(s.pieces):>7}{new.mean():>10.0%}{r['old']:>11,.0f}"
                  f"{r['exact']:>11,.0f}{r['new']:>11,.0f}{r['batch']:>11,.0f}{r['new'] / r['exact']:>9.2f}x"
                  f"{r['batch'] / r['new']:>9.2f}x{r['new_two_threads']:>11,.0f}{r['batch_two_threads']:>11,.0f}"
                  f"{1e9 / (r['old'] * pairs):>12.2f}{1e9 / (r['new'] * pairs):>6.2f}{1e9 / (r['batch'] * pairs):>6.2f}"
                  f"{'yes' if same else 'NO':>5}")
    return rows


def motion_rows(links, obstacles, count, repeats, kinds=("step", "mutated", "random")):
    print("\nCertified motion checks of one IG step, one thread (shared prepare_motion_start)")
    print(f"{'links':>5}{'obst':>6}{'kind':>9}{'free':>6}{'old /s':>11}{'plain /s':>11}{'new /s':>11}{'new/plain':>10}"
          f"{'no start':>11}{'q old':>8}{'q plain':>8}{'q new':>7}{'us/q new':>9}  freed / lost vs old, vs plain")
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
                st_plain, q_plain = _core.check_motions_batch(s, q0, Q1, directional=False)
                st_old, q_old = _core.check_motions_batch(s, q0, Q1, reference=True)
                t_old, t_plain, t_new, t_alone = paired_medians(
                    [lambda: _core.check_motions_batch(s, q0, Q1, reference=True),
                     lambda: _core.check_motions_batch(s, q0, Q1, directional=False),
                     lambda: _core.check_motions_batch(s, q0, Q1),
                     lambda: _core.check_motions_batch(s, q0, Q1, shared_start=False)], repeats)
                n = len(Q1)

                def freed(a, b):
                    return int(np.sum((a == 0) & (b != 0))), int(np.sum((a != 0) & (b == 0)))

                row = dict(links=k, obstacles=len(s.obstacles), kind=kind, motions=n,
                           free=float(np.mean(st_new == 0)), old=n / t_old, plain=n / t_plain, new=n / t_new,
                           no_start=n / t_alone, queries_old=float(q_old.mean()),
                           queries_plain=float(q_plain.mean()), queries_new=float(q_new.mean()),
                           us_per_query_new=1e6 * t_new / max(1, q_new.sum()),
                           vs_old=freed(st_new, st_old), vs_plain=freed(st_new, st_plain))
                rows.append(row)
                per_query_new = f"{row['us_per_query_new']:.3f}" if row["queries_new"] >= 0.5 else "-"
                print(f"{k:>5}{len(s.obstacles):>6}{kind:>9}{row['free']:>6.0%}{row['old']:>11,.0f}"
                      f"{row['plain']:>11,.0f}{row['new']:>11,.0f}{row['new'] / row['plain']:>9.1f}x"
                      f"{row['no_start']:>11,.0f}{row['queries_old']:>8.1f}{row['queries_plain']:>8.1f}"
                      f"{row['queries_new']:>7.1f}{per_query_new:>9}"
                      f"  {row['vs_old'][0]} / {row['vs_old'][1]}, {row['vs_plain'][0]} / {row['vs_plain'][1]}")
    return rows


def cpu_medians(fns, repeats: int) -> list[float]:
    """paired_medians with the process's CPU time (time.process_time) in place of wall time: on a
    shared machine with more runnable threads than cores the wall time mostly measures waiting
    for a core, the CPU time what the call itself costs (the checks run on the calling thread)."""
    for fn in fns:
        fn()
    times: list[list[float]] = [[] for _ in fns]
    walls: list[list[float]] = [[] for _ in fns]
    for _ in range(repeats):
        for i, fn in enumerate(fns):
            t0, w0 = time.process_time(), time.perf_counter()
            fn()
            times[i].append(time.process_time() - t0)
            walls[i].append(time.perf_counter() - w0)
    cpu_medians.wall = [statistics.median(t) for t in walls]  # the wall-time medians of the last call
    return [statistics.median(t) for t in times]


def target_rates(inner: int = 5) -> dict:
    """One measurement of issue 22's figures in this process (the build on sys.path): the median
    CPU time of `inner` calls of each, after a warm-up call."""
    out = {}
    s = scene(100, 30)
    Q = start_perturbations(s, 6000, np.random.default_rng(0))
    Q_soa = np.ascontiguousarray(Q.T)
    if hasattr(s, "collides_soa"):
        def batch():
            return s.collides_soa(Q_soa)
    else:  # a build before issue 22: the same CollisionChecker::collides_batch, one block
        blocks = Q_soa[None]

        def batch():
            return _core.collides_soa_blocks(s, blocks)
    expected = s.collides_batch(Q)
    if not np.array_equal(np.asarray(batch()).astype(bool), expected):
        raise SystemExit("the SoA batch and the scalar check disagree")
    t_scalar, t_batch = cpu_medians([lambda: s.collides_batch(Q), batch], inner)
    out["configurations_scalar"] = len(Q) / t_scalar
    out["configurations_batch"] = len(Q) / t_batch
    out["wall_configurations_scalar"], out["wall_configurations_batch"] = (len(Q) / t for t in cpu_medians.wall)
    s = scene(50, 30)
    for kind in ("step", "mutated"):
        q0, Q1 = motions(s, 300, np.random.default_rng(1), kind)
        (t,) = cpu_medians([lambda: _core.check_motions_batch(s, q0, Q1)], inner)
        out[f"motions_{kind}"] = len(Q1) / t
        out[f"wall_motions_{kind}"] = len(Q1) / cpu_medians.wall[0]
    return out


TARGET_ROWS = [("configurations_scalar", "configuration checks/s, 100 links, 30 obstacles, scalar", None),
               ("configurations_batch", "configuration checks/s, 100 links, 30 obstacles, SoA batch", 1e6),
               ("motions_step", "certified motions/s, 50 links, 30 obstacles, step", 2e5),
               ("motions_mutated", "certified motions/s, 50 links, 30 obstacles, mutated", 2e5)]


def target_rows(repeats: int, base: str | None) -> dict:
    """Issue 22's figures, medians over `repeats`, this build against `base` when given."""
    variants = {"this": None} if base is None else {"base": base, "this": None}
    runs: dict[str, list[dict]] = {v: [] for v in variants}
    for r in range(repeats):
        order = list(variants) if r % 2 == 0 else list(variants)[::-1]
        for v in order:
            if base is None:
                runs[v].append(target_rates())
                continue
            env = dict(os.environ)
            if variants[v] is not None:
                env["PYTHONPATH"] = os.pathsep.join([variants[v], env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
            done = subprocess.run([sys.executable, os.path.abspath(__file__), "--targets-worker"], env=env,
                                  check=True, capture_output=True, text=True)
            runs[v].append(json.loads(done.stdout.strip().splitlines()[-1]))
    print(f"\nIssue 22 targets, one thread, per CPU second (process_time), medians of {repeats} repeats"
          + (f" (base: {base}, each repeat both builds in turn)" if base else ""))
    header = f"{'':<68}" + (f"{'base':>12}" if base else "") + f"{'this':>12}" + (f"{'this/base':>10}" if base else "")
    print(header + f"{'target':>10}")
    result = {}
    rows = TARGET_ROWS + [("wall_" + key, label + " (wall)", target) for key, label, target in TARGET_ROWS]
    for key, label, target in rows:
        if key == "wall_" + TARGET_ROWS[0][0]:
            print("per wall-clock second (the same calls; on a loaded machine, waiting for a core counts):")
        med = {v: statistics.median(run[key] for run in runs[v]) for v in variants}
        line = f"{label:<68}"
        if base:
            line += f"{med['base']:>12,.0f}"
        line += f"{med['this']:>12,.0f}"
        if base:
            line += f"{med['this'] / med['base']:>9.2f}x"
        line += f"{'' if target is None else f'{target:,.0f}':>10}"
        print(line)
        result[key] = med
    if base is None or "base" not in runs:
        return result
    # The spread of the per-repeat ratios (repeat r of this against repeat r of base).
    for key, label, _ in TARGET_ROWS:
        ratios = sorted(a[key] / b[key] for a, b in zip(runs["this"], runs["base"]))
        print(f"  {key}: per-repeat ratios {' '.join(f'{x:.2f}' for x in ratios)}")
    return result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--links", type=int, nargs="+", default=[6, 20, 50, 100])
    parser.add_argument("--obstacles", type=int, nargs="+", default=[3, 30, 300])
    parser.add_argument("--evaluations", type=int, default=100_000,
                        help="configurations at 6 links (fewer for longer arms)")
    parser.add_argument("--motions", type=int, default=300, help="motions per row")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--kinds", nargs="+", default=["step", "mutated", "random"],
                        help="motion families (random: long sweeps, the slowest rows)")
    parser.add_argument("--skip-configurations", action="store_true")
    parser.add_argument("--skip-motions", action="store_true")
    parser.add_argument("--targets", action="store_true", help="only issue 22's figures (see above)")
    parser.add_argument("--base", help="another build's hgaplan package directory to compare with (--targets)")
    parser.add_argument("--targets-worker", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.targets_worker:
        print(json.dumps(target_rates()))
        return
    if args.targets or args.base:
        print(f"load average before: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
        t0 = time.perf_counter()
        target_rows(args.repeats, args.base)
        print(f"\nload average after: {' '.join(f'{x:.2f}' for x in os.getloadavg())} ({time.perf_counter() - t0:.0f} s)")
        return
    print(f"load average before: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    seg_ns = plain_segment_ns()
    if not args.skip_configurations:
        configuration_rows(args.links, args.obstacles, args.evaluations, args.repeats, seg_ns)
    if not args.skip_motions:
        motion_rows(args.links, args.obstacles, args.motions, args.repeats, tuple(args.kinds))
    print(f"\nload average after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
