#include "hgaplan/connect/walk.hpp"

#include "hgaplan/errors.hpp"
#include "hgaplan/global/backbone.hpp"
#include "hgaplan/kinematics/forward.hpp"

#include <algorithm>
#include <optional>
#include <utility>

namespace hgaplan {

Walk walk_route(const CollisionChecker& checker, const std::vector<double>& start, const std::vector<Vec2>& goals,
                const std::vector<std::vector<Vec2>>& backbones, double tolerance, const std::vector<double>* goal_configuration, DirectConnector* connector,
                std::uint64_t& attempt, const WalkOptions& options, std::chrono::steady_clock::time_point deadline) {
    if (options.motion_queries == 0) throw ScenarioError("walk: motion_queries must be > 0");
    Walk walk;
    walk.path.push_back(start);
    MotionTester tester(checker, options.max_queries, options.motion_queries, deadline);
    auto finish = [&](bool success, std::string stopped) {
        walk.success = success;
        walk.stopped = std::move(stopped);
        walk.checks += tester.checks();
        walk.queries += tester.queries();
        return walk;
    };
    // A direct connection from the current posture; true when it ended the walk.
    auto connected = [&] {
        if (!connector) return false;
        const std::size_t checks = connector->checks(), queries = connector->queries();
        std::optional<Path> path =
            connector->connect(walk.path.back(), goals.back(), tolerance, goal_configuration, attempt++, deadline);
        walk.checks += connector->checks() - checks;
        walk.queries += connector->queries() - queries;
        if (!path) return false;
        walk.path.insert(walk.path.end(), path->begin() + 1, path->end());
        walk.connection_rows = path->size() - 1;
        walk.goals_reached = goals.size();
        return true;
    };
    const std::size_t n = goals.size();
    const Robot& robot = checker.robot();
    const std::size_t k = robot.dof();
    // Onto IG i from q: the postures fitted along its backbone (both bends of the slack, the
    // nearer in L1 first), then, only when no fit is reached, the nearest valid postures on it
    // (goal_postures_near). The fits first: the nearest postures alone let the body knot where the
    // tip turns, until no motion leaves it (in a scratch build of that order the walk planned far
    // fewer runs of the gap class).
    auto step = [&](const std::vector<double>& q, std::size_t i) -> std::optional<std::vector<double>> {
        if (i < backbones.size() && backbones[i].size() >= 2) {
            std::vector<std::vector<double>> fits;
            for (Slack slack : {Slack::arc, Slack::arc_flipped}) {
                std::vector<double> f(k);
                fit_backbone(robot, backbones[i], f.data(), q.data(), slack);
                if ((end_effector(robot, f.data()) - goals[i]).norm() <= tolerance) fits.push_back(std::move(f));
            }
            if (fits.size() == 2 &&
                joint_distance_l1(q.data(), fits[1].data(), k) < joint_distance_l1(q.data(), fits[0].data(), k))
                std::swap(fits[0], fits[1]);
            for (const std::vector<double>& f : fits)
                if (!tester.spent() && !checker.collides(f.data()) && tester.free(q, f)) return f;
        }
        for (const std::vector<double>& c : goal_postures_near(checker, q, goals[i], tolerance, options.candidates))
            if (!tester.spent() && tester.free(q, c)) return c;
        return std::nullopt;
    };
    // With goal_configuration the last IG is reached by the connection to it, not by a posture
    // of the walk's own.
    const std::size_t walked = goal_configuration ? (n > 0 ? n - 1 : 0) : n;
    for (std::size_t i = 0; i < walked; ++i) {
        if (tester.spent()) return finish(false, "out of budget at IG " + std::to_string(i + 1));
        std::optional<std::vector<double>> next = step(walk.path.back(), i);
        // Stuck: near the goal a direct connection often still joins it (two pieces round what
        // blocks the next IG).
        if (!next) return connected() ? finish(true, {}) : finish(false, "no free motion onto IG " + std::to_string(i + 1));
        walk.path.push_back(std::move(*next));
        walk.goal_of_row.push_back(i);
        walk.goals_reached = i + 1;
        if (i + 1 == n) return finish(true, {});
        if (options.connect_every > 0 && (i + 1) % options.connect_every == 0 && connected()) return finish(true, {});
    }
    return connected() ? finish(true, {}) : finish(false, "no direct connection to goal_configuration");
}

}  // namespace hgaplan
