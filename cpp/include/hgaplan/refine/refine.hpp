#pragma once
/// @file
/// Path refinement (our extension, beyond the paper): a stage that takes a collision-free path
/// (the planner's chain of GA answers, OMPL's path, a user's) and returns a shorter one, after
/// OMPL's PathSimplifier in shape and after Geraerts & Overmars ("Creating High-quality Paths for
/// Motion Planning", IJRR 2007) in method.
///
/// The measure is the path's total joint change (L1, PathQuality::total_joint_change): it is the
/// sum over joints of each joint's total variation, so it is least, for given ends, when every
/// joint moves monotonically; a straight motion is one such path, and so is any path where each
/// joint's angle only ever moves toward its end value. That is what the operations work toward:
/// - reduce_vertices: greedy shortcuts, from each kept configuration to the farthest later one a
///   single certified motion reaches;
/// - tighten_corners: each inner configuration moved, joint by joint, into the box spanned by its
///   neighbours (where the L1 length through it is least), or part of the way;
/// - partial_shortcuts: random windows of the path where a block of joints (the tip-side ones,
///   the base-side ones, a sliding window, one joint) is made to move straight or monotonically
///   while the others keep their motion, as Geraerts & Overmars recommend for many degrees of
///   freedom (a full shortcut between distant postures of a 50-link arm is rarely free; one over a
///   block of joints often is);
/// - better_goal (a point goal only): the last configuration replaced by a posture on the goal
///   near an earlier configuration (projected onto the goal's self-motion manifold, see
///   project_to_target) when one certified motion joins them, as OMPL's findBetterGoal;
/// - subdivide: midpoints on the motions at corners that would not tighten, so that the next
///   round can pull the path closer to the obstacles it bends round.
///
/// Every edit is accepted only when every new motion passes the certified motion check
/// (check_motion with its full budget or less: a motion that needs more counts as not free) and
/// the L1 measure strictly falls. So the result is collision-free wherever the input was, never
/// longer in L1, keeps the start exactly and the last configuration exactly unless a point goal is
/// given. Randomness comes from the refiner's own stream (the seed), the work is bounded by a
/// count of distance queries and rounds, not by time, so the same input and seed give the same
/// path on any machine and for any thread count; the time limit is a safety net that, when it is
/// reached first, ends the refinement early with the best path so far.
#include "hgaplan/collision/checker.hpp"
#include "hgaplan/connect/direct.hpp"
#include "hgaplan/genetic/random.hpp"
#include "hgaplan/path/path.hpp"

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>

namespace hgaplan {

struct RefineOptions {
    /// Master seed of the refiner's random stream (partial shortcuts' windows and blocks).
    std::uint64_t seed = 1;
    /// Budget of distance queries of the certified motion checks (MotionResult::queries), the
    /// unit of work that bounds the refinement deterministically. Each query is one link's (or
    /// one link pair's) distance, and a motion needs more of them the more links the arm has, so
    /// the default scales with the arm: queries_per_link x links, at most queries_cap (long arms:
    /// a query costs more there, and the budget, not time_limit, must end a refinement for the
    /// plan to be the same for any thread count). Explicitly 0: no budget (only the rounds end it).
    std::optional<std::size_t> max_queries;
    std::size_t queries_per_link = 3000;
    std::size_t queries_cap = 150000;
    /// Most queries one candidate motion may spend; a motion that needs more counts as not free.
    std::size_t motion_queries = 4000;
    /// Rounds of all operations at most; a round that changes nothing ends the refinement, and
    /// so does one (after the third) that shortens the path by less than round_gain of its L1.
    /// The values are measured (benchmarks/bench_refine_budget.py: against 1% and 2 shortcuts a
    /// configuration, total joint change geomean 0.93x to 0.96x on clutter at 6 to 16 links, the
    /// gaps and the horn, for 1.2x to 1.5x the queries).
    std::size_t max_rounds = 12;
    double round_gain = 0.002;
    /// Partial shortcuts tried per round, per configuration of the path (at least 8 a round).
    double shortcuts_per_waypoint = 4.0;
    /// A second start (beyond the shortcuts' reach: another homotopy class), for arms of at most
    /// reroute_max_joints joints (0: never) among at least reroute_min_obstacles obstacles, when
    /// the refined input is at least reroute_min_excess times the total joint change between its
    /// ends (room for a much shorter class) and the rounds on it left at least the tree's budget
    /// unspent: a bidirectional tree
    /// (RRT-Connect, Kuffner & LaValle 2000) from the start to the end (a point goal: to the last
    /// row or a goal posture better_goal found) through certified motions, its samples drawn where
    /// a path shorter than the refined one can pass (informed sampling, in L1). Its path, cut by
    /// reduce_vertices and better_goal, is refined in turn when it is at most reroute_gate times
    /// the refined input's length, and the shorter of the two results is kept. The shortcuts keep
    /// a path in its class: on clutter at 6 links the chain's class is often a long one. Among
    /// one or two obstacles (a wall with a gap, boxes behind the arm, a door) the classes are few,
    /// and the tree is left out there, as for paths near their ends' straight motion: there the
    /// refinement already takes most of its share of the plan, and a tree that finds nothing
    /// costs its whole budget (benchmarks/bench_refine_budget.py).
    std::size_t reroute_max_joints = 8;
    std::size_t reroute_min_obstacles = 3;
    double reroute_min_excess = 3.0;
    /// Queries the tree may spend, a link (within max_queries), and its longest step (radians,
    /// the largest change of one joint).
    std::size_t reroute_queries_per_link = 500;
    double reroute_step = 0.5;
    double reroute_gate = 1.1;
    /// A point goal (no goal_configuration): the last configuration may be replaced by another
    /// posture with the end effector within goal_tolerance of it. Unset: the last configuration
    /// stays exactly as it is.
    std::optional<Vec2> goal;
    double goal_tolerance = 0.0;
    /// Wall-clock safety net, seconds: refinement stops when reached, keeping its best path
    /// (RefineStats::timed_out). A refinement stopped by it depends on the machine's speed, so
    /// the query budget is sized to end refinements first.
    double time_limit = std::numeric_limits<double>::infinity();
};

/// What one refinement did.
struct RefineStats {
    /// The measures of the input and of the result.
    PathQuality before, after;
    /// Edits tried and accepted, by operation, and certified motion checks made.
    std::size_t attempts = 0;
    std::size_t accepted = 0;
    std::size_t motion_checks = 0;
    std::size_t queries = 0;
    std::size_t rounds = 0;
    /// The second start (RefineOptions::reroute_max_joints): the tree's nodes, whether it
    /// reached the end, and whether its refined path was kept.
    std::size_t reroute_nodes = 0;
    bool reroute_found = false, reroute_kept = false;
    /// Ended by the time limit (the result then depends on the machine's speed).
    bool timed_out = false;
    /// Ended by the query budget.
    bool out_of_budget = false;
    double seconds = 0.0;
};

struct RefineResult {
    Path path;
    RefineStats stats;
};

/// Thread safety: one refine() at a time per refiner; the checker is shared (const).
class PathRefiner {
public:
    /// The checker must outlive the refiner. @throws ScenarioError for invalid options (a goal
    /// with a tolerance that is not > 0).
    PathRefiner(const CollisionChecker& checker, RefineOptions options);

    /// Refines `path` (at least one row of robot.dof() angles, every configuration and motion
    /// certified free: see validate_path). Never throws for a valid path.
    RefineResult refine(const Path& path);

    /// Empty when every configuration of `path` is valid, every motion certified free with the
    /// full budget, and (with a goal) the last end effector within goal_tolerance of it;
    /// otherwise the first problem, naming the row ("configurations[3] to [4]: the motion is not
    /// certified collision-free: link 2 hits obstacles[0] (\"A\") at t = 0.4").
    std::string validate_path(const Path& path) const;

    // The operations, each usable alone on a valid path; each returns whether it changed it.
    bool reduce_vertices(Path& path);
    bool tighten_corners(Path& path);
    bool partial_shortcuts(Path& path, std::size_t attempts);
    /// `project` false: rows not seen before are offered the goal postures found so far instead
    /// of projections of their own (the rounds: each moves most rows a little, and a projection
    /// costs more than the checks).
    bool better_goal(Path& path, bool project = true);
    bool subdivide(Path& path);
    /// A path from path.front() to path.back() (a point goal: to path.back() or a goal posture
    /// found so far) by a bidirectional tree within the refiner's budget, only through postures
    /// where a path shorter than `path` can pass; empty when none is found.
    Path reroute(const Path& path, std::size_t max_queries);

    const RefineStats& stats() const { return stats_; }

private:
    // The certified check of one candidate motion, and the budget (counted in stats_).
    // `sampled`: rejected_by_samples has passed it already.
    bool motion_free(const std::vector<double>& a, const std::vector<double>& b, bool sampled = false);
    // Whether every motion of a window of rows is certified free (its first row valid): its inner
    // rows and samples along its motions tested first.
    bool window_free(const Path& window);
    // Fast rejection before the certificate: a few configurations along a long motion tested
    // alone (true: one collides, so the motion does; each counts as a query).
    bool rejected_by_samples(const std::vector<double>& a, const std::vector<double>& b);
    // A configuration test, counted in the budget.
    bool collides(const std::vector<double>& q);
    bool spent();
    // The rounds of refine() on one path.
    void rounds(Path& path);
    // The tester of refine(), or for an operation called alone one without a deadline.
    MotionTester& tester();

    const CollisionChecker& checker_;
    RefineOptions options_;
    RefineStats stats_;
    Rng rng_;
    // Made anew by refine() with its deadline; the operations called alone use one without.
    std::optional<MotionTester> tester_;
    std::vector<double> xy_, sample_;
    // better_goal's goal postures near each row it looked at, by the row's angles: most rows
    // stay as they are from one round to the next, and the projections cost more than the checks.
    std::map<std::vector<double>, std::vector<std::vector<double>>> near_goal_;
    // Every goal posture those projections found, in the order found.
    std::vector<std::vector<double>> goal_pool_;
    // Motions checked so far (both ends' angles, a then b) and whether they were free.
    std::map<std::vector<double>, bool> checked_;
};

/// Convenience: PathRefiner(checker, options).refine(path).
RefineResult refine_path(const CollisionChecker& checker, const Path& path, const RefineOptions& options);

}  // namespace hgaplan
