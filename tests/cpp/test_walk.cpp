// The route walk (hgaplan/connect/walk.hpp) alone: on the examples it must walk the tip's route
// to the goal, every row on its IG and every motion certified; where an IG cannot be
// reached it must stop there and say so; and in the planner it ends the plan where it succeeds
// and gives way to the chain where it does not.
#include "hgaplan/collision/motion.hpp"
#include "hgaplan/connect/walk.hpp"
#include "hgaplan/global/backbone.hpp"
#include "hgaplan/kinematics/forward.hpp"
#include "hgaplan/planner/global_stage.hpp"
#include "hgaplan/planner/planner.hpp"
#include "hgaplan/scenario/scenario.hpp"

#include "certified_path.hpp"

#include <doctest/doctest.h>

#include <string>

using namespace hgaplan;
using hgaplan::testing::certified;

namespace {

Scenario example(const std::string& name) { return load_scenario(std::string(HGAPLAN_EXAMPLES_DIR) + "/" + name + ".json"); }

// Six unit links from (0, 0), straight along +x, the goal above the base; a square beside the
// tip's way up, so that the route bends round it.
Scenario square_scene(const std::string& square = R"({"vertices": [[3.5, 1.0], [4.5, 1.0], [4.5, 2.0], [3.5, 2.0]]})") {
    return parse_scenario(R"({"name": "walk", "workspace": {"bounds": [-7, -7, 7, 7]},
        "obstacles": [)" + square + R"(], "robot": {"links": [1, 1, 1, 1, 1, 1]},
        "start": [0, 0, 0, 0, 0, 0], "goal": [0.5, 5.0]})");
}

}  // namespace

TEST_CASE("the walk follows the tip's route to the goal, each row on its IG, each motion certified") {
    for (const char* name : {"three_obstacles", "two_obstacles", "u_obstacle", "narrow_passage"}) {
        CAPTURE(name);
        const Scenario s = example(name);
        const CollisionChecker checker(s.workspace, s.robot);
        const GlobalStage stage = plan_tip_stage(s, PlannerOptions{});
        REQUIRE(stage.path.found());
        const std::vector<Vec2>& igs = stage.path.intermediate_goals;
        const double tolerance = 0.02 * s.robot.shortest_link();
        const auto backbones = route_backbones(stage.path, start_joints(s));
        CHECK(backbones.size() == igs.size());
        std::uint64_t attempt = 0;
        // No direct connections: the walk alone.
        const Walk w = walk_route(checker, s.start, igs, backbones, tolerance, nullptr, nullptr, attempt, WalkOptions{});
        REQUIRE_MESSAGE(w.success, w.stopped);
        CHECK(w.connection_rows == 0);
        CHECK(w.goals_reached == igs.size());
        REQUIRE(w.goal_of_row.size() == igs.size());
        REQUIRE(w.path.size() == igs.size() + 1);
        CHECK(w.path.front() == s.start);
        for (std::size_t r = 1; r < w.path.size(); ++r) {
            CHECK(w.goal_of_row[r - 1] == r - 1);
            CHECK((end_effector(s.robot, w.path[r].data()) - igs[r - 1]).norm() <= tolerance);
        }
        CHECK(certified(checker, w.path));
        CHECK(w.queries > 0);

        // The same walk again: computed, not drawn.
        std::uint64_t again = 0;
        CHECK(walk_route(checker, s.start, igs, backbones, tolerance, nullptr, nullptr, again, WalkOptions{}).path == w.path);
    }
}

TEST_CASE("the walk stops at an IG no posture reaches, and says which") {
    const Scenario s = square_scene();
    const CollisionChecker checker(s.workspace, s.robot);
    // The third IG inside the square: nothing valid has its tip there.
    const std::vector<Vec2> goals{Vec2(5.5, 0.5), Vec2(5.0, 1.0), Vec2(4.0, 1.5), Vec2(0.5, 5.0)};
    std::uint64_t attempt = 0;
    const Walk w = walk_route(checker, s.start, goals, {}, 0.02, nullptr, nullptr, attempt, WalkOptions{});
    CHECK_FALSE(w.success);
    CHECK(w.goals_reached == 2);
    CHECK(w.path.size() == 3);
    CHECK(w.stopped == "no free motion onto IG 3");
    CHECK(certified(checker, w.path));
}

TEST_CASE("in the planner the walk ends the plan where it succeeds, and the chain plans where it is off") {
    CHECK_FALSE(PlannerOptions{}.walk);  // off by default
    const Scenario s = example("three_obstacles");
    PlannerOptions o;
    o.genetic.seed = 1;
    o.refine = false;
    o.walk = true;
    const Plan walked = Planner(o).plan(s);
    REQUIRE_MESSAGE(walked.success, walked.reason);
    // The first direct try does not end this plan; the walk does, without a GA.
    CHECK(walked.method.rfind("walk", 0) == 0);
    CHECK(walked.metrics.total_evaluations == 0);
    CHECK(walked.per_goal.size() + 1 + walked.connection_rows == static_cast<std::size_t>(walked.chain_configurations.rows()));
    o.walk = false;
    const Plan chained = Planner(o).plan(s);
    REQUIRE_MESSAGE(chained.success, chained.reason);
    CHECK(chained.method.rfind("chain", 0) == 0);
    CHECK(chained.metrics.total_evaluations > 0);
}
