// The genetic solver on a chain of intermediate goals built directly (no global planner):
// reaching, validity, determinism across thread counts and seeds, the two modes.
#include "hgaplan/errors.hpp"
#include "hgaplan/genetic/genetic.hpp"
#include "hgaplan/kinematics/forward.hpp"
#include "hgaplan/kinematics/inverse.hpp"
#include "hgaplan/options/options.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <utility>
#include <vector>

using namespace hgaplan;

namespace {

Workspace three_obstacles() {
    Workspace ws;
    ws.bounds = {-7.0, -1.0, 7.0, 7.0};
    ws.obstacles = {
        Polygon{"A", {{3.2, 5.0}, {4.4, 5.0}, {4.4, 6.2}, {3.2, 6.2}}},
        Polygon{"B", {{1.8, 3.7}, {1.4, 4.3928}, {0.6, 4.3928}, {0.2, 3.7}, {0.6, 3.0072}, {1.4, 3.0072}}},
        Polygon{"C", {{-2.6, 1.0}, {-1.4, 0.8}, {-1.2, 2.0}, {-2.3, 2.3}}},
    };
    return ws;
}

// The start posture of every test here: the arm nearly straight along the x axis, clear of the
// three obstacles.
const std::vector<double> start_posture{0.3, 0.1, 0.1, 0.1, 0.1, 0.1};

// A query for `target` from the start posture.
GoalQuery query_from_start(Vec2 target) {
    GoalQuery q;
    q.target = target;
    q.previous = start_posture.data();
    return q;
}

Robot six_links() {
    Robot r;
    r.links = {1, 1, 1, 1, 1, 1};
    r.limits.assign(6, JointLimit{-3.1416, 3.1416});
    return r;
}

struct Chain {
    std::vector<std::vector<double>> configs;
    std::vector<GoalResult> results;
};

// IGs on a straight line from the start's end effector towards `to`, 0.5 apart.
Chain run_chain(const GeneticOptions& options, std::size_t goals = 7, Vec2 to = Vec2(3.0, 0.5)) {
    const Workspace ws = three_obstacles();
    const Robot robot = six_links();
    const CollisionChecker checker(ws, robot);
    ThreadPool pool(options.threads);
    GeneticOptions o = options;
    if (!o.goal_tolerance) o.goal_tolerance = 0.02;
    GeneticSolver solver(checker, o, pool);
    Chain chain;
    chain.configs.push_back(start_posture);
    const Vec2 from = end_effector(robot, chain.configs[0].data());
    const Vec2 dir = (to - from).normalized();
    for (std::size_t i = 0; i < goals; ++i) {
        GoalQuery q;
        q.target = from + 0.5 * static_cast<double>(i + 1) * dir;
        q.previous = chain.configs.back().data();
        q.index = i;
        GoalResult r = solver.solve(q);
        chain.configs.push_back(r.best);
        chain.results.push_back(r);
    }
    return chain;
}

bool identical(const Chain& a, const Chain& b) {
    if (a.configs.size() != b.configs.size()) return false;
    for (std::size_t i = 0; i < a.configs.size(); ++i) {
        if (std::memcmp(a.configs[i].data(), b.configs[i].data(), a.configs[i].size() * sizeof(double)) != 0)
            return false;
    }
    for (std::size_t i = 0; i < a.results.size(); ++i) {
        if (a.results[i].generations != b.results[i].generations) return false;
        if (a.results[i].evaluations != b.results[i].evaluations) return false;
        if (std::memcmp(&a.results[i].best_evaluation.fitness, &b.results[i].best_evaluation.fitness, sizeof(double)))
            return false;
    }
    return true;
}

}  // namespace

TEST_CASE("every IG of a chain is reached with a valid configuration and motion") {
    GeneticOptions o;
    o.seed = 3;
    const Chain chain = run_chain(o);
    const CollisionChecker checker(three_obstacles(), six_links());
    for (std::size_t i = 0; i < chain.results.size(); ++i) {
        const GoalResult& r = chain.results[i];
        CHECK(r.reached);
        CHECK(r.best_evaluation.valid);
        CHECK(r.best_evaluation.distance <= 0.02);
        CHECK(r.best_evaluation.fitness == doctest::Approx(r.best_evaluation.distance));
        CHECK(r.generations <= o.max_generations);
        CHECK(r.evaluations == o.population + r.generations * (o.population - o.population / 2));
        CHECK_FALSE(checker.collides(chain.configs[i + 1].data()));
        CHECK(check_motion(checker, chain.configs[i].data(), chain.configs[i + 1].data()).free());
        CHECK(six_links().within_limits(chain.configs[i + 1].data()));
    }
}

TEST_CASE("results are bit-identical for 1, 2 and 4 threads and for the same seed twice") {
    GeneticOptions o;
    o.seed = 17;
    o.population = 60;
    o.threads = 1;
    const Chain one = run_chain(o, 6);
    for (unsigned threads : {1u, 2u, 4u}) {
        o.threads = threads;
        CAPTURE(threads);
        CHECK(identical(one, run_chain(o, 6)));
    }
    o.threads = 2;
    o.mode = GaMode::conventional;
    const Chain c1 = run_chain(o, 4);
    o.threads = 4;
    CHECK(identical(c1, run_chain(o, 4)));
}

TEST_CASE("different seeds give different results") {
    GeneticOptions o;
    o.population = 60;
    o.seed = 1;
    const Chain a = run_chain(o, 4);
    o.seed = 2;
    const Chain b = run_chain(o, 4);
    CHECK_FALSE(identical(a, b));
}

TEST_CASE("hga seeds IG_i with the best of IG_{i-1}'s last generation, as they were and moved; conventional does not") {
    const CollisionChecker checker(three_obstacles(), six_links());
    ThreadPool pool(2);
    for (const auto& variant : {std::pair{GaMode::hga, true}, std::pair{GaMode::hga, false},
                                std::pair{GaMode::conventional, true}}) {
        const GaMode mode = variant.first;
        const bool shift = variant.second;
        GeneticOptions o;
        o.mode = mode;
        o.shift_inherited = shift;
        o.goal_tolerance = 0.02;
        GeneticSolver solver(checker, o, pool);
        GoalQuery q = query_from_start(Vec2(4.6, 2.9));
        const GoalResult first = solver.solve(q);
        REQUIRE(first.reached);
        const std::vector<double> last = solver.genes();  // best first
        q.target = Vec2(4.3, 2.5);
        q.previous = first.best.data();
        q.index = 1;
        std::size_t found = 0, shifted = 0;
        bool looked = false;
        // The initial population of IG_2, as evaluated and sorted (seen before generation 1, or
        // after the run when the initial population already reached the IG): which of the best
        // 10% of IG_1's last generation are in it, bit for bit, as they were and moved?
        auto inspect = [&]() {
            looked = true;
            const std::vector<double>& now = solver.genes();
            for (std::size_t r = 0; r < 10; ++r) {
                for (std::size_t s = 0; s < o.population; ++s) {
                    if (std::memcmp(&last[r * 6], &now[s * 6], 6 * sizeof(double)) == 0) {
                        ++found;
                        break;
                    }
                }
            }
            // shift_inherited: the same ten, each moved toward IG_2 by approach_target.
            std::vector<double> xy(14);
            ApproachOptions approach;
            approach.tolerance = 0.25 * 0.02;
            for (std::size_t r = 0; r < 10; ++r) {
                std::vector<double> moved(last.begin() + r * 6, last.begin() + (r + 1) * 6);
                approach_target(checker.robot(), moved.data(), q.target, approach, xy.data());
                for (std::size_t s = 0; s < o.population; ++s) {
                    if (std::memcmp(moved.data(), &now[s * 6], 6 * sizeof(double)) == 0) {
                        ++shifted;
                        break;
                    }
                }
            }
        };
        const GoalResult second = solver.solve(q, [&](std::size_t generation, const Evaluation&) {
            if (generation == 1 && !looked) inspect();
            return true;
        });
        if (second.generations == 0) inspect();
        CAPTURE(to_string(mode));
        CAPTURE(shift);
        CHECK(looked);
        CHECK(found == (mode == GaMode::hga ? 10u : 0u));
        CHECK(shifted == (mode == GaMode::hga && shift ? 10u : 0u));
    }
}

// The paper's claim on a chain of IGs 0.5 apart: seeded from the previous IG, the hga needs far
// fewer generations than a random start at every IG (measured: 23 against 389 over 3 seeds x 7
// IGs). A factor of 4 leaves room for another compiler's rounding of the same streams.
TEST_CASE("generations per IG: the hga needs far fewer than the conventional GA") {
    std::size_t hga = 0, conventional = 0;
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        GeneticOptions o;
        o.seed = seed;
        for (const GoalResult& r : run_chain(o).results) hga += r.generations;
        o.mode = GaMode::conventional;
        for (const GoalResult& r : run_chain(o).results) conventional += r.generations;
    }
    MESSAGE("generations over 3 seeds x 7 IGs: hga " << hga << ", conventional " << conventional);
    CHECK(4 * hga < conventional);
}

TEST_CASE("smoothness_weight adds the weighted joint change to the fitness") {
    GeneticOptions o;
    o.smoothness_weight = 0.01;
    const Chain chain = run_chain(o, 3);
    for (const GoalResult& r : chain.results) {
        CHECK(r.reached);
        CHECK(r.best_evaluation.fitness ==
              doctest::Approx(r.best_evaluation.distance + 0.01 * r.best_evaluation.joint_change));
    }
}

TEST_CASE("an avoided posture is never the answer: the next one is at least the radius away") {
    const CollisionChecker checker(three_obstacles(), six_links());
    ThreadPool pool(1);
    GeneticOptions o;
    o.goal_tolerance = 0.02;
    GeneticSolver solver(checker, o, pool);
    GoalQuery q = query_from_start(Vec2(2.5, 2.0));
    q.fresh = true;
    std::vector<std::vector<double>> found;
    auto mean_gap = [](const std::vector<double>& a, const std::vector<double>& b) {
        double s = 0.0;
        for (std::size_t i = 0; i < a.size(); ++i) s += std::fabs(a[i] - b[i]);
        return s / static_cast<double>(a.size());
    };
    for (int attempt = 0; attempt < 3; ++attempt) {
        q.attempt = 0;  // the same streams every time: only the avoided postures differ
        if (!found.empty()) {
            q.avoid = &found;
            q.avoid_radius = 0.2;
        }
        const GoalResult r = solver.solve(q);
        REQUIRE(r.reached);
        CHECK(r.best_evaluation.valid);
        for (const std::vector<double>& before : found) CHECK(mean_gap(r.best, before) >= 0.2);
        found.push_back(r.best);
    }
    // Without the list the same query finds the first posture again.
    q.avoid = nullptr;
    CHECK(solver.solve(q).best == found.front());
}

TEST_CASE("the hook sees every generation and can stop a run") {
    const CollisionChecker checker(three_obstacles(), six_links());
    ThreadPool pool(1);
    GeneticOptions o;
    o.goal_tolerance = 1e-9;  // practically unreachable from a random population
    o.seed_from_start = false;  // a start copy moved by damped least squares would reach it
    o.max_generations = 50;
    GeneticSolver solver(checker, o, pool);
    GoalQuery q = query_from_start(Vec2(3.0, 3.0));
    std::size_t calls = 0;
    GoalResult r = solver.solve(q, [&](std::size_t generation, const Evaluation&) {
        CHECK(generation == ++calls);
        return generation < 10;
    });
    CHECK(r.stopped);
    CHECK_FALSE(r.reached);
    CHECK(r.generations == 9);
    // Unreached after max_generations: not stopped, not reached.
    solver.reset();
    r = solver.solve(q);
    CHECK_FALSE(r.stopped);
    CHECK_FALSE(r.reached);
    CHECK(r.generations == 50);
    solver.reset();  // the last generation, moved by approach_target, would reach even 1e-9
    CHECK_THROWS_AS(solver.solve(q, [](std::size_t, const Evaluation&) -> bool { throw Cancelled(); }), Cancelled);
}

TEST_CASE("a stalled IG is given up after a window of generations; reached ones are untouched") {
    const CollisionChecker checker(three_obstacles(), six_links());
    ThreadPool pool(1);
    GeneticOptions o;
    o.goal_tolerance = 0.02;
    // Beyond the reach of 6: the nearest valid tip stays 0.9 away.
    GoalQuery q = query_from_start(Vec2(0.0, 6.9));
    GeneticSolver solver(checker, o, pool);
    GoalResult r = solver.solve(q);
    CHECK(r.stalled);
    CHECK_FALSE(r.reached);
    CHECK_FALSE(r.stopped);
    CHECK(r.generations >= o.stall_window);  // at least one window, 5 x 6 links < 50
    CHECK(r.generations < o.max_generations);
    CHECK(r.best_evaluation.distance > 0.8);
    // Off (the paper's fixed budget): every generation runs.
    o.stall_window = 0;
    GeneticSolver fixed(checker, o, pool);
    r = fixed.solve(q);
    CHECK_FALSE(r.stalled);
    CHECK(r.generations == o.max_generations);
    // A chain whose IGs are all reached is the same with the rule on or off.
    GeneticOptions on;
    GeneticOptions off;
    off.stall_window = 0;
    const Chain a = run_chain(on);
    const Chain b = run_chain(off);
    for (const GoalResult& g : a.results) CHECK(g.reached);
    CHECK(identical(a, b));
}

TEST_CASE("bad options are rejected naming the field") {
    GeneticOptions o;
    o.population = 1;
    CHECK_THROWS_WITH_AS(o.validate(), doctest::Contains("planner.population"), ScenarioError);
    o = {};
    o.crossover_rate = 1.5;
    CHECK_THROWS_WITH_AS(o.validate(), doctest::Contains("planner.crossover_rate"), ScenarioError);
    o = {};
    o.mutation_step = std::nan("");
    CHECK_THROWS_WITH_AS(o.validate(), doctest::Contains("planner.mutation_step"), ScenarioError);
    o = {};
    o.punishment = 0.5;
    CHECK_THROWS_WITH_AS(o.validate(), doctest::Contains("planner.punishment"), ScenarioError);
    o = {};
    o.goal_tolerance = -1.0;
    CHECK_THROWS_WITH_AS(o.validate(), doctest::Contains("planner.goal_tolerance"), ScenarioError);
    PlannerOptions p;
    p.time_limit = 0.0;
    CHECK_THROWS_WITH_AS(p.validate(), doctest::Contains("planner.time_limit"), ScenarioError);
    o = {};
    o.max_generations = 0;
    CHECK_THROWS_WITH_AS(o.validate(), doctest::Contains("planner.max_generations"), ScenarioError);
    CHECK_NOTHROW(GeneticOptions{}.validate());
    CHECK_NOTHROW(PlannerOptions{}.validate());
    CHECK(std::string(to_string(GaMode::conventional)) == "conventional");
    CHECK(std::string(to_string(CollisionCheck::configuration)) == "configuration");
    CHECK(std::string(to_string(RouteKind::optimised)) == "optimised");
}
