// Collision and clearance: exact touching, walls, self-collision, bars, scale invariance.
#include "hgaplan/collision/checker.hpp"
#include "hgaplan/collision/reference.hpp"
#include "hgaplan/genetic/random.hpp"
#include "hgaplan/kinematics/forward.hpp"

#include "../../cpp/src/collision/fast_trig.hpp"  // the filter's sin and cos (private to the library)
#include "../../cpp/src/collision/filter.hpp"     // the filter itself, for its frames

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

using namespace hgaplan;

namespace {

Workspace box_world(double scale = 1.0) {
    Workspace w;
    w.bounds = {-4 * scale, -4 * scale, 4 * scale, 4 * scale};
    // A unit square with its left edge at x = 2, and an L (non-convex) lower left.
    w.obstacles.push_back({"square", {{2 * scale, -0.5 * scale}, {3 * scale, -0.5 * scale}, {3 * scale, 0.5 * scale}, {2 * scale, 0.5 * scale}}});
    w.obstacles.push_back({"L", {{-3 * scale, -3 * scale}, {-1 * scale, -3 * scale}, {-1 * scale, -2.5 * scale}, {-2.5 * scale, -2.5 * scale},
                                 {-2.5 * scale, -1 * scale}, {-3 * scale, -1 * scale}}});
    return w;
}

Robot line_arm(std::size_t k, double length, double scale = 1.0) {
    Robot r;
    r.links.assign(k, length * scale);
    r.limits.assign(k, JointLimit{});
    return r;
}

}  // namespace

TEST_CASE("touching counts as collision, a near miss does not") {
    const Workspace w = box_world();
    // Two links of 1: the tip reaches exactly x = 2, the square's left edge.
    const CollisionChecker touching(w, line_arm(2, 1.0));
    const double q[2] = {0.0, 0.0};
    CHECK(touching.collides(q));
    const Contact c = touching.check(q);
    CHECK(c.kind == Contact::Kind::obstacle);
    CHECK(c.link == 1);
    CHECK(c.other == 0);
    CHECK(touching.describe(c) == "link 2 hits obstacles[0] (\"square\")");

    Robot shorter = line_arm(2, 1.0);
    shorter.links[1] = 1.0 - 1e-9;
    const CollisionChecker near(w, shorter);
    CHECK_FALSE(near.collides(q));
    CHECK(near.clearance(q) == doctest::Approx(1e-9).epsilon(1e-6));
}

TEST_CASE("the concave corner of the L is found by its convex pieces") {
    const Workspace w = box_world();
    Robot r = line_arm(1, 1.0);
    r.base = Vec2(-2.7, -2.7);  // inside the L's notch? no: (-2.7,-2.7) is inside the L
    const CollisionChecker inside(w, r);
    const double q[1] = {0.0};
    CHECK(inside.collides(q));
    r.base = Vec2(-2.0, -2.0);  // in the notch of the L: free
    const CollisionChecker notch(w, r);
    const double up[1] = {M_PI / 2};
    CHECK_FALSE(notch.collides(up));
    const double down[1] = {-M_PI / 2};
    CHECK(notch.collides(down));  // reaches y = -3
    CHECK(notch.clearance(up) == doctest::Approx(0.5));  // to x = -2.5
    CHECK(inside.piece_count() >= 3);
}

TEST_CASE("walls: leaving the bounds is a collision, lying on them is not") {
    const Workspace w = box_world();
    Robot r = line_arm(1, 4.0);
    const CollisionChecker checker(w, r);
    const double up[1] = {M_PI / 2};
    CHECK_FALSE(checker.collides(up));  // tip on the wall y = 4 (up to rounding)
    const double left[1] = {M_PI};
    CHECK_FALSE(checker.collides(left));
    r.links[0] = 4.5;
    const CollisionChecker longer(w, r);
    CHECK(longer.check(up).kind == Contact::Kind::wall);
}

TEST_CASE("self-collision: non-adjacent links may not cross, adjacent ones may fold") {
    Workspace w;
    w.bounds = {-5, -5, 5, 5};
    Robot r = line_arm(4, 1.0);
    r.links[3] = 1.5;
    const CollisionChecker checker(w, r);
    // Three sides of a square, then link 4 comes down through link 1.
    const double loop[4] = {0.0, M_PI / 2, M_PI / 2, M_PI / 2 + 0.3};
    CHECK(checker.check(loop).kind == Contact::Kind::self);
    const double open[4] = {0.0, M_PI / 2, M_PI / 2, 0.3};
    CHECK_FALSE(checker.collides(open));
    r.self_collision = false;
    const CollisionChecker relaxed(w, r);
    CHECK_FALSE(relaxed.collides(loop));
}

TEST_CASE("joint limits are part of validity") {
    Workspace w;
    w.bounds = {-5, -5, 5, 5};
    Robot r = line_arm(2, 1.0);
    r.limits[1] = {-0.5, 0.5};
    const CollisionChecker checker(w, r);
    const double q[2] = {0.0, 0.6};
    CHECK(checker.check(q).kind == Contact::Kind::limits);
}

TEST_CASE("bars (width > 0) hit what a segment would miss") {
    const Workspace w = box_world();
    Robot r = line_arm(2, 1.0);
    r.base = Vec2(0.0, 0.6);  // 0.1 above the square's top edge, the tip inside x in [2, 3]? no: tip at x = 2
    r.links = {1.25, 1.25};   // tip at x = 2.5, 0.1 above the square
    const double q[2] = {0.0, 0.0};
    CHECK_FALSE(CollisionChecker(w, r).collides(q));
    CHECK(CollisionChecker(w, r).clearance(q) == doctest::Approx(0.1));
    r.width = 0.3;
    CHECK(CollisionChecker(w, r).collides(q));
    r.width = 0.1;
    CHECK(CollisionChecker(w, r).clearance(q) == doctest::Approx(0.05));
}

TEST_CASE("answers do not depend on the scene's scale") {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> angle(-M_PI, M_PI);
    for (double scale : {0.01, 100.0}) {
        const CollisionChecker unit(box_world(), line_arm(5, 0.9));
        const CollisionChecker scaled(box_world(scale), line_arm(5, 0.9, scale));
        int collisions = 0;
        for (int n = 0; n < 2000; ++n) {
            double q[5];
            for (double& x : q) x = angle(rng);
            const bool hit = unit.collides(q);
            collisions += hit;
            CHECK(hit == scaled.collides(q));
            CHECK(scaled.clearance(q) == doctest::Approx(unit.clearance(q) * scale).epsilon(1e-9));
        }
        CHECK(collisions > 100);
        CHECK(collisions < 1900);
    }
}

TEST_CASE("a base on a wall: clearance is 0, but the motion distance of link 1 leaves the fixed base out") {
    Workspace w;
    w.bounds = {-4, 0, 4, 4};
    Robot r = line_arm(2, 1.0);  // base (0, 0) on the wall y = 0
    const CollisionChecker checker(w, r);
    const double q[2] = {M_PI / 2, 0.0};  // straight up
    CHECK_FALSE(checker.collides(q));
    CHECK(checker.clearance(q) == 0.0);
    double xy[6];
    forward_into(r, q, xy);
    // Link 1's far end is 1 above the wall and 4 from the side walls.
    CHECK(checker.link_clearance(xy, 0) == doctest::Approx(1.0));
    CHECK(checker.link_clearance(xy, 1) == doctest::Approx(1.0));
    Robot bar = r;
    bar.width = 0.1;  // a bar's corners at the base do move: no exception for it
    const CollisionChecker bar_checker(w, bar);
    const double tilted[2] = {M_PI / 2, 0.0};
    forward_into(bar, tilted, xy);
    CHECK(bar_checker.link_clearance(xy, 0) == 0.0);
}

namespace {

// A scatter of small convex obstacles (triangles to octagons) that keep clear of the base.
Workspace scattered(std::uint64_t seed, std::size_t count, double half = 5.0) {
    Workspace w;
    w.bounds = {-half, -half, half, half};
    Rng rng(seed);
    while (w.obstacles.size() < count) {
        const double cx = rng.uniform(-0.9 * half, 0.9 * half), cy = rng.uniform(-0.9 * half, 0.9 * half);
        const double r = rng.uniform(0.05, 0.3);
        if (std::hypot(cx, cy) < r + 0.3) continue;
        const int n = 3 + static_cast<int>(rng.uniform() * 6);
        Polygon p;
        p.name = "O" + std::to_string(w.obstacles.size());
        for (int i = 0; i < n; ++i) {
            const double a = 6.283185307179586 * i / n;
            p.vertices.emplace_back(cx + r * std::cos(a), cy + r * std::sin(a));
        }
        w.obstacles.push_back(std::move(p));
    }
    return w;
}

}  // namespace

TEST_CASE("the grid and strip broadphases give the all-pairs answers (segments and bars, 3 to 120 links)") {
    int total_hits = 0, total_self = 0, total = 0;
    for (const std::size_t pieces : {std::size_t{3}, std::size_t{40}, std::size_t{300}}) {
        const Workspace w = scattered(pieces, pieces);
        for (const std::size_t k : {std::size_t{3}, std::size_t{6}, std::size_t{11}, std::size_t{12}, std::size_t{40},
                                    std::size_t{120}}) {
            for (const double width : {0.0, 0.02}) {
                Robot r = line_arm(k, 4.0 / static_cast<double>(k));
                r.width = width;
                r.self_collision = true;
                const CollisionChecker checker(w, r);
                Rng rng(k * 1000 + pieces);
                std::vector<double> q(k), xy(2 * (k + 1));
                int hits = 0, self = 0;
                for (int n = 0; n < 1500; ++n) {
                    // From gentle curves to tight folds, so that self-collision decides often.
                    const double spread = n % 3 == 0 ? 0.05 : (n % 3 == 1 ? 0.5 : 2.5);
                    for (std::size_t i = 0; i < k; ++i)
                        q[i] = std::clamp(0.1 + spread * (2 * rng.uniform() - 1), -3.14, 3.14);
                    const bool fast = checker.collides(q.data());
                    REQUIRE(fast == collides_reference(checker, q.data()));
                    forward_into(r, q.data(), xy.data());
                    REQUIRE(checker.collides_positions(xy.data()) == collides_positions_reference(checker, xy.data()));
                    hits += fast;
                    self += checker.check(q.data()).kind == Contact::Kind::self;
                    // The per-link and per-pair tests agree with the whole check.
                    bool any = false;
                    for (std::size_t i = 0; i < k && !any; ++i) any = checker.link_collides(xy.data(), i);
                    for (std::size_t i = 0; i + 2 < k && !any; ++i)
                        for (std::size_t j = i + 2; j < k && !any; ++j) any = checker.links_cross(xy.data(), j, i);
                    REQUIRE(any == fast);
                }
                total_hits += hits;
                total_self += self;
                total += 1500;
            }
        }
    }
    // The sample is informative: many collisions, many of them self-collisions.
    CHECK(total_hits > total / 4);
    CHECK(total_self > 200);
}

TEST_CASE("fast_sincos stays well within the error the filter assumes") {
    // The filter's proof rests on |fast_sincos - libm| <= trig_error; measure the real error.
    std::mt19937_64 gen(11);
    double worst = 0.0;
    for (const double range : {1.0, 4.0, 40.0, 400.0, 1e5}) {
        std::uniform_real_distribution<double> x_of(-range, range);
        for (int n = 0; n < 200000; ++n) {
            const double x = x_of(gen);
            double s, c;
            detail::fast_sincos(x, s, c);
            worst = std::max({worst, std::abs(s - std::sin(x)), std::abs(c - std::cos(x))});
        }
    }
    // Multiples of pi/2 and their neighbours, where the quadrant changes.
    for (int m = -2000; m <= 2000; ++m) {
        for (const double off : {-1e-12, 0.0, 1e-12}) {
            const double x = m * 1.5707963267948966 + off;
            double s, c;
            detail::fast_sincos(x, s, c);
            worst = std::max({worst, std::abs(s - std::sin(x)), std::abs(c - std::cos(x))});
        }
    }
    CHECK(worst < detail::trig_error / 16);
}

namespace {

// Configurations from gentle curves to tight folds, some outside the limits, one array per joint.
std::vector<double> soa_configurations(std::size_t k, std::size_t count, std::uint64_t seed) {
    Rng rng(seed);
    std::vector<double> q(k * count);
    for (std::size_t n = 0; n < count; ++n) {
        const double spread = n % 3 == 0 ? 0.05 : (n % 3 == 1 ? 0.5 : 2.5);
        for (std::size_t i = 0; i < k; ++i) q[i * count + n] = 0.1 + spread * (2 * rng.uniform() - 1);
        if (n % 17 == 5) q[(n % k) * count + n] = 3.5;  // beyond the limits (+-3.2)
    }
    return q;
}

// A random line of joint space, q0 within 0.1 of straight and q1 up to spread / sqrt(k) from it,
// and [lo, hi] bisected (to the last bits) onto its first contact by collides_reference; false,
// and no bisection, unless q0 is free and q1 collides.
bool boundary_line(const CollisionChecker& checker, Rng& rng, double spread, std::vector<double>& q0,
                   std::vector<double>& q1, double& lo, double& hi) {
    const std::size_t k = q0.size();
    for (std::size_t i = 0; i < k; ++i) {
        q0[i] = 0.1 * (2 * rng.uniform() - 1);
        q1[i] = q0[i] + spread * (2 * rng.uniform() - 1) / std::sqrt(static_cast<double>(k));
    }
    if (collides_reference(checker, q0.data()) || !collides_reference(checker, q1.data())) return false;
    std::vector<double> qt(k);
    lo = 0.0;
    hi = 1.0;
    for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        for (std::size_t i = 0; i < k; ++i) qt[i] = q0[i] + mid * (q1[i] - q0[i]);
        (collides_reference(checker, qt.data()) ? hi : lo) = mid;
    }
    return true;
}

}  // namespace

TEST_CASE("the batch check gives collides()'s answers bit for bit (3 to 120 links, segments and bars)") {
    int hits = 0, total = 0;
    for (const std::size_t pieces : {std::size_t{3}, std::size_t{40}, std::size_t{300}}) {
        const Workspace w = scattered(pieces + 7, pieces);
        for (const std::size_t k : {std::size_t{3}, std::size_t{6}, std::size_t{13}, std::size_t{50}, std::size_t{120}}) {
            for (const double width : {0.0, 0.02}) {
                Robot r = line_arm(k, 4.0 / static_cast<double>(k));
                r.width = width;
                r.limits.assign(k, JointLimit{-3.2, 3.2});
                const CollisionChecker checker(w, r);
                const std::size_t count = 1003;  // not a multiple of the lanes
                const std::vector<double> soa = soa_configurations(k, count, k * 31 + pieces);
                std::vector<std::uint8_t> out(count, 7);
                checker.collides_batch(soa.data(), count, out.data());
                std::vector<double> q(k);
                for (std::size_t n = 0; n < count; ++n) {
                    for (std::size_t i = 0; i < k; ++i) q[i] = soa[i * count + n];
                    const bool expected = collides_reference(checker, q.data());
                    REQUIRE(checker.collides(q.data()) == expected);
                    REQUIRE(out[n] == static_cast<std::uint8_t>(expected));
                    hits += expected;
                }
                total += static_cast<int>(count);
            }
        }
    }
    CHECK(hits > total / 4);
    CHECK(hits < 3 * total / 4);
}

TEST_CASE("the filter decides only what the exact check decides the same way, and hands over grazing contacts") {
    // Exact touching (the tip on the square's edge) and a near miss far beyond the filter's
    // error bound: the filter must leave the first to the exact check and prove the second.
    const Workspace w = box_world();
    const double q[2] = {0.0, 0.0};
    const CollisionChecker touching(w, line_arm(2, 1.0));
    CHECK(collides_filter_verdict(touching, q) == 2);
    CHECK(touching.collides(q));
    Robot shorter = line_arm(2, 1.0);
    shorter.links[1] = 1.0 - 1e-9;
    const CollisionChecker near(w, shorter);
    CHECK(filter_position_error(near) < 1e-10);
    CHECK(collides_filter_verdict(near, q) == 0);
    CHECK_FALSE(near.collides(q));
    Robot bar = line_arm(2, 1.0);
    bar.width = 0.1;
    CHECK(collides_filter_verdict(CollisionChecker(w, bar), q) == 3);

    // Configurations on the boundary between free and colliding, found by bisection to the
    // last bit along random joint-space lines: the filter's verdicts, where it gives one, must
    // be the exact check's, and most such configurations must be handed over.
    int decided = 0, handed_over = 0, total = 0;
    for (const std::size_t pieces : {std::size_t{3}, std::size_t{40}}) {
        const Workspace sw = scattered(pieces + 3, pieces);
        for (const std::size_t k : {std::size_t{5}, std::size_t{24}, std::size_t{80}}) {
            const Robot r = line_arm(k, 4.0 / static_cast<double>(k));
            const CollisionChecker checker(sw, r);
            // Short arms among many pieces keep the exact path (checker.cpp says why).
            if (k < 12 && pieces > 8) {
                std::vector<double> zero(k, 0.0);
                CHECK(collides_filter_verdict(checker, zero.data()) == 3);
                continue;
            }
            Rng rng(k + pieces);
            std::vector<double> q0(k), q1(k), qt(k);
            for (int line = 0; line < 150; ++line) {
                double lo, hi;
                if (!boundary_line(checker, rng, 1.5, q0, q1, lo, hi)) continue;
                // On the boundary, then 1e-14 to 1e-8 of the line away from it on either side.
                for (const double off : {0.0, 1e-14, 1e-13, 1e-12, 1e-11, 1e-10, 1e-8}) {
                    for (const double t : {lo - off, hi + off}) {
                        for (std::size_t i = 0; i < k; ++i) qt[i] = q0[i] + t * (q1[i] - q0[i]);
                        const bool expected = collides_reference(checker, qt.data());
                        const int verdict = collides_filter_verdict(checker, qt.data());
                        if (verdict == 0 || verdict == 1) {
                            REQUIRE(verdict == static_cast<int>(expected));
                            ++decided;
                        } else if (off == 0.0) {
                            ++handed_over;
                        }
                        REQUIRE(checker.collides(qt.data()) == expected);
                        total += off == 0.0;
                    }
                }
            }
        }
    }
    CHECK(total > 150);
    CHECK(handed_over > total / 2);  // the boundary is within the error bound: mostly handed over
    CHECK(decided > total);  // and near it the filter decides
    MESSAGE("boundary configurations: ", total, ", decided by the filter ", decided, ", handed over ", handed_over);
}

TEST_CASE("the SoA batch agrees with the scalar checker on contact and near-contact configurations (issue 22)") {
    // Configurations on the free/colliding boundary (bisection to the last bit along random
    // joint-space lines) and 1e-14 to 1e-8 of the line either side, stored one row per joint and
    // checked in one collides_batch call: every answer must be collides_reference's, touching
    // included.
    int boundary = 0, hits = 0;
    for (const std::size_t pieces : {std::size_t{3}, std::size_t{30}}) {
        const Workspace w = scattered(pieces + 11, pieces);
        for (const std::size_t k : {std::size_t{12}, std::size_t{50}, std::size_t{100}}) {
            Robot r = line_arm(k, 4.0 / static_cast<double>(k));
            r.limits.assign(k, JointLimit{-3.2, 3.2});
            const CollisionChecker checker(w, r);
            Rng rng(k * 7 + pieces);
            std::vector<std::vector<double>> configurations;
            std::vector<double> q0(k), q1(k), qt(k);
            for (int line = 0; line < 300; ++line) {
                double lo, hi;
                if (!boundary_line(checker, rng, 2.0, q0, q1, lo, hi)) continue;
                ++boundary;
                for (const double off : {0.0, 1e-14, 1e-12, 1e-10, 1e-8})
                    for (const double t : {lo - off, hi + off}) {
                        for (std::size_t i = 0; i < k; ++i) qt[i] = q0[i] + t * (q1[i] - q0[i]);
                        configurations.push_back(qt);
                    }
            }
            const std::size_t count = configurations.size();
            std::vector<double> soa(k * count);
            for (std::size_t n = 0; n < count; ++n)
                for (std::size_t i = 0; i < k; ++i) soa[i * count + n] = configurations[n][i];
            std::vector<std::uint8_t> out(count, 7);
            checker.collides_batch(soa.data(), count, out.data());
            for (std::size_t n = 0; n < count; ++n) {
                const bool expected = collides_reference(checker, configurations[n].data());
                REQUIRE(out[n] == static_cast<std::uint8_t>(expected));
                REQUIRE(checker.collides(configurations[n].data()) == expected);
                hits += expected;
            }
        }
    }
    MESSAGE("boundary lines: ", boundary, ", colliding answers: ", hits);
    CHECK(boundary > 100);
    CHECK(hits > 0);
}

TEST_CASE("the filter's four-lane frames are positions()'s, bit for bit") {
    const Workspace w = scattered(5, 12);
    std::vector<std::vector<Vec2>> rings;
    for (const Polygon& p : w.obstacles) rings.push_back(p.vertices);
    for (const std::size_t k : {std::size_t{3}, std::size_t{8}, std::size_t{13}, std::size_t{100}, std::size_t{150}}) {
        Robot r = line_arm(k, 4.0 / static_cast<double>(k));
        r.limits.assign(k, JointLimit{-3.2, 3.2});
        const detail::PositionFilter filter(r, w.bounds, rings, detail::PieceGrid{}, 8);
        REQUIRE(filter.enabled());
        const std::size_t count = 37, lanes = detail::PositionFilter::lanes, fs = filter.frame_size();
        const std::vector<double> soa = soa_configurations(k, count, k);
        std::vector<double> frames(lanes * fs), single(fs), q(k);
        int compared = 0;
        for (std::size_t first = 0; first + lanes <= count; first += lanes) {
            detail::FrameStatus status[lanes];
            filter.positions_lanes(soa.data(), count, first, frames.data(), status);
            for (std::size_t l = 0; l < lanes; ++l) {
                for (std::size_t i = 0; i < k; ++i) q[i] = soa[i * count + first + l];
                REQUIRE(status[l] == filter.positions(q.data(), single.data()));
                if (status[l] != detail::FrameStatus::ok) continue;
                REQUIRE(std::memcmp(frames.data() + l * fs, single.data(), fs * sizeof(double)) == 0);
                ++compared;
            }
        }
        CHECK(compared > 10);
    }
}

TEST_CASE("link_pair_distances gives link_pair_distance's values bit for bit, in the motion start's order") {
    // (For segment arms it runs four pairs side by side in vector types: the lanes must do the
    // scalar arithmetic exactly.)
    const Workspace w = scattered(3, 5);
    for (const double width : {0.0, 0.03}) {
        for (const std::size_t k : {std::size_t{3}, std::size_t{7}, std::size_t{60}, std::size_t{140}}) {
            Robot r = line_arm(k, 4.0 / static_cast<double>(k));
            r.width = width;
            const CollisionChecker checker(w, r);
            Rng rng(k + 17);
            std::vector<double> q(k), xy(2 * (k + 1)), all((k - 1) * (k - 2) / 2, -1.0);
            int zeros = 0;
            for (int n = 0; n < 20; ++n) {
                const double spread = n % 2 ? 2.5 : 0.3;  // folded arms: touching and crossing pairs too
                for (std::size_t i = 0; i < k; ++i) q[i] = spread * (2 * rng.uniform() - 1);
                // Collinear links: a straight arm (apart only along the line), one folded back on
                // itself at every joint (overlapping on the line), and right-angle zigzags.
                if (n == 0) std::fill(q.begin(), q.end(), 0.0);
                if (n == 2) for (std::size_t i = 1; i < k; ++i) q[i] = 3.141592653589793;
                if (n == 4) for (std::size_t i = 0; i < k; ++i) q[i] = i % 2 ? 1.5707963267948966 : -1.5707963267948966;
                forward_into(r, q.data(), xy.data());
                checker.link_pair_distances(xy.data(), all.data());
                std::size_t p = 0;
                for (std::size_t a = 0; a + 2 < k; ++a) {
                    for (std::size_t b = a + 2; b < k; ++b, ++p) {
                        const double one = checker.link_pair_distance(xy.data(), a, b);
                        REQUIRE(std::memcmp(&one, &all[p], sizeof one) == 0);
                        zeros += one == 0.0;
                    }
                }
                REQUIRE(p == all.size());
            }
            if (k >= 60) CHECK(zeros > 0);
        }
    }
}
