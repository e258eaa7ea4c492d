// The whole plan: global planner + GA + re-check, on several scenes; determinism; time limit,
// cancellation, progress; the JSON document.
#include "hgaplan/collision/motion.hpp"
#include "hgaplan/errors.hpp"
#include "hgaplan/genetic/random.hpp"
#include "hgaplan/kinematics/forward.hpp"
#include "hgaplan/planner/planner.hpp"
#include "hgaplan/scenario/scenario.hpp"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <cstdint>
#include <cstring>
#include <set>
#include <string>
#include <thread>

using namespace hgaplan;

namespace {

const char* three_obstacles = R"({"name": "three-obstacles-between", "workspace": {"bounds": [-7, -1, 7, 7]},
 "obstacles": [{"name": "A", "vertices": [[3.2, 5.0], [4.4, 5.0], [4.4, 6.2], [3.2, 6.2]]},
  {"name": "B", "vertices": [[1.8, 3.7], [1.4, 4.3928], [0.6, 4.3928], [0.2, 3.7], [0.6, 3.0072], [1.4, 3.0072]]},
  {"name": "C", "vertices": [[-2.6, 1.0], [-1.4, 0.8], [-1.2, 2.0], [-2.3, 2.3]]}],
 "robot": {"base": [0, 0], "links": [1, 1, 1, 1, 1, 1]},
 "start": [0.3, 0.1, 0.1, 0.1, 0.1, 0.1], "goal": [-2.0, 3.2], "planner": {"seed": 1}})";

const char* two_obstacles = R"({"name": "two-obstacles", "workspace": {"bounds": [-7, -1, 7, 7]},
 "obstacles": [{"name": "big", "vertices": [[-1.0, 4.2], [1.5, 4.2], [1.5, 6.0], [-1.0, 6.0]]},
               {"name": "small", "vertices": [[4.0, 3.2], [4.8, 3.2], [4.8, 4.0], [4.0, 4.0]]}],
 "robot": {"base": [0, 0], "links": [1, 1, 1, 1, 1, 1]},
 "start": [0.2, 0.1, 0.1, 0.1, 0.1, 0.1], "goal": [-4.0, 2.5], "planner": {"seed": 1}})";

const char* three_links = R"({"name": "three-links", "workspace": {"bounds": [-4, -1, 4, 4]},
 "obstacles": [{"name": "P", "vertices": [[-0.5, 2.2], [0.5, 2.2], [0.5, 3.0], [-0.5, 3.0]]},
               {"name": "Q", "vertices": [[2.2, -0.8], [3.0, -0.8], [3.0, -0.2], [2.2, -0.2]]}],
 "robot": {"base": [0, 0], "links": [1.2, 1.0, 0.8]},
 "start": [0.2, 0.3, 0.3], "goal": [-2.0, 1.2], "planner": {"seed": 1}})";

// A wall from side to side: the goal (within reach) is in another free region than the start.
const char* walled_off = R"({"name": "walled-off", "workspace": {"bounds": [-5, -1, 5, 5]},
 "obstacles": [{"name": "wall", "vertices": [[-5, 2.0], [5, 2.0], [5, 2.3], [-5, 2.3]]}],
 "robot": {"base": [0, 0], "links": [0.6, 0.6, 0.6, 0.6, 0.6, 0.6]},
 "start": [0, 0, 0, 0, 0, 0], "goal": [0.0, 3.0]})";

bool same_plan(const Plan& a, const Plan& b) {
    if (a.configurations.rows() != b.configurations.rows() || a.configurations.cols() != b.configurations.cols())
        return false;
    if (std::memcmp(a.configurations.data(), b.configurations.data(),
                    sizeof(double) * static_cast<std::size_t>(a.configurations.size())) != 0)
        return false;
    if (a.per_goal.size() != b.per_goal.size()) return false;
    for (std::size_t i = 0; i < a.per_goal.size(); ++i) {
        if (a.per_goal[i].generations != b.per_goal[i].generations) return false;
        if (a.per_goal[i].evaluations != b.per_goal[i].evaluations) return false;
    }
    return a.success == b.success;
}

}  // namespace

TEST_CASE("plans succeed and every configuration and motion is valid") {
    for (const char* text : {three_obstacles, two_obstacles, three_links}) {
        for (const bool paper_chain : {false, true}) {
            Scenario s = parse_scenario(text);
            CAPTURE(s.name);
            CAPTURE(paper_chain);
            // The defaults (a direct connection first, refinement after) and the chain alone.
            if (paper_chain) {
                s.options.direct = false;
                s.options.refine = false;
            }
            const Plan plan = hgaplan::plan(s);
            CHECK_MESSAGE(plan.success, plan.reason);
            CHECK(plan.reason.empty());
            const std::size_t n = plan.intermediate_goals.size();
            const std::size_t c = plan.connection_rows;
            REQUIRE(static_cast<std::size_t>(plan.chain_configurations.rows()) == n + 1 + c);
            REQUIRE(plan.per_goal.size() == n);
            // Found by the walk of the tip's route or by the chain, either ended by a direct
            // connection or not; "direct" alone from the start.
            const std::string way = plan.method.rfind("walk", 0) == 0 ? "walk" : "chain";
            CHECK(plan.method == (n == 0 ? std::string("direct") : way + (c > 0 ? "+direct" : "")));
            if (paper_chain) {
                CHECK(n > 0);
                CHECK(c == 0);
                CHECK(plan.configurations == plan.chain_configurations);
            }
            CHECK(static_cast<std::size_t>(plan.configurations.cols()) == s.robot.dof());
            for (std::size_t i = 0; i < s.robot.dof(); ++i) CHECK(plan.configurations(0, Eigen::Index(i)) == s.start[i]);
            CHECK(plan.options.genetic.goal_tolerance.has_value());
            CHECK(plan.options.global.ig_spacing.has_value());
            const double tol = *plan.options.genetic.goal_tolerance;
            CHECK(tol == doctest::Approx(0.02 * s.robot.shortest_link()));
            if (c == 0) CHECK((plan.intermediate_goals.back() - s.goal).norm() < 1e-9);
            const CollisionChecker checker(s.workspace, s.robot);
            // The chain's rows on their IGs, ...
            for (std::size_t r = 1; r <= n; ++r) {
                const Eigen::VectorXd q = plan.chain_configurations.row(Eigen::Index(r)).transpose();
                CHECK((end_effector(s.robot, q.data()) - plan.intermediate_goals[r - 1]).norm() <= tol);
                CHECK(plan.per_goal[r - 1].reached);
                CHECK(plan.per_goal[r - 1].valid);
            }
            // ... and both paths valid, on the goal at the end.
            for (const ConfigurationBatch* path : {&plan.chain_configurations, &plan.configurations}) {
                for (Eigen::Index r = 1; r < path->rows(); ++r) {
                    const Eigen::VectorXd q = path->row(r).transpose();
                    const Eigen::VectorXd p = path->row(r - 1).transpose();
                    CHECK_FALSE(checker.collides(q.data()));
                    CHECK(check_motion(checker, p.data(), q.data()).free());
                }
                const Eigen::VectorXd last = path->row(path->rows() - 1).transpose();
                CHECK((end_effector(s.robot, last.data()) - s.goal).norm() <= tol);
            }
            const PlanMetrics& m = plan.metrics;
            CHECK(m.invalid_configurations == 0);
            CHECK(m.invalid_motions == 0);
            CHECK(m.goals_reached == n);
            CHECK(m.min_clearance > 0.0);
            CHECK(m.link_variation.size() == s.robot.dof());
            CHECK(m.max_joint_change <= m.total_joint_change);
            CHECK(m.joint_path_length <= m.total_joint_change);
            CHECK(m.end_effector_path_length > 0.0);
            CHECK(m.total_joint_change <= m.before_refinement.total_joint_change * (1.0 + 1e-12));
            CHECK(plan.timings.total_seconds >= plan.timings.local_seconds);
        }
    }
}

TEST_CASE("plans are bit-identical for 1, 2 and 4 threads; seeds matter") {
    Scenario s = parse_scenario(three_obstacles);
    s.options.genetic.threads = 1;
    const Plan one = Planner(s.options).plan(s);
    for (unsigned threads : {2u, 4u}) {
        s.options.genetic.threads = threads;
        CAPTURE(threads);
        CHECK(same_plan(one, Planner(s.options).plan(s)));
    }
    s.options.genetic.threads = 1;
    CHECK(same_plan(one, Planner(s.options).plan(s)));
    // The hga here reaches every IG with the first tier of its initial population (the kept
    // posture moved onto the IG, no random draw), so its plan is the same for every seed; the
    // conventional GA draws for every IG.
    s.options.genetic.mode = GaMode::conventional;
    s.options.genetic.threads = 1;
    const Plan c1 = Planner(s.options).plan(s);
    s.options.genetic.threads = 4;
    CHECK(same_plan(c1, Planner(s.options).plan(s)));
    s.options.genetic.threads = 1;
    s.options.genetic.seed = 2;
    CHECK_FALSE(same_plan(c1, Planner(s.options).plan(s)));
}

namespace {

// FNV-1a over the bytes of the configurations, start first.
std::uint64_t configurations_hash(const Plan& plan) {
    std::uint64_t h = 14695981039346656037ull;
    const auto* bytes = reinterpret_cast<const unsigned char*>(plan.configurations.data());
    const std::size_t n = sizeof(double) * static_cast<std::size_t>(plan.configurations.size());
    for (std::size_t i = 0; i < n; ++i) h = (h ^ bytes[i]) * 1099511628211ull;
    return h;
}

}  // namespace

// Golden test after Box2D's test_determinism.c: a plan's configurations hashed, one hash for 1, 2
// and 4 threads. The hash is compared across thread counts, not pinned: the libm of Debian 12 and
// 13 need not round every sin and cos alike, and one last bit changes the hash.
TEST_CASE("golden: the configurations' hash is the same for 1, 2 and 4 threads") {
    for (const GaMode mode : {GaMode::hga, GaMode::conventional}) {
        Scenario s = parse_scenario(two_obstacles);
        s.options.genetic.mode = mode;
        s.options.genetic.threads = 1;
        s.options.walk = false;  // the GA's plans: the walk draws nothing
        const Plan one = Planner(s.options).plan(s);
        REQUIRE(one.success);
        const std::uint64_t expected = configurations_hash(one);
        MESSAGE(std::string(to_string(mode)) << ": " << one.configurations.rows() << " configurations, hash " << expected);
        for (unsigned threads : {2u, 4u}) {
            CAPTURE(threads);
            s.options.genetic.threads = threads;
            CHECK(configurations_hash(Planner(s.options).plan(s)) == expected);
        }
        if (mode == GaMode::conventional) {
            // Random draws at every IG: another seed, another plan. (The hga reaches each IG of
            // this scene without a draw, see above.)
            s.options.genetic.threads = 1;
            s.options.genetic.seed = 2;
            CHECK(configurations_hash(Planner(s.options).plan(s)) != expected);
        }
    }
}

TEST_CASE("one planner serves several plans, also from two threads at once") {
    const Scenario a = parse_scenario(three_links);
    const Scenario b = parse_scenario(two_obstacles);
    PlannerOptions o;
    o.genetic.threads = 2;
    Planner planner(o);
    const Plan pa = planner.plan(a), pb = planner.plan(b);
    Plan qa, qb;
    std::thread t1([&] { qa = planner.plan(a); });
    std::thread t2([&] { qb = planner.plan(b); });
    t1.join();
    t2.join();
    CHECK(same_plan(pa, qa));
    CHECK(same_plan(pb, qb));
}

TEST_CASE("no route is a planning failure with a reason") {
    const Scenario s = parse_scenario(walled_off);
    const Plan plan = hgaplan::plan(s);
    CHECK_FALSE(plan.success);
    CHECK(plan.reason.find("no route") != std::string::npos);
    CHECK(plan.status == PlanStatus::no_route);
    CHECK(plan.configurations.rows() == 1);
    CHECK(plan.per_goal.empty());
}

TEST_CASE("time limit, cancellation and progress") {
    Scenario s = parse_scenario(two_obstacles);
    // The tip-only chain: with body guidance every IG is reached by its initial population, and
    // this test cancels after five generations (and without a direct connection, which plans
    // this scene with none).
    s.options.body_guidance = false;
    s.options.direct = false;
    s.options.time_limit = 1e-4;
    const Plan limited = hgaplan::plan(s);
    CHECK_FALSE(limited.success);
    CHECK(limited.reason.find("time limit") != std::string::npos);
    CHECK(limited.status == PlanStatus::time_limit);
    CHECK(std::size_t(limited.configurations.rows()) == limited.per_goal.size() + 1);
    s.options.time_limit.reset();

    std::atomic<bool> cancel{false};
    PlanControl control;
    control.cancel = &cancel;
    std::size_t generations = 0;
    const auto planning_thread = std::this_thread::get_id();
    bool other_thread = false;
    std::vector<Progress::Event> events;
    control.progress = [&](const Progress& p) {
        if (std::this_thread::get_id() != planning_thread) other_thread = true;
        if (events.empty() || events.back() != p.event) events.push_back(p.event);
        if (p.event == Progress::Event::generation && ++generations == 5) cancel = true;
    };
    s.options.genetic.threads = 2;
    Planner planner(s.options);
    CHECK_THROWS_AS(planner.plan(s, control), Cancelled);
    CHECK(generations == 5);
    CHECK_FALSE(other_thread);

    cancel = false;
    events.clear();
    control.progress = [&](const Progress& p) {
        if (std::this_thread::get_id() != planning_thread) other_thread = true;
        if (events.empty() || events.back() != p.event) events.push_back(p.event);
    };
    const Plan plan = planner.plan(s, control);
    CHECK(plan.success);
    CHECK_FALSE(other_thread);
    REQUIRE(events.size() > 3);
    CHECK(events.front() == Progress::Event::global_done);
    CHECK(events[1] == Progress::Event::goal_started);
    CHECK(events.back() == Progress::Event::verified);
    // An exception from the callback leaves plan() as it is.
    control.progress = [](const Progress& p) {
        if (p.event == Progress::Event::goal_finished) throw std::runtime_error("stop here");
    };
    CHECK_THROWS_WITH(planner.plan(s, control), "stop here");
    // The planner is still usable afterwards.
    CHECK(planner.plan(s).success);
}

TEST_CASE("configuration mode plans and still reports the motions re-checked") {
    Scenario s = parse_scenario(three_links);
    s.options.genetic.collision_check = CollisionCheck::configuration;
    const Plan plan = hgaplan::plan(s);
    CHECK(plan.metrics.invalid_configurations == 0);
    CHECK(plan.metrics.goals_reached == plan.intermediate_goals.size());
    if (plan.metrics.invalid_motions > 0) {
        CHECK_FALSE(plan.success);
        CHECK(plan.reason.find("motions") != std::string::npos);
        CHECK(plan.status == PlanStatus::invalid_on_recheck);
    } else {
        CHECK(plan.success);
    }
}

TEST_CASE("bad options and scenarios throw ScenarioError") {
    PlannerOptions o;
    o.genetic.population = 1;
    CHECK_THROWS_WITH_AS(Planner{o}, doctest::Contains("planner.population"), ScenarioError);
    Scenario s = parse_scenario(three_links);
    s.start = {0.0, 0.0};  // wrong size
    CHECK_THROWS_AS(hgaplan::plan(s), ScenarioError);
}

TEST_CASE("the JSON document has exactly the documented top-level keys") {
    const Scenario s = parse_scenario(three_links);
    const Plan plan = hgaplan::plan(s);
    const nlohmann::json doc = nlohmann::json::parse(plan.to_json());
    std::set<std::string> keys;
    for (auto it = doc.begin(); it != doc.end(); ++it) keys.insert(it.key());
    CHECK(keys == std::set<std::string>{"success", "status", "reason", "method", "configurations",
                                        "chain_configurations", "connection_rows", "intermediate_goals", "route",
                                        "free_links", "per_goal", "metrics", "refinement", "timings", "options"});
    CHECK(doc["method"].get<std::string>() == plan.method);
    CHECK(doc["chain_configurations"].size() == std::size_t(plan.chain_configurations.rows()));
    CHECK(doc["metrics"]["before_refinement"]["waypoints"].get<std::size_t>() ==
          std::size_t(plan.chain_configurations.rows()));
    CHECK(doc["refinement"]["ran"].get<bool>() == plan.refinement.ran);
    CHECK(doc["success"].get<bool>() == plan.success);
    CHECK(doc["status"].get<std::string>() == status_name(plan.status));
    CHECK(doc["configurations"].size() == std::size_t(plan.configurations.rows()));
    CHECK(doc["configurations"][0].size() == 3);
    CHECK(doc["configurations"][1][2].get<double>() == plan.configurations(1, 2));  // full precision
    for (const auto& g : doc["per_goal"]) {
        CHECK(g.contains("generations"));
        CHECK(g.contains("evaluations"));
        CHECK(g.contains("best_fitness"));
        CHECK(g.contains("reached"));
    }
    CHECK(doc["options"]["seed"].get<std::uint64_t>() == 1);
    CHECK(doc["options"]["goal_tolerance"].get<double>() == doctest::Approx(0.016));
    CHECK(doc["options"]["mode"].get<std::string>() == "hga");
    CHECK(doc["metrics"]["link_variation"].size() == 3);
    CHECK(nlohmann::json::parse(plan.to_json(-1)) == doc);
}

TEST_CASE("a start at zero clearance fails at once, naming the contact") {
    // The tip of a straight arm lies on the top wall: valid, but no certified motion leaves it.
    Scenario s = parse_scenario(R"({"workspace": {"bounds": [-1, -1, 4, 3]}, "obstacles": [],
        "robot": {"base": [0, 0], "links": [1, 1, 1]}, "start": [1.5707963267948966, 0, 0], "goal": [2, 1]})");
    const Plan plan = hgaplan::plan(s);
    CHECK_FALSE(plan.success);
    CHECK(plan.reason.rfind("start: link 3 touches a wall (zero clearance)", 0) == 0);
    CHECK(plan.status == PlanStatus::invalid_start);
    CHECK(plan.per_goal.empty());
    // The paper's configuration check does not stop there.
    s.options.genetic.collision_check = CollisionCheck::configuration;
    CHECK(hgaplan::plan(s).reason.find("zero clearance") == std::string::npos);
}

namespace hgaplan {
// planner.cpp's diagnosis of a start no certified motion can leave (not in a public header).
std::string stuck_start(const CollisionChecker& checker, const std::vector<double>& start);
}  // namespace hgaplan

namespace {

constexpr double pi = 3.14159265358979323846;

// stuck_start as it was before its pairs' broadphase (issue 22): every constraint of the motion
// start measured, the first within the tolerance named.
std::string stuck_start_reference(const CollisionChecker& checker, const std::vector<double>& start) {
    const std::size_t k = checker.robot().dof();
    const MotionStart ms = prepare_motion_start(checker, start.data());
    const double tol = checker.tolerance();
    std::vector<double> xy(2 * (k + 1));
    forward_into(checker.robot(), start.data(), xy.data());
    for (std::size_t j = 0; j < k; ++j)
        if (ms.distance[j] <= tol) return "link " + std::to_string(j + 1) + (checker.link_wall_distance(xy.data(), j) <= tol ? " wall" : " obstacle");
    std::size_t index = k;
    for (std::size_t a = 0; a < k; ++a)
        for (std::size_t c = a + 2; c < k; ++c, ++index)
            if (ms.distance[index] <= tol) return "links " + std::to_string(a + 1) + " and " + std::to_string(c + 1);
    return {};
}

// The same contact named, in the reference's short form.
std::string short_form(const std::string& reason) {
    if (reason.empty()) return reason;
    const std::size_t open = reason.find(" (zero clearance)");
    std::string what = reason.substr(7, open - 7);  // after "start: "
    if (what.rfind("links ", 0) == 0) return what.substr(0, what.size() - 6);  // " touch"
    const bool wall = what.find("touches a wall") != std::string::npos;
    return what.substr(0, what.find(" touches")) + (wall ? " wall" : " obstacle");
}

}  // namespace

TEST_CASE("a stuck start names the contact the full measurement of the start names") {
    // Arms of segments and of bars, crumpled at random in a box with a post: links that cross,
    // touch (folded back onto a joint exactly) or stay clear, against the reference.
    Rng rng(7);
    std::size_t touching = 0, clear = 0;
    for (double width : {0.0, 0.05}) {
        for (std::size_t k : {3, 12, 40}) {
            std::string links = "[";
            for (std::size_t i = 0; i < k; ++i) links += std::string(i ? ", " : "") + "0.5";
            std::string zeros = "[";
            for (std::size_t i = 0; i < k; ++i) zeros += std::string(i ? ", " : "") + "0";
            const Scenario s = parse_scenario(R"({"workspace": {"bounds": [-30, -30, 30, 30]}, "obstacles": [
                {"name": "post", "vertices": [[2, 2], [3, 2], [3, 3], [2, 3]]}],
                "robot": {"base": [0, 0], "links": )" + links + "], \"width\": " + std::to_string(width) +
                                              R"(}, "start": )" + zeros + R"(], "goal": [1, 1]})");
            const CollisionChecker checker(s.workspace, s.robot);
            for (int trial = 0; trial < 60; ++trial) {
                std::vector<double> q(k);
                const double spread = trial % 3 == 0 ? 0.3 : 2.5;
                for (double& x : q) x = rng.uniform(-spread, spread);
                if (trial % 5 == 1 && k >= 4) {
                    // A square folded back onto its first joint: links 1 and 4 meet at the base.
                    q[0] = 0.0;
                    q[1] = q[2] = q[3] = pi / 2;
                }
                const std::string reference = stuck_start_reference(checker, q);
                CHECK(short_form(stuck_start(checker, q)) == reference);
                (reference.empty() ? clear : touching) += 1;
            }
        }
    }
    CHECK(touching > 10);
    CHECK(clear > 10);
}

TEST_CASE("a prepared problem is validated once, shares its checker and plans as the scenario does") {
    const Scenario s = parse_scenario(three_obstacles);
    const Problem problem(s);
    PlannerOptions other = s.options;
    other.genetic.seed = 9;
    const Problem again = problem.with_options(other);
    CHECK(again.shared_checker() == problem.shared_checker());
    CHECK(again.scenario().options.genetic.seed == 9);
    other.genetic.population = 1;
    CHECK_THROWS_WITH_AS(problem.with_options(other), doctest::Contains("planner.population"), ScenarioError);
    Planner planner(s.options);
    CHECK(same_plan(planner.plan(problem), planner.plan(s)));
    Scenario bad = s;
    bad.start = {0.0, 0.0};
    CHECK_THROWS_WITH_AS(Problem{bad}, doctest::Contains("start"), ScenarioError);
    CHECK_THROWS_WITH_AS(parse_problem("{}"), doctest::Contains("missing required key"), ScenarioError);
}
