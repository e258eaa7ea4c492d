// hga_plan: the command-line front of hgaplan. Argument dispatch only; each subcommand lives in
// its own cmd_*.cpp and the work in the core library.
#include "commands.hpp"

#include "hgaplan/version.hpp"

#include <exception>
#include <iostream>
#include <string>
#include <vector>

namespace {

constexpr const char* usage = R"(usage: hga_plan <command> [options]

Hierarchical genetic path planner for planar manipulators among polygonal obstacles.

commands:
  check SCENARIO.json...    validate scenarios and print a summary (one line per file for several)
  decompose SCENARIO.json   MAKLINK free-link decomposition and route, as JSON
  plan SCENARIO.json        plan a collision-free trajectory; the result JSON to -o FILE or stdout
  options                   the planner options, their defaults and ranges (markdown)

Run 'hga_plan <command> --help' for a command's options.
options:
  -h, --help      show this help
  -V, --version   show the version

exit codes: 0 success, 1 planning failed, 2 bad input
)";

}  // namespace

namespace hgaplan::app {

int report_error(const std::string& message) {
    std::string line = message;
    for (char& c : line) {
        if (c == '\n' || c == '\r') c = ' ';
    }
    std::cerr << "hga_plan: error: " << line << '\n';
    return 2;
}

}  // namespace hgaplan::app

int main(int argc, char** argv) {
    std::vector<std::string> args(argv + 1, argv + argc);
    if (args.empty()) {
        std::cerr << usage;
        return 2;
    }
    const std::string command = args.front();
    const std::vector<std::string> rest(args.begin() + 1, args.end());
    try {
        if (command == "-h" || command == "--help" || command == "help") {
            std::cout << usage;
            return 0;
        }
        if (command == "-V" || command == "--version") {
            std::cout << "hga_plan " << hgaplan::version << '\n';
            return 0;
        }
        if (command == "check") return hgaplan::app::run_check(rest);
        if (command == "decompose") return hgaplan::app::run_decompose(rest);
        if (command == "plan") return hgaplan::app::run_plan(rest);
        if (command == "options") return hgaplan::app::run_options(rest);
        return hgaplan::app::report_error("unknown command '" + command + "' (try --help)");
    } catch (const std::exception& e) {
        // Subcommands report bad input themselves; anything reaching here is unexpected.
        std::cerr << "hga_plan: internal error: " << e.what() << '\n';
        return 3;
    }
}
