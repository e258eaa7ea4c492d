// hga_plan plan SCENARIO.json: plan a trajectory, write the result JSON, print a summary.
#include "commands.hpp"

#include "hgaplan/errors.hpp"
#include "hgaplan/planner/planner.hpp"
#include "hgaplan/scenario/scenario.hpp"
#include "hgaplan/version.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#if defined(_WIN32)
#include <io.h>
#else
#include <unistd.h>
#endif
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

namespace hgaplan::app {

namespace {

constexpr const char* plan_usage = R"(usage: hga_plan plan SCENARIO.json [-o RESULT.json] [options]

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

planner options (see the scenario format for ranges and defaults):
  --mode hga|conventional   seed each IG from the previous one (hga) or randomly (conventional)
  --seed N                  master seed
  --threads N               worker threads, 0 = all cores (results do not depend on it)
  --population N            individuals per generation
  --max-generations N       generations allowed per IG
  --inherit-fraction X      share of the previous IG's population that seeds the next (hga)
  --mutation-rate-base X    mutation probability of the base joint
  --mutation-rate-tip X     mutation probability of the distal joint
  --mutation-step X         standard deviation of a mutation, radians
  --crossover-rate X        probability that a pair of parents exchanges genes
  --punishment X            V_max, the fitness factor of an invalid chromosome
  --goal-tolerance X        distance at which an IG counts as reached
  --smoothness-weight X     weight of the joint change added to the fitness (0 = the paper's)
  --seed-from-start true|false  hga: seed IG 1 from the start configuration (needed for 25+ links)
  --shift-inherited true|false  hga: add inherited chromosomes moved toward the new IG (Jacobian)
  --approach-rate X         probability that an offspring is moved toward the IG (Jacobian)
  --backtracks N            re-solves of a previous IG allowed when an IG is not reached (0 = none)
  --collision-check motion|configuration
  --ig-spacing X            spacing of the IGs along the route
  --route midpoint|optimised
  --time-limit SECONDS      stop the plan (as a failure, partial result kept) after this long

exit codes: 0 success, 1 planning failed (the result is still written, with the reason),
2 bad input
)";

enum class ValueKind { number, text, boolean };

// Flag -> option key and the kind of value it takes.
const std::map<std::string, std::pair<std::string, ValueKind>>& option_flags() {
    static const std::map<std::string, std::pair<std::string, ValueKind>> flags = {
        {"--mode", {"mode", ValueKind::text}},
        {"--seed", {"seed", ValueKind::number}},
        {"--threads", {"threads", ValueKind::number}},
        {"--population", {"population", ValueKind::number}},
        {"--max-generations", {"max_generations", ValueKind::number}},
        {"--inherit-fraction", {"inherit_fraction", ValueKind::number}},
        {"--mutation-rate-base", {"mutation_rate_base", ValueKind::number}},
        {"--mutation-rate-tip", {"mutation_rate_tip", ValueKind::number}},
        {"--mutation-step", {"mutation_step", ValueKind::number}},
        {"--crossover-rate", {"crossover_rate", ValueKind::number}},
        {"--punishment", {"punishment", ValueKind::number}},
        {"--goal-tolerance", {"goal_tolerance", ValueKind::number}},
        {"--smoothness-weight", {"smoothness_weight", ValueKind::number}},
        {"--seed-from-start", {"seed_from_start", ValueKind::boolean}},
        {"--body-guidance", {"body_guidance", ValueKind::boolean}},
        {"--shift-inherited", {"shift_inherited", ValueKind::boolean}},
        {"--approach-rate", {"approach_rate", ValueKind::number}},
        {"--backtracks", {"backtracks", ValueKind::number}},
        {"--collision-check", {"collision_check", ValueKind::text}},
        {"--ig-spacing", {"ig_spacing", ValueKind::number}},
        {"--route", {"route", ValueKind::text}},
        {"--time-limit", {"time_limit", ValueKind::number}},
    };
    return flags;
}

struct Arguments {
    std::string scenario;
    std::string output;
    bool quiet = false;
    bool help = false;
    bool version = false;
    std::vector<std::pair<std::string, std::string>> overrides;  // flag, value
};

Arguments parse_arguments(const std::vector<std::string>& args) {
    Arguments a;
    for (std::size_t i = 0; i < args.size(); ++i) {
        std::string arg = args[i];
        std::string value;
        bool inline_value = false;
        if (arg.rfind("--", 0) == 0) {
            const auto eq = arg.find('=');
            if (eq != std::string::npos) {
                value = arg.substr(eq + 1);
                arg = arg.substr(0, eq);
                inline_value = true;
            }
        }
        auto take_value = [&]() -> std::string {
            if (inline_value) return value;
            if (i + 1 >= args.size()) throw ScenarioError(arg + " needs a value (try 'hga_plan plan --help')");
            return args[++i];
        };
        if (arg == "-h" || arg == "--help") {
            a.help = true;
        } else if (arg == "-V" || arg == "--version") {
            a.version = true;
        } else if (arg == "-q" || arg == "--quiet") {
            a.quiet = true;
        } else if (arg == "-o" || arg == "--output") {
            a.output = take_value();
            if (a.output.empty()) throw ScenarioError(arg + " needs a file name");
        } else if (option_flags().count(arg)) {
            a.overrides.emplace_back(arg, take_value());
        } else if (!arg.empty() && arg[0] == '-' && arg != "-") {
            throw ScenarioError("unknown option '" + arg + "' (try 'hga_plan plan --help')");
        } else if (a.scenario.empty()) {
            a.scenario = arg;
        } else {
            throw ScenarioError("plan takes one SCENARIO.json, got also '" + arg + "'");
        }
    }
    return a;
}

void apply_override(PlannerOptions& options, const std::string& flag, const std::string& value) {
    const auto& [key, kind] = option_flags().at(flag);
    nlohmann::json v;
    if (kind == ValueKind::text) {
        v = value;
    } else if (kind == ValueKind::boolean) {
        if (value != "true" && value != "false")
            throw ScenarioError(flag + ": expects true or false, got '" + value + "'");
        v = value == "true";
    } else {
        try {
            v = nlohmann::json::parse(value);
        } catch (const nlohmann::json::exception&) {
        }
        if (!v.is_number()) throw ScenarioError(flag + ": expects a number, got '" + value + "'");
    }
    nlohmann::json obj = nlohmann::json::object();
    obj[key] = v;
    try {
        // replace: a value that is not UTF-8 becomes an invalid value, reported as such.
        apply_planner_options(options, obj.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), "planner");
    } catch (const ScenarioError& e) {
        throw ScenarioError(flag + ": " + e.what());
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
        << "  trajectory:  " << plan.configurations.rows() << " configurations, joint change " << m.total_joint_change
        << " rad (max " << m.max_joint_change << "), average link variation " << m.average_variation
        << " rad, end-effector path " << m.end_effector_path_length << '\n'
        << "  check:       min clearance " << m.min_clearance << ", invalid configurations "
        << m.invalid_configurations << ", invalid motions " << m.invalid_motions << '\n'
        << "  time:        " << plan.timings.total_seconds << " s (global " << plan.timings.global_seconds << ", GA "
        << plan.timings.local_seconds << ", re-check " << plan.timings.verify_seconds << "), mode "
        << to_string(plan.options.genetic.mode) << ", seed " << plan.options.genetic.seed << '\n';
    if (!output.empty() && output != "-") out << "  result:      " << output << '\n';
}

}  // namespace

int run_plan(const std::vector<std::string>& args) {
    Arguments a;
    Scenario scenario;
    try {
        a = parse_arguments(args);
        if (a.help) {
            std::cout << plan_usage;
            return 0;
        }
        if (a.version) {
            std::cout << "hga_plan " << version << '\n';
            return 0;
        }
        if (a.scenario.empty()) throw ScenarioError("plan needs a SCENARIO.json argument (try 'hga_plan plan --help')");
        scenario = load_scenario(a.scenario);
        for (const auto& [flag, value] : a.overrides) apply_override(scenario.options, flag, value);
        scenario.options.validate();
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
                    line << "IG " << p.goal_index + 1 << " of " << p.goal_count << ": "
                         << (p.reached ? "reached" : "NOT reached") << " after " << p.generation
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
        Planner planner(scenario.options);
        plan = planner.plan(scenario, control);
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
