#pragma once
/// @file
/// The route walk (our extension, beyond the paper; PlannerOptions::walk): the second cheap try,
/// after the direct connection and before the body-guided chain. It walks the end effector's
/// route (the IGs of the tip's global path, no body route) without a GA: at each IG the posture
/// is carried to the nearest valid posture on the IG (goal_postures_near: two-joint turns and
/// least-squares projections of the current posture) that one certified straight motion reaches,
/// and every few IGs a direct connection to the goal is tried. Where the body can follow the
/// tip, as in light clutter, that costs a few motion checks an IG; where it cannot (every near
/// posture collides, or its motion is blocked) the walk gives up at once, and the planner runs the
/// full method from the start.
///
/// Deterministic: the candidates are computed, not drawn; the direct connections draw from their
/// own stream by attempt number. Work is bounded by a count of distance queries.
#include "hgaplan/collision/checker.hpp"
#include "hgaplan/connect/direct.hpp"
#include "hgaplan/path/path.hpp"

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace hgaplan {

struct WalkOptions {
    /// Distance-query budget of the whole walk, its direct connections apart (0: none), and of
    /// one motion.
    std::size_t max_queries = 20000;
    std::size_t motion_queries = 4000;
    /// Nearest postures on an IG tried, each by one motion from the current posture.
    std::size_t candidates = 4;
    /// A direct connection to the goal is tried after every this many IGs (0: never).
    std::size_t connect_every = 4;
};

/// What walk_route() did. On success `path` runs from the start to the goal: rows 1 ..
/// goal_of_row.size() on the IGs named there, then connection_rows rows of a direct connection.
struct Walk {
    bool success = false;
    Path path;
    std::vector<std::size_t> goal_of_row;
    std::size_t connection_rows = 0;
    /// IGs the walk reached before it ended (all of them, or up to where it gave up).
    std::size_t goals_reached = 0;
    std::size_t checks = 0, queries = 0;
    /// Why it gave up (empty on success).
    std::string stopped;
};

/// Walks from `start` (valid) through `goals` (IG_1..IG_n, the goal last). `backbones`: empty,
/// or one per IG (route_backbones): the postures fitted along an IG's backbone join the
/// candidates, so that the body follows the route instead of knotting where the tip turns. The last IG is reached
/// within `tolerance`; with `goal_configuration` the walk must end there, by a direct connection
/// from the last posture. `connector` supplies the direct connections (nullptr: none, and then a
/// goal_configuration cannot be reached); `attempt` numbers them and is advanced.
Walk walk_route(const CollisionChecker& checker, const std::vector<double>& start, const std::vector<Vec2>& goals,
                const std::vector<std::vector<Vec2>>& backbones, double tolerance, const std::vector<double>* goal_configuration, DirectConnector* connector,
                std::uint64_t& attempt, const WalkOptions& options,
                std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max());

}  // namespace hgaplan
