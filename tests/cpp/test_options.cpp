// The option table: one record per option drives validation and JSON; its messages are the
// ones each option had when its limits were written out by hand.
#include "hgaplan/errors.hpp"
#include "hgaplan/options/options.hpp"
#include "hgaplan/scenario/scenario.hpp"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <set>
#include <string>

using namespace hgaplan;

namespace {

std::string problem(const std::string& json_object) {
    PlannerOptions o;
    try {
        apply_planner_options(o, json_object);
    } catch (const ScenarioError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("every option has one record, a flag and a default that reads back") {
    std::set<std::string> names;
    for (const OptionRecord& r : option_table()) {
        CAPTURE(r.name);
        CHECK(names.insert(r.name).second);
        CHECK(find_option(r.name) == &r);
        CHECK(r.flag().rfind("--", 0) == 0);
        CHECK(r.flag().find('_') == std::string::npos);
        CHECK(std::string(r.summary).size() > 0);
        CHECK(std::string(r.description).size() > 0);
        CHECK(r.check(r.get(PlannerOptions{})).empty());
    }
    CHECK(find_option("populaton") == nullptr);
    // The JSON of the options has exactly the table's keys, and reads back to the same JSON.
    const nlohmann::json j = nlohmann::json::parse(planner_options_to_json(PlannerOptions{}));
    CHECK(j.size() == names.size());
    for (const std::string& n : names) CHECK(j.contains(n));
    PlannerOptions o;
    apply_planner_options(o, R"({"population": 50, "route": "optimized", "time_limit": 2.5, "seed_from_start": false,
                                 "goal_tolerance": null, "seed": 18446744073709551615})");
    CHECK(o.genetic.population == 50);
    CHECK(o.global.route == RouteKind::optimised);
    CHECK(o.time_limit == 2.5);
    CHECK_FALSE(o.genetic.seed_from_start);
    CHECK_FALSE(o.genetic.goal_tolerance.has_value());
    CHECK(o.genetic.seed == UINT64_MAX);
    PlannerOptions back;
    apply_planner_options(back, planner_options_to_json(o));
    CHECK(planner_options_to_json(back) == planner_options_to_json(o));
}

TEST_CASE("the table's limits give the messages the hand-written checks gave") {
    CHECK(problem(R"({"population": 1})") == "planner.population: must be in [2, 100000], got 1");
    CHECK(problem(R"({"population": 100001})") == "planner.population: must be at most 100000, got 100001");
    CHECK(problem(R"({"max_generations": 0})") == "planner.max_generations: must be in [1, 100000000], got 0");
    CHECK(problem(R"({"threads": 2000})") == "planner.threads: must be at most 1024, got 2000");
    CHECK(problem(R"({"backtracks": -1})") == "planner.backtracks: must not be negative, got -1");
    CHECK(problem(R"({"crossover_rate": 1.5})") == "planner.crossover_rate: must be in [0, 1], got 1.5");
    CHECK(problem(R"({"mutation_step": 0})") == "planner.mutation_step: must be a finite number > 0, got 0");
    CHECK(problem(R"({"punishment": 0.5})") == "planner.punishment: must be a finite number >= 1, got 0.5");
    CHECK(problem(R"({"smoothness_weight": -1})") == "planner.smoothness_weight: must be a finite number >= 0, got -1");
    CHECK(problem(R"({"time_limit": 0})") == "planner.time_limit: must be a finite number > 0, got 0");
    CHECK(problem(R"({"mode": "fast"})") == "planner.mode: expected \"hga\" or \"conventional\", got \"fast\"");
    CHECK(problem(R"({"route": 3})") == "planner.route: expected a string, got a number");
    CHECK(problem(R"({"body_guidance": 1})") == "planner.body_guidance: expected true or false, got a number");
    CHECK(problem(R"({"populaton": 3})").rfind("planner.populaton: unknown key (expected one of: approach_rate, ", 0) == 0);
    // Set in code: the same limits through validate().
    PlannerOptions o;
    o.genetic.threads = 2000;
    CHECK_THROWS_WITH_AS(o.validate(), "planner.threads: must be in [0, 1024] (0 = all cores), got 2000", ScenarioError);
    o = {};
    o.backtracks = 100001;
    CHECK_THROWS_WITH_AS(o.validate(), "planner.backtracks: must be in [0, 100000], got 100001", ScenarioError);
    o = {};
    o.genetic.mode = static_cast<GaMode>(7);
    CHECK_THROWS_WITH_AS(o.validate(), "planner.mode: must be \"hga\" or \"conventional\"", ScenarioError);
    o = {};
    o.global.ig_spacing = std::nan("");
    CHECK_THROWS_WITH_AS(o.global.validate(), "planner.ig_spacing: must be a finite number > 0, got nan", ScenarioError);
    CHECK_NOTHROW(o.genetic.validate());  // a stage checks its own options only
}

TEST_CASE("the README's options table lists every option with its default") {
    const std::string md = options_markdown();
    CHECK(md.rfind("| option | default | range | meaning |\n", 0) == 0);
    for (const OptionRecord& r : option_table()) CHECK(md.find(std::string("| `") + r.name + "` |") != std::string::npos);
    CHECK(md.find("| `population` | 100 | 2 .. 100000 |") != std::string::npos);
    CHECK(md.find("| `mode` | `\"hga\"` | `\"hga\"`, `\"conventional\"` |") != std::string::npos);
    CHECK(md.find("| `goal_tolerance` | 2% of the shortest link | > 0 |") != std::string::npos);
    CHECK(md.find("| `seed_from_start` | `true` | true, false |") != std::string::npos);
}
