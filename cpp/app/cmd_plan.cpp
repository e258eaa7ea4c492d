// hga_plan plan SCENARIO.json: plan a trajectory, write the result JSON, print a summary.
#include "commands.hpp"

#include "hgaplan/errors.hpp"
#include "hgaplan/planner/planner.hpp"
#include "hgaplan/scenario/scenario.hpp"
#include "hgaplan/version.hpp"

#include <CLI/CLI.hpp>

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
  -q, --quiet               no progress on stderr (without -q: a status line redrawn in place on
                            a terminal, one plain line per IG otherwise); the summary is still printed
  -h, --help                this help
  -V, --version             the version

planner options (ranges and defaults: 'hga_plan options'):
)";

constexpr const char* plan_usage_tail = R"(
exit codes: 0 success, 1 planning failed (the result is still written, with the reason),
2 bad input
)";

std::string plan_usage() {
    std::vector<const OptionRecord*> records;
    for (const OptionRecord& r : option_table()) records.push_back(&r);
    return plan_usage_head + flags_usage(records) + plan_usage_tail;
}

struct Arguments {
    std::string scenario;
    std::string output;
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
    return a;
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

    const std::string json = plan.to_json(2);
    const bool json_to_stdout = a.output.empty() || a.output == "-";
    if (json_to_stdout) {
        std::cout << json << '\n';
    } else {
        std::ofstream f(a.output, std::ios::binary | std::ios::trunc);
        f << json << '\n';
        f.close();
        if (!f) return report_error("cannot write the result to '" + a.output + "'");
    }
    std::cout << std::flush;
    print_summary(json_to_stdout ? std::cerr : std::cout, plan, a.output);
    return plan.success ? 0 : 1;
}

}  // namespace hgaplan::app
