#pragma once
/// @file
/// The exceptions hgaplan throws. Each message names the offending place ("obstacles[2] (\"B\")",
/// "robot.links[3]", "planner.population") and the problem.
#include <stdexcept>
#include <string>

namespace hgaplan {

/// Bad input: a scenario, option or argument that cannot be used. Python sees it as
/// hgaplan.ScenarioError (a ValueError); hga_plan prints it on one line and exits 2.
class ScenarioError : public std::invalid_argument {
public:
    explicit ScenarioError(const std::string& message) : std::invalid_argument(message) {}
};

/// A plan was stopped on request (Ctrl-C from Python, a cancel flag).
class Cancelled : public std::runtime_error {
public:
    Cancelled() : std::runtime_error("planning was cancelled") {}
};

}  // namespace hgaplan
