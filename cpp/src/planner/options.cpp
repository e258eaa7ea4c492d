#include "hgaplan/planner/options.hpp"

#include "hgaplan/errors.hpp"

#include <cmath>
#include <sstream>
#include <string>

namespace hgaplan {

namespace {

[[noreturn]] void bad(const char* key, const std::string& what) {
    throw ScenarioError(std::string("planner.") + key + ": " + what);
}

std::string show(double v) {
    std::ostringstream s;
    s.precision(17);
    s << v;
    return s.str();
}

void check_unit(const char* key, double v) {
    if (!(v >= 0.0 && v <= 1.0)) bad(key, "must be in [0, 1], got " + show(v));
}

void check_positive(const char* key, double v) {
    if (!(std::isfinite(v) && v > 0.0)) bad(key, "must be a finite number > 0, got " + show(v));
}

}  // namespace

void PlannerOptions::validate() const {
    if (mode != GaMode::hga && mode != GaMode::conventional) bad("mode", "must be \"hga\" or \"conventional\"");
    if (population < 2 || population > 100000)
        bad("population", "must be in [2, 100000], got " + std::to_string(population));
    if (max_generations < 1 || max_generations > 100000000)
        bad("max_generations", "must be in [1, 100000000], got " + std::to_string(max_generations));
    check_unit("inherit_fraction", inherit_fraction);
    check_unit("mutation_rate_base", mutation_rate_base);
    check_unit("mutation_rate_tip", mutation_rate_tip);
    check_positive("mutation_step", mutation_step);
    check_unit("crossover_rate", crossover_rate);
    check_unit("approach_rate", approach_rate);
    if (!(std::isfinite(punishment) && punishment >= 1.0))
        bad("punishment", "must be a finite number >= 1, got " + show(punishment));
    if (goal_tolerance) check_positive("goal_tolerance", *goal_tolerance);
    if (threads > 1024) bad("threads", "must be in [0, 1024] (0 = all cores), got " + std::to_string(threads));
    if (!(std::isfinite(smoothness_weight) && smoothness_weight >= 0.0))
        bad("smoothness_weight", "must be a finite number >= 0, got " + show(smoothness_weight));
    if (collision_check != CollisionCheck::motion && collision_check != CollisionCheck::configuration)
        bad("collision_check", "must be \"motion\" or \"configuration\"");
    if (ig_spacing) check_positive("ig_spacing", *ig_spacing);
    if (route != RouteKind::midpoint && route != RouteKind::optimised)
        bad("route", "must be \"midpoint\" or \"optimised\"");
    if (time_limit) check_positive("time_limit", *time_limit);
}

const char* to_string(GaMode mode) {
    switch (mode) {
        case GaMode::hga: return "hga";
        case GaMode::conventional: return "conventional";
    }
    return "?";
}

const char* to_string(CollisionCheck check) {
    switch (check) {
        case CollisionCheck::motion: return "motion";
        case CollisionCheck::configuration: return "configuration";
    }
    return "?";
}

const char* to_string(RouteKind route) {
    switch (route) {
        case RouteKind::midpoint: return "midpoint";
        case RouteKind::optimised: return "optimised";
    }
    return "?";
}

}  // namespace hgaplan
