// The planner for Python: hgaplan.plan(...), Planner and Plan (metrics, timings, per-goal
// statistics and progress reports as dicts with the JSON document's keys). The GIL is released
// while C++ plans; the progress hook re-acquires it on the planning thread only (the thread
// that called plan; workers never touch Python) to run the user's callback and to check for
// Ctrl-C, which cancels the plan and raises KeyboardInterrupt.
#include "common.hpp"

#include "hgaplan/errors.hpp"
#include "hgaplan/planner/planner.hpp"
#include "hgaplan/planner/trajectory.hpp"

#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <chrono>
#include <iomanip>
#include <optional>
#include <sstream>

namespace py = pybind11;

namespace hgaplan::python {
namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

RowMatrix points(const std::vector<Vec2>& ps) {
    RowMatrix out(static_cast<Eigen::Index>(ps.size()), 2);
    for (std::size_t i = 0; i < ps.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = ps[i].transpose();
    return out;
}

const char* event_name(Progress::Event e) {
    switch (e) {
        case Progress::Event::global_done: return "global_done";
        case Progress::Event::goal_started: return "goal_started";
        case Progress::Event::generation: return "generation";
        case Progress::Event::goal_finished: return "goal_finished";
        case Progress::Event::verified: return "verified";
    }
    return "?";
}

py::dict progress_dict(const Progress& p) {
    using P = Progress;
    py::dict d;
    d["event"] = event_name(p.event);
    put_fields(d, p, field("goal_index", &P::goal_index), field("goal_count", &P::goal_count),
               field("generation", &P::generation), field("best_distance", &P::best_distance),
               field("best_valid", &P::best_valid), field("reached", &P::reached), field("connected", &P::connected),
               field("elapsed", &P::elapsed));
    return d;
}

py::dict goal_dict(const GoalStats& g) {
    using G = GoalStats;
    py::dict d;
    put_fields(d, g, field("generations", &G::generations), field("evaluations", &G::evaluations),
               field("best_fitness", &G::best_fitness), field("reached", &G::reached), field("distance", &G::distance),
               field("valid", &G::valid), field("seconds", &G::seconds));
    return d;
}

}  // namespace

py::dict quality_dict(const PathQuality& q) {
    using Q = PathQuality;
    py::dict d;
    put_fields(d, q, field("total_joint_change", &Q::total_joint_change),
               field("joint_path_length", &Q::joint_path_length),
               field("end_effector_path_length", &Q::end_effector_path_length),
               field("max_joint_change", &Q::max_joint_change), field("average_variation", &Q::average_variation),
               field("waypoints", &Q::waypoints));
    return d;
}

namespace {

// The trajectory's part of the metrics (what measure_trajectory fills).
py::dict trajectory_dict(const PlanMetrics& m) {
    using M = PlanMetrics;
    py::dict d;
    put_fields(d, m, field("link_variation", &M::link_variation), field("average_variation", &M::average_variation),
               field("joint_variation", &M::joint_variation), field("total_joint_change", &M::total_joint_change),
               field("joint_path_length", &M::joint_path_length), field("max_joint_change", &M::max_joint_change),
               field("end_effector_path_length", &M::end_effector_path_length),
               field("min_clearance", &M::min_clearance), field("invalid_configurations", &M::invalid_configurations),
               field("invalid_motions", &M::invalid_motions));
    return d;
}

// The same keys as the "metrics" object of the JSON document.
py::dict metrics_dict(const PlanMetrics& m) {
    using M = PlanMetrics;
    py::dict d = trajectory_dict(m);
    put_fields(d, m, field("goals_reached", &M::goals_reached), field("total_generations", &M::total_generations),
               field("total_evaluations", &M::total_evaluations), field("backtracks", &M::backtracks),
               field("evaluations_per_second", &M::evaluations_per_second),
               field("before_refinement", &M::before_refinement));
    return d;
}

py::dict refinement_dict(const RefinementReport& r) {
    py::dict d;
    d["ran"] = r.ran;
    add_refinement_counts(d, r);
    return d;
}

py::dict timings_dict(const PlanTimings& t) {
    using T = PlanTimings;
    py::dict d;
    put_fields(d, t, field("direct_seconds", &T::direct_seconds), field("global_seconds", &T::global_seconds),
               field("local_seconds", &T::local_seconds), field("refine_seconds", &T::refine_seconds),
               field("verify_seconds", &T::verify_seconds), field("total_seconds", &T::total_seconds));
    return d;
}

PlannerOptions options_with(PlannerOptions base, const std::optional<std::string>& overrides) {
    if (overrides) apply_planner_options(base, *overrides, "planner");
    base.validate();
    return base;
}

// Runs planner.plan with the GIL released. `progress` is None or a callable taking a Progress.
// The problem's checker is the Scenario object's: nothing is validated or partitioned again.
// The hooks of a plan called from Python: `progress` (None or a callable taking a Progress
// dict) must outlive the returned control, which refers to it (no copy: copying a Python object
// takes the GIL, which the planning thread does not hold).
PlanControl python_control(const py::object& progress);

Plan run(Planner& planner, const Problem& problem, const py::object& progress) {
    PlanControl control = python_control(progress);
    py::gil_scoped_release release;
    return planner.plan(problem, control);
}

// planner.plan_many with the GIL released (the goals read from Python by goals_of).
std::vector<Plan> run_many(Planner& planner, const Problem& problem, const std::vector<Planner::Goal>& goals,
                           const py::object& progress) {
    PlanControl control = python_control(progress);
    py::gil_scoped_release release;
    return planner.plan_many(problem, goals, control);
}

// The goals of plan_many from Python: rows of (x, y), or dicts {"goal": [x, y],
// "goal_configuration": [...]} (the scenario format's keys).
std::vector<Planner::Goal> goals_of(const py::handle& goals) {
    std::vector<Planner::Goal> out;
    std::size_t i = 0;
    for (const py::handle& g : goals) {
        Planner::Goal goal;
        const std::string where = "goals[" + std::to_string(i++) + "]";
        py::object point = py::reinterpret_borrow<py::object>(g);
        if (py::isinstance<py::dict>(g)) {
            const py::dict d = py::reinterpret_borrow<py::dict>(g);
            for (const auto& item : d) {
                const std::string key = py::str(item.first);
                if (key != "goal" && key != "goal_configuration")
                    throw ScenarioError(where + ": unknown key \"" + key + "\" (expected goal, goal_configuration)");
            }
            if (!d.contains("goal")) throw ScenarioError(where + ": missing required key \"goal\"");
            point = d["goal"];
            if (d.contains("goal_configuration") && !d["goal_configuration"].is_none()) {
                try {
                    goal.configuration = d["goal_configuration"].cast<std::vector<double>>();
                } catch (const py::cast_error&) {
                    throw ScenarioError(where + ".goal_configuration: expected a list of joint angles");
                }
            }
        }
        std::vector<double> xy;
        try {
            xy = point.cast<std::vector<double>>();
        } catch (const py::cast_error&) {
            throw ScenarioError(where + ": expected a point [x, y]");
        }
        if (xy.size() != 2) throw ScenarioError(where + ": expected a point [x, y], got " + std::to_string(xy.size()) + " numbers");
        goal.point = Vec2(xy[0], xy[1]);
        out.push_back(std::move(goal));
    }
    return out;
}

PlanControl python_control(const py::object& progress) {
    using Clock = std::chrono::steady_clock;
    // Generation events come many times a second: the callback and the signal check see them
    // at most every 20 ms; every other event always.
    constexpr auto interval = std::chrono::milliseconds(20);
    const bool has_callback = !progress.is_none();
    PlanControl control;
    auto last = std::make_shared<Clock::time_point>(Clock::now());
    control.progress = [last, has_callback, &progress, interval](const Progress& p) {
        const Clock::time_point now = Clock::now();
        if (p.event == Progress::Event::generation && now - *last < interval) return;
        *last = now;
        py::gil_scoped_acquire gil;
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // Ctrl-C: KeyboardInterrupt
        if (has_callback) progress(progress_dict(p));
    };
    return control;
}

}  // namespace

void init_planner(py::module_& m) {
    py::enum_<PlanStatus>(m, "PlanStatus", R"pbdoc(How a plan ended (Plan.status; "status" in the plan's JSON).
Branch on this, not on the text of Plan.reason.)pbdoc")
        .value("success", PlanStatus::success)
        .value("invalid_start", PlanStatus::invalid_start, "the start touches an obstacle, a wall or itself")
        .value("no_route", PlanStatus::no_route, "the goal's free region is not connected to the start's")
        .value("unreachable", PlanStatus::unreachable, "an IG is out of reach for the arm's body")
        .value("no_valid_configuration", PlanStatus::no_valid_configuration,
               "an IG had no valid configuration: the chain of motions broke there")
        .value("goals_not_reached", PlanStatus::goals_not_reached, "some IGs were left outside the tolerance")
        .value("no_goal_posture", PlanStatus::no_goal_posture,
               "the chain failed and no valid posture on the goal was found to plan back from")
        .value("time_limit", PlanStatus::time_limit, "the time limit stopped planning or the re-check")
        .value("invalid_on_recheck", PlanStatus::invalid_on_recheck,
               "configurations or motions fail the independent re-check");
    py::class_<Plan>(m, "Plan", R"pbdoc(The result of a plan. success means every intermediate goal
was reached and every configuration and motion is valid on re-check; otherwise reason says why.)pbdoc")
        .def_readonly("success", &Plan::success)
        .def_readonly("status", &Plan::status, "How the plan ended: a PlanStatus.")
        .def_readonly("reason", &Plan::reason)
        .def_property_readonly("configurations", [](const Plan& p) { return RowMatrix(p.configurations); },
                               "(m, k) array, radians: the path to follow, the start first, joined by straight "
                               "joint-space motions (refined when refinement ran, else chain_configurations).")
        .def_property_readonly("chain_configurations", [](const Plan& p) { return RowMatrix(p.chain_configurations); },
                               "(n+1, k) array: the path as planned, before refinement: the start, one row per IG "
                               "reached (on intermediate_goals[i - 1]), then connection_rows rows of a direct "
                               "connection to the goal, if one ended the plan.")
        .def_readonly("connection_rows", &Plan::connection_rows,
                      "Rows at the end of chain_configurations that a direct connection added (0, 1 or 2).")
        .def_readonly("method", &Plan::method,
                      "How the path was found: \"direct\", \"walk\", \"chain\", \"walk+direct\" or \"chain+direct\".")
        .def_property_readonly("refinement", [](const Plan& p) { return refinement_dict(p.refinement); },
                               "What refinement did: ran, attempts, accepted, motion_checks, queries, rounds, "
                               "timed_out.")
        .def_property_readonly("intermediate_goals", [](const Plan& p) { return points(p.intermediate_goals); },
                               "(n, 2) array.")
        .def_property_readonly("route", [](const Plan& p) { return points(p.route); }, "(m, 2) array.")
        .def_property_readonly("free_links", [](const Plan& p) {
            py::array_t<double> out({static_cast<py::ssize_t>(p.free_links.size()), py::ssize_t(2), py::ssize_t(2)});
            auto a = out.mutable_unchecked<3>();
            for (std::size_t i = 0; i < p.free_links.size(); ++i) {
                const auto ii = static_cast<py::ssize_t>(i);
                a(ii, 0, 0) = p.free_links[i].a.x();
                a(ii, 0, 1) = p.free_links[i].a.y();
                a(ii, 1, 0) = p.free_links[i].b.x();
                a(ii, 1, 1) = p.free_links[i].b.y();
            }
            return out;
        }, "(M, 2, 2) array of free-link segments.")
        .def_property_readonly("per_goal", [](const Plan& p) {
            py::list out;
            for (const GoalStats& g : p.per_goal) out.append(goal_dict(g));
            return out;
        }, "Per IG: a dict with generations, evaluations, best_fitness, reached, distance, valid, seconds.")
        .def_property_readonly("generations", [](const Plan& p) {
            Eigen::Matrix<std::int64_t, Eigen::Dynamic, 1> g(static_cast<Eigen::Index>(p.per_goal.size()));
            for (std::size_t i = 0; i < p.per_goal.size(); ++i) g(static_cast<Eigen::Index>(i)) = static_cast<std::int64_t>(p.per_goal[i].generations);
            return g;
        }, "Generations per IG, as an array.")
        .def_property_readonly("metrics", [](const Plan& p) { return metrics_dict(p.metrics); },
                               R"pbdoc(A dict with the keys of the JSON document's "metrics": link_variation (the
paper's average variation of each link's absolute angle between contiguous configurations, an
array), average_variation, joint_variation, total_joint_change, joint_path_length, max_joint_change,
end_effector_path_length, min_clearance, invalid_configurations, invalid_motions, goals_reached,
total_generations, total_evaluations, backtracks, evaluations_per_second, and before_refinement (the
measures of chain_configurations: total_joint_change, joint_path_length, end_effector_path_length,
max_joint_change, average_variation, waypoints).)pbdoc")
        .def_property_readonly("timings", [](const Plan& p) { return timings_dict(p.timings); },
                               "A dict: direct_seconds, global_seconds, local_seconds, refine_seconds, "
                               "verify_seconds, total_seconds.")
        .def_property_readonly("options_json", [](const Plan& p) { return planner_options_to_json(p.options); })
        .def_property_readonly("options", [](const Plan& p) {
            return py::module_::import("json").attr("loads")(planner_options_to_json(p.options));
        }, "Every option as used (goal_tolerance and ig_spacing resolved), as a dict.")
        .def("to_json", &Plan::to_json, py::arg("indent") = 2,
             "The result document, the same as hga_plan plan writes (indent < 0: one line).")
        .def("__bool__", [](const Plan& p) { return p.success; })
        .def("__repr__", [](const Plan& p) {
            std::ostringstream out;
            out << std::setprecision(3) << "Plan(success=" << (p.success ? "True" : "False");
            if (!p.success) out << ", reason=" << std::string(py::repr(py::str(p.reason)));
            out << ", " << p.metrics.goals_reached << " of " << p.intermediate_goals.size() << " IGs reached, "
                << p.configurations.rows() << (p.configurations.rows() == 1 ? " configuration, " : " configurations, ")
                << p.timings.total_seconds << " s)";
            return out.str();
        });

    py::class_<Planner>(m, "Planner", R"pbdoc(A planner with fixed options and its own thread pool, reusable
for many scenarios. Its options replace the scenario's planner block. Calls on one Planner are
serialised; use one per thread to plan in parallel.)pbdoc")
        .def(py::init([](const std::optional<std::string>& options_json) {
                 return std::make_unique<Planner>(options_with(PlannerOptions{}, options_json));
             }),
             py::arg("options_json") = py::none(),
             "options_json: a JSON object of options over the defaults, e.g. '{\"seed\": 3}'.")
        .def_property_readonly("options_json", [](const Planner& p) { return planner_options_to_json(p.options()); })
        .def("plan", [](Planner& planner, const ScenarioHandle& h, const py::object& progress) {
                 return run(planner, h.problem, progress);
             },
             py::arg("scenario"), py::arg("progress") = py::none(),
             R"pbdoc(Plans the scenario. progress, if given, is called on this thread with a dict: event
("global_done", "goal_started", "generation" at most every 20 ms, "goal_finished", "verified"),
goal_index (0-based), goal_count, generation, best_distance, best_valid, reached, connected (a direct connection reached the goal), elapsed
(seconds). Ctrl-C cancels the plan and raises KeyboardInterrupt.)pbdoc")
        .def("plan_many", [](Planner& planner, const ScenarioHandle& h, const py::object& goals, const py::object& progress) {
                 return run_many(planner, h.problem, goals_of(goals), progress);
             },
             py::arg("scenario"), py::arg("goals"), py::arg("progress") = py::none(),
             R"pbdoc(Plans the scenario once for each goal (rows of (x, y), or dicts with "goal" and optionally
"goal_configuration"), from its start, in order: a list of Plans, each the plan that plan() gives for
that goal. The checker and the workspace's decompositions are made once and shared. A bad goal
raises ScenarioError naming it (goals[3]: ...) before anything is planned.)pbdoc");

    m.def("_plan_many", [](const ScenarioHandle& h, const py::object& goals, const std::optional<std::string>& options_json,
                           const py::object& progress) {
              const std::vector<Planner::Goal> wanted = goals_of(goals);  // a bad goal raises first
              Planner planner(options_with(h.scenario.options, options_json));
              return run_many(planner, h.problem, wanted, progress);
          },
          py::arg("scenario"), py::arg("goals"), py::arg("options_json") = py::none(), py::arg("progress") = py::none(),
          "Plans the scenario for each goal with its options, overridden by options_json; see hgaplan.plan_many.");

    m.def("measure_trajectory", [](const ScenarioHandle& h, const Eigen::Ref<const RowMatrix>& configurations) {
        if (configurations.cols() != static_cast<Eigen::Index>(h.scenario.robot.dof()))
            throw ScenarioError("configurations: expected rows of " + std::to_string(h.scenario.robot.dof()) +
                                " joint angles, got " + std::to_string(configurations.cols()));
        std::vector<std::vector<double>> configs;
        for (Eigen::Index r = 0; r < configurations.rows(); ++r) {
            std::vector<double> row(static_cast<std::size_t>(configurations.cols()));
            for (Eigen::Index c = 0; c < configurations.cols(); ++c) row[static_cast<std::size_t>(c)] = configurations(r, c);
            configs.push_back(std::move(row));
        }
        PlanMetrics metrics;
        {
            py::gil_scoped_release release;
            measure_trajectory(*h.checker, configs, metrics);
        }
        py::dict d = trajectory_dict(metrics);
        d["waypoints"] = configs.size();
        return d;
    }, py::arg("scenario"), py::arg("configurations"),
       R"pbdoc(The planner's re-check and quality metrics of a trajectory ((n, k) configurations joined by
straight joint-space motions, each certified by check_motion): the trajectory keys of Plan.metrics
(link_variation ... invalid_motions) and waypoints. The same C++ code measures hga's plans and
hga_ompl's paths.)pbdoc");

    m.def("_plan", [](const ScenarioHandle& h, const std::optional<std::string>& options_json, const py::object& progress) {
              Planner planner(options_with(h.scenario.options, options_json));
              return run(planner, h.problem, progress);
          },
          py::arg("scenario"), py::arg("options_json") = py::none(), py::arg("progress") = py::none(),
          "Plans with the scenario's options, overridden by options_json. See hgaplan.plan.");
}

}  // namespace hgaplan::python
