// Refinement (hgaplan/refine/refine.hpp) and the direct connections (hgaplan/connect/direct.hpp)
// on constructed scenes where the answer is known: a free workspace where a zigzag must become
// one straight motion, a straight path that must stay straight, an obstacle the path must keep
// going round, a goal posture nearer the path, and a two-piece connection round an obstacle that
// blocks the straight one.
#include "hgaplan/collision/motion.hpp"
#include "hgaplan/connect/direct.hpp"
#include "hgaplan/connect/motion_workers.hpp"
#include "hgaplan/genetic/thread_pool.hpp"
#include "hgaplan/errors.hpp"
#include "hgaplan/global/decomposition_cache.hpp"
#include "hgaplan/kinematics/forward.hpp"
#include "hgaplan/planner/planner.hpp"
#include "hgaplan/planner/trajectory.hpp"
#include "hgaplan/refine/refine.hpp"
#include "hgaplan/scenario/scenario.hpp"

#include "certified_path.hpp"

#include <doctest/doctest.h>

#include <chrono>
#include <cmath>
#include <optional>
#include <string>

using namespace hgaplan;
using hgaplan::testing::certified;
using Clock = std::chrono::steady_clock;

namespace {

constexpr double pi = 3.14159265358979323846;

Scenario example(const std::string& name) { return load_scenario(std::string(HGAPLAN_EXAMPLES_DIR) + "/" + name + ".json"); }

// k unit links from (0, 0), the start straight along +x, among the given obstacles.
Scenario arm(std::size_t k, const std::string& obstacles = "[]", const std::string& goal = "", double bound = 0.0) {
    const double b = bound > 0 ? bound : static_cast<double>(k) + 1.0;
    std::string links = "[", start = "[";
    for (std::size_t i = 0; i < k; ++i) {
        links += std::string(i ? ", " : "") + "1";
        start += std::string(i ? ", " : "") + "0";
    }
    links += "]";
    start += "]";
    const std::string g = goal.empty() ? "[0, " + std::to_string(static_cast<double>(k) - 0.5) + "]" : goal;
    return parse_scenario(R"({"name": "arm", "workspace": {"bounds": [)" + std::to_string(-b) + ", " + std::to_string(-b) +
                          ", " + std::to_string(b) + ", " + std::to_string(b) + R"(]}, "obstacles": )" + obstacles +
                          R"(, "robot": {"links": )" + links + R"(}, "start": )" + start + R"(, "goal": )" + g + "}");
}

// The planner's chain on an example, without the extensions that already shorten it.
Path chain_of(const Scenario& s, std::uint64_t seed) {
    PlannerOptions o;
    o.genetic.seed = seed;
    o.refine = false;
    o.direct = false;
    const Plan p = Planner(o).plan(s);
    REQUIRE(p.success);
    Path path;
    for (Eigen::Index r = 0; r < p.configurations.rows(); ++r)
        path.emplace_back(p.configurations.row(r).data(), p.configurations.row(r).data() + p.configurations.cols());
    return path;
}

}  // namespace

TEST_CASE("a zigzag through free space becomes the straight motion between its ends") {
    const Scenario s = arm(4);
    const CollisionChecker checker(s.workspace, s.robot);
    Path zigzag{{0, 0, 0, 0}, {0.3, -0.2, 0.1, 0.2}, {0.1, 0.2, -0.2, 0.3}, {0.5, 0.1, 0.2, 0.1}, {0.4, 0.3, 0.3, 0.4}};
    REQUIRE(certified(checker, zigzag));
    const RefineResult r = refine_path(checker, zigzag, RefineOptions{});
    REQUIRE(r.path.size() == 2);
    CHECK(r.path.front() == zigzag.front());
    CHECK(r.path.back() == zigzag.back());
    CHECK(r.stats.after.total_joint_change == doctest::Approx(1.4).epsilon(1e-12));
    CHECK(r.stats.before.total_joint_change > r.stats.after.total_joint_change);
}

TEST_CASE("a straight motion, cut into many rows, stays straight and as long") {
    const Scenario s = arm(5);
    const CollisionChecker checker(s.workspace, s.robot);
    const std::vector<double> a{0, 0, 0, 0, 0}, b{0.9, -0.4, 0.3, 0.5, -0.2};
    Path straight;
    for (int i = 0; i <= 10; ++i) {
        std::vector<double> q(5);
        for (std::size_t j = 0; j < 5; ++j) q[j] = a[j] + 0.1 * i * (b[j] - a[j]);
        straight.push_back(q);
    }
    straight.back() = b;
    const RefineResult r = refine_path(checker, straight, RefineOptions{});
    REQUIRE(r.path.size() == 2);
    CHECK(r.path.front() == a);
    CHECK(r.path.back() == b);
    CHECK(r.stats.after.total_joint_change == doctest::Approx(r.stats.before.total_joint_change).epsilon(1e-12));
    // Already one straight motion: nothing to do.
    const RefineResult again = refine_path(checker, r.path, RefineOptions{});
    CHECK(again.path == r.path);
}

TEST_CASE("a planned path is refined into a certified, shorter one with the same ends, deterministically") {
    for (const char* name : {"three_obstacles", "u_obstacle", "narrow_passage"}) {
        CAPTURE(name);
        const Scenario s = example(name);
        const CollisionChecker checker(s.workspace, s.robot);
        const Path path = chain_of(s, 1);
        RefineOptions o;
        o.seed = 3;
        PathRefiner refiner(checker, o);
        REQUIRE(refiner.validate_path(path).empty());
        const RefineResult r = refiner.refine(path);
        CHECK(certified(checker, r.path));
        CHECK(r.path.front() == path.front());
        CHECK(r.path.back() == path.back());  // no point goal given: the last row stays
        CHECK(total_joint_change(r.path) <= total_joint_change(path) * (1.0 + 1e-12));
        CHECK(r.stats.after.total_joint_change == doctest::Approx(total_joint_change(r.path)));
        CHECK_FALSE(r.stats.timed_out);
        // The same seed gives the same path.
        CHECK(refine_path(checker, path, o).path == r.path);
    }
}

TEST_CASE("with a point goal the last posture may move along the goal, and the path gets shorter still") {
    const Scenario s = example("three_obstacles");
    const CollisionChecker checker(s.workspace, s.robot);
    const Path path = chain_of(s, 1);
    const double tolerance = 0.02 * s.robot.shortest_link();
    RefineOptions fixed, free_end;
    free_end.goal = s.goal;
    free_end.goal_tolerance = tolerance;
    const RefineResult kept = refine_path(checker, path, fixed);
    const RefineResult moved = refine_path(checker, path, free_end);
    CHECK(certified(checker, moved.path));
    CHECK(moved.path.front() == path.front());
    CHECK((end_effector(s.robot, moved.path.back().data()) - s.goal).norm() <= tolerance);
    CHECK(moved.stats.after.total_joint_change <= kept.stats.after.total_joint_change * (1.0 + 1e-12));
}

TEST_CASE("tighten_corners moves an inner row into the box of its neighbours where that is free") {
    const Scenario s = arm(3);
    const CollisionChecker checker(s.workspace, s.robot);
    Path path{{0, 0, 0}, {0.6, -0.3, 0.4}, {0.4, 0.2, 0.2}};
    PathRefiner refiner(checker, RefineOptions{});
    REQUIRE(refiner.tighten_corners(path));
    for (std::size_t i = 0; i < 3; ++i) {
        CHECK(path[1][i] >= std::min(path[0][i], path[2][i]));
        CHECK(path[1][i] <= std::max(path[0][i], path[2][i]));
    }
    CHECK(total_joint_change(path) == doctest::Approx(0.8));
}

TEST_CASE("partial shortcuts straighten one joint that goes back and forth while the others move on") {
    const Scenario s = arm(4);
    const CollisionChecker checker(s.workspace, s.robot);
    Path path;
    for (int r = 0; r <= 8; ++r) path.push_back({r % 2 ? 0.3 : 0.0, 0.05 * r, 0.05 * r, 0.05 * r});
    const double before = total_joint_change(path);
    PathRefiner refiner(checker, RefineOptions{});
    CHECK(refiner.partial_shortcuts(path, 200));
    CHECK(total_joint_change(path) < before);
    CHECK(certified(checker, path));
    CHECK(path.front() == std::vector<double>{0, 0, 0, 0});
    CHECK(path.back() == std::vector<double>{0, 0.4, 0.4, 0.4});
}

TEST_CASE("validate_path names the first row or motion that is not valid") {
    // A box across the straight motion from the start to a posture turned back round it.
    const Scenario s = arm(2, R"([{"name": "B", "vertices": [[0.6, 1.6], [0.8, 1.6], [0.8, 1.8], [0.6, 1.8]]}])");
    const CollisionChecker checker(s.workspace, s.robot);
    PathRefiner refiner(checker, RefineOptions{});
    CHECK(refiner.validate_path({}).find("no configuration") != std::string::npos);
    CHECK(refiner.validate_path({{0, 0}, {0.1}}).find("configurations[1]: expected 2") == 0);
    CHECK(refiner.validate_path({{0, 0}, {0.1, std::nan("")}}).find("configurations[1][1]") == 0);
    const std::string crossing = refiner.validate_path({{0, 0}, {pi / 2, pi / 2}});
    CHECK(crossing.find("configurations[0] to [1]: the motion is not certified") == 0);
    CHECK(crossing.find("obstacles[0] (\"B\")") != std::string::npos);
    RefineOptions with_goal;
    with_goal.goal = Vec2(0.0, 1.5);
    with_goal.goal_tolerance = 0.01;
    CHECK(PathRefiner(checker, with_goal).validate_path({{0, 0}}).find("from the goal") != std::string::npos);
    CHECK_THROWS_AS(PathRefiner(checker, [] {
                        RefineOptions o;
                        o.goal = Vec2(0.0, 1.0);
                        return o;
                    }()),
                    ScenarioError);
}

TEST_CASE("a direct connection is one straight motion in free space, two round an obstacle that blocks it") {
    const Scenario free = arm(4);
    const CollisionChecker free_checker(free.workspace, free.robot);
    DirectConnector direct(free_checker, DirectOptions{});
    const double tolerance = 0.02;
    const std::optional<Path> one = direct.connect(free.start, free.goal, tolerance, nullptr);
    REQUIRE(one);
    CHECK(one->size() == 2);
    CHECK((end_effector(free.robot, one->back().data()) - free.goal).norm() <= tolerance);
    CHECK(certified(free_checker, *one));

    // Two links from +x to (pi/2, pi/2): the straight motion's middle (pi/4, pi/4) puts the tip
    // in the box at (0.707, 1.707); turning the elbow first, then the base, keeps clear of it.
    const Scenario s = arm(2, R"([{"name": "B", "vertices": [[0.66, 1.66], [0.76, 1.66], [0.76, 1.76], [0.66, 1.76]]}])",
                           "[-1, 1]", 3.0);
    const CollisionChecker checker(s.workspace, s.robot);
    const std::vector<double> goal_posture{pi / 2, pi / 2};
    REQUIRE_FALSE(check_motion(checker, s.start.data(), goal_posture.data()).free());
    DirectConnector around(checker, DirectOptions{});
    const std::optional<Path> two = around.connect(s.start, s.goal, tolerance, &goal_posture);
    REQUIRE(two);
    REQUIRE(two->size() == 3);
    CHECK(two->back() == goal_posture);
    CHECK((*two)[1] == std::vector<double>{0.0, pi / 2});
    CHECK(certified(checker, *two));
}

TEST_CASE("the planner refines its plans: certified, never longer, the same for any thread count") {
    const Scenario s = example("three_obstacles");
    PlannerOptions o;
    o.genetic.seed = 2;
    o.direct = false;
    Plan one, two;
    o.genetic.threads = 1;
    one = Planner(o).plan(s);
    o.genetic.threads = 2;
    two = Planner(o).plan(s);
    REQUIRE(one.success);
    CHECK(one.refinement.ran);
    CHECK(one.configurations == two.configurations);
    CHECK(one.chain_configurations == two.chain_configurations);
    CHECK(one.metrics.total_joint_change <= one.metrics.before_refinement.total_joint_change * (1.0 + 1e-12));
    CHECK(one.metrics.invalid_motions == 0);
    CHECK(one.chain_configurations.rows() == static_cast<Eigen::Index>(one.intermediate_goals.size()) + 1);
    o.refine = false;
    const Plan raw = Planner(o).plan(s);
    CHECK_FALSE(raw.refinement.ran);
    CHECK(raw.configurations == raw.chain_configurations);
    CHECK(raw.chain_configurations == one.chain_configurations);
}

TEST_CASE("plan_many shares the decompositions and gives the plans separate calls give") {
    const Scenario s = example("three_obstacles");
    const Problem problem(s);
    Planner planner(s.options);
    const std::vector<Planner::Goal> goals{{Vec2(-3.5, 4.0), std::nullopt}, {Vec2(3.0, 3.0), std::nullopt}};
    const std::vector<Plan> plans = planner.plan_many(problem, goals);
    REQUIRE(plans.size() == 2);
    for (std::size_t g = 0; g < goals.size(); ++g) {
        Scenario alone = s;
        alone.goal = goals[g].point;
        const Plan single = Planner(s.options).plan(alone);
        CHECK(plans[g].configurations == single.configurations);
        CHECK(plans[g].success == single.success);
    }
    CHECK(problem.decompositions().made() >= 1);
    CHECK_THROWS_WITH_AS(planner.plan_many(problem, {{Vec2(100.0, 0.0), std::nullopt}}), doctest::Contains("goals[0]: goal"),
                         ScenarioError);
}

TEST_CASE("a long arm's goal postures include its swing: the base turned and every other joint bent alike") {
    // 40 unit links along +x; the goal is the tip of the start with its base turned by 0.5 and
    // each other joint bent by 0.01 rad (issue 22: the witness's kind of motion).
    const std::size_t k = 40;
    Scenario s = arm(k);
    std::vector<double> swing(k, 0.01);
    swing[0] = 0.5;
    s.goal = end_effector(s.robot, swing.data());
    const CollisionChecker checker(s.workspace, s.robot);
    const double tolerance = 0.02;
    const std::vector<std::vector<double>> goals = goal_postures_near(checker, s.start, s.goal, tolerance, 4);
    REQUIRE(goals.size() <= 4);
    bool found = false;
    for (const std::vector<double>& g : goals) {
        CHECK((end_effector(s.robot, g.data()) - s.goal).norm() <= 0.5 * tolerance);
        bool alike = std::fabs(g[1]) > 1e-6;
        for (std::size_t i = 2; i < k; ++i) alike = alike && std::fabs(g[i] - g[1]) <= 1e-12;
        found = found || alike;
    }
    CHECK(found);
    // The connection is one certified straight motion to a posture on the goal.
    DirectConnector direct(checker, DirectOptions{});
    const std::optional<Path> path = direct.connect(s.start, s.goal, tolerance, nullptr);
    REQUIRE(path);
    CHECK((end_effector(s.robot, path->back().data()) - s.goal).norm() <= tolerance);
    CHECK(certified(checker, *path));
}

TEST_CASE("a straight motion the check gives up on for want of queries is certified in pieces") {
    const std::size_t k = 40;
    const Scenario s = arm(k);
    const CollisionChecker checker(s.workspace, s.robot);
    std::vector<double> to(k, 0.05);
    to[0] = 1.0;
    bool found = false;
    for (std::size_t budget = 10; budget <= 20480 && !found; budget *= 2) {
        MotionCheckOptions o;
        o.max_queries = budget;
        o.max_probes = 16;
        if (check_motion(checker, s.start.data(), to.data(), o).status != MotionStatus::budget) continue;
        MotionTester tester(checker, 0, budget);
        std::vector<std::vector<double>> between;
        if (!tester.free_in_pieces(s.start, to, 3, between)) {
            CHECK(between.empty());
            continue;
        }
        found = true;
        // 4, 16 or up to 64 pieces along the line, each certified within the one budget: the
        // four quarters when `between` is empty (the motion is then one row, which the re-check
        // certifies in the same quarters).
        CHECK(between.size() < 64);
        Path path{s.start};
        if (between.empty()) {
            for (double t : {0.25, 0.5, 0.75}) {
                std::vector<double> q(k);
                for (std::size_t i = 0; i < k; ++i) q[i] = s.start[i] + t * (to[i] - s.start[i]);
                path.push_back(q);
            }
        }
        path.insert(path.end(), between.begin(), between.end());
        path.push_back(to);
        for (std::size_t r = 1; r < path.size(); ++r) {
            CHECK(check_motion(checker, path[r - 1].data(), path[r].data(), o).free());
            // On the line from the start to `to`, in order.
            double t = 0.0;
            for (std::size_t i = 0; i < k; ++i) t = std::max(t, (path[r][i] - s.start[i]) / (to[i] - s.start[i]));
            double before = 0.0;
            for (std::size_t i = 0; i < k; ++i) before = std::max(before, (path[r - 1][i] - s.start[i]) / (to[i] - s.start[i]));
            CHECK(t > before);
        }
    }
    CHECK(found);
}

// Issue 22, both cores: a long arm's pieced motions, its goal postures and the re-check's pieces
// run on the threads, and every answer and count is the one thread's.
TEST_CASE("a long arm's direct connection and re-check are bit-identical on one thread and on two") {
    const std::size_t k = 40;
    ThreadPool two(2);
    MotionWorkers threads(&two);
    REQUIRE(threads.size() == 2);
    std::vector<double> to(k, 0.05), swing(k, 0.01);
    to[0] = 1.0;
    swing[0] = 0.5;
    std::size_t pieced = 0, spent = 0, blocked = 0, connected = 0;
    // A free workspace, and a post in the swing's way.
    for (const char* obstacles : {"[]", R"([{"name": "post", "vertices": [[20, 9], [21, 9], [21, 10], [20, 10]]}])"}) {
        Scenario s = arm(k, obstacles);
        s.goal = end_effector(s.robot, swing.data());
        const CollisionChecker checker(s.workspace, s.robot);
        // Pieces within motion budgets that need them, under call budgets that run out part
        // way: the same verdicts, rows and counts.
        for (std::size_t budget : {40, 160, 300, 320, 340, 360, 640, 20480}) {
            for (std::size_t total : {0, 200, 1000, 5000}) {
                MotionTester alone(checker, total, budget),
                    both(checker, total, budget, Clock::time_point::max(), &threads);
                std::vector<std::vector<double>> a, b;
                const bool free_alone = alone.free_in_pieces(s.start, to, 3, a);
                CHECK(both.free_in_pieces(s.start, to, 3, b) == free_alone);
                CHECK(a == b);
                CHECK(alone.checks() == both.checks());
                CHECK(alone.queries() == both.queries());
                CHECK(alone.out_of_budget() == both.out_of_budget());
                pieced += free_alone && !a.empty() ? 1 : 0;
                spent += alone.out_of_budget() ? 1 : 0;
                blocked += !free_alone && !alone.out_of_budget() ? 1 : 0;
            }
        }
        // The connection to the swing's goal (its goal postures made on the threads too).
        const double tolerance = 0.02;
        CHECK(goal_postures_near(checker, s.start, s.goal, tolerance, 4) ==
              goal_postures_near(checker, s.start, s.goal, tolerance, 4, &threads));
        DirectConnector one(checker, DirectOptions{}), many(checker, DirectOptions{}, &threads);
        const std::optional<Path> path = one.connect(s.start, s.goal, tolerance, nullptr);
        CHECK(many.connect(s.start, s.goal, tolerance, nullptr) == path);
        CHECK(one.checks() == many.checks());
        CHECK(one.queries() == many.queries());
        connected += path ? 1 : 0;
        // The re-check: one motion (in four pieces) and several (whole), with and without threads.
        std::vector<Path> paths{Path{s.start, to}, Path{s.start, swing, to, s.start, swing}};
        if (path) paths.push_back(*path);
        for (const Path& p : paths) {
            PlanMetrics m1, m2;
            CHECK(measure_trajectory(checker, p, m1) ==
                  measure_trajectory(checker, p, m2, Clock::time_point::max(), &threads));
            CHECK(m1.invalid_configurations == m2.invalid_configurations);
            CHECK(m1.invalid_motions == m2.invalid_motions);
            CHECK(m1.min_clearance == m2.min_clearance);
            CHECK(m1.total_joint_change == m2.total_joint_change);
            CHECK(m1.link_variation == m2.link_variation);
        }
        if (path) {
            PlanMetrics m;
            measure_trajectory(checker, *path, m, Clock::time_point::max(), &threads);
            CHECK(m.invalid_motions == 0);
            CHECK(m.invalid_configurations == 0);
        }
    }
    CHECK(pieced > 0);
    CHECK(spent > 0);
    CHECK(blocked > 0);
    CHECK(connected > 0);
}

TEST_CASE("the re-check certifies a short path's motions in four pieces, and counts a colliding one") {
    // One straight motion through a post: every piece but the ones clear of it is not free.
    const std::size_t k = 10;
    const Scenario s = arm(k, R"([{"name": "post", "vertices": [[3, 2], [4, 2], [4, 3], [3, 3]]}])");
    const CollisionChecker checker(s.workspace, s.robot);
    std::vector<double> up(k, 0.0);
    up[0] = 1.2;
    ThreadPool two(2);
    MotionWorkers threads(&two);
    for (MotionWorkers* w : {static_cast<MotionWorkers*>(nullptr), &threads}) {
        PlanMetrics m;
        CHECK(measure_trajectory(checker, {s.start, up}, m, Clock::time_point::max(), w) == 0);
        CHECK(m.invalid_configurations == 0);
        CHECK(m.invalid_motions == 1);
        CHECK(m.min_clearance > 0.0);
        PlanMetrics free_m;
        std::vector<double> low(k, 0.0);
        low[0] = 0.2;
        measure_trajectory(checker, {s.start, low}, free_m, Clock::time_point::max(), w);
        CHECK(free_m.invalid_motions == 0);
    }
}

TEST_CASE("the second start: a tree's certified path between the same ends, kept only when it refines shorter") {
    // Two unit links; a box where the straight arm sweeps from +x to +y, so the path folds the
    // elbow round it. The input folds it far more than it needs to.
    const Scenario s = arm(2, R"([{"name": "B", "vertices": [[1.2, 1.2], [1.4, 1.2], [1.4, 1.4], [1.2, 1.4]]}])", "[0, 2]", 3.0);
    const CollisionChecker checker(s.workspace, s.robot);
    const Path detour{{0, 0}, {0, -2.6}, {pi / 2, -2.6}, {pi / 2, 0}};
    REQUIRE(certified(checker, detour));
    REQUIRE_FALSE(certified(checker, Path{detour.front(), detour.back()}));
    RefineOptions on;
    on.reroute_min_obstacles = 1;
    on.reroute_min_excess = 0.0;  // the refined detour is within 3x its ends' distance
    PathRefiner refiner(checker, on);
    const Path tree = refiner.reroute(detour, 100000);
    REQUIRE(tree.size() >= 3);
    CHECK(tree.front() == detour.front());
    CHECK(tree.back() == detour.back());  // no point goal: the end stays
    CHECK(certified(checker, tree));
    CHECK(refiner.stats().reroute_nodes >= tree.size());
    CHECK(refiner.reroute(detour, 100000) != tree);  // the stream goes on: another tree

    RefineOptions off = on;
    off.reroute_max_joints = 0;
    const RefineResult with = refine_path(checker, detour, on);
    const RefineResult without = refine_path(checker, detour, off);
    // The defaults leave it out among fewer than three obstacles, and for a refined path within
    // reroute_min_excess of its ends' distance.
    CHECK_FALSE(refine_path(checker, detour, RefineOptions{}).stats.reroute_found);
    RefineOptions near = on;
    near.reroute_min_excess = 3.0;
    const RefineResult gated = refine_path(checker, detour, near);
    CHECK(gated.stats.after.total_joint_change < 3.0 * total_joint_change(Path{detour.front(), detour.back()}));
    CHECK_FALSE(gated.stats.reroute_found);
    CHECK(with.stats.reroute_found);
    CHECK_FALSE(without.stats.reroute_found);
    CHECK(certified(checker, with.path));
    CHECK(with.path.front() == detour.front());
    CHECK(with.path.back() == detour.back());
    CHECK(with.stats.after.total_joint_change <= without.stats.after.total_joint_change * (1.0 + 1e-12));
    CHECK(refine_path(checker, detour, on).path == with.path);  // deterministic
    // Its options are checked.
    RefineOptions bad = on;
    bad.reroute_step = 0.0;
    CHECK_THROWS_AS(PathRefiner(checker, bad), ScenarioError);
    bad = on;
    bad.reroute_gate = std::nan("");
    CHECK_THROWS_AS(PathRefiner(checker, bad), ScenarioError);
}

TEST_CASE("arms of more joints than reroute_max_joints are refined as without the second start") {
    const Scenario s = example("three_obstacles");
    const CollisionChecker checker(s.workspace, s.robot);
    const Path path = chain_of(s, 1);
    RefineOptions below, off;
    below.reroute_max_joints = s.robot.dof() - 1;
    off.reroute_max_joints = 0;
    const RefineResult r = refine_path(checker, path, below);
    CHECK_FALSE(r.stats.reroute_found);
    CHECK(r.path == refine_path(checker, path, off).path);
}
