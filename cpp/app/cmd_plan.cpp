// hga_plan plan SCENARIO.json: plan a trajectory, write the result JSON, print a summary; with
// --goals FILE, one plan per goal of FILE (Planner::plan_many), written as a JSON list.
#include "commands.hpp"

#include "hgaplan/errors.hpp"
#include "hgaplan/planner/planner.hpp"
#include "hgaplan/scenario/scenario.hpp"
#include "hgaplan/version.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#if defined(_WIN32)
#include <io.h>
#else
#include <unistd.h>
#endif
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>

namespace hgaplan::app {

namespace {

constexpr const char* plan_usage_head = R"(usage: hga_plan plan SCENARIO.json [-o RESULT.json] [options]

Plans a collision-free trajectory: the MAKLINK global route and its intermediate goals (IGs),
then the genetic algorithm for each IG, then an independent re-check of every configuration and
motion, and writes the result JSON. Options override the scenario's "planner" block.

output:
  -o, --output FILE         write the result JSON to FILE and the summary to stdout; without -o
                            (or with '-o -') the JSON goes to stdout and the summary to stderr
  --goals FILE              plan once for each goal of FILE (the scenario's own goal is not
                            planned), from the same start, sharing the checker and the
                            decompositions; FILE is a JSON list whose items are a point [x, y]
                            or {"goal": [x, y], "goal_configuration": [...]}; writes a JSON list
                            of result documents, one per goal, in FILE's order
  -q, --quiet               no progress on stderr (without -q: a status line redrawn in place on
                            a terminal, one plain line per IG otherwise); the summary is still printed
  -h, --help                this help
  -V, --version             the version

planner options (ranges and defaults: 'hga_plan options'):
)";

constexpr const char* plan_usage_tail = R"(
exit codes: 0 success, 1 planning failed (the result is still written, with the reason; with
--goals, any goal's plan), 2 bad input
)";

std::string plan_usage() {
    std::vector<const OptionRecord*> records;
    for (const OptionRecord& r : option_table()) records.push_back(&r);
    return plan_usage_head + flags_usage(records) + plan_usage_tail;
}

struct Arguments {
    std::string scenario;
    std::string output;
    std::string goals;
    bool quiet = false;
    bool help = false;
    bool version = false;
    /// The table's options given as flags, with their text (the last one of each flag).
    std::vector<std::pair<const OptionRecord*, std::string>> overrides;
};

Arguments parse_arguments(const std::vector<std::string>& args) {
    Arguments a;
    CLI::App app;
    prepare_app(app, a.help);
    app.add_flag("-V,--version", a.version);
    app.add_flag("-q,--quiet", a.quiet);
    CLI::Option* output = app.add_option("-o,--output", a.output);
    CLI::Option* goals = app.add_option("--goals", a.goals);
    app.add_option("scenario", a.scenario);
    for (const OptionRecord& r : option_table()) {
        app.add_option_function<std::string>(r.flag(), [&a, &r](const std::string& v) { a.overrides.emplace_back(&r, v); })
            ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
    }
    for (const std::string& extra : parse_command(app, args, "plan")) {
        if (extra.size() > 1 && extra[0] == '-')
            throw ScenarioError("unknown option '" + printable(extra) + "' (try 'hga_plan plan --help')");
        throw ScenarioError("plan takes one SCENARIO.json, got also '" + printable(extra) + "'");
    }
    if (output->count() > 0 && a.output.empty()) throw ScenarioError("--output needs a file name");
    if (goals->count() > 0 && a.goals.empty()) throw ScenarioError("--goals needs a file name");
    return a;
}

// A goal's two numbers, or a ScenarioError naming `where`.
Vec2 goal_point(const nlohmann::json& v, const std::string& where) {
    if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
        throw ScenarioError(where + ": expected a point [x, y]");
    const Vec2 p(v[0].get<double>(), v[1].get<double>());
    if (!std::isfinite(p.x()) || !std::isfinite(p.y())) throw ScenarioError(where + ": expected finite numbers");
    return p;
}

/// The goals of a --goals file: a JSON list of points [x, y] or objects {"goal": [x, y],
/// "goal_configuration": [...]}. Only their form is checked here; Planner::plan_many validates
/// them against the scenario ("goals[2]: goal: ... is beyond reach").
/// The messages are those of the Python plan_many's goals.
/// @throws ScenarioError naming the file and the goal ("goals.json: goals[1]: expected a point [x, y]").
std::vector<Planner::Goal> load_goals(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw ScenarioError(path + ": cannot open the file");
    std::ostringstream text;
    text << in.rdbuf();
    const nlohmann::json doc = nlohmann::json::parse(text.str(), nullptr, /*allow_exceptions=*/false);
    try {
        if (doc.is_discarded()) throw ScenarioError("not valid JSON");
        if (!doc.is_array()) throw ScenarioError("expected a JSON list of goals");
        if (doc.empty()) throw ScenarioError("no goals");
        std::vector<Planner::Goal> goals;
        for (std::size_t i = 0; i < doc.size(); ++i) {
            const std::string where = "goals[" + std::to_string(i) + "]";
            const nlohmann::json& item = doc[i];
            Planner::Goal g;
            if (item.is_array()) {
                g.point = goal_point(item, where);
            } else if (item.is_object()) {
                for (const auto& [key, value] : item.items()) {
                    if (key != "goal" && key != "goal_configuration")
                        throw ScenarioError(where + ": unknown key \"" + printable(key) +
                                            "\" (expected goal, goal_configuration)");
                }
                if (!item.contains("goal")) throw ScenarioError(where + ": missing required key \"goal\"");
                g.point = goal_point(item["goal"], where);
                if (item.contains("goal_configuration") && !item["goal_configuration"].is_null()) {
                    const nlohmann::json& q = item["goal_configuration"];
                    if (!q.is_array()) throw ScenarioError(where + ".goal_configuration: expected a list of joint angles");
                    std::vector<double> angles;
                    for (std::size_t j = 0; j < q.size(); ++j) {
                        if (!q[j].is_number() || !std::isfinite(q[j].get<double>()))
                            throw ScenarioError(where + ".goal_configuration[" + std::to_string(j) +
                                                "]: expected a finite number");
                        angles.push_back(q[j].get<double>());
                    }
                    g.configuration = std::move(angles);
                }
            } else {
                throw ScenarioError(where + ": expected a point [x, y] or {\"goal\": [x, y], ...}");
            }
            goals.push_back(std::move(g));
        }
        return goals;
    } catch (const ScenarioError& e) {
        throw ScenarioError(path + ": " + e.what());
    }
}

bool stderr_is_terminal() {
#if defined(_WIN32)
    return _isatty(_fileno(stderr)) != 0;
#else
    return isatty(STDERR_FILENO) != 0;
#endif
}

/// The progress on stderr: on a terminal one status line redrawn in place with '\r' (keep()
/// leaves a line on screen), elsewhere (a file, a pipe) plain lines only, never a '\r'.
class StatusLine {
public:
    explicit StatusLine(bool terminal) : terminal_(terminal) {}
    bool terminal() const { return terminal_; }

    /// Replaces the status line on a terminal; prints nothing otherwise.
    void redraw(const std::string& text) {
        if (!terminal_) return;
        std::cerr << '\r' << text << "\033[K" << std::flush;  // ESC[K: clear the rest of the old line
        open_ = true;
    }

    /// A line that stays: over the status line on a terminal, appended otherwise.
    void keep(const std::string& text) {
        if (terminal_ && open_) std::cerr << '\r' << text << "\033[K\n";
        else std::cerr << text << '\n';
        std::cerr << std::flush;
        open_ = false;
    }

    /// Ends an open status line, so that what follows starts on a line of its own.
    void finish() {
        if (open_) std::cerr << '\n' << std::flush;
        open_ = false;
    }

private:
    bool terminal_;
    bool open_ = false;
};

void print_summary(std::ostream& out, const Plan& plan, const std::string& output) {
    const PlanMetrics& m = plan.metrics;
    const std::size_t n = plan.intermediate_goals.size();
    out << std::setprecision(4);
    if (plan.success)
        out << "plan: success\n";
    else
        out << "plan: FAILED: " << plan.reason << '\n';
    const double per_goal = plan.per_goal.empty() ? 0.0 : double(m.total_generations) / double(plan.per_goal.size());
    out << "  goals:       " << m.goals_reached << " of " << n << " IGs reached, " << m.total_generations
        << " generations (" << per_goal << " per IG), " << m.total_evaluations << " evaluations ("
        << m.evaluations_per_second << "/s)\n"
        << "  path:        found by " << plan.method << ", " << plan.configurations.rows()
        << " configurations, joint change " << m.total_joint_change << " rad (L2 " << m.joint_path_length << ", max "
        << m.max_joint_change << "), average link variation " << m.average_variation << " rad, end-effector path "
        << m.end_effector_path_length << '\n';
    if (plan.refinement.ran) {
        const PathQuality& b = m.before_refinement;
        out << "  refined:     from " << b.waypoints << " configurations, joint change " << b.total_joint_change
            << " rad (L2 " << b.joint_path_length << ", max " << b.max_joint_change << "), average link variation "
            << b.average_variation << " rad, end-effector path " << b.end_effector_path_length << "; "
            << plan.refinement.accepted << " of " << plan.refinement.attempts << " edits kept\n";
    }
    out << "  check:       min clearance " << m.min_clearance << ", invalid configurations " << m.invalid_configurations
        << ", invalid motions " << m.invalid_motions << '\n'
        << "  time:        " << plan.timings.total_seconds << " s (direct " << plan.timings.direct_seconds << ", global "
        << plan.timings.global_seconds << ", GA " << plan.timings.local_seconds << ", refine "
        << plan.timings.refine_seconds << ", re-check " << plan.timings.verify_seconds << "), mode "
        << to_string(plan.options.genetic.mode) << ", seed " << plan.options.genetic.seed << '\n';
    if (!output.empty() && output != "-") out << "  result:      " << output << '\n';
}

// Writes `json` to the output (stdout without -o or with '-o -'); returns false when the file
// cannot be written.
bool write_result(const std::string& json, const std::string& output) {
    if (output.empty() || output == "-") {
        std::cout << json << '\n' << std::flush;
        return true;
    }
    std::ofstream f(output, std::ios::binary | std::ios::trunc);
    f << json << '\n';
    f.close();
    return static_cast<bool>(f);
}

// --goals: one plan per goal, a JSON list of the documents, a line per goal in the summary.
int run_plan_many(const Arguments& a, const Problem& problem) {
    std::vector<Planner::Goal> goals;
    std::vector<Plan> plans;
    PlanControl control;
    std::size_t verified = 0;
    try {
        goals = load_goals(a.goals);
        if (!a.quiet) {
            control.progress = [&](const Progress& p) {
                if (p.event != Progress::Event::verified) return;
                ++verified;
                std::cerr << "goal " << verified << " of " << goals.size() << ": planned\n" << std::flush;
            };
        }
        Planner planner(problem.scenario().options);
        plans = planner.plan_many(problem, goals, control);
    } catch (const ScenarioError& e) {
        return report_error(e.what());
    }
    nlohmann::ordered_json docs = nlohmann::ordered_json::array();
    for (const Plan& plan : plans) docs.push_back(nlohmann::ordered_json::parse(plan.to_json()));
    if (!write_result(docs.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace), a.output))
        return report_error("cannot write the result to '" + a.output + "'");
    std::ostream& out = a.output.empty() || a.output == "-" ? std::cerr : std::cout;
    out << std::setprecision(4);
    std::size_t failed = 0;
    for (std::size_t i = 0; i < plans.size(); ++i) {
        const Plan& plan = plans[i];
        if (!plan.success) ++failed;
        out << "goal " << i << ": " << (plan.success ? "success" : "FAILED: " + plan.reason) << ", "
            << plan.configurations.rows() << " configurations, joint change " << plan.metrics.total_joint_change
            << " rad, " << plan.timings.total_seconds << " s\n";
    }
    out << "plan: " << plans.size() - failed << " of " << plans.size() << " goals planned\n";
    if (!a.output.empty() && a.output != "-") out << "  result:      " << a.output << '\n';
    return failed == 0 ? 0 : 1;
}

}  // namespace

int run_plan(const std::vector<std::string>& args) {
    Arguments a;
    // One Problem: the scenario validated once, its collision checker built once and used to plan.
    std::optional<Problem> problem;
    try {
        a = parse_arguments(args);
        if (a.help) {
            std::cout << plan_usage();
            return 0;
        }
        if (a.version) {
            std::cout << "hga_plan " << version << '\n';
            return 0;
        }
        if (a.scenario.empty()) throw ScenarioError("plan needs a SCENARIO.json argument (try 'hga_plan plan --help')");
        problem.emplace(load_problem(a.scenario));
        PlannerOptions options = problem->scenario().options;
        for (const auto& [record, value] : a.overrides) apply_flag(options, *record, value);
        problem.emplace(problem->with_options(options));
    } catch (const ScenarioError& e) {
        return report_error(e.what());
    }
    if (!a.goals.empty()) return run_plan_many(a, *problem);

    PlanControl control;
    StatusLine status(stderr_is_terminal());
    std::size_t last_reported_generation = 0;
    if (!a.quiet) {
        control.progress = [&](const Progress& p) {
            std::ostringstream line;
            line << std::setprecision(4);
            switch (p.event) {
                case Progress::Event::global_done:
                    line << "global: " << p.goal_count << " intermediate goals";
                    status.keep(line.str());
                    break;
                case Progress::Event::generation:
                    // On a terminal the line is redrawn (the planner reports at most every 20 ms);
                    // in a log, a line now and then for long runs.
                    line << "IG " << p.goal_index + 1 << " of " << p.goal_count << ": generation " << p.generation
                         << ", best distance " << p.best_distance << (p.best_valid ? "" : " (invalid)");
                    if (status.terminal()) {
                        status.redraw(line.str());
                    } else if (p.generation % 100 == 0 && p.generation != last_reported_generation) {
                        last_reported_generation = p.generation;
                        status.keep(line.str());
                    }
                    break;
                case Progress::Event::goal_finished:
                    line << "IG " << p.goal_index + 1 << " of " << p.goal_count << ": ";
                    if (p.connected)
                        line << "reached by a direct connection, distance " << p.best_distance;
                    else
                        line << (p.reached ? "reached" : "NOT reached") << " after " << p.generation
                             << " generations, distance " << p.best_distance;
                    // In a log every IG gets its line. On a terminal a reached IG is overwritten by the
                    // next; one not reached, and the last, stay on screen.
                    if (status.terminal() && p.reached && p.goal_index + 1 < p.goal_count)
                        status.redraw(line.str());
                    else
                        status.keep(line.str());
                    break;
                default:
                    break;
            }
        };
    }

    Plan plan;
    try {
        Planner planner(problem->scenario().options);
        plan = planner.plan(*problem, control);
    } catch (const ScenarioError& e) {
        status.finish();
        return report_error(e.what());
    }
    status.finish();

    const bool json_to_stdout = a.output.empty() || a.output == "-";
    if (!write_result(plan.to_json(2), a.output)) return report_error("cannot write the result to '" + a.output + "'");
    print_summary(json_to_stdout ? std::cerr : std::cout, plan, a.output);
    return plan.success ? 0 : 1;
}

}  // namespace hgaplan::app
