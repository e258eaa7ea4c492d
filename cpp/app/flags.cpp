// What the subcommands share: CLI11 parsing with hga_plan's one-line errors, and planner options
// set by flags through the option table.
#include "commands.hpp"

#include "hgaplan/errors.hpp"
#include "hgaplan/scenario/scenario.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>

namespace hgaplan::app {

void prepare_app(CLI::App& app, bool& help) {
    app.set_help_flag();
    app.allow_extras();
    app.add_flag("-h,--help", help);
}

std::vector<std::string> parse_command(CLI::App& app, const std::vector<std::string>& args, const std::string& command) {
    // CLI11 takes whatever follows a flag as its value, so a value can only be missing at the end.
    // Named here in hga_plan's words rather than CLI11's ("--seed: 1 required TEXT missing").
    if (!args.empty()) {
        const std::string& last = args.back();
        const CLI::Option* option = last.rfind("-", 0) == 0 ? app.get_option_no_throw(last) : nullptr;
        if (option && option->get_expected_min() > 0)
            throw ScenarioError(last + " needs a value (try 'hga_plan " + command + " --help')");
    }
    std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 consumes from the back
    try {
        app.parse(reversed);
    } catch (const CLI::ParseError& e) {
        throw ScenarioError(command + ": " + e.what() + " (try 'hga_plan " + command + " --help')");
    }
    return app.remaining();
}

void apply_flag(PlannerOptions& options, const OptionRecord& record, const std::string& value) {
    const std::string flag = record.flag();
    nlohmann::json v;
    switch (record.type) {
        case OptionType::boolean:
            if (value != "true" && value != "false")
                throw ScenarioError(flag + ": expects true or false, got '" + printable(value) + "'");
            v = value == "true";
            break;
        case OptionType::choice:
            // Matched here rather than passed through JSON: text that is not UTF-8 would make the
            // JSON library throw.
            if (!record.find_choice(value))
                throw ScenarioError(flag + ": planner." + record.name + ": expected " + record.choices_text() +
                                    ", got \"" + printable(value) + "\"");
            v = *record.find_choice(value);
            break;
        case OptionType::whole:
        case OptionType::real:
            v = nlohmann::json::parse(value, nullptr, /*allow_exceptions=*/false);
            if (!v.is_number()) throw ScenarioError(flag + ": expects a number, got '" + printable(value) + "'");
            break;
    }
    try {
        apply_planner_options(options, nlohmann::json{{record.name, v}}.dump(), "planner");
    } catch (const ScenarioError& e) {
        throw ScenarioError(flag + ": " + e.what());
    }
}

std::string flags_usage(const std::vector<const OptionRecord*>& records) {
    std::string out;
    for (const OptionRecord* r : records) {
        std::string left = "  " + r->flag() + " " + r->metavar;
        if (left.size() >= 28) {
            out += left + "\n";
            left.clear();
        }
        left.resize(28, ' ');
        out += left + r->summary + "\n";
    }
    return out;
}

}  // namespace hgaplan::app
