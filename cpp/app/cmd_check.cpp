// hga_plan check SCENARIO.json: validate and summarise.
#include "commands.hpp"

#include "hgaplan/collision/checker.hpp"
#include "hgaplan/errors.hpp"
#include "hgaplan/scenario/scenario.hpp"

#include <iomanip>
#include <iostream>

namespace hgaplan::app {

namespace {
constexpr const char* check_usage = R"(usage: hga_plan check SCENARIO.json

Validates the scenario (format v1) and prints a summary: links, reach, obstacles and their convex
pieces, the start's clearance. Exit 0 when valid, 2 with a one-line error otherwise.
)";
}  // namespace

int run_check(const std::vector<std::string>& args) {
    if (args.size() == 1 && (args[0] == "-h" || args[0] == "--help")) {
        std::cout << check_usage;
        return 0;
    }
    if (args.size() != 1) return report_error("check takes exactly one SCENARIO.json argument (try 'hga_plan check --help')");
    try {
        const Scenario scenario = load_scenario(args[0]);
        const CollisionChecker checker(scenario.workspace, scenario.robot);
        std::size_t vertices = 0;
        for (const Polygon& p : scenario.workspace.obstacles) vertices += p.vertices.size();
        const Bounds& b = scenario.workspace.bounds;
        std::cout << std::setprecision(6);
        std::cout << "scenario:   " << (scenario.name.empty() ? "(unnamed)" : scenario.name) << " (valid)\n"
                  << "workspace:  [" << b.xmin << ", " << b.ymin << "] - [" << b.xmax << ", " << b.ymax << "]\n"
                  << "robot:      " << scenario.robot.dof() << " links, reach " << scenario.robot.reach() << ", width "
                  << scenario.robot.width << ", self-collision " << (scenario.robot.self_collision ? "on" : "off") << '\n'
                  << "obstacles:  " << scenario.workspace.obstacles.size() << " (" << vertices << " vertices, "
                  << checker.piece_count() << " convex pieces)\n"
                  << "start:      clearance " << checker.clearance(scenario.start.data()) << '\n'
                  << "goal:       [" << scenario.goal.x() << ", " << scenario.goal.y() << "], "
                  << (scenario.goal - scenario.robot.base).norm() << " from the base\n";
        return 0;
    } catch (const ScenarioError& e) {
        return report_error(e.what());
    }
}

}  // namespace hgaplan::app
