// Box2DReferenceChecker, the benchmarks' yardstick, against the CollisionChecker: it sees every
// collision the checker sees, and where it alone sees one the arm is within Box2D's skin (two
// radii of b2_polygonRadius, 0.02) of an obstacle. A piece Box2D would weld is refused.
#include "hgaplan/collision/box2d_reference.hpp"
#include "hgaplan/errors.hpp"

#include <doctest/doctest.h>

#include <random>
#include <vector>

using namespace hgaplan;

namespace {

Workspace cluttered() {
    Workspace w;
    w.bounds = {-4, -4, 4, 4};
    w.obstacles.push_back({"square", {{2, -0.5}, {3, -0.5}, {3, 0.5}, {2, 0.5}}});
    w.obstacles.push_back({"L", {{-3, -3}, {-1, -3}, {-1, -2.5}, {-2.5, -2.5}, {-2.5, -1}, {-3, -1}}});
    w.obstacles.push_back({"post", {{-0.4, 1.5}, {0.4, 1.5}, {0.4, 2.1}, {-0.4, 2.1}}});
    return w;
}

Robot arm(bool self_collision) {
    Robot r;
    r.links = {1.0, 0.9, 0.8, 0.7};
    r.limits.assign(4, JointLimit{});
    r.self_collision = self_collision;
    return r;
}

}  // namespace

TEST_CASE("the Box2D reference agrees with the checker up to its skin") {
    for (const bool self_collision : {false, true}) {
        CAPTURE(self_collision);
        const CollisionChecker checker(cluttered(), arm(self_collision));
        const Box2DReferenceChecker reference(checker);
        std::mt19937_64 rng(11);
        std::uniform_real_distribution<double> angle(-3.14159, 3.14159);
        std::size_t hits = 0, free = 0, skin_only = 0;
        for (int n = 0; n < 3000; ++n) {
            std::vector<double> q(4);
            for (double& a : q) a = angle(rng);
            const bool exact = checker.collides(q.data());
            const bool box2d = reference.collides(q.data());
            // Sound: every collision of the checker (touching included) is one for Box2D too.
            CHECK((!exact || box2d));
            if (box2d && !exact) {
                ++skin_only;
                // Without self-collision only the obstacles' skin can add a hit.
                if (!self_collision) CHECK(checker.clearance(q.data()) < 0.021);
            }
            hits += exact;
            free += !box2d;
        }
        MESSAGE(hits << " collisions, " << free << " free, " << skin_only << " within the skin only, of 3000");
        CHECK(hits > 300);
        CHECK(free > 300);
        CHECK(skin_only < 100);
    }
}

TEST_CASE("a piece with an edge Box2D would weld is refused") {
    Workspace w;
    w.bounds = {-4, -4, 4, 4};
    w.obstacles.push_back({"sliver", {{2, 0}, {3, 0}, {3, 0.004}}});
    const CollisionChecker checker(w, arm(true));
    CHECK_THROWS_AS(Box2DReferenceChecker{checker}, ScenarioError);
}
