// The certified straight joint-space motion check.
#include "hgaplan/collision/motion.hpp"
#include "hgaplan/genetic/random.hpp"
#include "hgaplan/kinematics/forward.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using namespace hgaplan;

namespace {

Robot make_arm(std::vector<double> links, double width = 0.0, double limit = 3.14159265358979323846) {
    Robot r;
    r.base = Vec2(0.0, 0.0);
    r.links = std::move(links);
    r.width = width;
    r.limits.assign(r.links.size(), JointLimit{-limit, limit});
    r.self_collision = true;
    return r;
}

// A sliver along the ray at angle `angle` from r1 to r2 from the origin, `w` wide.
Polygon sliver(double angle, double r1, double r2, double w) {
    const Vec2 d(std::cos(angle), std::sin(angle));
    const Vec2 n(-d.y(), d.x());
    Polygon p;
    p.name = "sliver";
    p.vertices = {r1 * d - 0.5 * w * n, r2 * d - 0.5 * w * n, r2 * d + 0.5 * w * n, r1 * d + 0.5 * w * n};
    return p;
}

Workspace box(double half) {
    Workspace ws;
    ws.bounds = {-half, -half, half, half};
    return ws;
}

}  // namespace

TEST_CASE("a thin obstacle between two coarse samples is caught") {
    Workspace ws = box(5.0);
    // The link sweeps from -0.5 to 0.6 rad; the sliver sits at 0.105 rad, between the samples at
    // t = 0.5 (0.05 rad) and t = 0.6 (0.16 rad), and is only 1e-3 rad wide.
    ws.obstacles.push_back(sliver(0.105, 1.0, 1.8, 1e-3));
    const CollisionChecker checker(ws, make_arm({2.0}));
    const double q0[] = {-0.5}, q1[] = {0.6};
    for (int i = 0; i <= 10; ++i) {
        const double q[] = {q0[0] + 0.1 * i * (q1[0] - q0[0])};
        CHECK_FALSE(checker.collides(q));  // sampling at 11 points sees nothing
    }
    const MotionResult r = check_motion(checker, q0, q1);
    CHECK(r.status == MotionStatus::contact);
    CHECK(r.contact.kind == Contact::Kind::obstacle);
    CHECK(r.contact.link == 0);
    // The contact is where the link meets the sliver's near edge.
    const double angle = q0[0] + r.t * (q1[0] - q0[0]);
    CHECK(angle == doctest::Approx(0.105 - 0.5e-3 / 1.0).epsilon(1e-3));
    CHECK_FALSE(motion_free(checker, q0, q1));
    // Reversed, the same.
    CHECK(check_motion(checker, q1, q0).status == MotionStatus::contact);
}

TEST_CASE("a thin obstacle is caught on a 6-link arm sweeping past it") {
    Workspace ws = box(8.0);
    ws.obstacles.push_back(sliver(0.8, 4.0, 5.5, 2e-3));
    const CollisionChecker checker(ws, make_arm({1, 1, 1, 1, 1, 1}));
    const double q0[] = {0.2, 0.05, 0.05, 0.05, 0.05, 0.05};
    const double q1[] = {1.2, 0.05, 0.05, 0.05, 0.05, 0.05};
    CHECK_FALSE(checker.collides(q0));
    CHECK_FALSE(checker.collides(q1));
    CHECK(check_motion(checker, q0, q1).status == MotionStatus::contact);
}

TEST_CASE("a clear motion is certified free with a modest number of queries") {
    Workspace ws = box(5.0);
    ws.obstacles.push_back(sliver(1.5, 1.0, 1.8, 1e-3));
    const CollisionChecker checker(ws, make_arm({1.0, 1.0}));
    const double q0[] = {-0.5, 0.2}, q1[] = {0.6, -0.3};
    const MotionResult r = check_motion(checker, q0, q1);
    CHECK(r.status == MotionStatus::free);
    CHECK(r.t == 1.0);
    CHECK(r.queries > 0);
    CHECK(r.queries < 200);
    // No motion at all: just the configuration.
    const MotionResult still = check_motion(checker, q0, q0);
    CHECK(still.free());
}

TEST_CASE("ends outside the limits are contacts; the budget is a clear third outcome") {
    Workspace ws = box(5.0);
    ws.obstacles.push_back(sliver(1.0, 2.5, 3.0, 0.2));
    const CollisionChecker checker(ws, make_arm({1.0, 1.0}, 0.0, 2.0));
    const double in[] = {0.0, 0.0}, out[] = {0.0, 2.5};
    const MotionResult r = check_motion(checker, in, out);
    CHECK(r.status == MotionStatus::contact);
    CHECK(r.contact.kind == Contact::Kind::limits);
    CHECK(r.contact.link == 1);
    const double a[] = {-1.9, 0.0}, b[] = {1.9, 0.0};
    MotionCheckOptions tight;
    tight.max_queries = 3;
    const MotionResult budget = check_motion(checker, a, b, tight);
    CHECK(budget.status == MotionStatus::budget);
    CHECK_FALSE(budget.free());
    CHECK(budget.t < 1.0);
}

TEST_CASE("certified answers agree with dense sampling on random motions (segments and bars)") {
    for (double width : {0.0, 0.15}) {
        Workspace ws;
        ws.bounds = {-7.0, -1.0, 7.0, 7.0};
        Polygon a{"A", {{3.2, 5.0}, {4.4, 5.0}, {4.4, 6.2}, {3.2, 6.2}}};
        Polygon b{"B", {{1.8, 3.7}, {1.4, 4.3928}, {0.6, 4.3928}, {0.2, 3.7}, {0.6, 3.0072}, {1.4, 3.0072}}};
        Polygon c{"C", {{-2.6, 1.0}, {-1.4, 0.8}, {-1.2, 2.0}, {-2.3, 2.3}}};
        ws.obstacles = {a, b, c};
        const Robot robot = make_arm({1, 1, 1, 1, 1, 1}, width);
        const CollisionChecker checker(ws, robot);
        Rng rng(42);
        int free_motions = 0, blocked = 0, sampled_hits = 0;
        std::vector<double> q0(6), q1(6), q(6);
        while (free_motions + blocked < 300) {
            for (std::size_t i = 0; i < 6; ++i) {
                q0[i] = rng.uniform(-1.2, 1.2) + (i == 0 ? 1.57 : 0.0);
                q1[i] = q0[i] + rng.uniform(-0.6, 0.6);
            }
            if (checker.collides(q0.data()) || checker.collides(q1.data())) continue;
            const MotionResult r = check_motion(checker, q0.data(), q1.data());
            bool hit = false;
            for (int s = 0; s <= 2000 && !hit; ++s) {
                const double t = s / 2000.0;
                for (std::size_t i = 0; i < 6; ++i) q[i] = q0[i] + t * (q1[i] - q0[i]);
                hit = checker.collides(q.data());
            }
            sampled_hits += hit;
            // Soundness: a motion that sampling sees collide is never certified free.
            if (hit) CHECK_FALSE(r.free());
            (r.free() ? free_motions : blocked) += 1;
            if (r.status == MotionStatus::contact) {
                // At the reported t the arm is in contact or within the tolerance of it.
                for (std::size_t i = 0; i < 6; ++i) q[i] = q0[i] + r.t * (q1[i] - q0[i]);
                std::vector<double> xy(14);
                forward_into(robot, q.data(), xy.data());
                if (r.contact.kind == Contact::Kind::self) {
                    CHECK(checker.link_pair_distance(xy.data(), std::size_t(r.contact.link),
                                                     std::size_t(r.contact.other)) <= 1e-6);
                } else {
                    CHECK(checker.clearance(q.data()) <= 1e-6);
                }
            }
        }
        CHECK(free_motions > 20);
        CHECK(sampled_hits > 20);
        // Tightness: most motions sampling finds free are certified free too.
        CHECK(blocked <= sampled_hits + 30);
    }
}

TEST_CASE("a thin obstacle is caught on long arms (past the quadratic step's 128 links too)") {
    for (const std::size_t k : {std::size_t{70}, std::size_t{150}}) {
        Workspace ws = box(8.0);
        const double length = 6.0 / static_cast<double>(k);
        ws.obstacles.push_back(sliver(0.8, 4.0, 5.5, 2e-3));
        const CollisionChecker checker(ws, make_arm(std::vector<double>(k, length)));
        std::vector<double> q0(k, 0.0), q1(k, 0.0);
        q0[0] = 0.2;
        q1[0] = 1.2;
        CHECK_FALSE(checker.collides(q0.data()));
        CHECK_FALSE(checker.collides(q1.data()));
        CHECK(check_motion(checker, q0.data(), q1.data()).status == MotionStatus::contact);
        const MotionStart start = prepare_motion_start(checker, q0.data());
        CHECK(check_motion(checker, q0.data(), q1.data(), {}, nullptr, &start).status == MotionStatus::contact);
        // The sliver missed by a shorter sweep: certified free, with and without the start.
        q1[0] = 0.6;
        CHECK(check_motion(checker, q0.data(), q1.data()).free());
        CHECK(check_motion(checker, q0.data(), q1.data(), {}, nullptr, &start).free());
    }
}

TEST_CASE("a shared start (with its blocks of pairs) gives the answers of a fresh check; dense sampling agrees") {
    Workspace ws = box(5.0);
    Rng placement(7);
    while (ws.obstacles.size() < 25) {
        const double a = placement.uniform(0.0, 6.283185307179586), r = placement.uniform(1.2, 4.0);
        Polygon p = sliver(a, r, r + placement.uniform(0.05, 0.6), placement.uniform(0.01, 0.2));
        ws.obstacles.push_back(p);
    }
    for (const std::size_t k : {std::size_t{9}, std::size_t{40}}) {
        const Robot robot = make_arm(std::vector<double>(k, 4.0 / static_cast<double>(k)));
        const CollisionChecker checker(ws, robot);
        Rng rng(k);
        std::vector<double> q0(k), q1(k), q(k);
        int tested = 0, free_motions = 0, sampled_hits = 0;
        MotionScratch scratch;
        while (tested < 150) {
            for (std::size_t i = 0; i < k; ++i) q0[i] = rng.uniform(-3.0, 3.0) / static_cast<double>(k) + (i == 0 ? rng.uniform(-3.0, 3.0) : 0.0);
            if (checker.collides(q0.data())) continue;
            const MotionStart start = prepare_motion_start(checker, q0.data());
            for (int m = 0; m < 5; ++m) {
                const double scale = m < 2 ? 0.02 : (m < 4 ? 0.2 : 1.0);
                for (std::size_t i = 0; i < k; ++i) q1[i] = q0[i] + scale * rng.uniform(-1.0, 1.0);
                if (checker.collides(q1.data())) continue;
                ++tested;
                const MotionResult fresh = check_motion(checker, q0.data(), q1.data());
                const MotionResult shared = check_motion(checker, q0.data(), q1.data(), {}, &scratch, &start);
                CHECK(fresh.status == shared.status);
                bool hit = false;
                for (int s = 1; s < 1500 && !hit; ++s) {
                    const double t = s / 1500.0;
                    for (std::size_t i = 0; i < k; ++i) q[i] = q0[i] + t * (q1[i] - q0[i]);
                    hit = checker.collides(q.data());
                }
                sampled_hits += hit;
                free_motions += shared.free();
                if (hit) CHECK_FALSE(shared.free());
            }
        }
        CHECK(sampled_hits > 10);
        CHECK(free_motions > 30);
    }
}

TEST_CASE("the directional step: a link turning away from an obstacle it grazes is freed in a few queries") {
    // A box whose lower edge is 1e-3 above a 2-long link lying along +x; the link turns away
    // (down) at 0.5 rad per unit t, its tip at 1 per unit t. Without the direction the check
    // advances from a clearance of 1e-3 at that speed; with it, only the acceleration limits.
    Workspace ws = box(5.0);
    ws.obstacles.push_back({"lid", {{1.0, 1e-3}, {1.8, 1e-3}, {1.8, 1.0}, {1.0, 1.0}}});
    const CollisionChecker checker(ws, make_arm({2.0}));
    const double q0[] = {0.0}, away[] = {-0.5};
    MotionCheckOptions directional, plain;
    directional.max_probes = plain.max_probes = 0;  // the certificate alone
    plain.directional = false;
    const MotionResult with = check_motion(checker, q0, away, directional);
    const MotionResult without = check_motion(checker, q0, away, plain);
    MESSAGE("queries with the direction ", with.queries, ", without ", without.queries);
    CHECK(with.free());
    CHECK(without.free());
    CHECK(with.queries <= 3);
    CHECK(without.queries >= with.queries + 5);
    // Turning toward it, the same start is a contact for both, where the link meets the box's
    // corner (1.8, 1e-3).
    const double toward[] = {0.5};
    for (const MotionCheckOptions& options : {directional, plain}) {
        const MotionResult hit = check_motion(checker, q0, toward, options);
        CHECK(hit.status == MotionStatus::contact);
        CHECK(hit.t == doctest::Approx(std::atan2(1e-3, 1.8) / 0.5).epsilon(1e-3));
    }
}

TEST_CASE("motions that start grazing an obstacle agree with dense sampling, with and without the direction") {
    // Starts found by bisection toward a colliding pose, backed off by 1e-4 to 1e-2 of the line,
    // then a short step away, along or toward the contact: where the directional step matters.
    for (double width : {0.0, 0.1}) {
        Workspace ws = box(6.0);
        Rng scene_rng(7);
        while (ws.obstacles.size() < 25) {
            const double cx = scene_rng.uniform(-5, 5), cy = scene_rng.uniform(-5, 5), r = scene_rng.uniform(0.1, 0.5);
            if (std::hypot(cx, cy) < r + 0.4) continue;
            Polygon p;
            p.name = "O" + std::to_string(ws.obstacles.size());
            const int n = 3 + static_cast<int>(ws.obstacles.size() % 5);
            for (int i = 0; i < n; ++i)
                p.vertices.emplace_back(cx + r * std::cos(6.283185307179586 * i / n), cy + r * std::sin(6.283185307179586 * i / n));
            ws.obstacles.push_back(std::move(p));
        }
        const std::size_t k = 12;
        const Robot robot = make_arm(std::vector<double>(k, 0.4), width);
        const CollisionChecker checker(ws, robot);
        MotionCheckOptions plain;
        plain.directional = false;
        Rng rng(width > 0 ? 19 : 17);
        std::vector<double> qa(k), qb(k), q0(k), q1(k), q(k);
        int motions = 0, hits = 0, freed = 0, freed_plain = 0;
        std::size_t queries = 0, queries_plain = 0;
        while (motions < 150) {
            for (std::size_t i = 0; i < k; ++i) {
                qa[i] = rng.uniform(-0.3, 0.3) + (i == 0 ? rng.uniform(-3.1, 3.1) : 0.0);
                qb[i] = qa[i] + rng.uniform(-0.5, 0.5);
            }
            if (checker.collides(qa.data()) || !checker.collides(qb.data())) continue;
            double lo = 0.0, hi = 1.0;
            for (int it = 0; it < 40; ++it) {
                const double mid = 0.5 * (lo + hi);
                for (std::size_t i = 0; i < k; ++i) q[i] = qa[i] + mid * (qb[i] - qa[i]);
                (checker.collides(q.data()) ? hi : lo) = mid;
            }
            const double back = std::pow(10.0, rng.uniform(-4.0, -2.0));
            const double push = rng.uniform(-0.1, 0.1);  // < 0 away, > 0 toward the contact
            const double spread = rng.uniform() < 0.5 ? 0.02 : 0.3;  // a step, or a sweep past it
            for (std::size_t i = 0; i < k; ++i) {
                q0[i] = qa[i] + (lo - back) * (qb[i] - qa[i]);
                q1[i] = q0[i] + push * (qb[i] - qa[i]) + rng.uniform(-spread, spread);
            }
            if (checker.collides(q0.data()) || checker.collides(q1.data())) continue;
            ++motions;
            const MotionResult r = check_motion(checker, q0.data(), q1.data());
            const MotionResult p = check_motion(checker, q0.data(), q1.data(), plain);
            bool hit = false;
            for (int s = 0; s <= 4000 && !hit; ++s) {
                for (std::size_t i = 0; i < k; ++i) q[i] = q0[i] + s / 4000.0 * (q1[i] - q0[i]);
                hit = checker.collides(q.data());
            }
            hits += hit;
            if (hit) {
                REQUIRE_FALSE(r.free());
                REQUIRE_FALSE(p.free());
            }
            freed += r.free();
            freed_plain += p.free();
            queries += r.queries;
            queries_plain += p.queries;
        }
        MESSAGE("width ", width, ": ", motions, " motions, ", hits, " sampled hits, free ", freed, " (", freed_plain,
                " without the direction), queries ", queries, " (", queries_plain, ")");
        CHECK(hits > 5);  // the sample is informative: some motions do collide
        CHECK(freed > 50);
        CHECK(freed >= freed_plain);
        CHECK(queries < queries_plain);
    }
}
