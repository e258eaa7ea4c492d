// hgaplan._core: each binding file defines init_<area>(m); this file only calls them.
#include "common.hpp"

#include "hgaplan/errors.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_core, m) {
    m.doc() = R"pbdoc(C++ core of hgaplan: scenarios, kinematics, collision, global and local planning.)pbdoc";
    m.attr("__version__") = HGAPLAN_VERSION;
    // ScenarioError is a ValueError, so callers that catch ValueError keep working.
    py::register_exception<hgaplan::ScenarioError>(m, "ScenarioError", PyExc_ValueError);
    hgaplan::python::init_scenario(m);
    hgaplan::python::init_global(m);
    hgaplan::python::init_planner(m);
    hgaplan::python::init_collision(m);
    hgaplan::python::init_refine(m);
}
