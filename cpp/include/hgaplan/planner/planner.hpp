#pragma once
/// @file
/// The hierarchical planner: the global path planner (MAKLINK route and intermediate goals),
/// then the genetic local motion planner along the IGs, then an independent re-check.
#include "hgaplan/genetic/thread_pool.hpp"
#include "hgaplan/options/options.hpp"
#include "hgaplan/planner/plan.hpp"
#include "hgaplan/scenario/scenario.hpp"

#include <atomic>
#include <cstddef>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

namespace hgaplan {

/// A progress report, passed to PlanControl::progress.
struct Progress {
    enum class Event {
        global_done,    ///< the route and IGs are known (goal_count set)
        goal_started,   ///< IG goal_index starts (generation 0)
        generation,     ///< before generation `generation` of IG goal_index
        goal_finished,  ///< IG goal_index done (reached says how)
        verified,       ///< the trajectory was re-checked; the plan is about to be returned
    };
    Event event = Event::global_done;
    /// 0-based IG index, and the number of IGs.
    std::size_t goal_index = 0;
    std::size_t goal_count = 0;
    std::size_t generation = 0;
    /// Best end-effector distance so far for this IG, and whether that chromosome is valid.
    double best_distance = 0.0;
    bool best_valid = false;
    bool reached = false;
    /// goal_finished only: the goal was reached by a direct joint-space connection from the
    /// chain's posture (options.direct), not by the GA (generation is then 0).
    bool connected = false;
    /// Seconds since the plan started.
    double elapsed = 0.0;
};

/// Hooks of one plan() call.
struct PlanControl {
    /// Called on the planning thread (the one that called plan(), never a worker) after the
    /// global stage, at the start and end of every IG and before every generation. It may throw
    /// to abort the plan; the exception leaves plan() unchanged.
    std::function<void(const Progress&)> progress;
    /// Checked before every generation; when it reads true, plan() throws Cancelled.
    const std::atomic<bool>* cancel = nullptr;
};

/// Thread safety: plan() may be called from several threads; calls on one Planner are
/// serialised (they share its thread pool), so use one Planner per thread for parallel plans.
class Planner {
public:
    /// Validates the options and starts the thread pool (options.threads, 0 = all cores), which
    /// lives as long as the planner.
    /// @throws ScenarioError naming the option.
    explicit Planner(PlannerOptions options = {});
    ~Planner();
    Planner(const Planner&) = delete;
    Planner& operator=(const Planner&) = delete;

    const PlannerOptions& options() const { return options_; }

    /// Plans `scenario` with this planner's options (scenario.options is not used: see
    /// hgaplan::plan for that). Planning failures (no route, an IG not reached, the time limit)
    /// are a Plan with success = false and a reason, not exceptions. time_limit is checked
    /// before every generation; the re-check of the trajectory afterwards may run until
    /// 1.25 * time_limit + 0.25 s, and motions not re-checked by then count as invalid.
    /// @throws ScenarioError for an invalid scenario; Cancelled when control.cancel is set;
    /// whatever control.progress throws.
    Plan plan(const Scenario& scenario, const PlanControl& control = {});

    /// Plans a prepared problem (validated once, its checker shared) with this planner's options.
    Plan plan(const Problem& problem, const PlanControl& control = {});

    /// One goal of plan_many: a point, and optionally the posture to end in.
    struct Goal {
        Vec2 point = Vec2::Zero();
        std::optional<std::vector<double>> configuration;
    };
    /// Plans `problem` once for each goal (its own goal is not planned), from the same start:
    /// many goals in one workspace. The checker and the workspace's decompositions are made once
    /// and shared; each plan is the plan that plan(problem.with_goal(...)) gives (the same options
    /// and seed), in the goals' order. With one thread (options.threads), the goals are planned
    /// one after the other with `control` as for plan(). With more, that many goals are planned
    /// at once, each by a planner of one thread (the same plans: they do not depend on the thread
    /// count); control.progress is then still called on the calling thread only: with the
    /// verified event of each plan as the goals finish in order (goal_index the goal's index,
    /// goal_count the number of goals), and while it waits a generation event every 20 ms
    /// (goal_index the first goal not finished), so that it may throw to stop them all;
    /// control.cancel stops them all (Cancelled).
    /// @throws ScenarioError naming the goal ("goals[3]: goal: ... is beyond reach ...") before
    /// anything is planned.
    std::vector<Plan> plan_many(const Problem& problem, const std::vector<Goal>& goals, const PlanControl& control = {});

private:
    PlannerOptions options_;
    std::unique_ptr<ThreadPool> pool_;
    std::mutex mutex_;
};

/// Plans with the scenario's own options: Planner(scenario.options).plan(scenario, control).
Plan plan(const Scenario& scenario, const PlanControl& control = {});

/// The options a plan of `scenario` would use: unset goal_tolerance becomes 2% of the shortest
/// link, unset ig_spacing half the mean link length.
PlannerOptions resolve_options(const PlannerOptions& options, const Robot& robot);

}  // namespace hgaplan
