// hga_plan decompose SCENARIO.json: the MAKLINK decomposition, the route and its intermediate
// goals, as JSON.
#include "commands.hpp"

#include "hgaplan/planner/global_stage.hpp"

#include "hgaplan/errors.hpp"
#include "hgaplan/global/global_planner.hpp"
#include "hgaplan/kinematics/forward.hpp"
#include "hgaplan/scenario/scenario.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <fstream>
#include <iostream>

namespace hgaplan::app {

namespace {

constexpr const char* decompose_description = R"(Cuts the scenario's free space into convex regions with MAKLINK free links, finds the
end-effector route from the start configuration's end effector to the goal, and resamples it
into intermediate goals. Writes JSON with the keys free_links ([[x1, y1], [x2, y2]] each),
regions (counter-clockwise vertex lists), edges ([region_a, region_b, free_link_index] each),
start_region, goal_region (-1: not in free space), route ([x, y] from start to goal; empty when
there is none), route_links, route_length and intermediate_goals.)";

constexpr const char* decompose_footer = R"(exit codes: 0 success, 1 no route from the start's region to the goal's (the JSON is still
written), 2 bad input)";

nlohmann::json point_json(const Vec2& p) { return nlohmann::json::array({p.x(), p.y()}); }

nlohmann::json points_json(const std::vector<Vec2>& pts) {
    nlohmann::json out = nlohmann::json::array();
    for (const Vec2& p : pts) out.push_back(point_json(p));
    return out;
}

}  // namespace

int run_decompose(const std::vector<std::string>& args) {
    std::string scenario_path, output, route_flag, spacing_flag;
    bool help = false;
    try {
        // The help is CLI11's, from these descriptions.
        CLI::App app(decompose_description, "hga_plan decompose");
        app.footer(decompose_footer);
        prepare_app(app, help);
        app.get_option("--help")->description("this help");
        app.add_option("scenario", scenario_path, "the scenario (format v1 JSON)")->type_name("SCENARIO.json");
        CLI::Option* output_option =
            app.add_option("-o,--output", output, "write the JSON to FILE (default and '-': stdout)")->type_name("FILE");
        CLI::Option* route_option =
            app.add_option(find_option("route")->flag(), route_flag,
                           "cross each free link at its midpoint (the paper) or where the route is shortest; "
                           "default: the scenario's planner.route")
                ->type_name("midpoint|optimised");
        CLI::Option* spacing_option =
            app.add_option(find_option("ig_spacing")->flag(), spacing_flag,
                           "spacing of the intermediate goals (> 0); default: the scenario's planner.ig_spacing, "
                           "else half the mean robot link length")
                ->type_name("X");
        for (const std::string& extra : parse_command(app, args, "decompose")) {
            if (help) break;
            if (extra.size() > 1 && extra[0] == '-')
                return report_error("unknown option '" + printable(extra) + "' (try 'hga_plan decompose --help')");
            return report_error("decompose takes one SCENARIO.json, got also '" + printable(extra) + "'");
        }
        if (help) {
            std::cout << app.help();
            return 0;
        }
        if (output_option->count() > 0 && output.empty()) return report_error("--output needs a file name");
        if (scenario_path.empty()) return report_error("decompose needs a SCENARIO.json (try 'hga_plan decompose --help')");

        Scenario scenario = load_scenario(scenario_path);
        PlannerOptions& opts = scenario.options;
        if (route_option->count() > 0) apply_flag(opts, *find_option("route"), route_flag);
        if (spacing_option->count() > 0) apply_flag(opts, *find_option("ig_spacing"), spacing_flag);
        opts.body_guidance = false;  // decompose shows the paper's global planner: the tip's route
        const GlobalPath path = plan_global_stage(scenario, opts).path;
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
        out["start"] = point_json(end_effector(scenario.robot, scenario.start.data()));
        out["goal"] = point_json(scenario.goal);
        out["start_region"] = path.start_region;
        out["goal_region"] = path.goal_region;
        out["route_kind"] = to_string(opts.global.route);
        out["route"] = points_json(path.route.points);
        out["route_links"] = path.route.links;
        out["route_regions"] = path.route.regions;
        out["route_length"] = path.route.length;
        out["ig_spacing"] = resolved_ig_spacing(opts, scenario.robot);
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
