// hga_plan check SCENARIO.json [MORE.json ...]: validate and summarise each file.
#include "commands.hpp"

#include "hgaplan/collision/checker.hpp"
#include "hgaplan/errors.hpp"
#include "hgaplan/scenario/scenario.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace hgaplan::app {

namespace {
constexpr const char* check_usage = R"(usage: hga_plan check SCENARIO.json [MORE.json ...]

Validates each scenario (format v1). With one file, prints a summary: links, reach, obstacles
and their convex pieces, the start's clearance. With several, prints one line per file: on
stdout "FILE: valid: ..." for a good one, on stderr "hga_plan: error: FILE: ..." for a bad one,
and goes on with the next file.

exit codes: the worst over the files: 0 all valid, 2 at least one bad input
)";

struct Summary {
    std::string name;
    std::size_t links = 0;
    double reach = 0.0;
    double width = 0.0;
    bool self_collision = true;
    std::size_t obstacles = 0;
    std::size_t vertices = 0;
    std::size_t pieces = 0;
    double clearance = 0.0;
    Bounds bounds;
    Vec2 goal = Vec2::Zero();
    double goal_distance = 0.0;
};

/// Loads and validates one file; throws ScenarioError (its message starts with the path).
Summary summarise(const std::string& path) {
    const Scenario scenario = load_scenario(path);
    const CollisionChecker checker(scenario.workspace, scenario.robot);
    Summary s;
    s.name = scenario.name.empty() ? "(unnamed)" : scenario.name;
    s.links = scenario.robot.dof();
    s.reach = scenario.robot.reach();
    s.width = scenario.robot.width;
    s.self_collision = scenario.robot.self_collision;
    s.obstacles = scenario.workspace.obstacles.size();
    for (const Polygon& p : scenario.workspace.obstacles) s.vertices += p.vertices.size();
    s.pieces = checker.piece_count();
    s.clearance = checker.clearance(scenario.start.data());
    s.bounds = scenario.workspace.bounds;
    s.goal = scenario.goal;
    s.goal_distance = (scenario.goal - scenario.robot.base).norm();
    return s;
}

void print_long(const Summary& s) {
    const Bounds& b = s.bounds;
    std::cout << std::setprecision(6);
    std::cout << "scenario:   " << s.name << " (valid)\n"
              << "workspace:  [" << b.xmin << ", " << b.ymin << "] - [" << b.xmax << ", " << b.ymax << "]\n"
              << "robot:      " << s.links << " links, reach " << s.reach << ", width " << s.width << ", self-collision "
              << (s.self_collision ? "on" : "off") << '\n'
              << "obstacles:  " << s.obstacles << " (" << s.vertices << " vertices, " << s.pieces << " convex pieces)\n"
              << "start:      clearance " << s.clearance << '\n'
              << "goal:       [" << s.goal.x() << ", " << s.goal.y() << "], " << s.goal_distance << " from the base\n";
}

/// The file name on one line: a newline in a path would split the one-line-per-file output.
std::string one_line(std::string text) {
    std::replace(text.begin(), text.end(), '\n', ' ');
    std::replace(text.begin(), text.end(), '\r', ' ');
    return text;
}

void print_short(const std::string& path, const Summary& s) {
    std::ostringstream line;
    line << std::setprecision(6) << one_line(path) << ": valid: " << one_line(s.name) << ", " << s.links << " links (reach "
         << s.reach << "), " << s.obstacles << " obstacles (" << s.pieces << " convex pieces), start clearance "
         << s.clearance << ", goal " << s.goal_distance << " from the base\n";
    std::cout << line.str() << std::flush;  // flushed: stdout and stderr lines stay in file order
}

}  // namespace

int run_check(const std::vector<std::string>& args) {
    std::vector<std::string> files;
    bool help = false;
    try {
        CLI::App app;
        prepare_app(app, help);
        app.add_option("files", files);
        const std::vector<std::string> extras = parse_command(app, args, "check");
        if (help) {
            std::cout << check_usage;
            return 0;
        }
        if (!extras.empty())
            return report_error("check: unknown option '" + one_line(extras.front()) + "' (try 'hga_plan check --help')");
    } catch (const ScenarioError& e) {
        return report_error(e.what());
    }
    if (files.empty()) return report_error("check needs at least one SCENARIO.json (try 'hga_plan check --help')");
    if (files.size() == 1) {
        try {
            print_long(summarise(files[0]));
            return 0;
        } catch (const ScenarioError& e) {
            return report_error(e.what());
        }
    }
    int worst = 0;
    for (const std::string& path : files) {
        try {
            print_short(path, summarise(path));
        } catch (const ScenarioError& e) {
            worst = std::max(worst, report_error(e.what()));
            std::cerr << std::flush;
        }
    }
    return worst;
}

}  // namespace hgaplan::app
