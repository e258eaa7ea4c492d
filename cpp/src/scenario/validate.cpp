// Scenario validation: every check names the field and the problem, so that bad input never
// reaches the geometry code (Box2D, for one, aborts the process on degenerate shapes).
#include "hgaplan/collision/checker.hpp"
#include "hgaplan/errors.hpp"
#include "hgaplan/geometry/polygon_ops.hpp"
#include "hgaplan/global/decomposition_cache.hpp"
#include "hgaplan/kinematics/forward.hpp"
#include "hgaplan/scenario/scenario.hpp"

#include <cmath>
#include <memory>
#include <sstream>

namespace hgaplan {
namespace {

[[noreturn]] void fail(const std::string& where, const std::string& what) { throw ScenarioError(where + ": " + what); }

std::string fmt(double x) {
    std::ostringstream s;
    s.precision(6);
    s << x;
    return s.str();
}

std::string fmt(const Vec2& p) { return "[" + fmt(p.x()) + ", " + fmt(p.y()) + "]"; }

bool finite(double x) { return std::isfinite(x) && std::abs(x) <= ScenarioLimits::max_magnitude; }

void check_number(double x, const std::string& where) {
    if (!finite(x)) fail(where, "must be a finite number of magnitude at most 1e9, got " + fmt(x));
}

void validate_bounds(const Bounds& b) {
    check_number(b.xmin, "workspace.bounds[0]");
    check_number(b.ymin, "workspace.bounds[1]");
    check_number(b.xmax, "workspace.bounds[2]");
    check_number(b.ymax, "workspace.bounds[3]");
    if (!(b.xmax > b.xmin)) fail("workspace.bounds", "xmax (" + fmt(b.xmax) + ") must be greater than xmin (" + fmt(b.xmin) + ")");
    if (!(b.ymax > b.ymin)) fail("workspace.bounds", "ymax (" + fmt(b.ymax) + ") must be greater than ymin (" + fmt(b.ymin) + ")");
    // A rectangle thinner than double precision can resolve is degenerate too.
    const double magnitude = std::max({std::abs(b.xmin), std::abs(b.xmax), std::abs(b.ymin), std::abs(b.ymax), 1e-300});
    if (b.width() < 1e-9 * magnitude || b.height() < 1e-9 * magnitude) fail("workspace.bounds", "the rectangle is degenerate (too thin)");
}

void validate_obstacle(const Workspace& ws, std::size_t index) {
    const Polygon& polygon = ws.obstacles[index];
    const std::string label = ws.obstacle_label(index);
    for (std::size_t j = 0; j < polygon.vertices.size(); ++j) {
        const Vec2& v = polygon.vertices[j];
        const std::string where = label + ".vertices[" + std::to_string(j) + "]";
        check_number(v.x(), where);
        check_number(v.y(), where);
        if (!ws.bounds.contains(v)) fail(where, "vertex " + fmt(v) + " is outside the workspace bounds");
    }
    const std::vector<Vec2> ring = clean_ring(polygon.vertices);
    if (ring.size() < 3) {
        fail(label, "needs at least 3 distinct, non-collinear vertices (has " + std::to_string(ring.size()) + ")");
    }
    // Crossing edges are named by the input's own vertex indices (0-based, as the JSON paths).
    if (const auto crossing = find_edge_crossing(polygon.vertices)) {
        const std::size_t n = polygon.vertices.size();
        const auto edge = [&](std::size_t e) {
            return "the edge vertices[" + std::to_string(e) + "]-[" + std::to_string((e + 1) % n) + "] " +
                   fmt(polygon.vertices[e]) + "-" + fmt(polygon.vertices[(e + 1) % n]);
        };
        // Repeated vertices make zero-length edges that "touch" their neighbours; check the cleaned ring then.
        bool repeated = false;
        for (std::size_t e = 0; e < n && !repeated; ++e) repeated = polygon.vertices[e] == polygon.vertices[(e + 1) % n];
        if (!repeated) fail(label, "is self-intersecting: " + edge(crossing->first) + " crosses " + edge(crossing->second));
        if (const auto c2 = find_edge_crossing(ring)) {
            fail(label, "is self-intersecting: edges between " + fmt(ring[c2->first]) + " and " + fmt(ring[c2->second]) + " cross");
        }
    }
    const double area = 0.5 * std::abs(twice_signed_area(ring));
    const double scale = ws.bounds.diagonal();
    // Exactly zero areas are caught above (collinear vertices); this is the relative floor, and the
    // message must not call a 1 x 1 square in a 2e9-wide workspace "zero".
    if (!(area > 1e-18 * scale * scale)) {
        fail(label, "has an area of " + fmt(area) + ", too small for this workspace (it must exceed 1e-18 times the "
                    "squared workspace diagonal, " + fmt(1e-18 * scale * scale) + ")");
    }
}

void validate_robot(const Scenario& s) {
    const Robot& r = s.robot;
    const Workspace& ws = s.workspace;
    if (r.links.empty()) fail("robot.links", "needs at least one link");
    if (r.links.size() > ScenarioLimits::max_links) {
        fail("robot.links", "has " + std::to_string(r.links.size()) + " links, at most " + std::to_string(ScenarioLimits::max_links) + " are supported");
    }
    for (std::size_t i = 0; i < r.links.size(); ++i) {
        const std::string where = "robot.links[" + std::to_string(i) + "]";
        check_number(r.links[i], where);
        if (!(r.links[i] > 1e-12 * ws.bounds.diagonal()))
            fail(where, "the length of link " + std::to_string(i + 1) + " must be > 0, got " + fmt(r.links[i]));
    }
    check_number(r.width, "robot.width");
    if (r.width < 0) fail("robot.width", "must be >= 0, got " + fmt(r.width));
    if (r.width >= std::min(ws.bounds.width(), ws.bounds.height())) fail("robot.width", "is wider than the workspace");
    if (r.limits.size() != r.links.size()) {
        fail("robot.joint_limits", "has " + std::to_string(r.limits.size()) + " entries for " + std::to_string(r.links.size()) + " joints");
    }
    for (std::size_t i = 0; i < r.limits.size(); ++i) {
        const std::string where = "robot.joint_limits[" + std::to_string(i) + "]";
        check_number(r.limits[i].lo, where + "[0]");
        check_number(r.limits[i].hi, where + "[1]");
        const std::string joint = "joint " + std::to_string(i + 1) + "'s ";
        if (r.limits[i].lo > r.limits[i].hi) {
            fail(where, joint + "lo (" + fmt(r.limits[i].lo) + ") is greater than its hi (" + fmt(r.limits[i].hi) + ")");
        }
        if (r.limits[i].hi - r.limits[i].lo > 4 * M_PI + 1e-9) fail(where, joint + "range spans more than 4 pi radians");
    }
    const auto check_rates = [&](const std::vector<double>& limits, const std::string& field, const std::string& what) {
        if (limits.empty()) return;  // not given
        if (limits.size() != r.links.size()) {
            fail(field, "expected 1 or " + std::to_string(r.links.size()) + " values, got " + std::to_string(limits.size()));
        }
        for (std::size_t i = 0; i < limits.size(); ++i) {
            // `!(x > 0)` also refuses NaN.
            if (!finite(limits[i]) || !(limits[i] > 0)) {
                fail(field + "[" + std::to_string(i) + "]", "joint " + std::to_string(i + 1) + "'s " + what +
                                                                " limit must be a finite number > 0, got " + fmt(limits[i]));
            }
        }
    };
    check_rates(r.max_velocity, "robot.max_velocity", "velocity");
    check_rates(r.max_acceleration, "robot.max_acceleration", "acceleration");
    check_number(r.base.x(), "robot.base[0]");
    check_number(r.base.y(), "robot.base[1]");
    if (!ws.bounds.contains(r.base)) fail("robot.base", fmt(r.base) + " is outside the workspace bounds");
    for (std::size_t i = 0; i < ws.obstacles.size(); ++i) {
        if (point_in_polygon(ws.obstacles[i].vertices, r.base)) fail("robot.base", fmt(r.base) + " is inside " + ws.obstacle_label(i));
    }
}

}  // namespace

// The goal's part of validation, apart for Problem::with_goal: the point (before the checker
// is built, in the order the messages have always come), then its posture.
void validate_goal_point(const Scenario& s);
void validate_goal_configuration(const Scenario& s, const CollisionChecker& checker);

std::shared_ptr<const CollisionChecker> validated_checker(const Scenario& s) {
    validate_bounds(s.workspace.bounds);
    if (s.workspace.obstacles.size() > ScenarioLimits::max_obstacles) fail("obstacles", "too many obstacles");
    std::size_t total = 0;
    for (std::size_t i = 0; i < s.workspace.obstacles.size(); ++i) {
        total += s.workspace.obstacles[i].vertices.size();
        if (s.workspace.obstacles[i].vertices.size() > ScenarioLimits::max_vertices_per_obstacle || total > ScenarioLimits::max_total_vertices) {
            fail(s.workspace.obstacle_label(i), "too many vertices");
        }
        validate_obstacle(s.workspace, i);
    }
    validate_robot(s);

    const Robot& r = s.robot;
    if (s.start.size() != r.dof()) {
        fail("start", "has " + std::to_string(s.start.size()) + " joint angles, the robot has " + std::to_string(r.dof()) + " joints");
    }
    for (std::size_t i = 0; i < s.start.size(); ++i) {
        const std::string where = "start[" + std::to_string(i) + "]";
        check_number(s.start[i], where);
        if (s.start[i] < r.limits[i].lo || s.start[i] > r.limits[i].hi) {
            fail(where, "joint " + std::to_string(i + 1) + "'s angle " + fmt(s.start[i]) + " is outside its limits robot.joint_limits[" +
                            std::to_string(i) + "] [" + fmt(r.limits[i].lo) + ", " + fmt(r.limits[i].hi) + "]");
        }
    }

    validate_goal_point(s);
    s.options.validate();

    // The geometry is valid from here on, so the checker (its convex partition) can be built;
    // it is the one the prepared problem keeps.
    auto shared = std::make_shared<const CollisionChecker>(s.workspace, s.robot);
    const CollisionChecker& checker = *shared;
    const Contact contact = checker.check(s.start.data());
    if (contact.collides()) fail("start", "the start configuration is in collision: " + checker.describe(contact));
    validate_goal_configuration(s, checker);
    return shared;
}

void validate_goal_point(const Scenario& s) {
    const Robot& r = s.robot;
    check_number(s.goal.x(), "goal[0]");
    check_number(s.goal.y(), "goal[1]");
    if (!s.workspace.bounds.contains(s.goal)) fail("goal", fmt(s.goal) + " is outside the workspace bounds");
    for (std::size_t i = 0; i < s.workspace.obstacles.size(); ++i) {
        if (point_in_polygon(s.workspace.obstacles[i].vertices, s.goal)) {
            fail("goal", fmt(s.goal) + " is inside or on the boundary of " + s.workspace.obstacle_label(i));
        }
    }
    const double distance = (s.goal - r.base).norm();
    if (distance > r.reach()) {
        fail("goal", fmt(s.goal) + " is beyond reach: " + fmt(distance) + " from the base, the links reach " + fmt(r.reach()));
    }
}

void validate_goal_configuration(const Scenario& s, const CollisionChecker& checker) {
    const Robot& r = s.robot;
    if (s.goal_configuration) {
        const std::vector<double>& g = *s.goal_configuration;
        if (g.size() != r.dof()) {
            fail("goal_configuration", "has " + std::to_string(g.size()) + " joint angles, the robot has " +
                                           std::to_string(r.dof()) + " joints");
        }
        for (std::size_t i = 0; i < g.size(); ++i) {
            const std::string where = "goal_configuration[" + std::to_string(i) + "]";
            check_number(g[i], where);
            if (g[i] < r.limits[i].lo || g[i] > r.limits[i].hi) {
                fail(where, "joint " + std::to_string(i + 1) + "'s angle " + fmt(g[i]) + " is outside its limits robot.joint_limits[" +
                                std::to_string(i) + "] [" + fmt(r.limits[i].lo) + ", " + fmt(r.limits[i].hi) + "]");
            }
        }
        const Contact at_goal = checker.check(g.data());
        if (at_goal.collides()) fail("goal_configuration", "the goal configuration is in collision: " + checker.describe(at_goal));
        const double tolerance = s.options.genetic.goal_tolerance.value_or(0.02 * r.shortest_link());
        const Vec2 tip = end_effector(r, g.data());
        if ((tip - s.goal).norm() > tolerance) {
            fail("goal_configuration", "its end effector is at " + fmt(tip) + ", " + fmt((tip - s.goal).norm()) +
                                           " from the goal " + fmt(s.goal) + " (goal_tolerance " + fmt(tolerance) + ")");
        }
    }
}

void validate_scenario(const Scenario& s) { validated_checker(s); }

Problem::Problem(Scenario scenario)
    : scenario_(std::move(scenario)), checker_(validated_checker(scenario_)),
      decompositions_(std::make_shared<DecompositionCache>()) {}

Problem Problem::with_goal(const Vec2& goal, std::optional<std::vector<double>> goal_configuration) const {
    Problem p = *this;
    p.scenario_.goal = goal;
    p.scenario_.goal_configuration = std::move(goal_configuration);
    validate_goal_point(p.scenario_);
    validate_goal_configuration(p.scenario_, *checker_);
    return p;
}

Problem Problem::with_options(const PlannerOptions& options) const {
    options.validate();
    Problem p = *this;
    p.scenario_.options = options;
    return p;
}

}  // namespace hgaplan
