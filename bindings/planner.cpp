// The planner for Python: hgaplan.plan(...), Planner, Plan and Progress. The GIL is released
// while C++ plans; the progress hook re-acquires it on the planning thread only (the thread
// that called plan; workers never touch Python) to run the user's callback and to check for
// Ctrl-C, which cancels the plan and raises KeyboardInterrupt.
#include "common.hpp"

#include "hgaplan/errors.hpp"
#include "hgaplan/planner/planner.hpp"

#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <chrono>
#include <optional>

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

PlannerOptions options_with(PlannerOptions base, const std::optional<std::string>& overrides) {
    if (overrides) apply_planner_options(base, *overrides, "planner");
    base.validate();
    return base;
}

// Runs planner.plan with the GIL released. `progress` is None or a callable taking a Progress.
Plan run(Planner& planner, const Scenario& scenario, const py::object& progress) {
    using Clock = std::chrono::steady_clock;
    // Generation events come many times a second: the callback and the signal check see them
    // at most every 20 ms; every other event always.
    constexpr auto interval = std::chrono::milliseconds(20);
    Clock::time_point last = Clock::now();
    const bool has_callback = !progress.is_none();
    PlanControl control;
    control.progress = [&](const Progress& p) {
        const Clock::time_point now = Clock::now();
        if (p.event == Progress::Event::generation && now - last < interval) return;
        last = now;
        py::gil_scoped_acquire gil;
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // Ctrl-C: KeyboardInterrupt
        if (has_callback) progress(p);
    };
    py::gil_scoped_release release;
    return planner.plan(scenario, control);
}

}  // namespace

void init_planner(py::module_& m) {
    py::class_<Progress>(m, "Progress", R"pbdoc(A progress report passed to the callback of plan().

event is "global_done", "goal_started", "generation" (at most every 20 ms), "goal_finished" or
"verified"; goal_index is 0-based.)pbdoc")
        .def_property_readonly("event", [](const Progress& p) { return event_name(p.event); })
        .def_readonly("goal_index", &Progress::goal_index)
        .def_readonly("goal_count", &Progress::goal_count)
        .def_readonly("generation", &Progress::generation)
        .def_readonly("best_distance", &Progress::best_distance)
        .def_readonly("best_valid", &Progress::best_valid)
        .def_readonly("reached", &Progress::reached)
        .def_readonly("elapsed", &Progress::elapsed, "Seconds since the plan started.")
        .def("__repr__", [](const Progress& p) {
            return "Progress(" + std::string(event_name(p.event)) + ", goal " + std::to_string(p.goal_index + 1) +
                   " of " + std::to_string(p.goal_count) + ", generation " + std::to_string(p.generation) + ")";
        });

    py::class_<GoalStats>(m, "GoalStats", "The GA's run for one intermediate goal.")
        .def_readonly("generations", &GoalStats::generations)
        .def_readonly("evaluations", &GoalStats::evaluations)
        .def_readonly("best_fitness", &GoalStats::best_fitness)
        .def_readonly("distance", &GoalStats::distance)
        .def_readonly("valid", &GoalStats::valid)
        .def_readonly("reached", &GoalStats::reached)
        .def_readonly("seconds", &GoalStats::seconds)
        .def("__repr__", [](const GoalStats& g) {
            return "GoalStats(generations=" + std::to_string(g.generations) + ", reached=" +
                   (g.reached ? "True" : "False") + ")";
        });

    py::class_<PlanMetrics>(m, "PlanMetrics", R"pbdoc(Quality of a trajectory (radians and workspace units).
link_variation is the paper's average variation of each link's absolute angle between
contiguous configurations (Figures 8, 9, 12).)pbdoc")
        .def_readonly("link_variation", &PlanMetrics::link_variation)
        .def_readonly("average_variation", &PlanMetrics::average_variation)
        .def_readonly("joint_variation", &PlanMetrics::joint_variation)
        .def_readonly("total_joint_change", &PlanMetrics::total_joint_change)
        .def_readonly("max_joint_change", &PlanMetrics::max_joint_change)
        .def_readonly("end_effector_path_length", &PlanMetrics::end_effector_path_length)
        .def_readonly("min_clearance", &PlanMetrics::min_clearance)
        .def_readonly("invalid_configurations", &PlanMetrics::invalid_configurations)
        .def_readonly("invalid_motions", &PlanMetrics::invalid_motions)
        .def_readonly("goals_reached", &PlanMetrics::goals_reached)
        .def_readonly("total_generations", &PlanMetrics::total_generations)
        .def_readonly("total_evaluations", &PlanMetrics::total_evaluations)
        .def_readonly("evaluations_per_second", &PlanMetrics::evaluations_per_second);

    py::class_<PlanTimings>(m, "PlanTimings", "Wall-clock seconds of each stage.")
        .def_readonly("global_seconds", &PlanTimings::global_seconds)
        .def_readonly("local_seconds", &PlanTimings::local_seconds)
        .def_readonly("verify_seconds", &PlanTimings::verify_seconds)
        .def_readonly("total_seconds", &PlanTimings::total_seconds);

    py::class_<Plan>(m, "Plan", R"pbdoc(The result of a plan. success means every intermediate goal
was reached and every configuration and motion is valid on re-check; otherwise reason says why.)pbdoc")
        .def_readonly("success", &Plan::success)
        .def_readonly("reason", &Plan::reason)
        .def_property_readonly("configurations", [](const Plan& p) { return RowMatrix(p.configurations); },
                               "(n+1, k) array: the start, then one configuration per IG, radians.")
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
        .def_readonly("per_goal", &Plan::per_goal)
        .def_property_readonly("generations", [](const Plan& p) {
            Eigen::Matrix<std::int64_t, Eigen::Dynamic, 1> g(static_cast<Eigen::Index>(p.per_goal.size()));
            for (std::size_t i = 0; i < p.per_goal.size(); ++i) g(static_cast<Eigen::Index>(i)) = static_cast<std::int64_t>(p.per_goal[i].generations);
            return g;
        }, "Generations per IG, as an array.")
        .def_readonly("metrics", &Plan::metrics)
        .def_readonly("timings", &Plan::timings)
        .def_property_readonly("options_json", [](const Plan& p) { return planner_options_to_json(p.options); })
        .def_property_readonly("options", [](const Plan& p) {
            return py::module_::import("json").attr("loads")(planner_options_to_json(p.options));
        }, "Every option as used (goal_tolerance and ig_spacing resolved), as a dict.")
        .def("to_json", &Plan::to_json, py::arg("indent") = 2,
             "The result document, the same as hga_plan plan writes (indent < 0: one line).")
        .def("__bool__", [](const Plan& p) { return p.success; })
        .def("__repr__", [](const Plan& p) {
            return std::string("Plan(success=") + (p.success ? "True" : "False") + ", configurations=" +
                   std::to_string(p.configurations.rows()) + (p.reason.empty() ? "" : ", reason='" + p.reason + "'") + ")";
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
                 return run(planner, h.scenario, progress);
             },
             py::arg("scenario"), py::arg("progress") = py::none(),
             "Plans the scenario; progress(Progress) is called on this thread. Ctrl-C raises KeyboardInterrupt.");

    m.def("_plan", [](const ScenarioHandle& h, const std::optional<std::string>& options_json, const py::object& progress) {
              Scenario scenario = h.scenario;
              scenario.options = options_with(scenario.options, options_json);
              Planner planner(scenario.options);
              return run(planner, scenario, progress);
          },
          py::arg("scenario"), py::arg("options_json") = py::none(), py::arg("progress") = py::none(),
          "Plans with the scenario's options, overridden by options_json. See hgaplan.plan.");
}

}  // namespace hgaplan::python
