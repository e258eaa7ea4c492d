// The body-aware global stage (hgaplan/global/backbone.hpp): when the base joint's cut is
// searched and when its searches are skipped (issue 23). The references are independent of the
// code under test: the cut's ray crossed or not (a segment test here), the decompositions counted
// by the cache, and the guide made with base_cut off.
#include "hgaplan/global/backbone.hpp"
#include "hgaplan/global/decomposition_cache.hpp"
#include "hgaplan/planner/global_stage.hpp"
#include "hgaplan/scenario/scenario.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

using namespace hgaplan;

namespace {

constexpr double kPi = 3.14159265358979323846;

double orient(const Vec2& o, const Vec2& a, const Vec2& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Whether the polyline meets the segment a..b (touching counts).
bool polyline_meets(const std::vector<Vec2>& points, const Vec2& a, const Vec2& b) {
    for (std::size_t i = 1; i < points.size(); ++i) {
        const Vec2 &p = points[i - 1], &q = points[i];
        const double d1 = orient(a, b, p), d2 = orient(a, b, q), d3 = orient(p, q, a), d4 = orient(p, q, b);
        if (((d1 <= 0 && d2 >= 0) || (d1 >= 0 && d2 <= 0)) && ((d3 <= 0 && d4 >= 0) || (d3 >= 0 && d4 <= 0))) return true;
    }
    return false;
}

// The cut's middle line as guide_body lays it: from 0.35 of the first link out of the base, in
// direction `angle`, far past the walls.
std::pair<Vec2, Vec2> cut_ray(const Scenario& s, double angle) {
    const Vec2 u(std::cos(angle), std::sin(angle));
    return {s.robot.base + 0.35 * s.robot.links.front() * u, s.robot.base + 100.0 * u};
}

// The global stage as the planner makes it, its decompositions counted.
struct Staged {
    GlobalStage stage;
    std::size_t decompositions = 0;
};
Staged staged(const Scenario& s, bool base_cut = true) {
    PlannerOptions o = s.options;
    o.base_cut = base_cut;
    DecompositionCache cache;
    Staged out;
    out.stage = plan_tip_stage(s, o, &cache);
    add_body_guide(out.stage, s, o, &cache);
    out.decompositions = cache.made();
    return out;
}

// Six links of 0.6 from (0, 0) in [-5, 5]^2, the base joint in `base_limit`.
Scenario arm_scene(const std::string& obstacles, const std::string& start, const std::string& goal,
                   const std::string& base_limit = "[-3.14159265358979, 3.14159265358979]") {
    return parse_scenario(R"({"name": "cut", "workspace": {"bounds": [-5, -5, 5, 5]}, "obstacles": [)" + obstacles +
                          R"(], "robot": {"links": [0.6, 0.6, 0.6, 0.6, 0.6, 0.6], "joint_limits": [)" + base_limit +
                          R"(, [-3.14, 3.14], [-3.14, 3.14], [-3.14, 3.14], [-3.14, 3.14], [-3.14, 3.14]]},
        "start": )" + start + R"(, "goal": )" + goal + "}");
}

void check_same_guide(const GlobalStage& a, const GlobalStage& b) {
    CHECK(a.path.route.points == b.path.route.points);
    CHECK(a.path.route.links == b.path.route.links);
    CHECK(a.path.intermediate_goals == b.path.intermediate_goals);
    CHECK(a.guide.backbones == b.guide.backbones);
    CHECK(a.guide.needed_reach == b.guide.needed_reach);
    CHECK(a.guide.goal_class == b.guide.goal_class);
}

}  // namespace

TEST_CASE("a route found without the base joint's cut that keeps clear of it skips the cut's decompositions") {
    // The tip goes from the right of the base round a box to below it: nowhere near the cut
    // along -x. The route is the one found without the cut, and only the workspace's own
    // decomposition and the one with the disc about the base are made (the cut's two are not).
    const Scenario s = arm_scene(R"({"vertices": [[1.5, -1.5], [2.5, -1.5], [2.5, -0.5], [1.5, -0.5]]})",
                                 "[0.3, 0, 0, 0, 0, 0]", "[2.0, -2.5]");
    const Staged with = staged(s), without = staged(s, false);
    REQUIRE(with.stage.guide.body_route);
    CHECK(with.stage.guide.cut_skipped);
    CHECK_FALSE(with.stage.guide.cut);
    CHECK(with.stage.guide.unreachable.empty());
    CHECK(with.decompositions == 2);
    CHECK(without.decompositions == 2);
    check_same_guide(with.stage, without.stage);
    const auto [a, b] = cut_ray(s, kPi);
    CHECK_FALSE(polyline_meets(with.stage.path.route.points, a, b));
    for (const auto& backbone : with.stage.guide.backbones) CHECK_FALSE(polyline_meets(backbone, a, b));
}

TEST_CASE("a route without the cut that crosses it is searched again with the cut") {
    // The base joint limited to [0, pi]: the cut points down. Start and goal below the base,
    // mirrored: the tip's route and the route found without the cut run under the base, across
    // the cut; with it, the route goes over the base (the decompositions with the cut are made).
    const Scenario probe = arm_scene("", "[2.8, 0.2, 0.2, 0.2, 0.2, 0.2]", "[1.0, 1.0]", "[0.0, 3.14159265358979]");
    const GlobalStage tip_only = plan_tip_stage(probe, PlannerOptions{});
    const Vec2 tip = tip_only.path.route.points.front();
    REQUIRE(tip.y() < -0.5);
    const Scenario s = arm_scene("", "[2.8, 0.2, 0.2, 0.2, 0.2, 0.2]",
                                 "[" + std::to_string(-tip.x()) + ", " + std::to_string(tip.y()) + "]",
                                 "[0.0, 3.14159265358979]");
    const auto [a, b] = cut_ray(s, 1.5 * kPi);
    const Staged with = staged(s), without = staged(s, false);
    REQUIRE(without.stage.guide.body_route);
    CHECK(polyline_meets(without.stage.path.route.points, a, b));
    REQUIRE(with.stage.guide.body_route);
    CHECK(with.stage.guide.cut);
    CHECK_FALSE(with.stage.guide.cut_skipped);
    CHECK(with.decompositions >= 3);
    CHECK_FALSE(polyline_meets(with.stage.path.route.points, a, b));
    for (const auto& backbone : with.stage.guide.backbones) CHECK_FALSE(polyline_meets(backbone, a, b));
}

TEST_CASE("a goal inside the cut leaves it out: its searches could not reach the goal") {
    // The goal on the -x axis, inside the slit a [-pi, pi] base joint's cut lays along it: no
    // decomposition with the cut has a region there, so none is made, and the stage is the one
    // made with base_cut off.
    const Scenario s = arm_scene("", "[1.5, 0, 0, 0, 0, 0]", "[-2.0, 0.0]");
    const Staged with = staged(s), without = staged(s, false);
    CHECK_FALSE(with.stage.guide.cut);
    CHECK_FALSE(with.stage.guide.cut_skipped);
    CHECK(with.decompositions == without.decompositions);
    CHECK(with.decompositions <= 2);
    check_same_guide(with.stage, without.stage);
}
