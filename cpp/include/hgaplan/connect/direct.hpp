#pragma once
/// @file
/// Direct connections (our extension, beyond the paper): the cheap first try before and during
/// the chain of GA answers. From a configuration q to a posture on the goal, one straight
/// joint-space motion, or two through one intermediate posture, each certified by the motion
/// check: what a sampling planner's connect step does, without a tree. Where the goal is a point,
/// the goal postures tried are q's own projections onto the goal (the arm's self-motion manifold:
/// the postures whose end effector is on it), the nearest in joint space first; a door's links can
/// stay still while a joint beyond it swings (see ProjectionNorm::l1).
///
/// Work is bounded by a count of distance queries (deterministic); a wall-clock deadline is only a
/// safety net.
#include "hgaplan/collision/checker.hpp"
#include "hgaplan/collision/motion.hpp"
#include "hgaplan/connect/motion_workers.hpp"
#include "hgaplan/genetic/random.hpp"
#include "hgaplan/path/path.hpp"

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace hgaplan {

/// Certified checks of candidate motions under a budget of distance queries and a deadline, with
/// counts of what they cost. Not thread-safe (one per thread); free_in_pieces spreads its pieces
/// over `workers` (see MotionWorkers).
class MotionTester {
public:
    /// `max_queries` 0: no budget. `motion_queries`: most queries one motion may spend (a motion
    /// that needs more counts as not free). `workers`: threads and scratches for the checks
    /// (none: this thread and a scratch of the tester's own).
    MotionTester(const CollisionChecker& checker, std::size_t max_queries, std::size_t motion_queries,
                 std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max(),
                 MotionWorkers* workers = nullptr);
    MotionTester(const MotionTester&) = delete;
    MotionTester& operator=(const MotionTester&) = delete;

    /// Whether the straight motion from a to b is certified free (both ends included).
    bool free(const double* a, const double* b);
    bool free(const std::vector<double>& a, const std::vector<double>& b) { return free(a.data(), b.data()); }
    /// Whether the straight motion from a to b is certified free as four equal pieces, each
    /// certified whole or, where its check runs out of queries (no contact found), as four equal
    /// pieces again, `levels` levels in all (4^levels pieces at most; `levels` >= 1). `between`
    /// gets the inner ends of the pieces, in order: nothing when the four first pieces are each
    /// certified whole (the re-check, measure_trajectory, checks a motion of a short path in the
    /// same four pieces), nor when the motion is not certified.
    ///
    /// The four pieces of a level are checked on the pool's threads at once, and counted (checks,
    /// queries, the budget) in their order as if checked one after the other, up to the first
    /// that is not free: the result and the counts are the same for any thread count.
    bool free_in_pieces(const std::vector<double>& a, const std::vector<double>& b, std::size_t levels,
                        std::vector<std::vector<double>>& between);
    /// Counts queries spent outside its checks (a caller's own configuration tests before them)
    /// against the same budget.
    void charge(std::size_t queries) { queries_ += queries; }
    /// The budget or the deadline is reached (out_of_budget / timed_out say which).
    bool spent();

    std::size_t checks() const { return checks_; }
    std::size_t queries() const { return queries_; }
    bool out_of_budget() const { return out_of_budget_; }
    bool timed_out() const { return timed_out_; }
    const CollisionChecker& checker() const { return checker_; }

private:
    bool pieces(const std::vector<double>& a, const std::vector<double>& b, std::size_t levels,
                std::vector<std::vector<double>>& between, bool top);

    const CollisionChecker& checker_;
    std::size_t max_queries_, motion_queries_;
    std::chrono::steady_clock::time_point deadline_;
    std::size_t checks_ = 0, queries_ = 0;
    bool out_of_budget_ = false, timed_out_ = false;
    MotionWorkers own_;
    MotionWorkers& workers_;
};

/// Valid postures with the end effector within `tolerance` of `goal`, near q: those that turn only
/// two joints of q (two_joint_postures), and q projected onto the goal by least-squares steps
/// (project_to_target), with all joints moving and with only tip-side blocks (from joint k/4, k/2,
/// 3k/4); sorted by L1 distance from q, duplicates left out. At most `most` (the nearest). Arms
/// of 17+ links also get swing postures (issue 22): q with its base turned and its other joints
/// all bent by one angle, or their angles all scaled by one factor, solved for the goal; the
/// nearest valid one of each kind is always among those returned.
/// The candidates are made on the threads of `workers` (none: this thread), the same for any
/// number of them.
std::vector<std::vector<double>> goal_postures_near(const CollisionChecker& checker, const std::vector<double>& q,
                                                    const Vec2& goal, double tolerance, std::size_t most = 16,
                                                    MotionWorkers* workers = nullptr);

struct DirectOptions {
    /// Seed of the intermediate postures' random part.
    std::uint64_t seed = 1;
    /// Distance-query budget of one connect() call (0: none), and of one motion. The planner
    /// raises both for arms beyond 200 links (20 queries a link a motion, five motions a call).
    std::size_t max_queries = 20000;
    std::size_t motion_queries = 4000;
    /// Goal postures tried for one straight motion, and for two pieces (the nearest first).
    std::size_t straight_goals = 4;
    std::size_t two_piece_goals = 2;
    /// Intermediate postures tried per goal posture (block-wise ones first, then random ones).
    std::size_t intermediates = 8;
    /// Arms of 17+ links (issue 22): a straight motion to a goal posture is certified in 4
    /// pieces (checked on the threads at once), and a piece that the check gives up on for want
    /// of queries in 4 again, down to 64 pieces (3 levels; 0 = whole motions only), and a call
    /// may spend piece_queries more than max_queries. The extra is one
    /// number for every arm (what a 200-link corridor's straightening needs, 8 times its call's
    /// budget): a query's cost grows with the arm, and a failed call of a 1500-link arm at 8 times
    /// its budget would take seconds.
    std::size_t piece_levels = 3;
    std::size_t piece_queries = 140000;
};

/// What connect() found: the path [q, g] or [q, m, g], with g on the goal (a long arm's straight
/// motion may come in up to 64 pieces along the line, see DirectOptions::piece_levels).
struct Connection {
    Path path;
    std::size_t checks = 0, queries = 0;
};

/// Thread safety: one connect() at a time; the checker is shared (const). A long arm's pieced
/// motions are checked on the threads of `workers` (see MotionTester::free_in_pieces); the paths
/// and counts do not depend on how many there are.
class DirectConnector {
public:
    DirectConnector(const CollisionChecker& checker, DirectOptions options, MotionWorkers* workers = nullptr);

    /// A certified path from q (a valid configuration) to the goal: to goal_configuration when
    /// given, otherwise to a posture within `tolerance` of `goal`; none within the budget.
    /// `attempt` numbers the calls of one plan, so that each draws its own random postures.
    std::optional<Path> connect(const std::vector<double>& q, const Vec2& goal, double tolerance,
                                const std::vector<double>* goal_configuration, std::uint64_t attempt = 0,
                                std::chrono::steady_clock::time_point deadline =
                                    std::chrono::steady_clock::time_point::max());

    /// Work of the calls so far.
    std::size_t checks() const { return checks_; }
    std::size_t queries() const { return queries_; }

private:
    const CollisionChecker& checker_;
    DirectOptions options_;
    MotionWorkers* workers_;
    std::size_t checks_ = 0, queries_ = 0;
};

}  // namespace hgaplan
