#pragma once
/// @file
/// The subcommands of hga_plan. Each takes the arguments after its name and returns the exit
/// code: 0 success, 1 planning failed, 2 bad input.
#include "hgaplan/errors.hpp"
#include "hgaplan/options/options.hpp"

#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace hgaplan::app {

int run_check(const std::vector<std::string>& args);
int run_decompose(const std::vector<std::string>& args);
int run_plan(const std::vector<std::string>& args);
int run_options(const std::vector<std::string>& args);

/// Prints "hga_plan: error: <message>" on one line (newlines folded) to stderr; returns 2.
int report_error(const std::string& message);

/// An argument fit to quote in a message: at most 80 bytes, those outside printable ASCII as '?',
/// so that a stray byte (invalid UTF-8) never breaks the one-line error.
inline std::string printable(const std::string& text) { return hgaplan::printable(text, Escape::question_mark, 80); }

/// Sets up `app` for a subcommand: help and errors are hga_plan's own (the usage texts and
/// report_error), unknown arguments are kept as extras for the subcommand to name, and -h/--help
/// sets `help`.
void prepare_app(CLI::App& app, bool& help);

/// Parses `args` (the arguments after the subcommand) with `app` (see prepare_app): the
/// unknown options and surplus positionals are returned in order.
/// @throws ScenarioError naming the flag ("--seed needs a value (try 'hga_plan plan --help')").
std::vector<std::string> parse_command(CLI::App& app, const std::vector<std::string>& args, const std::string& command);

/// Applies one flag's text to `options` through the option table's record, then validates.
/// @throws ScenarioError naming the flag ("--population: planner.population: must be in ...").
void apply_flag(PlannerOptions& options, const OptionRecord& record, const std::string& value);

/// The usage lines of the given records' flags ("  --population N   individuals per generation").
std::string flags_usage(const std::vector<const OptionRecord*>& records);

}  // namespace hgaplan::app
