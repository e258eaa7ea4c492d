// Scenario loading, kinematics and collision queries for Python, numpy in and out.
#include "common.hpp"

#include "hgaplan/collision/box2d_reference.hpp"
#include "hgaplan/errors.hpp"
#include "hgaplan/kinematics/forward.hpp"

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <iomanip>
#include <optional>
#include <sstream>

namespace py = pybind11;

namespace hgaplan::python {

const char* kind_name(Contact::Kind kind) {
    switch (kind) {
        case Contact::Kind::none: return "none";
        case Contact::Kind::wall: return "wall";
        case Contact::Kind::obstacle: return "obstacle";
        case Contact::Kind::self: return "self";
        case Contact::Kind::limits: return "limits";
    }
    return "none";
}

namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

Eigen::VectorXd configuration(const ScenarioHandle& h, const Eigen::Ref<const Eigen::VectorXd>& q) {
    if (static_cast<std::size_t>(q.size()) != h.scenario.robot.dof()) {
        throw ScenarioError("q: has " + std::to_string(q.size()) + " joint angles, the robot has " +
                            std::to_string(h.scenario.robot.dof()) + " joints");
    }
    return q;
}

void check_batch(const ScenarioHandle& h, const Eigen::Ref<const RowMatrix>& Q) {
    if (static_cast<std::size_t>(Q.cols()) != h.scenario.robot.dof()) {
        throw ScenarioError("Q: has " + std::to_string(Q.cols()) + " columns, the robot has " +
                            std::to_string(h.scenario.robot.dof()) + " joints");
    }
}

struct PyContact {
    bool collides;
    std::string kind;
    int link;
    int other;
    std::string reason;
};

// robot.max_velocity or max_acceleration for Python: None when not given.
std::optional<Eigen::VectorXd> rate_limits(const std::vector<double>& limits) {
    if (limits.empty()) return std::nullopt;
    return Eigen::Map<const Eigen::VectorXd>(limits.data(), static_cast<Eigen::Index>(limits.size())).eval();
}

RowMatrix ring_array(const std::vector<Vec2>& ring) {
    RowMatrix out(static_cast<Eigen::Index>(ring.size()), 2);
    for (std::size_t i = 0; i < ring.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = ring[i].transpose();
    return out;
}

}  // namespace

void init_scenario(py::module_& m) {
    py::class_<PyContact>(m, "Contact", R"pbdoc(What a configuration hits: kind is "none", "wall",
"obstacle", "self" or "limits"; link and other are 0-based (-1 when not applicable).)pbdoc")
        .def_readonly("collides", &PyContact::collides)
        .def_readonly("kind", &PyContact::kind)
        .def_readonly("link", &PyContact::link)
        .def_readonly("other", &PyContact::other)
        .def_readonly("reason", &PyContact::reason)
        .def("__bool__", [](const PyContact& c) { return c.collides; })
        .def("__repr__", [](const PyContact& c) { return "Contact(" + c.reason + ")"; });

    py::class_<ScenarioHandle, std::shared_ptr<ScenarioHandle>>(m, "Scenario", R"pbdoc(A validated scenario
with its collision checker. Build one with hgaplan.load_scenario().)pbdoc")
        .def_property_readonly("name", [](const ScenarioHandle& h) { return h.scenario.name; })
        .def_property_readonly("bounds", [](const ScenarioHandle& h) {
            const Bounds& b = h.scenario.workspace.bounds;
            return py::make_tuple(b.xmin, b.ymin, b.xmax, b.ymax);
        }, "(xmin, ymin, xmax, ymax)")
        .def_property_readonly("obstacles", [](const ScenarioHandle& h) {
            std::vector<RowMatrix> out;
            for (const Polygon& p : h.scenario.workspace.obstacles) out.push_back(ring_array(p.vertices));
            return out;
        }, "The obstacles as given: a list of (n, 2) arrays.")
        .def_property_readonly("obstacle_names", [](const ScenarioHandle& h) {
            std::vector<std::string> out;
            for (const Polygon& p : h.scenario.workspace.obstacles) out.push_back(p.name);
            return out;
        })
        .def_property_readonly("pieces", [](const ScenarioHandle& h) {
            std::vector<RowMatrix> out;
            for (const auto& ring : h.checker->pieces()) out.push_back(ring_array(ring));
            return out;
        }, "Convex pieces of the obstacles (at most 8 vertices, counter-clockwise).")
        .def_property_readonly("piece_owner", [](const ScenarioHandle& h) { return h.checker->piece_owner(); })
        .def_property_readonly("base", [](const ScenarioHandle& h) { return Eigen::Vector2d(h.scenario.robot.base); })
        .def_property_readonly("links", [](const ScenarioHandle& h) {
            return Eigen::Map<const Eigen::VectorXd>(h.scenario.robot.links.data(), static_cast<Eigen::Index>(h.scenario.robot.dof())).eval();
        })
        .def_property_readonly("width", [](const ScenarioHandle& h) { return h.scenario.robot.width; })
        .def_property_readonly("self_collision", [](const ScenarioHandle& h) { return h.scenario.robot.self_collision; })
        .def_property_readonly("joint_limits", [](const ScenarioHandle& h) {
            RowMatrix out(static_cast<Eigen::Index>(h.scenario.robot.dof()), 2);
            for (std::size_t i = 0; i < h.scenario.robot.dof(); ++i) {
                out(static_cast<Eigen::Index>(i), 0) = h.scenario.robot.limits[i].lo;
                out(static_cast<Eigen::Index>(i), 1) = h.scenario.robot.limits[i].hi;
            }
            return out;
        }, "(k, 2) array of [lo, hi] per joint, radians.")
        .def_property_readonly("max_velocity", [](const ScenarioHandle& h) { return rate_limits(h.scenario.robot.max_velocity); },
                               "Joint velocity limits, rad/s: a (k,) array, or None when the robot gives none.")
        .def_property_readonly("max_acceleration", [](const ScenarioHandle& h) { return rate_limits(h.scenario.robot.max_acceleration); },
                               "Joint acceleration limits, rad/s^2: a (k,) array, or None when the robot gives none.")
        .def_property_readonly("dof", [](const ScenarioHandle& h) { return h.scenario.robot.dof(); })
        .def_property_readonly("reach", [](const ScenarioHandle& h) { return h.scenario.robot.reach(); })
        .def_property_readonly("start", [](const ScenarioHandle& h) {
            return Eigen::Map<const Eigen::VectorXd>(h.scenario.start.data(), static_cast<Eigen::Index>(h.scenario.start.size())).eval();
        })
        .def_property_readonly("goal", [](const ScenarioHandle& h) { return Eigen::Vector2d(h.scenario.goal); })
        .def_property_readonly("goal_configuration", [](const ScenarioHandle& h) -> std::optional<Eigen::VectorXd> {
            if (!h.scenario.goal_configuration) return std::nullopt;
            const std::vector<double>& g = *h.scenario.goal_configuration;
            return Eigen::Map<const Eigen::VectorXd>(g.data(), static_cast<Eigen::Index>(g.size())).eval();
        }, "The posture to end in (k angles), or None: the goal is then the point alone.")
        .def_property_readonly("options_json", [](const ScenarioHandle& h) { return planner_options_to_json(h.scenario.options); },
                               "The planner options as a JSON object text, every option present.")
        .def("to_json", [](const ScenarioHandle& h) { return scenario_to_json(h.scenario); },
             "The scenario as format v1 JSON text.")
        .def("__repr__", [](const ScenarioHandle& h) {
            // Python's repr of the name: quotes, escapes and non-ASCII come out as Python writes them.
            const Scenario& s = h.scenario;
            std::ostringstream out;
            out << std::setprecision(6) << "Scenario(" << std::string(py::repr(py::str(s.name))) << ", " << s.robot.dof()
                << (s.robot.dof() == 1 ? " link" : " links") << " (reach " << s.robot.reach() << "), "
                << s.workspace.obstacles.size() << (s.workspace.obstacles.size() == 1 ? " obstacle" : " obstacles")
                << ", goal [" << s.goal.x() << ", " << s.goal.y() << "])";
            return out.str();
        })
        .def("forward", [](const ScenarioHandle& h, const Eigen::Ref<const Eigen::VectorXd>& q) {
            return JointPositions(forward(h.scenario.robot, configuration(h, q)));
        }, py::arg("q"), "Joint positions of configuration q: a (k+1, 2) array, base first, end effector last.")
        .def("forward_batch", [](const ScenarioHandle& h, const Eigen::Ref<const RowMatrix>& Q) {
            check_batch(h, Q);
            RowMatrix flat;
            {
                py::gil_scoped_release release;
                flat = forward_batch(h.scenario.robot, Q);
            }
            const auto n = static_cast<py::ssize_t>(Q.rows());
            const auto k1 = static_cast<py::ssize_t>(h.scenario.robot.dof() + 1);
            py::array_t<double> out({n, k1, py::ssize_t{2}});
            std::copy(flat.data(), flat.data() + flat.size(), out.mutable_data());
            return out;
        }, py::arg("Q"), "Joint positions of N configurations (N, k): an (N, k+1, 2) array.")
        .def("check", [](const ScenarioHandle& h, const Eigen::Ref<const Eigen::VectorXd>& q) {
            const Eigen::VectorXd c = configuration(h, q);
            const Contact contact = h.checker->check(c.data());
            return PyContact{contact.collides(), kind_name(contact.kind), contact.link, contact.other, h.checker->describe(contact)};
        }, py::arg("q"), "What configuration q hits (a Contact, falsy when q is valid).")
        .def("collides", [](const ScenarioHandle& h, const Eigen::Ref<const Eigen::VectorXd>& q) {
            const Eigen::VectorXd c = configuration(h, q);
            return h.checker->collides(c.data());
        }, py::arg("q"), "True when q leaves its limits or the bounds, touches an obstacle, or crosses itself.")
        .def("clearance", [](const ScenarioHandle& h, const Eigen::Ref<const Eigen::VectorXd>& q) {
            const Eigen::VectorXd c = configuration(h, q);
            return h.checker->clearance(c.data());
        }, py::arg("q"), "Distance from the arm to the nearest obstacle or wall (0 in contact).")
        .def("collides_batch", [](const ScenarioHandle& h, const Eigen::Ref<const RowMatrix>& Q) {
            check_batch(h, Q);
            Eigen::Matrix<bool, Eigen::Dynamic, 1> out(Q.rows());
            py::gil_scoped_release release;
            for (Eigen::Index n = 0; n < Q.rows(); ++n) out(n) = h.checker->collides(Q.row(n).data());
            return out;
        }, py::arg("Q"), "collides() for each row of an (N, k) array: an (N,) bool array.")
        .def("collides_soa", [](const ScenarioHandle& h,
                                const py::array_t<double, py::array::c_style | py::array::forcecast>& Q_soa) {
            const std::size_t k = h.scenario.robot.dof();
            auto shape_text = [&] {
                std::string t = "(";
                for (py::ssize_t d = 0; d < Q_soa.ndim(); ++d)
                    t += (d ? ", " : "") + std::to_string(Q_soa.shape(d));
                return t + (Q_soa.ndim() == 1 ? ",)" : ")");
            };
            if (Q_soa.ndim() != 2 || static_cast<std::size_t>(Q_soa.shape(0)) != k) {
                throw ScenarioError("Q_soa: needs shape (k, N) = (" + std::to_string(k) +
                                    ", N), one row per joint, got shape " + shape_text());
            }
            const std::size_t n = static_cast<std::size_t>(Q_soa.shape(1));
            py::array_t<bool> out(static_cast<py::ssize_t>(n));
            static_assert(sizeof(bool) == sizeof(std::uint8_t), "bool must be one byte");
            const double* in = Q_soa.data();
            auto* o = reinterpret_cast<std::uint8_t*>(out.mutable_data());
            {
                py::gil_scoped_release release;
                if (n > 0) h.checker->collides_batch(in, n, o);
            }
            return out;
        }, py::arg("Q_soa"), R"pbdoc(collides() for N configurations stored one row per joint (structure of
arrays): Q_soa[i, n] is joint i of configuration n, shape (k, N). An (N,) bool array, the same
answers as collides_batch(Q_soa.T) bit for bit, computed four configurations side by side
(CollisionChecker::collides_batch; one thread, GIL released). Q_soa is converted to a C-ordered
float64 array if it is not one.)pbdoc")
        .def("clearance_batch", [](const ScenarioHandle& h, const Eigen::Ref<const RowMatrix>& Q) {
            check_batch(h, Q);
            Eigen::VectorXd out(Q.rows());
            py::gil_scoped_release release;
            for (Eigen::Index n = 0; n < Q.rows(); ++n) out(n) = h.checker->clearance(Q.row(n).data());
            return out;
        }, py::arg("Q"), "clearance() for each row of an (N, k) array: an (N,) array.");

    m.def("box2d_reference_collides_batch", [](const ScenarioHandle& h, const Eigen::Ref<const RowMatrix>& Q) {
        check_batch(h, Q);
        const Box2DReferenceChecker reference(*h.checker);
        Eigen::Matrix<bool, Eigen::Dynamic, 1> out(Q.rows());
        py::gil_scoped_release release;
        for (Eigen::Index n = 0; n < Q.rows(); ++n) out(n) = reference.collides(Q.row(n).data());
        return out;
    }, py::arg("scenario"), py::arg("Q"), R"pbdoc(The benchmarks' yardstick: Box2D b2TestOverlap on every
link-piece and link-link pair, no broadphase, no early exit. Box2D's 0.01 skin per shape makes
near misses under ~0.02 units count as hits.)pbdoc");

    m.def("planner_options", [] {
        const char* types[] = {"bool", "int", "float", "str"};
        const py::module_ json = py::module_::import("json");
        py::list out;
        const py::object defaults = json.attr("loads")(planner_options_to_json(PlannerOptions{}));
        for (const OptionRecord& r : option_table()) {
            py::dict d;
            d["name"] = r.name;
            d["type"] = types[static_cast<int>(r.type)];
            d["optional"] = r.optional;
            d["default"] = defaults[r.name];
            d["range"] = r.range_text();
            d["flag"] = r.flag();
            d["summary"] = r.summary;
            d["description"] = r.description;
            if (r.type == OptionType::choice) d["choices"] = r.choices;
            out.append(d);
        }
        return out;
    }, R"pbdoc(The option table: one dict per planner option (name, type, optional, default, range,
flag, summary, description, and choices for a str option), in the documentation's order. The names are
the keyword arguments of hgaplan.plan and load_scenario and the keys of the planner block.)pbdoc");

    m.def("parse_scenario", [](const std::string& text) { return std::make_shared<ScenarioHandle>(parse_problem(text)); },
          py::arg("text"), "Parse and validate scenario JSON text. Raises ScenarioError.");
    m.def("load_scenario_file", [](const std::string& path) { return std::make_shared<ScenarioHandle>(load_problem(path)); },
          py::arg("path"), "Read, parse and validate a scenario file. Raises ScenarioError.");
}

}  // namespace hgaplan::python
