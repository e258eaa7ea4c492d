"""Collision and clearance against shapely, on several scenes, near contact and at other scales."""

import numpy as np
import pytest
import shapely
from reference import Reference, forward, forward_batch, scaled
from scenes import example, random_scene

import hgaplan
from hgaplan import _core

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


def first_contact(s, a, b):
    """(t0, t1) along the straight motion from a (free) to b (colliding): free at t0, colliding at t1,
    t1 - t0 down to the last bits (60 halvings)."""
    t0, t1 = 0.0, 1.0
    for _ in range(60):
        mid = 0.5 * (t0 + t1)
        if s.collides(a + mid * (b - a)):
            t1 = mid
        else:
            t0 = mid
    return t0, t1


def boundary_pairs(s, rng, count, delta):
    """Configurations just before and just after first contact along random joint-space segments."""
    pairs = []
    lo, hi = s.joint_limits[:, 0], s.joint_limits[:, 1]
    while len(pairs) < count:
        a = s.start
        b = np.clip(s.start + rng.normal(0, 0.8, s.dof), lo, hi)
        if not s.collides(b):
            continue
        t0, t1 = first_contact(s, a, b)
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


# --- Issue 11: the fast configuration check and the sharper motion certificate -------------

@pytest.mark.parametrize("name", SCENES)
def test_fast_configuration_check_gives_the_old_answers(name):
    """collides_batch (grid, strips) against the pre-issue-11 all-pairs path, bit for bit, from
    gentle perturbations to folded arms."""
    s = hgaplan.load_scenario(SCENES[name])
    rng = np.random.default_rng(11)
    lo, hi = s.joint_limits[:, 0], s.joint_limits[:, 1]
    for spread in (0.02, 0.2, 1.0, 3.0):
        Q = np.clip(s.start + rng.normal(0, spread, size=(3000, s.dof)), lo, hi)
        np.testing.assert_array_equal(s.collides_batch(Q), _core.collides_reference_batch(s, Q))


def test_fast_configuration_check_on_long_folded_arms():
    """The strips broadphase against all pairs where self-collision decides: 60 links, folded."""
    s = hgaplan.load_scenario(random_scene(21, 60, 10))
    rng = np.random.default_rng(12)
    lo, hi = s.joint_limits[:, 0], s.joint_limits[:, 1]
    for spread in (0.05, 0.3, 1.0):
        Q = np.clip(s.start + rng.normal(0, spread, size=(2000, s.dof)), lo, hi)
        hits = s.collides_batch(Q)
        np.testing.assert_array_equal(hits, _core.collides_reference_batch(s, Q))
    kinds = {s.check(q).kind for q in Q[:300]}
    assert "self" in kinds


def sampled_hits(ref, s, q0, q1, samples, t=None):
    """Whether shapely sees a collision at each of `samples` evenly spaced configurations of the
    motion (or at the fractions `t`): vectorised shapely for the walls and obstacles, and for a
    segment arm's self-collision (is_simple: non-adjacent segments neither cross nor touch)."""
    t = np.linspace(0.0, 1.0, samples)[:, None] if t is None else np.asarray(t, dtype=float).reshape(-1, 1)
    samples = len(t)
    Q = q0 + t * (q1 - q0)
    P = forward_batch(ref.base, ref.links, Q)  # (samples, k+1, 2)
    xmin, ymin, xmax, ymax = ref.bounds
    if ref.width > 0:
        d = P[:, 1:] - P[:, :-1]
        n = np.stack([-d[..., 1], d[..., 0]], -1) / np.linalg.norm(d, axis=-1, keepdims=True) * ref.width / 2
        a, b = P[:, :-1], P[:, 1:]
        rings = np.stack([a - n, b - n, b + n, a + n], axis=2)  # (samples, k, 4, 2)
        geoms = shapely.polygons(rings.reshape(-1, 4, 2))
        pts = rings.reshape(samples, -1, 2)
    else:
        geoms = None
        pts = P
    x, y = pts[..., 0], pts[..., 1]
    out = ((x < xmin) | (x > xmax) | (y < ymin) | (y > ymax)).any(axis=1)
    arms = shapely.linestrings(P) if ref.width == 0 else None
    if ref.obstacles is not None:
        shapely.prepare(ref.obstacles)
        if arms is not None:
            # A segment arm meets the obstacles where one of its segments does: one query per sample.
            out |= shapely.intersects(arms, ref.obstacles)
        else:
            # A link meets the obstacles where it meets one of their parts; the tree asks shapely
            # only about the parts whose boxes the link's box overlaps.
            if getattr(ref, "obstacle_tree", None) is None:
                ref.obstacle_tree = shapely.STRtree(shapely.get_parts(ref.obstacles))
            touching = np.zeros(len(geoms), dtype=bool)
            touching[ref.obstacle_tree.query(geoms, predicate="intersects")[0]] = True
            out |= touching.reshape(samples, -1).any(axis=1)
    if ref.self_collision:
        if ref.width > 0:
            G = geoms.reshape(samples, -1)
            k = G.shape[1]
            lo, hi = rings.min(axis=2), rings.max(axis=2)  # (samples, k, 2): each link's box
            for i in range(k):
                for j in range(i + 2, k):
                    # Only links whose boxes overlap can meet: shapely decides those.
                    near = ((lo[:, i] <= hi[:, j]) & (lo[:, j] <= hi[:, i])).all(axis=1)
                    if near.any():
                        out[near] |= shapely.intersects(G[near, i], G[near, j])
        else:
            out |= ~shapely.is_simple(arms)
    return out


def sampled_hit(ref, s, q0, q1, samples, chunk=200) -> bool:
    """sampled_hits(...).any(), the same samples in order, a chunk at a time until one collides
    (a colliding motion usually needs only its first chunks)."""
    t = np.linspace(0.0, 1.0, samples)
    return any(sampled_hits(ref, s, q0, q1, 0, t[i : i + chunk]).any() for i in range(0, samples, chunk))


def check_both_against_samples(ref, s, q0, q1, samples, counts, **other):
    """One motion of a soundness test: check_motion by default and with the `other` options, and
    neither may free a motion that shapely sees collide at one of `samples` configurations.
    Counts the motion and whether it hit; returns both answers and the hit."""
    counts["motions"] += 1
    new = _core.check_motion(s, q0, q1)
    alt = _core.check_motion(s, q0, q1, **other)
    hit = sampled_hit(ref, s, q0, q1, samples)
    counts["sampled"] += hit
    if hit:
        assert new["status"] != "free", (q0.tolist(), q1.tolist())
        assert alt["status"] != "free"
    return new, alt, hit


MOTION_SCENES = {
    "three-obstacles": example(),
    "twenty-links-thirty-obstacles": random_scene(5, 20, 30),
    "bars-among-l-shapes": random_scene(8, 8, 60, width=0.15, nonconvex=True),
    "fifty-links": random_scene(9, 50, 40),
}


@pytest.mark.parametrize("name", MOTION_SCENES)
def test_motion_certificate_agrees_with_fine_sampled_shapely(name):
    """Soundness: no motion that shapely sees collide at one of 1500 samples is certified free,
    by the new check or the old. Where the sharper new certificate frees a motion the old one
    rejected, shapely finds it free too. The new check rejects no more motions than the old one
    (so it is at least as tight) and not many more than sampling does."""
    s = hgaplan.load_scenario(MOTION_SCENES[name])
    ref = Reference(s)
    rng = np.random.default_rng(3)
    lo, hi = s.joint_limits[:, 0], s.joint_limits[:, 1]
    k = s.dof
    counts = dict(motions=0, sampled=0, new_free=0, old_free=0, sharper=0)
    while counts["motions"] < 120:
        q0 = np.clip(s.start + rng.normal(0, 0.8 / np.sqrt(k), k), lo, hi)
        q1 = np.clip(q0 + rng.normal(0, rng.choice([0.2, 1.0, 3.0]) / np.sqrt(k), k), lo, hi)
        if s.collides(q0) or s.collides(q1):
            continue
        new, old, hit = check_both_against_samples(ref, s, q0, q1, 1500, counts, reference=True)
        counts["new_free"] += new["status"] == "free"
        counts["old_free"] += old["status"] == "free"
        if new["status"] == "free" and old["status"] != "free":
            counts["sharper"] += 1
            assert not hit
        if new["status"] == "contact" and new["kind"] != "limits":
            # A contact is reported where the arm touches or comes within the tolerance.
            q = q0 + new["t"] * (q1 - q0)
            assert s.collides(q) or s.clearance(q) <= 1e-6 or new["kind"] == "self"
    print(name, counts)
    assert counts["sampled"] >= 5, counts  # the sample is informative
    assert counts["new_free"] >= counts["old_free"], counts
    assert counts["motions"] - counts["new_free"] <= counts["sampled"] + 12, counts


def test_motion_batch_with_a_shared_start_matches_single_checks():
    s = hgaplan.load_scenario(MOTION_SCENES["twenty-links-thirty-obstacles"])
    rng = np.random.default_rng(5)
    lo, hi = s.joint_limits[:, 0], s.joint_limits[:, 1]
    q0 = s.start
    Q1 = np.clip(q0 + rng.normal(0, 0.1, size=(200, s.dof)), lo, hi)
    status, queries = _core.check_motions_batch(s, q0, Q1)
    code = {"free": 0, "contact": 1, "budget": 2}
    alone = np.array([code[_core.check_motion(s, q0, q1)["status"]] for q1 in Q1])
    np.testing.assert_array_equal(status == 0, alone == 0)
    assert (queries >= 0).all()


def soa_blocks(Q, block):
    """(n, k) configurations as (blocks, k, block), one row per joint, padded with the last one."""
    n, k = Q.shape
    nb = -(-n // block)
    padded = np.vstack([Q, np.repeat(Q[-1:], nb * block - n, axis=0)])
    return np.ascontiguousarray(padded.reshape(nb, block, k).transpose(0, 2, 1))


@pytest.mark.parametrize("links, width", [(3, 0.0), (7, 0.1), (24, 0.0), (50, 0.0), (120, 0.0), (60, 0.05)])
def test_batch_and_filter_give_the_all_pairs_answers(links, width):
    """collides_batch (lanes of configurations stored one row per joint) and collides() (the
    filtered fast path) against the pre-issue-11 all-pairs check, bit for bit, gentle to folded,
    limits crossed, on 1 and 3 threads."""
    s = hgaplan.load_scenario(random_scene(links, links, 40, width=width, nonconvex=True))
    rng = np.random.default_rng(links)
    lo, hi = s.joint_limits[:, 0], s.joint_limits[:, 1]
    Q = np.vstack([s.start + rng.normal(0, spread / np.sqrt(links), size=(700, links))
                   for spread in (0.1, 1.0, 6.0)])
    Q[::37, 0] = hi[0] + 0.1  # outside the limits
    expected = _core.collides_reference_batch(s, Q)
    assert 0.1 < expected.mean() < 0.9
    np.testing.assert_array_equal(s.collides_batch(Q), expected)
    for block in (4, 13, 256):
        blocks = soa_blocks(Q, block)
        for threads in (1, 3):
            got = _core.collides_soa_blocks(s, blocks, threads)[: len(Q)].astype(bool)
            np.testing.assert_array_equal(got, expected)


GRAZING_SCENES = {
    "twenty-links-thirty-obstacles": random_scene(5, 20, 30),
    "bars-among-l-shapes": random_scene(8, 8, 60, width=0.15, nonconvex=True),
    "fifty-links": random_scene(9, 50, 40),
}


@pytest.mark.parametrize("name", GRAZING_SCENES)
def test_directional_step_on_grazing_motions_agrees_with_shapely(name):
    """Motions that start grazing an obstacle (bisected toward a colliding pose, then backed off
    by 1e-4 to 1e-2 of the line) and step away, along or toward it: where the directional step
    certifies more than conservative advancement did. No motion that shapely sees collide at one
    of 2000 samples is certified free, with or without the direction; the directional check
    frees at least the motions the plain one does, with fewer queries."""
    s = hgaplan.load_scenario(GRAZING_SCENES[name])
    ref = Reference(s)
    rng = np.random.default_rng(17)
    lo, hi = s.joint_limits[:, 0], s.joint_limits[:, 1]
    k = s.dof
    counts = dict(motions=0, sampled=0, free=0, plain_free=0, freed=0, queries=0, plain_queries=0)
    while counts["motions"] < 100:
        qa = np.clip(s.start + rng.normal(0, 0.8 / np.sqrt(k), k), lo, hi)
        qb = np.clip(qa + rng.normal(0, 1.5 / np.sqrt(k), k), lo, hi)
        if s.collides(qa) or not s.collides(qb):
            continue
        a, b = 0.0, 1.0
        for _ in range(40):
            mid = 0.5 * (a + b)
            a, b = (a, mid) if s.collides(qa + mid * (qb - qa)) else (mid, b)
        q0 = qa + (a - 10 ** rng.uniform(-4, -2)) * (qb - qa)
        spread = rng.choice([0.02, 0.3, 1.0]) / np.sqrt(k)  # a step, or sweeps past the contact
        q1 = np.clip(q0 + rng.uniform(-0.1, 0.1) * (qb - qa) + rng.normal(0, spread, k), lo, hi)
        if s.collides(q0) or s.collides(q1):
            continue
        new, plain, _ = check_both_against_samples(ref, s, q0, q1, 2000, counts, directional=False)
        counts["free"] += new["status"] == "free"
        counts["plain_free"] += plain["status"] == "free"
        counts["queries"] += new["queries"]
        counts["plain_queries"] += plain["queries"]
        if new["status"] == "free" and plain["status"] != "free":
            counts["freed"] += 1
    print(name, counts)
    assert counts["sampled"] >= 2, counts  # some motions do collide
    assert counts["free"] >= counts["plain_free"], counts
    assert counts["queries"] < counts["plain_queries"], counts


def test_configuration_answers_do_not_depend_on_the_thread_count():
    s = hgaplan.load_scenario(random_scene(6, 40, 60, nonconvex=True))
    rng = np.random.default_rng(8)
    lo, hi = s.joint_limits[:, 0], s.joint_limits[:, 1]
    Q = np.clip(s.start + rng.normal(0, 0.3, size=(5000, s.dof)), lo, hi)
    one = s.collides_batch(Q)
    assert 0.05 < one.mean() < 0.95
    for threads in (1, 2, 3, 8):
        np.testing.assert_array_equal(_core.collides_batch_threads(s, Q, threads), one)


# Motions the planner checked on narrow_passage (seed 1, single pass) that the old certificate gave
# up on within the GA's budget of 300 queries and the new one certifies: the sharper certificate's
# extra answers. On that plan 578 motions were so, none the other way (free new, contact old).
# Two start postures, each the start of several motions; the planner checked the last motion twice.
_GRAZING_STARTS = (
    [
        -0.590116051753466, 0.1575640782765045, 0.42313105364112574, 0.5734413276630905,
        0.5832848239994978, 0.4510954540747484
    ],
    [
        -0.24943665858679376, 0.5923330232713515, 0.7639814739244053, 0.8748036210021177,
        0.8777326636182665, 0.2332498170709476
    ],
)
_GRAZING_TWICE = [
    -0.2669681032739355, 0.6063635799747962, 0.8619734914746373, 0.8983013660839778,
    0.8373547546447413, -0.2699604315974833
]
GRAZING_NARROW_PASSAGE = [
    (_GRAZING_STARTS[0], [
        1.0994872837005825, 2.2549049191861825, -2.3864581066969714, -1.177810734629482,
        -1.4155899330327848, 0.45349403088458295
    ]),
    (_GRAZING_STARTS[0], [
        0.5891516441068032, -1.2057959788361556, 1.8626265903798278, 0.3961892234797717,
        2.4652668565611005, -0.7193209126765856
    ]),
    (_GRAZING_STARTS[1], [
        -0.2669681032739355, 0.6063635799747962, 0.7827560815082175, 0.8928104341509573,
        0.9042151782899608, -0.12054537617297223
    ]),
    (_GRAZING_STARTS[1], [
        -0.2669681032739355, 0.6063635799747962, 0.7854725684882844, 0.8928104341509573,
        0.9036473271179903, -0.13016986849366807
    ]),
    (_GRAZING_STARTS[1], _GRAZING_TWICE),
    (_GRAZING_STARTS[1], _GRAZING_TWICE),
]


@pytest.mark.parametrize("index", range(len(GRAZING_NARROW_PASSAGE)))
def test_motions_only_the_sharper_certificate_frees_are_free_for_shapely(index):
    s = hgaplan.load_scenario(hgaplan.example_path("narrow_passage"))
    q0, q1 = (np.array(q) for q in GRAZING_NARROW_PASSAGE[index])
    assert _core.check_motion(s, q0, q1, max_queries=300)["status"] == "free"
    assert _core.check_motion(s, q0, q1, max_queries=300, reference=True)["status"] == "budget"
    assert not sampled_hits(Reference(s), s, q0, q1, 20001).any()
