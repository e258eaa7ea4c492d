#pragma once
/// @file
/// The global path planner's options (see global_planner.hpp). Nested in PlannerOptions as
/// `global`; set by the names in parentheses (the option table, hgaplan/options/options.hpp,
/// holds their ranges and defaults).
#include <optional>

namespace hgaplan {

/// How the end-effector route crosses each free link.
enum class RouteKind {
    midpoint,   ///< ("midpoint") through free-link midpoints, as in the paper.
    optimised,  ///< ("optimised", also "optimized") the shortest crossing points on the same links.
};

struct GlobalOptions {
    /// (route) See RouteKind.
    RouteKind route = RouteKind::midpoint;
    /// (ig_spacing) Spacing of the intermediate goals along the route, workspace units, > 0;
    /// unset: half the mean link length.
    std::optional<double> ig_spacing;

    /// Checks every field against the option table's range.
    /// @throws ScenarioError naming the field ("planner.ig_spacing") when a value is out of range.
    void validate() const;
};

const char* to_string(RouteKind route);

}  // namespace hgaplan
