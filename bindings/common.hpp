#pragma once
// Shared by the binding files: the Python-side Scenario object (a validated scenario and its
// collision checker, built once).
#include "hgaplan/collision/checker.hpp"
#include "hgaplan/path/path.hpp"
#include "hgaplan/scenario/scenario.hpp"

#include <pybind11/pybind11.h>
#include <Eigen/Core>

#include <memory>
#include <vector>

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

/// A field of T and its key in a result dict (the JSON document's).
template <class T, class M>
struct Field {
    const char* key;
    M T::* member;
};

template <class T, class M>
Field<T, M> field(const char* key, M T::* member) {
    return {key, member};
}

/// A field's value as the dicts hold it: as it is, but a vector as a numpy array and a
/// PathQuality as its dict.
template <class V>
const V& dict_value(const V& v) {
    return v;
}
inline Eigen::VectorXd dict_value(const std::vector<double>& v) {
    return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}
inline pybind11::dict dict_value(const PathQuality& q) {
    return quality_dict(q);
}

/// Puts each of `o`'s fields in d under its key: the one loop behind the result dicts.
template <class O, class... T, class... M>
void put_fields(pybind11::dict& d, const O& o, const Field<T, M>&... fields) {
    ((d[fields.key] = dict_value(o.*fields.member)), ...);
}

/// Adds the work counts a refinement reports, under the JSON document's keys: Plan.refinement
/// (RefinementReport) and hgaplan.refine's result (RefineStats) share them.
template <class Counts>
void add_refinement_counts(pybind11::dict& d, const Counts& c) {
    using C = Counts;
    put_fields(d, c, field("attempts", &C::attempts), field("accepted", &C::accepted),
               field("motion_checks", &C::motion_checks), field("queries", &C::queries), field("rounds", &C::rounds),
               field("timed_out", &C::timed_out));
}

void init_scenario(pybind11::module_& m);
void init_global(pybind11::module_& m);
void init_planner(pybind11::module_& m);
void init_collision(pybind11::module_& m);
void init_refine(pybind11::module_& m);

}  // namespace hgaplan::python
