// The local stage on its own (ChainPlanner): the forward chain's rows, the backward search from
// goal postures meeting it, the time limit, and determinism over thread counts.
#include "hgaplan/collision/motion.hpp"
#include "hgaplan/global/global_planner.hpp"
#include "hgaplan/kinematics/forward.hpp"
#include "hgaplan/planner/chain.hpp"
#include "hgaplan/planner/planner.hpp"
#include "hgaplan/scenario/scenario.hpp"

#include <doctest/doctest.h>

#include <string>

using namespace hgaplan;

namespace {

Scenario example(const std::string& name) { return load_scenario(std::string(HGAPLAN_EXAMPLES_DIR) + "/" + name + ".json"); }

struct Stage {
    Scenario scenario;
    PlannerOptions options;
    std::vector<Vec2> goals;
    CollisionChecker checker;
    ThreadPool pool;

    Stage(Scenario s, PlannerOptions o)
        : scenario(std::move(s)), options(resolve_options(o, scenario.robot)),
          checker(scenario.workspace, scenario.robot), pool(options.genetic.threads) {
        const Vec2 start = end_effector(scenario.robot, scenario.start.data());
        goals = plan_global_path(scenario.workspace, start, scenario.goal, options.global.route, *options.global.ig_spacing)
                    .intermediate_goals;
    }

    ChainResult run(const ChainHooks& hooks = always()) {
        return ChainPlanner(checker, options, pool).run(scenario.start, goals, {}, hooks);
    }

    static ChainHooks always() {
        ChainHooks h;
        h.keep_going = [] { return true; };
        return h;
    }

    // Every row on its IG within tolerance, every motion between rows certified free.
    void check_rows(const ChainResult& r) const {
        REQUIRE(r.configs.size() == r.goal_of_row.size() + 1);
        REQUIRE(r.per_goal.size() == r.goal_of_row.size());
        MotionScratch scratch;
        for (std::size_t row = 1; row < r.configs.size(); ++row) {
            const Vec2 tip = end_effector(scenario.robot, r.configs[row].data());
            CHECK((tip - goals[r.goal_of_row[row - 1]]).norm() <= *options.genetic.goal_tolerance);
            CHECK_FALSE(checker.collides(r.configs[row].data()));
            CHECK(check_motion(checker, r.configs[row - 1].data(), r.configs[row].data(), MotionCheckOptions{}, &scratch)
                      .free());
        }
    }
};

PlannerOptions tip_only(std::size_t goal_postures) {
    // The greedy tip-only chain of the paper's reading, which fails u_obstacle at seed 7 (IG 13).
    PlannerOptions o;
    o.genetic.seed = 7;
    o.body_guidance = false;
    o.backtracks = 0;
    o.goal_postures = goal_postures;
    return o;
}

}  // namespace

TEST_CASE("a forward chain that gets through has one row per IG, in order") {
    PlannerOptions o;
    o.genetic.seed = 1;
    Stage stage(example("three_obstacles"), o);
    const ChainResult r = stage.run();
    CHECK(r.status == PlanStatus::success);
    CHECK_FALSE(r.met);
    REQUIRE(r.goal_of_row.size() == stage.goals.size());
    for (std::size_t i = 0; i < r.goal_of_row.size(); ++i) CHECK(r.goal_of_row[i] == i);
    stage.check_rows(r);
}

TEST_CASE("without goal postures the failed greedy chain is the result") {
    Stage stage(example("u_obstacle"), tip_only(0));
    const ChainResult r = stage.run();
    CHECK(r.status == PlanStatus::goals_not_reached);
    CHECK(r.goal_postures == 0);
    CHECK_FALSE(r.met);
}

TEST_CASE("a chain planned back from a goal posture meets the failed greedy chain") {
    Stage stage(example("u_obstacle"), tip_only(4));
    const ChainResult r = stage.run();
    REQUIRE_MESSAGE(r.status == PlanStatus::success, r.reason);
    CHECK(r.met);
    CHECK(r.goal_postures >= 1);
    CHECK(r.goal_of_row.back() == stage.goals.size() - 1);
    stage.check_rows(r);
    // Deterministic for any thread count.
    PlannerOptions two = tip_only(4);
    two.genetic.threads = 2;
    Stage stage2(example("u_obstacle"), two);
    const ChainResult r2 = stage2.run();
    CHECK(r2.configs == r.configs);
    CHECK(r2.goal_of_row == r.goal_of_row);
}

TEST_CASE("a chain told to stop reports the time limit with the start as its only row") {
    PlannerOptions o;
    o.genetic.seed = 1;
    Stage stage(example("three_obstacles"), o);
    ChainHooks stop;
    stop.keep_going = [] { return false; };
    const ChainResult r = stage.run(stop);
    CHECK(r.status == PlanStatus::time_limit);
    CHECK(r.configs.size() == 1);
    CHECK(r.reason.find("time limit") != std::string::npos);
}

TEST_CASE("with a goal configuration the chain ends on it exactly") {
    PlannerOptions o;
    o.genetic.seed = 5;
    Stage other(example("three_obstacles"), o);
    const std::vector<double> posture = other.run().configs.back();
    o.genetic.seed = 3;
    Stage stage(example("three_obstacles"), o);
    const ChainResult free = stage.run();
    REQUIRE(free.status == PlanStatus::success);
    REQUIRE(free.configs.back() != posture);
    const ChainResult r = ChainPlanner(stage.checker, stage.options, stage.pool)
                              .run(stage.scenario.start, stage.goals, {}, Stage::always(), &posture);
    REQUIRE_MESSAGE(r.status == PlanStatus::success, r.reason);
    CHECK(r.configs.back() == posture);
    CHECK(r.met);
    stage.check_rows(r);
}
