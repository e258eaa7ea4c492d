#pragma once
// Shared by the binding files: the Python-side Scenario object (a validated scenario and its
// collision checker, built once).
#include "hgaplan/collision/checker.hpp"
#include "hgaplan/scenario/scenario.hpp"

#include <pybind11/pybind11.h>

#include <memory>

namespace hgaplan::python {

struct ScenarioHandle {
    explicit ScenarioHandle(Scenario s)
        : scenario(std::move(s)), checker(std::make_shared<const CollisionChecker>(scenario.workspace, scenario.robot)) {}
    Scenario scenario;
    std::shared_ptr<const CollisionChecker> checker;
};

/// "none", "wall", "obstacle", "self" or "limits": how Python names a contact's kind.
const char* kind_name(Contact::Kind kind);

void init_scenario(pybind11::module_& m);
void init_global(pybind11::module_& m);
void init_planner(pybind11::module_& m);
void init_collision(pybind11::module_& m);

}  // namespace hgaplan::python
