// The global path planner for Python: MAKLINK decomposition, route, intermediate goals.
// Thin: conversion to numpy at the boundary, the GIL released around the geometry.
#include "common.hpp"

#include "hgaplan/planner/global_stage.hpp"

#include "hgaplan/errors.hpp"
#include "hgaplan/global/backbone.hpp"
#include "hgaplan/global/global_planner.hpp"
#include "hgaplan/kinematics/forward.hpp"

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

namespace py = pybind11;

namespace hgaplan::python {
namespace {

using PointArray = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;

py::array_t<double> points_array(const std::vector<Vec2>& pts) {
    py::array_t<double> out({static_cast<py::ssize_t>(pts.size()), static_cast<py::ssize_t>(2)});
    auto a = out.mutable_unchecked<2>();
    for (std::size_t i = 0; i < pts.size(); ++i) {
        a(i, 0) = pts[i].x();
        a(i, 1) = pts[i].y();
    }
    return out;
}

// A route name, as the option table reads planner.route.
RouteKind route_kind(const std::string& name) {
    const OptionRecord& route = *find_option("route");
    const std::string* choice = route.find_choice(name);
    if (!choice) throw ScenarioError("route must be " + route.choices_text() + ", got \"" + name + "\"");
    PlannerOptions options;
    route.set(options, *choice);
    return options.global.route;
}

Workspace make_workspace(const std::vector<double>& bounds, const std::vector<PointArray>& obstacles) {
    if (bounds.size() != 4) throw ScenarioError("bounds: expected [xmin, ymin, xmax, ymax]");
    Workspace ws;
    ws.bounds = Bounds{bounds[0], bounds[1], bounds[2], bounds[3]};
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
        Polygon p;
        for (Eigen::Index r = 0; r < obstacles[i].rows(); ++r) p.vertices.emplace_back(obstacles[i](r, 0), obstacles[i](r, 1));
        ws.obstacles.push_back(std::move(p));
    }
    return ws;
}

std::vector<Vec2> to_points(const Eigen::Ref<const PointArray>& points) {
    std::vector<Vec2> out;
    for (Eigen::Index i = 0; i < points.rows(); ++i) out.emplace_back(points(i, 0), points(i, 1));
    return out;
}

Channel make_channel(const Decomposition& d, int first_region, const std::vector<int>& links) {
    if (first_region < 0 || first_region >= static_cast<int>(d.regions.size()))
        throw ScenarioError("first_region: " + std::to_string(first_region) + " is not a region of the decomposition");
    Channel c;
    c.first_region = first_region;
    for (std::size_t i = 0; i < links.size(); ++i) {
        const int l = links[i];
        if (l < 0 || l >= static_cast<int>(d.edges.size()) ||
            (d.edges[l].region_a != c.region() && d.edges[l].region_b != c.region()))
            throw ScenarioError("links[" + std::to_string(i) + "]: link " + std::to_string(l) + " does not bound region " +
                                std::to_string(c.region()));
        c.cross(d, l);
    }
    return c;
}

}  // namespace

void init_global(py::module_& m) {
    py::class_<Decomposition>(m, "Decomposition", R"pbdoc(The free space cut into convex regions by MAKLINK
free links (the paper's Figures 2 and 3): regions are the vertices of the graph G, free links its
edges. Build one with hgaplan.decompose().)pbdoc")
        .def_property_readonly("free_links", [](const Decomposition& d) {
            py::array_t<double> out({static_cast<py::ssize_t>(d.free_links.size()), static_cast<py::ssize_t>(2),
                                     static_cast<py::ssize_t>(2)});
            auto a = out.mutable_unchecked<3>();
            for (std::size_t i = 0; i < d.free_links.size(); ++i) {
                a(i, 0, 0) = d.free_links[i].a.x();
                a(i, 0, 1) = d.free_links[i].a.y();
                a(i, 1, 0) = d.free_links[i].b.x();
                a(i, 1, 1) = d.free_links[i].b.y();
            }
            return out;
        }, "Free links as an (M, 2, 2) array: link i joins [i, 0] and [i, 1].")
        .def_property_readonly("regions", [](const Decomposition& d) {
            py::list out;
            for (const auto& r : d.regions) out.append(points_array(r));
            return out;
        }, "Convex regions: a list of (n, 2) vertex arrays, counter-clockwise.")
        .def_property_readonly("edges", [](const Decomposition& d) {
            py::array_t<int> out({static_cast<py::ssize_t>(d.edges.size()), static_cast<py::ssize_t>(3)});
            auto a = out.mutable_unchecked<2>();
            for (std::size_t i = 0; i < d.edges.size(); ++i) {
                a(i, 0) = d.edges[i].region_a;
                a(i, 1) = d.edges[i].region_b;
                a(i, 2) = d.edges[i].link;
            }
            return out;
        }, "Graph edges as an (M, 3) int array of [region_a, region_b, free_link_index]; row i is link i.")
        .def_property_readonly("adjacency", [](const Decomposition& d) {
            std::vector<std::vector<int>> adj(d.regions.size());
            for (const RegionEdge& e : d.edges) {
                if (e.region_a < 0 || e.region_b < 0) continue;
                adj[e.region_a].push_back(e.region_b);
                adj[e.region_b].push_back(e.region_a);
            }
            for (auto& a : adj) {
                std::sort(a.begin(), a.end());
                a.erase(std::unique(a.begin(), a.end()), a.end());
            }
            return adj;
        }, "For each region, the sorted indices of the regions sharing a free link with it.")
        .def_property_readonly("region_count", [](const Decomposition& d) { return d.regions.size(); })
        .def_property_readonly("link_count", [](const Decomposition& d) { return d.free_links.size(); })
        .def("locate", [](const Decomposition& d, const Eigen::Vector2d& p) { return d.locate(p); }, py::arg("point"),
             "Index of the region whose closed area holds point (the lowest if on a shared link), or -1.")
        .def("__repr__", [](const Decomposition& d) {
            return "Decomposition(" + std::to_string(d.regions.size()) + " regions, " + std::to_string(d.free_links.size()) +
                   " free links)";
        });

    py::class_<Route>(m, "Route", "The end-effector route (the paper's Figure 4).")
        .def_readonly("regions", &Route::regions, "Regions visited, start region first.")
        .def_readonly("links", &Route::links, "Free links crossed, in order.")
        .def_property_readonly("points", [](const Route& r) { return points_array(r.points); },
                               "The polyline as an (n, 2) array: start, one crossing per link, goal.")
        .def_readonly("length", &Route::length)
        .def("__repr__", [](const Route& r) {
            return "Route(" + std::to_string(r.links.size()) + " links, length " + std::to_string(r.length) + ")";
        });

    py::class_<GlobalPath>(m, "GlobalPath", "Everything the global planner produces for one query.")
        .def_readonly("decomposition", &GlobalPath::decomposition)
        .def_readonly("start_region", &GlobalPath::start_region, "-1 when the start is not in free space.")
        .def_readonly("goal_region", &GlobalPath::goal_region, "-1 when the goal is not in free space.")
        .def_property_readonly("route", [](const GlobalPath& p) -> std::optional<Route> {
            if (!p.found()) return std::nullopt;
            return p.route;
        }, "The Route, or None when the goal's region is not connected to the start's.")
        .def_property_readonly("intermediate_goals", [](const GlobalPath& p) { return points_array(p.intermediate_goals); },
                               "IG_1..IG_n as an (n, 2) array; the last is the goal.")
        .def_property_readonly("found", &GlobalPath::found)
        .def("__repr__", [](const GlobalPath& p) {
            return "GlobalPath(found=" + std::string(p.found() ? "True" : "False") + ", " +
                   std::to_string(p.route.links.size()) + " links, " + std::to_string(p.intermediate_goals.size()) + " IGs)";
        });

    m.def("decompose", [](const ScenarioHandle& h) {
        py::gil_scoped_release release;
        return decompose(h.scenario.workspace);
    }, py::arg("scenario"), R"pbdoc(MAKLINK decomposition of a scenario's free space.)pbdoc");
    m.def("decompose", [](const std::vector<double>& bounds, const std::vector<PointArray>& obstacles) {
        const Workspace ws = make_workspace(bounds, obstacles);
        py::gil_scoped_release release;
        return decompose(ws);
    }, py::arg("bounds"), py::arg("obstacles"), R"pbdoc(MAKLINK decomposition of the rectangle
bounds = (xmin, ymin, xmax, ymax) minus the obstacles, each an (n, 2) array of a simple polygon
(either orientation; they may touch or overlap). Raises ScenarioError for a bad polygon.)pbdoc");

    m.def("decompose_with_stats", [](const std::vector<double>& bounds, const std::vector<PointArray>& obstacles) {
        const Workspace ws = make_workspace(bounds, obstacles);
        DecompositionStats st;
        Decomposition d;
        {
            py::gil_scoped_release release;
            d = decompose(ws, st);
        }
        py::dict stats;
        stats["corners"] = st.corners;
        stats["reflex_corners"] = st.reflex_corners;
        stats["paper_links"] = st.paper_links;
        stats["repair_links"] = st.repair_links;
        stats["unresolved_corners"] = st.unresolved_corners;
        return py::make_tuple(d, stats);
    }, py::arg("bounds"), py::arg("obstacles"), R"pbdoc(decompose() on raw geometry, with what it did:
(Decomposition, {"corners", "reflex_corners", "paper_links", "repair_links", "unresolved_corners"}).)pbdoc");

    m.def("find_route", [](const Decomposition& d, const Eigen::Vector2d& start, const Eigen::Vector2d& goal,
                           const std::string& kind, double margin) {
        const RouteKind k = route_kind(kind);
        py::gil_scoped_release release;
        return find_route(d, start, goal, k, margin);
    }, py::arg("decomposition"), py::arg("start"), py::arg("goal"), py::arg("kind") = "midpoint",
          py::arg("margin") = kDefaultRouteMargin, R"pbdoc(Shortest route from start to goal through free
links: kind "midpoint" (the paper: through link midpoints) or "optimised" (the same links, each
crossed where the route is shortest, margin * the link's length away from its ends). None when
start or goal is not in free space or their regions are not connected.)pbdoc");

    m.def("intermediate_goals", [](const Eigen::Ref<const PointArray>& points, double spacing) {
        Route r;
        for (Eigen::Index i = 0; i < points.rows(); ++i) r.points.emplace_back(points(i, 0), points(i, 1));
        return points_array(intermediate_goals(r, spacing));
    }, py::arg("route_points"), py::arg("spacing"), R"pbdoc(A polyline ((n, 2) array) resampled in
equal steps of at most spacing along its length; the last point is the polyline's end.)pbdoc");
    m.def("intermediate_goals", [](const Route& route, double spacing) { return points_array(intermediate_goals(route, spacing)); },
          py::arg("route"), py::arg("spacing"), "intermediate_goals() of a Route's points.");

    m.def("plan_global_path", [](const ScenarioHandle& h, std::optional<std::string> kind, std::optional<double> spacing) {
        PlannerOptions o = h.scenario.options;
        if (kind) o.global.route = route_kind(*kind);
        if (spacing) o.global.ig_spacing = *spacing;
        o.body_guidance = false;  // the paper's tip route; body_global_path gives the other
        py::gil_scoped_release release;
        return plan_global_stage(h.scenario, o).path;
    }, py::arg("scenario"), py::arg("kind") = py::none(), py::arg("spacing") = py::none(), R"pbdoc(The global
planner for a scenario: from the start configuration's end effector to the goal. kind and spacing
default to the scenario's planner.route and planner.ig_spacing (else half the mean link length).)pbdoc");
    m.def("plan_global_path", [](const std::vector<double>& bounds, const std::vector<PointArray>& obstacles,
                                 const Eigen::Vector2d& start, const Eigen::Vector2d& goal, double spacing,
                                 const std::string& kind) {
        const Workspace ws = make_workspace(bounds, obstacles);
        const RouteKind k = route_kind(kind);
        py::gil_scoped_release release;
        return plan_global_path(ws, start, goal, k, spacing);
    }, py::arg("bounds"), py::arg("obstacles"), py::arg("start"), py::arg("goal"), py::arg("spacing"),
          py::arg("kind") = "midpoint", "The global planner on raw geometry (see decompose()).");

    // Body-aware global planning (our extension, see hgaplan/global/backbone.hpp).
    auto guide_info = [](const BodyGuide& guide) {
        py::list backbones;
        for (const auto& b : guide.backbones) backbones.append(points_array(b));
        py::dict info;
        info["backbones"] = backbones;
        info["needed_reach"] = guide.needed_reach;
        info["body_route"] = guide.body_route;
        info["cut"] = guide.cut;
        info["unreachable"] = guide.unreachable;
        info["goal_class"] = py::make_tuple(guide.goal_class.first_region, guide.goal_class.links);
        return info;
    };
    m.def("channel_of_polyline", [](const Decomposition& d, const Eigen::Ref<const PointArray>& points) -> py::object {
        const auto c = channel_of_polyline(d, to_points(points));
        if (!c) return py::none();
        return py::make_tuple(c->first_region, c->links, c->regions);
    }, py::arg("decomposition"), py::arg("points"), R"pbdoc(The homotopy class of a polyline in free space:
(first_region, links, regions), the free links it crosses in order with back-and-forth crossings
cancelled and the region entered after each. None when a point is not in free space.)pbdoc");
    m.def("taut_path", [](const Decomposition& d, int first_region, const std::vector<int>& links,
                          const Eigen::Vector2d& from, const Eigen::Vector2d& to, double margin) {
        if (!(margin >= 0.0 && margin < 0.5)) throw ScenarioError("margin must be in [0, 0.5)");
        const Channel c = make_channel(d, first_region, links);
        return points_array(taut_path(d, c, from, to, margin));
    }, py::arg("decomposition"), py::arg("first_region"), py::arg("links"), py::arg("start"), py::arg("goal"),
          py::arg("margin") = 0.0, R"pbdoc(The shortest path from start (in first_region) to goal in the class
that crosses `links` in order, each crossed margin * its length from its ends; (n, 2) array.)pbdoc");
    m.def("find_body_route", [](const Decomposition& d, const Eigen::Vector2d& base, int first_region,
                                const std::vector<int>& links, const Eigen::Vector2d& tip, const Eigen::Vector2d& goal,
                                double reach, std::size_t max_states) {
        const Channel c = make_channel(d, first_region, links);
        py::gil_scoped_release release;
        return find_body_route(d, base, c, tip, goal, reach, max_states);
    }, py::arg("decomposition"), py::arg("base"), py::arg("first_region"), py::arg("links"), py::arg("tip"),
          py::arg("goal"), py::arg("reach"), py::arg("max_states") = 20000, R"pbdoc(A tip route from `tip` to
`goal` that a body of length `reach` fixed at `base`, starting in the class (first_region, links),
can follow (see find_body_route in backbone.hpp); None when none is found.)pbdoc");
    m.def("body_global_path", [guide_info](const ScenarioHandle& h, std::optional<std::string> kind, std::optional<double> spacing) {
        PlannerOptions o = h.scenario.options;
        if (kind) o.global.route = route_kind(*kind);
        if (spacing) o.global.ig_spacing = *spacing;
        o.body_guidance = true;
        o.genetic.mode = GaMode::hga;
        GlobalStage stage;
        {
            py::gil_scoped_release release;
            stage = plan_global_stage(h.scenario, o);
        }
        return py::make_tuple(stage.path, guide_info(stage.guide));
    }, py::arg("scenario"), py::arg("kind") = py::none(), py::arg("spacing") = py::none(), R"pbdoc(The
body-aware global planner (planner option body_guidance): (GlobalPath, {"backbones": one (m, 2)
array per IG, "needed_reach": per IG the geodesic length its body's class needs, "body_route":
whether the route is the body-aware one, "cut": whether it keeps off the base joint's cut
(planner option base_cut), "unreachable": empty, or why an IG cannot be reached, "goal_class":
(first_region, links) of the body's class with the tip on the goal}).)pbdoc");
    m.def("body_routes", [guide_info](const ScenarioHandle& h, std::size_t count) {
        PlannerOptions o = h.scenario.options;
        o.body_guidance = true;
        o.genetic.mode = GaMode::hga;
        std::vector<GlobalStage> stages;
        {
            py::gil_scoped_release release;
            stages.push_back(plan_global_stage(h.scenario, o));
            std::vector<BodyGuide> tried{stages.front().guide};
            while (stages.size() < count) {
                std::optional<GlobalStage> other = plan_alternative_stage(h.scenario, o, stages.front(), tried);
                if (!other) break;
                tried.push_back(other->guide);
                stages.push_back(std::move(*other));
            }
        }
        py::list out;
        for (const GlobalStage& stage : stages) out.append(py::make_tuple(stage.path, guide_info(stage.guide)));
        return out;
    }, py::arg("scenario"), py::arg("count"), R"pbdoc(Up to `count` body routes of distinct classes, as the
planner tries them (planner option routes): [(GlobalPath, info as body_global_path gives it)], the
first body_global_path's, each next one alternative_body_guide's from those before it; fewer when
no other class is found.)pbdoc");
    m.def("fit_backbone", [](const ScenarioHandle& h, const Eigen::Ref<const PointArray>& backbone,
                             std::optional<std::vector<double>> previous, const std::string& slack) {
        const Robot& robot = h.scenario.robot;
        static const std::pair<const char*, Slack> slacks[] = {{"arc", Slack::arc}, {"arc_flipped", Slack::arc_flipped},
                                                               {"keep", Slack::keep}, {"zigzag", Slack::zigzag},
                                                               {"shrink", Slack::shrink}};
        const auto found = std::find_if(std::begin(slacks), std::end(slacks), [&](const auto& s) { return slack == s.first; });
        if (found == std::end(slacks))
            throw ScenarioError("slack: \"" + slack + "\" is none of arc, arc_flipped, keep, zigzag, shrink");
        if (previous && previous->size() != robot.dof())
            throw ScenarioError("previous: " + std::to_string(previous->size()) + " joint angles for an arm of " +
                                std::to_string(robot.dof()) + " joints");
        std::vector<double> q(robot.dof());
        fit_backbone(robot, to_points(backbone), q.data(), previous ? previous->data() : nullptr, found->second);
        return q;
    }, py::arg("scenario"), py::arg("backbone"), py::arg("previous") = py::none(), py::arg("slack") = "arc",
          R"pbdoc(A posture of the scenario's arm along a backbone polyline (base first), follow-the-leader
from the tip, the slack (the links the backbone leaves over near the base) as `slack` has it: "arc"
(bulging to the side `previous` turns to), "arc_flipped", "keep" (previous's angles), "zigzag", or
"shrink" (previous's body scaled about the base; see Slack and fit_backbone in backbone.hpp);
relative joint angles.)pbdoc");
}

}  // namespace hgaplan::python
