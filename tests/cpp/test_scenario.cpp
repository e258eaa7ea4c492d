// Scenario format v1: parsing, validation and the messages that name the bad field.
#include "hgaplan/errors.hpp"
#include "hgaplan/scenario/scenario.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <string>

using namespace hgaplan;

namespace {

std::string good() {
    return R"({
  "name": "t",
  "workspace": {"bounds": [-7.0, -1.0, 7.0, 7.0]},
  "obstacles": [{"name": "A", "vertices": [[2, 3], [3, 3], [3, 4], [2, 4]]}],
  "robot": {"base": [0.0, 0.0], "links": [1, 1, 1], "joint_limits": [[-3.1416, 3.1416]]},
  "start": [0.1, 0.1, 0.1],
  "goal": [-1.5, 1.5],
  "planner": {"seed": 7, "population": 50}
})";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    REQUIRE_MESSAGE(at != std::string::npos, from);
    return text.replace(at, from.size(), to);
}

/// The message of the ScenarioError that parsing `text` throws ("" if none).
std::string error_of(const std::string& text) {
    try {
        parse_scenario(text);
    } catch (const ScenarioError& e) {
        return e.what();
    }
    return "";
}

void check_error(const std::string& text, const std::string& expected) {
    const std::string message = error_of(text);
    CAPTURE(message);
    CHECK(message.find(expected) != std::string::npos);
}

}  // namespace

TEST_CASE("a good scenario parses with its fields and options") {
    const Scenario s = parse_scenario(good());
    CHECK(s.name == "t");
    CHECK(s.robot.dof() == 3);
    CHECK(s.robot.limits.size() == 3);
    CHECK(s.robot.limits[2].hi == doctest::Approx(3.1416));
    CHECK(s.workspace.obstacles.at(0).name == "A");
    CHECK(s.options.genetic.seed == 7);
    CHECK(s.options.genetic.population == 50);
    CHECK(s.robot.self_collision);
}

TEST_CASE("the scenario round-trips through its JSON form") {
    const Scenario s = parse_scenario(good());
    const Scenario t = parse_scenario(scenario_to_json(s));
    CHECK(t.workspace.obstacles.at(0).vertices == s.workspace.obstacles.at(0).vertices);
    CHECK(t.start == s.start);
    CHECK(t.options.genetic.population == s.options.genetic.population);
}

TEST_CASE("malformed JSON reports line and column") {
    check_error(replaced(good(), "\"goal\": [-1.5, 1.5],", "\"goal\": [-1.5, 1.5]"), "malformed JSON at line 8");
}

TEST_CASE("missing, unknown and mistyped fields are named") {
    check_error(replaced(good(), "\"goal\": [-1.5, 1.5],", ""), "goal: missing required key");
    check_error(replaced(good(), "\"name\": \"t\",", "\"nmae\": \"t\","), "nmae: unknown key");
    check_error(replaced(good(), "\"population\": 50", "\"populaton\": 50"), "planner.populaton: unknown key");
    check_error(replaced(good(), "\"links\": [1, 1, 1]", "\"links\": \"three\""), "robot.links: expected an array");
    check_error(replaced(good(), "\"seed\": 7", "\"seed\": -7"), "planner.seed: must not be negative");
}

TEST_CASE("huge numbers and degenerate bounds are rejected") {
    check_error(replaced(good(), "[-7.0, -1.0, 7.0, 7.0]", "[-7.0, -1.0, 7.0, 1e400]"), "number overflow parsing '1e400'");
    check_error(replaced(good(), "[-7.0, -1.0, 7.0, 7.0]", "[-7.0, -1.0, 7.0, 1e12]"), "workspace.bounds[3]: magnitude 1e+12 is too large");
    check_error(replaced(good(), "[-7.0, -1.0, 7.0, 7.0]", "[-7.0, 7.0, 7.0, 7.0]"), "ymax (7) must be greater than ymin");
}

TEST_CASE("bad polygons say what is wrong and which obstacle") {
    check_error(replaced(good(), "[[2, 3], [3, 3], [3, 4], [2, 4]]", "[[2, 3], [3, 3], [2, 3]]"), "obstacles[0] (\"A\"): needs at least 3");
    check_error(replaced(good(), "[[2, 3], [3, 3], [3, 4], [2, 4]]", "[[2, 3], [3, 3], [4, 3]]"), "needs at least 3 distinct, non-collinear");
    check_error(replaced(good(), "[[2, 3], [3, 3], [3, 4], [2, 4]]", "[[2, 3], [3, 4], [3, 3], [2, 4]]"), "is self-intersecting: the edge vertices[0]-[1]");
    check_error(replaced(good(), "[[2, 3], [3, 3], [3, 4], [2, 4]]", "[[2, 3], [8, 3], [3, 4]]"), "vertices[1]: vertex [8, 3] is outside");
}

TEST_CASE("robot, start and goal checks") {
    check_error(replaced(good(), "\"links\": [1, 1, 1]", "\"links\": [1, 0, 1]"), "robot.links[1]: the length of link 2 must be > 0");
    check_error(replaced(good(), "[[-3.1416, 3.1416]]", "[[1, -1]]"), "robot.joint_limits[0]: joint 1's lo (1) is greater than its hi (-1)");
    check_error(replaced(good(), "[[-3.1416, 3.1416]]", "[[-1, 1], [-1, 1]]"), "robot.joint_limits: has 2 entries");
    check_error(replaced(good(), "\"start\": [0.1, 0.1, 0.1]", "\"start\": [0.1, 0.1]"), "start: has 2 joint angles");
    check_error(replaced(good(), "\"start\": [0.1, 0.1, 0.1]", "\"start\": [0.1, 4.0, 0.1]"), "start[1]: joint 2's angle 4 is outside its limits robot.joint_limits[1]");
    check_error(replaced(good(), "\"base\": [0.0, 0.0]", "\"base\": [2.5, 3.5]"), "robot.base: [2.5, 3.5] is inside obstacles[0] (\"A\")");
    check_error(replaced(good(), "\"base\": [0.0, 0.0]", "\"base\": [0.0, -2.0]"), "robot.base: [0, -2] is outside");
    check_error(replaced(good(), "\"goal\": [-1.5, 1.5]", "\"goal\": [2.5, 3.5]"), "goal: [2.5, 3.5] is inside or on the boundary of obstacles[0]");
    check_error(replaced(good(), "\"goal\": [-1.5, 1.5]", "\"goal\": [-3.5, 1.5]"), "goal: [-3.5, 1.5] is beyond reach");
    check_error(replaced(good(), "\"start\": [0.1, 0.1, 0.1]", "\"start\": [-1.5, 0.0, 0.0]"), "start: the start configuration is in collision: link 2 leaves the workspace bounds");
    check_error(replaced(replaced(good(), "\"links\": [1, 1, 1]", "\"links\": [1, 1, 4]"), "\"start\": [0.1, 0.1, 0.1]", "\"start\": [0.1, 0.1, 1.1]"), "start: the start configuration is in collision: link 3 hits obstacles[0] (\"A\")");
}

TEST_CASE("joint velocity and acceleration limits: optional, one value or one per joint, written back") {
    const Scenario none = parse_scenario(good());
    CHECK(none.robot.max_velocity.empty());
    CHECK(none.robot.max_acceleration.empty());
    CHECK(scenario_to_json(none).find("max_velocity") == std::string::npos);

    const std::string robot = "\"joint_limits\": [[-3.1416, 3.1416]]";
    const Scenario one = parse_scenario(replaced(good(), robot, robot + ", \"max_velocity\": 1.5, \"max_acceleration\": [4]"));
    CHECK(one.robot.max_velocity == std::vector<double>{1.5, 1.5, 1.5});
    CHECK(one.robot.max_acceleration == std::vector<double>{4, 4, 4});
    const Scenario each =
        parse_scenario(replaced(good(), robot, robot + ", \"max_velocity\": [1, 2, 3], \"max_acceleration\": [0.5, 0.25, 8]"));
    CHECK(each.robot.max_velocity == std::vector<double>{1, 2, 3});
    const Scenario back = parse_scenario(scenario_to_json(each));
    CHECK(back.robot.max_velocity == each.robot.max_velocity);
    CHECK(back.robot.max_acceleration == each.robot.max_acceleration);
}

TEST_CASE("bad joint velocity and acceleration limits are refused naming the field and the joint") {
    const std::string robot = "\"joint_limits\": [[-3.1416, 3.1416]]";
    const auto with = [&](const std::string& extra) { return replaced(good(), robot, robot + ", " + extra); };
    check_error(with("\"max_velocity\": [1, 1, 0]"), "robot.max_velocity[2]: joint 3's velocity limit must be a finite number > 0, got 0");
    check_error(with("\"max_velocity\": [1, -2, 1]"), "robot.max_velocity[1]: joint 2's velocity limit must be a finite number > 0, got -2");
    check_error(with("\"max_acceleration\": [1, 1, 1, 1]"), "robot.max_acceleration: expected 1 or 3 values, got 4");
    check_error(with("\"max_acceleration\": []"), "robot.max_acceleration: expected 1 or 3 values, got 0");
    check_error(with("\"max_acceleration\": 0"), "robot.max_acceleration: the acceleration limit of every joint must be a finite number > 0, got 0");
    check_error(with("\"max_velocity\": [0]"), "robot.max_velocity[0]: joint 1's velocity limit must be a finite number > 0, got 0");
    check_error(with("\"max_velocity\": [1, \"fast\", 1]"), "robot.max_velocity[1]: expected a number, got a string");
    check_error(with("\"max_velocity\": \"fast\""), "robot.max_velocity: expected a number or an array of numbers");
    check_error(with("\"max_velocity\": [1, 1e400, 1]"), "number overflow");
    check_error(with("\"max_velocity\": [1, 2e9, 1]"), "robot.max_velocity[1]: magnitude 2e+09 is too large");

    // A Scenario built in C++ is validated too, by index, including NaN and infinity.
    Scenario s = parse_scenario(good());
    s.robot.max_velocity = {1.0, std::nan(""), 1.0};
    CHECK_THROWS_WITH_AS(validate_scenario(s), doctest::Contains("robot.max_velocity[1]: joint 2's velocity limit must be a finite number > 0, got nan"),
                         ScenarioError);
    s.robot.max_velocity = {1.0, 1.0, std::numeric_limits<double>::infinity()};
    CHECK_THROWS_WITH_AS(validate_scenario(s), doctest::Contains("robot.max_velocity[2]: joint 3's velocity limit must be a finite number > 0, got inf"),
                         ScenarioError);
    s.robot.max_velocity = {1.0, 1.0};
    CHECK_THROWS_WITH_AS(validate_scenario(s), doctest::Contains("robot.max_velocity: expected 1 or 3 values, got 2"), ScenarioError);
}

TEST_CASE("planner options are range-checked by name") {
    PlannerOptions o;
    CHECK_THROWS_WITH_AS(apply_planner_options(o, R"({"population": 1})"), doctest::Contains("planner.population"), ScenarioError);
    CHECK_THROWS_WITH_AS(apply_planner_options(o, R"({"mode": "fast"})"), doctest::Contains("planner.mode"), ScenarioError);
    apply_planner_options(o, R"({"mode": "conventional", "goal_tolerance": 0.01})");
    CHECK(o.genetic.mode == GaMode::conventional);
    CHECK(o.genetic.goal_tolerance.value() == doctest::Approx(0.01));
}

TEST_CASE("deep nesting is refused without exhausting the stack") {
    std::string deep = "{\"name\": " + std::string(100000, '[') + std::string(100000, ']') + "}";
    check_error(deep, "nesting deeper than");
}
