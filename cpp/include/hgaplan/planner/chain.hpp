#pragma once
/// @file
/// The local stage of the planner: the chain of GA answers along the intermediate goals, with
/// backtracking, and (our extension, PlannerOptions::goal_postures) a second chain planned back
/// from goal postures that meets the first.
///
/// The paper's chain is greedy: IG_i is solved from the answer for IG_{i-1}. When a goal near
/// full reach is only reachable in postures the chain does not arrive in (the elbow on the other
/// side of an obstacle), no re-solve near the end can help. A valid posture on the goal is often
/// easy to find on its own, and from it the route can be walked backwards like the forward chain
/// (the motions are reversible). Every answer of the backward chain is tried against the nearby
/// answers of the forward one with the certified motion check: as in RRTConnect, the two meet
/// where one direct motion joins them.
#include "hgaplan/collision/checker.hpp"
#include "hgaplan/genetic/genetic.hpp"
#include "hgaplan/genetic/thread_pool.hpp"
#include "hgaplan/options/options.hpp"
#include "hgaplan/path/path.hpp"
#include "hgaplan/planner/plan.hpp"

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace hgaplan {

/// What a chain run reports to its caller.
struct ChainHooks {
    /// Asked before each IG's run and before every generation: false stops the chain (the time
    /// limit). It may throw (cancellation); the exception leaves ChainPlanner::run.
    std::function<bool()> keep_going;
    /// What stopped the chain when keep_going said false, as its reason names it ("its share of
    /// the time limit (5 s)"); unset, or empty: "time limit of T s", the options' limit.
    std::function<std::string()> stopped_by;
    /// An IG's run starts (best = null), before a generation, or ends (reached set).
    enum class Event { goal_started, generation, goal_finished };
    std::function<void(Event event, std::size_t goal, std::size_t generation, const Evaluation* best, bool reached)>
        report;
    /// Our extension (PlannerOptions::direct): asked at some rows of the forward chain (every
    /// eighth of the IGs, and where an IG is not reached, before backtracking) for a direct
    /// connection from the row's configuration to the goal; `next_goal` is the IG the chain would
    /// go on with. A path it returns (from the configuration, ending on the goal) ends the chain
    /// with success, its rows after the first appended (ChainResult::connection_rows). Unset:
    /// never asked.
    std::function<std::optional<Path>(const std::vector<double>& from, std::size_t next_goal)> finish;
};

/// The chain a run ended with. Row 0 is the start; row r > 0 has the end effector on
/// goals[goal_of_row[r - 1]] and per_goal[r - 1] says how it was found, except for the last
/// connection_rows rows, which a direct connection added (ChainHooks::finish).
struct ChainResult {
    std::vector<std::vector<double>> configs;
    std::vector<std::size_t> goal_of_row;
    std::vector<GoalStats> per_goal;
    /// success when every row reached its IG and the last is on the goal; otherwise why not
    /// (no_valid_configuration, goals_not_reached, time_limit, no_goal_posture).
    PlanStatus status = PlanStatus::success;
    std::string reason;
    /// Backtracking steps taken.
    std::size_t backtracks = 0;
    /// Goal postures found and tried, and whether a backward chain met the forward one (the
    /// configs then hold the forward chain up to the meeting row, then the backward chain).
    std::size_t goal_postures = 0;
    bool met = false;
    /// Rows at the end of configs from a direct connection to the goal (0: none).
    std::size_t connection_rows = 0;
};

/// Runs the local stage for one plan. Not thread-safe; it uses the pool for evaluation.
class ChainPlanner {
public:
    /// `options` resolved (resolve_options); checker and pool outlive the chain planner.
    ChainPlanner(const CollisionChecker& checker, const PlannerOptions& options, ThreadPool& pool);

    /// Plans from `start` through goals (IG_1..IG_n, the goal last). backbones: empty, or one
    /// per IG (body guidance, GoalQuery::backbone). goal_configuration (k angles, on the goal):
    /// the posture the chain must end in; the backward search then starts from it alone, also
    /// in conventional mode or with goal_postures 0. Deterministic for any thread count.
    ChainResult run(const std::vector<double>& start, const std::vector<Vec2>& goals,
                    const std::vector<std::vector<Vec2>>& backbones, const ChainHooks& hooks,
                    const std::vector<double>* goal_configuration = nullptr);

    /// run() in two halves, so that the planner can try other routes between them: the chain
    /// from the start (on the goal in another posture than goal_configuration: goals_not_reached)...
    ChainResult forward(const std::vector<double>& start, const std::vector<Vec2>& goals,
                        const std::vector<std::vector<Vec2>>& backbones, const ChainHooks& hooks,
                        const std::vector<double>* goal_configuration = nullptr);
    /// ...whether its failure is one another chain may mend (an IG not reached, not the time
    /// limit)...
    static bool mendable(const ChainResult& chain);
    /// ...and the backward search on it (a no-op when the options leave it out).
    void meet(ChainResult& chain, const std::vector<Vec2>& goals, const std::vector<std::vector<Vec2>>& backbones,
              const ChainHooks& hooks, const std::vector<double>* goal_configuration = nullptr);

private:
    const CollisionChecker& checker_;
    PlannerOptions options_;
    ThreadPool& pool_;
};

}  // namespace hgaplan
