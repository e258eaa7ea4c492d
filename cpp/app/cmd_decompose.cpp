// hga_plan decompose SCENARIO.json: the MAKLINK decomposition, the route and its intermediate
// goals, as JSON.
#include "commands.hpp"

#include "hgaplan/errors.hpp"
#include "hgaplan/global/global_planner.hpp"
#include "hgaplan/kinematics/forward.hpp"
#include "hgaplan/scenario/scenario.hpp"

#include <nlohmann/json.hpp>

#include <fstream>
#include <iostream>

namespace hgaplan::app {

namespace {

constexpr const char* decompose_usage = R"(usage: hga_plan decompose SCENARIO.json [-o FILE] [--route midpoint|optimised] [--ig-spacing X]

Cuts the scenario's free space into convex regions with MAKLINK free links, finds the
end-effector route from the start configuration's end effector to the goal, and resamples it
into intermediate goals. Writes JSON with the keys free_links ([[x1, y1], [x2, y2]] each),
regions (counter-clockwise vertex lists), edges ([region_a, region_b, free_link_index] each),
start_region, goal_region (-1: not in free space), route ([x, y] from start to goal; empty when
there is none), route_links, route_length and intermediate_goals.

options:
  -o, --output FILE         write the JSON to FILE (default and '-': stdout)
  --route midpoint|optimised
                            cross each free link at its midpoint (the paper) or where the route
                            is shortest; default: the scenario's planner.route
  --ig-spacing X            spacing of the intermediate goals (> 0); default: the scenario's
                            planner.ig_spacing, else half the mean robot link length

exit codes: 0 success, 1 no route from the start's region to the goal's (the JSON is still
written), 2 bad input
)";

/// An argument fit to quote in a message: bytes outside printable ASCII become '?', so that a
/// stray byte (invalid UTF-8) never breaks the one-line error.
std::string printable(const std::string& text) {
    std::string out = text.substr(0, 80);
    for (char& c : out)
        if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) c = '?';
    return out;
}

nlohmann::json point_json(const Vec2& p) { return nlohmann::json::array({p.x(), p.y()}); }

nlohmann::json points_json(const std::vector<Vec2>& pts) {
    nlohmann::json out = nlohmann::json::array();
    for (const Vec2& p : pts) out.push_back(point_json(p));
    return out;
}

}  // namespace

int run_decompose(const std::vector<std::string>& args) {
    std::string scenario_path, output, route_flag, spacing_flag;
    for (std::size_t i = 0; i < args.size(); ++i) {
        std::string arg = args[i];
        std::string value;
        bool has_inline = false;
        if (arg.rfind("--", 0) == 0 && arg.find('=') != std::string::npos) {
            value = arg.substr(arg.find('=') + 1);
            arg = arg.substr(0, arg.find('='));
            has_inline = true;
        }
        const bool takes_value = arg == "-o" || arg == "--output" || arg == "--route" || arg == "--ig-spacing";
        if (takes_value && !has_inline) {
            if (i + 1 >= args.size()) return report_error(arg + " needs a value (try 'hga_plan decompose --help')");
            value = args[++i];
        }
        if (arg == "-h" || arg == "--help") {
            std::cout << decompose_usage;
            return 0;
        } else if (arg == "-o" || arg == "--output") {
            if (value.empty()) return report_error(arg + " needs a file name");
            output = value;
        } else if (arg == "--route") {
            route_flag = value;
        } else if (arg == "--ig-spacing") {
            spacing_flag = value;
        } else if (!arg.empty() && arg[0] == '-') {
            return report_error("unknown option '" + arg + "' (try 'hga_plan decompose --help')");
        } else if (scenario_path.empty()) {
            scenario_path = arg;
        } else {
            return report_error("decompose takes one SCENARIO.json, got also '" + arg + "'");
        }
    }
    if (scenario_path.empty()) return report_error("decompose needs a SCENARIO.json (try 'hga_plan decompose --help')");

    try {
        Scenario scenario = load_scenario(scenario_path);
        PlannerOptions& opts = scenario.options;
        if (!route_flag.empty()) {
            // Matched here rather than passed through JSON: a value that is not UTF-8 would make
            // the JSON library throw.
            if (route_flag == "midpoint")
                opts.global.route = RouteKind::midpoint;
            else if (route_flag == "optimised" || route_flag == "optimized")
                opts.global.route = RouteKind::optimised;
            else
                throw ScenarioError("--route: expected \"midpoint\" or \"optimised\", got \"" + printable(route_flag) + "\"");
        }
        if (!spacing_flag.empty()) {
            nlohmann::json v = nlohmann::json::parse(spacing_flag, nullptr, /*allow_exceptions=*/false);
            if (!v.is_number()) throw ScenarioError("--ig-spacing: expects a number, got '" + printable(spacing_flag) + "'");
            try {
                apply_planner_options(opts, nlohmann::json{{"ig_spacing", v}}.dump());
            } catch (const ScenarioError& e) {
                throw ScenarioError(std::string("--ig-spacing: ") + e.what());
            }
        }
        const double spacing = opts.global.ig_spacing.value_or(0.5 * scenario.robot.mean_link());
        const Vec2 start = end_effector(scenario.robot, scenario.start.data());
        const GlobalPath path = plan_global_path(scenario.workspace, start, scenario.goal, opts.global.route, spacing);
        const Decomposition& d = path.decomposition;

        nlohmann::json out;
        nlohmann::json links = nlohmann::json::array();
        for (const FreeLink& l : d.free_links) links.push_back({point_json(l.a), point_json(l.b)});
        nlohmann::json regions = nlohmann::json::array();
        for (const auto& r : d.regions) regions.push_back(points_json(r));
        nlohmann::json edges = nlohmann::json::array();
        for (const RegionEdge& e : d.edges) edges.push_back({e.region_a, e.region_b, e.link});
        out["free_links"] = std::move(links);
        out["regions"] = std::move(regions);
        out["edges"] = std::move(edges);
        out["start"] = point_json(start);
        out["goal"] = point_json(scenario.goal);
        out["start_region"] = path.start_region;
        out["goal_region"] = path.goal_region;
        out["route_kind"] = to_string(opts.global.route);
        out["route"] = points_json(path.route.points);
        out["route_links"] = path.route.links;
        out["route_regions"] = path.route.regions;
        out["route_length"] = path.route.length;
        out["ig_spacing"] = spacing;
        out["intermediate_goals"] = points_json(path.intermediate_goals);

        const std::string text = out.dump(1) + "\n";
        if (output.empty() || output == "-") {
            std::cout << text;
        } else {
            std::ofstream file(output);
            if (!(file << text)) throw ScenarioError("cannot write '" + output + "'");
            std::cout << d.free_links.size() << " free links, " << d.regions.size() << " regions; ";
            if (path.found())
                std::cout << "route through " << path.route.links.size() << " links, length " << path.route.length
                          << ", " << path.intermediate_goals.size() << " intermediate goals";
            else
                std::cout << "no route";
            std::cout << "; written to " << output << '\n';
        }
        if (!path.found()) {
            std::cerr << "hga_plan: no route: the goal's free region (" << path.goal_region
                      << ") is not connected to the start's (" << path.start_region << ")\n";
            return 1;
        }
        return 0;
    } catch (const ScenarioError& e) {
        return report_error(e.what());
    }
}

}  // namespace hgaplan::app
