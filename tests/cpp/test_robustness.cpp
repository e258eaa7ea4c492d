// Robustness of the input path and of degenerate geometry, in C++ so that the sanitizer build
// (HGAPLAN_SANITIZE, ASan + UBSan) runs it too: hostile documents (byte flips, truncations, deep
// nesting, huge numbers, broken UTF-8, enormous arrays) give a ScenarioError or a valid scenario,
// never another exception or undefined behaviour; valid and degenerate scenes decompose and plan
// (tiny budgets) or fail cleanly. tests/python/test_fuzz.py and test_degenerate.py go further.
#include "hgaplan/errors.hpp"
#include "hgaplan/global/global_planner.hpp"
#include "hgaplan/planner/planner.hpp"
#include "hgaplan/scenario/scenario.hpp"

#include <doctest/doctest.h>

#include <cstdint>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>
#include <string>

using namespace hgaplan;

namespace {

std::string read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    REQUIRE(in);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

const std::string& example() {
    static const std::string text = read_file(std::string(HGAPLAN_EXAMPLES_DIR) + "/three_obstacles.json");
    return text;
}

// A fixed document for the edits below (the examples may be reformatted).
const std::string base_doc = R"({"name": "three_obstacles", "workspace": {"bounds": [-7.0, -1.0, 7.0, 7.0]},
 "obstacles": [{"name": "A", "vertices": [[3.2, 5.0], [4.4, 5.0], [4.4, 6.2], [3.2, 6.2]]},
  {"name": "C", "vertices": [[-2.6, 1.0], [-1.4, 0.8], [-1.2, 2.0], [-2.3, 2.3]]}],
 "robot": {"base": [0, 0], "links": [1, 1, 1, 1, 1, 1]},
 "start": [0.3, 0.1, 0.1, 0.1, 0.1, 0.1], "goal": [-3.5, 4.0], "planner": {"seed": 1, "population": 100}})";

/// Parses `text`: the scenario, or nullopt after a ScenarioError with a message. Any other
/// exception fails the test (doctest reports it).
std::optional<Scenario> parse_cleanly(const std::string& text) {
    try {
        return parse_scenario(text);
    } catch (const ScenarioError& e) {
        CHECK(std::string(e.what()).size() > 0);
        return std::nullopt;
    }
}

/// Decomposes and plans a valid scenario with a tiny budget: success, or a failure with a reason.
void plan_cleanly(const Scenario& s) {
    const Decomposition d = decompose(s.workspace);
    CHECK(d.edges.size() == d.free_links.size());
    PlannerOptions o = s.options;
    o.genetic.population = 8;
    o.genetic.max_generations = 5;
    o.genetic.threads = 1;
    o.time_limit = 10.0;
    if (o.global.ig_spacing && *o.global.ig_spacing < 1e-3) o.global.ig_spacing.reset();
    Planner planner(o);
    const Plan p = planner.plan(s);
    CHECK((p.success || !p.reason.empty()));
    CHECK(p.configurations.rows() >= 1);
}

std::string replace_first(std::string text, const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    return text.replace(at, from.size(), to);
}

std::string rect(double x0, double y0, double x1, double y1) {
    std::ostringstream s;
    s << "{\"vertices\": [[" << x0 << ", " << y0 << "], [" << x1 << ", " << y0 << "], [" << x1 << ", " << y1 << "], ["
      << x0 << ", " << y1 << "]]}";
    return s.str();
}

/// A scenario in [0, 10] x [0, 6]: an arm of links 1, 1, 0.9 at `base`, pointing up by default.
std::string scene(const std::string& obstacles, const std::string& goal, const std::string& base = "[5, 3]",
                  const std::string& start = "[1.5707963267948966, 0, 0]", const std::string& links = "[1, 1, 0.9]") {
    return R"({"workspace": {"bounds": [0, 0, 10, 6]}, "obstacles": [)" + obstacles + R"(], "robot": {"base": )" + base +
           R"(, "links": )" + links + R"(}, "start": )" + start + R"(, "goal": )" + goal + "}";
}

}  // namespace

TEST_CASE("every proper prefix of an example is a ScenarioError") {
    const std::string& text = example();
    const std::size_t end = text.find_last_not_of(" \n\r\t") + 1;
    for (std::size_t cut = 0; cut < end; ++cut) CHECK_FALSE(parse_cleanly(text.substr(0, cut)).has_value());
    REQUIRE(parse_cleanly(text).has_value());
}

TEST_CASE("byte flips of an example parse or fail cleanly, and what parses also plans") {
    std::mt19937_64 rng(20261215);
    const std::string& text = example();
    std::size_t valid = 0, planned = 0;
    for (int round = 0; round < 1500; ++round) {
        std::string t = text;
        const int flips = 1 + static_cast<int>(rng() % 4);
        for (int f = 0; f < flips; ++f) t[rng() % t.size()] = static_cast<char>(rng() % 256);
        if (const auto s = parse_cleanly(t)) {
            ++valid;
            if (valid % 10 == 1) {  // a sample: planning is the slow part
                plan_cleanly(*s);
                ++planned;
            }
        }
    }
    MESSAGE(valid << " of 1500 flipped documents were still valid, " << planned << " of them planned");
    // The "also plans" half must have run: with no valid flip it would pass having planned nothing.
    CHECK(planned >= 1);
}

TEST_CASE("hostile documents are ScenarioErrors") {
    const std::string& text = base_doc;
    REQUIRE(parse_cleanly(text).has_value());
    const std::string name = "\"three_obstacles\"";
    for (const std::string& bad : {std::string("\xff"), std::string("\xc3\x28"), std::string("\xed\xa0\x80"),
                                   std::string("\xc0\xaf"), std::string("\xf4\x90\x80\x80"), std::string("\x80")}) {
        CAPTURE(bad);
        CHECK_FALSE(parse_cleanly(replace_first(text, name, "\"x" + bad + "\"")).has_value());
    }
    for (const char* literal : {"NaN", "-Infinity", "1e999", "-1e999", "0x10", "01", "+1", ".5", "1e"}) {
        CAPTURE(literal);
        CHECK_FALSE(parse_cleanly(replace_first(text, "-7.0", literal)).has_value());
    }
    for (const std::size_t depth : {33u, 1000u, 200000u}) {
        CAPTURE(depth);
        CHECK_FALSE(parse_cleanly(replace_first(text, name, std::string(depth, '[') + std::string(depth, ']'))).has_value());
    }
    std::string links = "[";
    for (int i = 0; i < 100000; ++i) links += "0.001,";
    links.back() = ']';
    CHECK_FALSE(parse_cleanly(replace_first(text, "[1, 1, 1, 1, 1, 1]", links)).has_value());
    CHECK_FALSE(parse_cleanly(std::string(65u << 20, ' ') + text).has_value());
    CHECK_FALSE(parse_cleanly("").has_value());
    CHECK_FALSE(parse_cleanly(std::string("\0{}", 3)).has_value());
}

TEST_CASE("whole numbers at the edge of uint64 are refused or kept exactly") {
    const std::string& text = base_doc;
    for (const char* seed : {"18446744073709551616", "1.8446744073709552e19", "1e20", "-1", "1.5", "-0.5"}) {
        CAPTURE(seed);
        CHECK_THROWS_AS(parse_scenario(replace_first(text, "\"seed\": 1", std::string("\"seed\": ") + seed)), ScenarioError);
    }
    CHECK(parse_scenario(replace_first(text, "\"seed\": 1", "\"seed\": 18446744073709551615")).options.genetic.seed ==
          UINT64_MAX);
    CHECK(parse_scenario(replace_first(text, "\"seed\": 1", "\"seed\": 9.2e18")).options.genetic.seed == 9200000000000000000u);
    CHECK_THROWS_WITH_AS(parse_scenario(replace_first(text, "\"population\": 100", "\"population\": 1e40")),
                         doctest::Contains("planner.population: must be at most 100000"), ScenarioError);
}

TEST_CASE("degenerate geometry decomposes and plans or fails cleanly") {
    const std::string touching = rect(0, 0, 2, 2) + ", " + rect(8, 4, 10, 6) + ", " + rect(1, 1, 2, 2) + ", " +
                                 rect(2, 1, 3, 2) + ", " + rect(3, 2, 4, 3);
    const std::string overlapping = rect(1, 1, 3, 3) + ", " + rect(2, 2, 4, 4) + ", " + rect(1.5, 1.5, 2.5, 2.5) +
                                    ", " + rect(7, 1, 9, 2) + ", " + rect(7, 1, 9, 2);
    const std::string collinear = R"({"vertices": [[1, 1], [1.5, 1], [2, 1], [2, 1], [2, 1.5], [2, 2], [1, 2], [1, 2]]},
        {"vertices": [[9, 1], [9, 3], [8, 3], [7, 3], [7, 1], [8, 1]]})";  // the second clockwise
    const std::string slivers = R"({"vertices": [[1, 1], [4, 1], [4, 1.001]]}, )" + rect(6, 1, 9, 1.0001);
    const struct {
        const char* name;
        std::string doc;
    } scenes[] = {
        {"touching walls and each other", scene(touching, "[7, 5]")},
        {"overlapping, nested and identical", scene(overlapping, "[3, 5]")},
        {"collinear, repeated, clockwise", scene(collinear, "[7.5, 4]")},
        {"slivers", scene(slivers, "[3, 1.5]")},
        {"a slot from wall to wall", scene(rect(0, 4.5, 3.5, 5) + ", " + rect(6.5, 4.5, 10, 5), "[5, 5.8]")},
        {"reach equal to the goal distance", scene(rect(8, 0, 10, 1), "[5, 5]", "[2, 1]", "[0.2, 0.3]", "[2, 3]")},
        {"base on a wall", scene(rect(1, 3, 2, 4), "[6, 2]", "[5, 0]")},
        {"base in a corner", scene(rect(3, 3, 4, 4), "[0.5, 2.5]", "[0, 0]", "[0.785, 0, 0]")},
        {"goal on a wall", scene(rect(1, 1, 2, 2), "[5, 6]", "[5, 3.5]", "[0, 0, 0]")},
        {"closed pocket around the goal",
         scene(rect(6, 1, 9, 2) + ", " + rect(8, 2, 9, 5) + ", " + rect(6, 4, 8, 5) + ", " + rect(6, 2, 7, 4),
               "[7.5, 3]")},
    };
    for (const auto& sc : scenes) {
        CAPTURE(sc.name);
        const auto s = parse_cleanly(sc.doc);
        REQUIRE(s.has_value());
        plan_cleanly(*s);
    }
    CHECK_THROWS_WITH_AS(parse_scenario(scene(rect(4, 5, 6, 6), "[5, 5]")),
                         doctest::Contains("goal: [5, 5] is inside or on the boundary of obstacles[0]"), ScenarioError);
    CHECK_THROWS_WITH_AS(parse_scenario(scene("", "[5, 5.0000001]", "[2, 1]", "[0.2, 0.3]", "[2, 3]")),
                         doctest::Contains("goal: "), ScenarioError);
}
