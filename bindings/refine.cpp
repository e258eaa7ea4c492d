// Refinement for Python: hgaplan.refine(scenario, configurations) on any path (ours, OMPL's, a
// user's), and the direct connection the planner tries first. The GIL is released while C++ works.
#include "common.hpp"

#include "hgaplan/connect/direct.hpp"
#include "hgaplan/errors.hpp"
#include "hgaplan/refine/refine.hpp"

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <limits>
#include <optional>

namespace py = pybind11;

namespace hgaplan::python {
namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

Path rows_of(const ScenarioHandle& h, const Eigen::Ref<const RowMatrix>& configurations) {
    const std::size_t k = h.scenario.robot.dof();
    if (configurations.cols() != static_cast<Eigen::Index>(k))
        throw ScenarioError("configurations: expected rows of " + std::to_string(k) + " joint angles, got " +
                            std::to_string(configurations.cols()));
    if (configurations.rows() == 0) throw ScenarioError("configurations: the path has no configuration");
    Path path;
    for (Eigen::Index r = 0; r < configurations.rows(); ++r) {
        std::vector<double> row(k);
        for (std::size_t c = 0; c < k; ++c) row[c] = configurations(r, static_cast<Eigen::Index>(c));
        path.push_back(std::move(row));
    }
    return path;
}

RowMatrix matrix_of(const Path& path, std::size_t k) {
    RowMatrix out(static_cast<Eigen::Index>(path.size()), static_cast<Eigen::Index>(k));
    for (std::size_t r = 0; r < path.size(); ++r)
        for (std::size_t c = 0; c < k; ++c) out(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = path[r][c];
    return out;
}

}  // namespace

void init_refine(py::module_& m) {
    m.def(
        "_refine",
        [](const ScenarioHandle& h, const Eigen::Ref<const RowMatrix>& configurations, std::uint64_t seed,
           bool keep_end, double goal_tolerance, double time_limit, std::optional<std::size_t> max_queries) {
            Path path = rows_of(h, configurations);
            RefineOptions o;
            o.seed = seed;
            if (!keep_end) {
                o.goal = h.scenario.goal;
                o.goal_tolerance = goal_tolerance;
            }
            o.time_limit = time_limit;
            o.max_queries = max_queries;
            RefineResult result;
            {
                py::gil_scoped_release release;
                PathRefiner refiner(*h.checker, o);
                const std::string problem = refiner.validate_path(path);
                if (!problem.empty()) throw ScenarioError(problem);
                result = refiner.refine(path);
            }
            const RefineStats& s = result.stats;
            py::dict d;
            d["configurations"] = matrix_of(result.path, h.scenario.robot.dof());
            d["before"] = quality_dict(s.before);
            d["after"] = quality_dict(s.after);
            add_refinement_counts(d, s);
            d["out_of_budget"] = s.out_of_budget;
            d["seconds"] = s.seconds;
            return d;
        },
        py::arg("scenario"), py::arg("configurations"), py::arg("seed"), py::arg("keep_end"),
        py::arg("goal_tolerance"), py::arg("time_limit"), py::arg("max_queries"),
        "Refines a certified path; see hgaplan.refine.");

    m.def(
        "_direct_connection",
        [](const ScenarioHandle& h, const Eigen::VectorXd& from, std::uint64_t seed, double goal_tolerance,
           bool to_goal_configuration) -> std::optional<RowMatrix> {
            const std::size_t k = h.scenario.robot.dof();
            if (from.size() != static_cast<Eigen::Index>(k))
                throw ScenarioError("from: expected " + std::to_string(k) + " joint angles, got " +
                                    std::to_string(from.size()));
            if (to_goal_configuration && !h.scenario.goal_configuration)
                throw ScenarioError("goal_configuration: the scenario has none");
            std::vector<double> q(from.data(), from.data() + from.size());
            if (h.checker->collides(q.data())) throw ScenarioError("from: the configuration is not valid");
            DirectOptions o;
            o.seed = seed;
            std::optional<Path> path;
            {
                py::gil_scoped_release release;
                DirectConnector connector(*h.checker, o);
                path = connector.connect(q, h.scenario.goal, goal_tolerance,
                                         to_goal_configuration ? &*h.scenario.goal_configuration : nullptr);
            }
            if (!path) return std::nullopt;
            return matrix_of(*path, k);
        },
        py::arg("scenario"), py::arg("start"), py::arg("seed"), py::arg("goal_tolerance"),
        py::arg("to_goal_configuration"),
        "The planner's direct connection from `start` to the goal (one or two certified straight motions), "
        "or None.");
}

}  // namespace hgaplan::python
