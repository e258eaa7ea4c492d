#pragma once
/// @file
/// The subcommands of hga_plan. Each takes the arguments after its name and returns the exit
/// code: 0 success, 1 planning failed, 2 bad input.
#include <string>
#include <vector>

namespace hgaplan::app {

int run_check(const std::vector<std::string>& args);
int run_decompose(const std::vector<std::string>& args);
int run_plan(const std::vector<std::string>& args);
int run_options(const std::vector<std::string>& args);

/// Prints "hga_plan: error: <message>" on one line (newlines folded) to stderr; returns 2.
int report_error(const std::string& message);

}  // namespace hgaplan::app
