#pragma once
/// @file
/// The result of a whole plan: the trajectory, what the global planner found, per-IG statistics,
/// quality metrics and timings.
#include "hgaplan/global/global_planner.hpp"
#include "hgaplan/kinematics/forward.hpp"
#include "hgaplan/options/options.hpp"
#include "hgaplan/path/path.hpp"

#include <string>
#include <vector>

namespace hgaplan {

/// The GA's run for one intermediate goal.
struct GoalStats {
    /// Generations of selection, crossover and mutation (0: the initial population reached it).
    std::size_t generations = 0;
    /// Fitness evaluations, the initial population included.
    std::size_t evaluations = 0;
    /// F of the chosen configuration (the paper's fitness, with the smoothness term if any).
    double best_fitness = 0.0;
    /// End-effector distance of the chosen configuration to the IG, workspace units.
    double distance = 0.0;
    /// The chosen configuration is valid (in the sense of the collision_check option).
    bool valid = false;
    /// Valid and within goal_tolerance.
    bool reached = false;
    /// Wall-clock time of this IG's run, seconds.
    double seconds = 0.0;
};

/// Quality of the trajectory. "Contiguous configurations" are rows i and i+1 of configurations.
struct PlanMetrics {
    /// The paper's Figures 8, 9, 12: per link, the mean absolute change of the link's absolute
    /// angle (the running sum of joint angles, the paper's theta_i) between contiguous
    /// configurations, radians. Empty with fewer than two configurations.
    std::vector<double> link_variation;
    /// Mean of link_variation (the "average" bar of the figures), radians.
    double average_variation = 0.0;
    /// Per joint, the mean absolute change of the (relative) joint angle, radians.
    std::vector<double> joint_variation;
    /// Sum over motions and joints of |dq|, radians (L1; PathQuality::total_joint_change).
    double total_joint_change = 0.0;
    /// Sum over motions of the Euclidean norm of dq, radians (L2; PathQuality::joint_path_length).
    double joint_path_length = 0.0;
    /// Largest |dq| of one joint in one motion, radians.
    double max_joint_change = 0.0;
    /// Length of the end effector's curve along the motions, workspace units
    /// (PathQuality::end_effector_path_length).
    double end_effector_path_length = 0.0;
    /// Smallest clearance (CollisionChecker::clearance) over the configurations; 0 if one collides.
    double min_clearance = 0.0;
    /// Configurations that collide or leave the limits, re-checked after planning.
    std::size_t invalid_configurations = 0;
    /// Motions between contiguous configurations that are not certified free (check_motion),
    /// re-checked after planning whatever collision_check was.
    std::size_t invalid_motions = 0;
    /// IGs whose run reached them.
    std::size_t goals_reached = 0;
    /// Generations and evaluations over all IGs, those of attempts undone by backtracking included.
    std::size_t total_generations = 0;
    std::size_t total_evaluations = 0;
    /// Backtracking steps taken (PlannerOptions::backtracks).
    std::size_t backtracks = 0;
    /// total_evaluations / timings.local_seconds.
    double evaluations_per_second = 0.0;
    /// The measures of the path as planned, before refinement (Plan::chain_configurations); the
    /// same as the fields above when the plan was not refined.
    PathQuality before_refinement;
};

/// What the refinement stage did (PlannerOptions::refine; see hgaplan/refine/refine.hpp).
struct RefinementReport {
    /// It ran: the plan succeeded and refine was on (and time was left).
    bool ran = false;
    std::size_t attempts = 0;
    std::size_t accepted = 0;
    std::size_t motion_checks = 0;
    std::size_t queries = 0;
    std::size_t rounds = 0;
    /// Ended by refine_time or the plan's time_limit rather than its work budget or convergence.
    bool timed_out = false;
};

/// Wall-clock seconds of each stage.
struct PlanTimings {
    double direct_seconds = 0.0;  ///< the direct connection tried before the global stage
    double global_seconds = 0.0;  ///< decomposition, route and IGs
    double local_seconds = 0.0;   ///< the GA over all IGs (with the direct connections along the chain)
    double refine_seconds = 0.0;  ///< the refinement
    double verify_seconds = 0.0;  ///< re-checking configurations and motions, metrics
    double total_seconds = 0.0;
};

/// How a plan ended, next to its human reason (OMPL's PlannerStatus is the model). Callers
/// branch on this, never on the reason's text.
enum class PlanStatus {
    success,                 ///< every IG reached, every configuration and motion valid on re-check
    invalid_start,           ///< the start touches an obstacle, a wall or itself: no certified motion leaves it
    no_route,                ///< the goal's free region is not connected to the start's
    unreachable,             ///< an IG is out of reach for the arm's body (body guidance)
    no_valid_configuration,  ///< an IG had no valid configuration at all: the chain of motions broke there
    goals_not_reached,       ///< some IGs were left outside the tolerance (valid, but not on them)
    no_goal_posture,         ///< and planning back from the goal found no valid posture on it
    time_limit,              ///< the time limit stopped planning, or the re-check, first
    invalid_on_recheck,      ///< planned, but configurations or motions fail the independent re-check
};

/// The status's name as written in JSON and by Python's PlanStatus: "success", "invalid_start", ...
const char* status_name(PlanStatus status);

struct Plan {
    /// Every IG reached and every configuration and motion valid (status == PlanStatus::success).
    bool success = false;
    /// How the plan ended; the reason gives the detail.
    PlanStatus status = PlanStatus::success;
    /// Why not, on failure (empty on success).
    std::string reason;
    /// The path to follow: row 0 the start, then configurations joined by straight joint-space
    /// motions, k relative joint angles each, radians. The refined path when refinement ran,
    /// otherwise chain_configurations.
    ConfigurationBatch configurations;
    /// The path as planned, before refinement: row 0 the start, then one row per IG planned (fewer
    /// than IGs + 1 when the plan stopped early), row i > 0 with its end effector on
    /// intermediate_goals[i - 1], then the last connection_rows rows of a direct connection to
    /// the goal, if one ended the plan.
    ConfigurationBatch chain_configurations;
    /// Rows at the end of chain_configurations that a direct connection added (0, 1 or 2).
    std::size_t connection_rows = 0;
    /// How the path was found: "direct" (a direct connection from the start), "chain" (the GA's
    /// chain along the IGs), "walk" (the tip's route walked without a GA, hgaplan/connect/walk.hpp),
    /// or "chain+direct" / "walk+direct" (ended by a direct connection).
    std::string method = "chain";
    /// What refinement did.
    RefinementReport refinement;
    /// The end-effector route polyline (start point, crossings, goal).
    std::vector<Vec2> route;
    /// The MAKLINK free links of the decomposition.
    std::vector<FreeLink> free_links;
    /// IG_1..IG_n; IG_n is the goal. When the chain from the start met one planned back from a
    /// goal posture (PlannerOptions::goal_postures), the IGs of both parts, in the order planned.
    std::vector<Vec2> intermediate_goals;
    /// One per IG planned.
    std::vector<GoalStats> per_goal;
    PlanMetrics metrics;
    PlanTimings timings;
    /// The options as used: goal_tolerance and ig_spacing resolved, the seed included.
    PlannerOptions options;

    /// The result document: top-level keys success, status, reason, method, configurations,
    /// chain_configurations, connection_rows, intermediate_goals, route, free_links, per_goal,
    /// metrics, refinement, timings, options. `indent` < 0: one line.
    std::string to_json(int indent = 2) const;
};

}  // namespace hgaplan
