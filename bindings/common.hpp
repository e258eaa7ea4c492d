#pragma once
// Shared by the binding files: the Python-side Scenario object (a validated scenario and its
// collision checker, built once).
#include "hgaplan/collision/checker.hpp"
#include "hgaplan/path/path.hpp"
#include "hgaplan/scenario/scenario.hpp"

#include <pybind11/pybind11.h>

#include <memory>

namespace hgaplan::python {

// A prepared problem (hgaplan::Problem: validated once, one checker) as Python sees it; the
// scenario and checker fields are the problem's, for the binding files' convenience.
struct ScenarioHandle {
    explicit ScenarioHandle(Problem p)
        : problem(std::move(p)), scenario(problem.scenario()), checker(problem.shared_checker()) {}
    Problem problem;
    Scenario scenario;
    std::shared_ptr<const CollisionChecker> checker;
};

/// "none", "wall", "obstacle", "self" or "limits": how Python names a contact's kind.
const char* kind_name(Contact::Kind kind);

/// The measures of a path as a dict with the JSON document's keys (before_refinement's).
pybind11::dict quality_dict(const PathQuality& quality);

/// Adds the work counts a refinement reports, under the JSON document's keys: Plan.refinement
/// (RefinementReport) and hgaplan.refine's result (RefineStats) share them.
template <class Counts>
void add_refinement_counts(pybind11::dict& d, const Counts& c) {
    d["attempts"] = c.attempts;
    d["accepted"] = c.accepted;
    d["motion_checks"] = c.motion_checks;
    d["queries"] = c.queries;
    d["rounds"] = c.rounds;
    d["timed_out"] = c.timed_out;
}

void init_scenario(pybind11::module_& m);
void init_global(pybind11::module_& m);
void init_planner(pybind11::module_& m);
void init_collision(pybind11::module_& m);
void init_refine(pybind11::module_& m);

}  // namespace hgaplan::python
