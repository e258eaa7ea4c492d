// hga_plan options: the option table as the README's markdown section.
#include "commands.hpp"

#include "hgaplan/options/options.hpp"

#include <iostream>

namespace hgaplan::app {

namespace {
constexpr const char* options_usage = R"(usage: hga_plan options

Prints every planner option (the scenario's "planner" block, the Python keyword arguments and
hga_plan plan's flags) with its default, range and meaning, as the markdown table of the README's
"Planner options" section. The option table in the core library is its only source.
)";
}  // namespace

int run_options(const std::vector<std::string>& args) {
    for (const std::string& a : args) {
        if (a == "-h" || a == "--help") {
            std::cout << options_usage;
            return 0;
        }
    }
    if (!args.empty()) return report_error("options: unexpected argument '" + args.front() + "' (try 'hga_plan options --help')");
    std::cout << options_markdown();
    return 0;
}

}  // namespace hgaplan::app
