#pragma once
/// @file
/// Every option of the planner, with its unit, range and default. The scenario's "planner"
/// block and hga_plan's flags set these by the names in parentheses.
#include <cstdint>
#include <optional>
#include <string>

namespace hgaplan {

/// How the population of each intermediate goal starts.
enum class GaMode {
    hga,           ///< ("hga") IG_1 random, IG_i seeded from IG_{i-1}'s last generation (the paper).
    conventional,  ///< ("conventional") a random population for every IG: the paper's baseline.
};

/// What makes a chromosome valid.
enum class CollisionCheck {
    motion,         ///< ("motion") the configuration and the certified straight joint-space motion to it.
    configuration,  ///< ("configuration") the configuration alone, as in the paper.
};

/// How the end-effector route crosses each free link.
enum class RouteKind {
    midpoint,   ///< ("midpoint") through free-link midpoints, as in the paper.
    optimised,  ///< ("optimised") the shortest crossing points on the same links.
};

struct PlannerOptions {
    /// (mode) See GaMode.
    GaMode mode = GaMode::hga;
    /// (population) Individuals per generation, 2 .. 100000.
    std::size_t population = 100;
    /// (max_generations) Generations allowed per intermediate goal, >= 1.
    std::size_t max_generations = 600;
    /// (inherit_fraction) Share of IG_{i-1}'s last generation (best first) that seeds IG_i, 0..1.
    double inherit_fraction = 0.1;
    /// (mutation_rate_base) Mutation probability of the base joint's gene, 0..1.
    double mutation_rate_base = 0.05;
    /// (mutation_rate_tip) Mutation probability of the distal joint's gene, 0..1; the rates rise
    /// linearly from base to tip.
    double mutation_rate_tip = 0.3;
    /// (mutation_step) Standard deviation of a mutation's change of one angle, radians, > 0.
    double mutation_step = 0.15;
    /// (crossover_rate) Probability that a pair of parents exchanges genes, 0..1.
    double crossover_rate = 0.9;
    /// (punishment) The paper's V_max: the fitness factor of an invalid chromosome, >= 1.
    double punishment = 1000.0;
    /// (goal_tolerance) End-effector distance at which an IG counts as reached, workspace units,
    /// > 0; unset: 2% of the shortest link.
    std::optional<double> goal_tolerance;
    /// (seed) Master seed: every random choice derives from it.
    std::uint64_t seed = 1;
    /// (threads) Worker threads for fitness evaluation; 0 = all cores. Results never depend on it.
    unsigned threads = 1;
    /// (smoothness_weight) Weight of the joint change from the previous configuration added to F
    /// (our extension; 0 = the paper's fitness), >= 0, per radian.
    double smoothness_weight = 0.0;
    /// (seed_from_start) hga only: IG_1's population is seeded from the start configuration
    /// (the start and perturbed copies of it, inherit_fraction of the population; the start is
    /// "IG_0") instead of being all random as in the paper (false). Long arms (25+ links) need
    /// it: their random configurations are almost never valid.
    bool seed_from_start = true;
    /// (shift_inherited) hga only: besides the seeded chromosomes as they are, the population
    /// starts with copies of them moved toward the new IG by damped-least-squares steps of the
    /// arm's Jacobian (our extension; false = the paper's Step 0). The previous answer sits one
    /// IG spacing from the new goal; the moved copy is on it to first order, so the GA mostly
    /// has to check it rather than search.
    bool shift_inherited = true;
    /// (body_guidance) hga only: plan for the whole arm, not only its tip (our extension; false =
    /// the paper's tip-only global planner). The route is one the body can follow: among the
    /// homotopy classes of the body (the start posture's body followed by the tip's route), only
    /// those whose taut backbone from the base to the tip is within reach (find_body_route); an
    /// IG no posture of its class can reach fails the plan at once. Each IG's backbone then
    /// guides the GA: a fitness term for the joints' distance from it and fitted seeds (see
    /// GoalQuery::backbone).
    bool body_guidance = true;
    /// (approach_rate) Probability that an offspring, after mutation, is moved toward the IG
    /// by damped-least-squares steps (approach_target), 0..1; 0 (default) = the paper's
    /// operators. Mutation then explores postures while the step puts the end effector back on
    /// the goal: a Lamarckian operator (our extension), in both modes. Measured: it cuts the
    /// generations of both modes (the conventional GA's most) but makes the hga's trajectories
    /// less smooth, as any posture on the goal is as fit as the one nearest the last.
    double approach_rate = 0.0;
    /// (backtracks) Budget of backtracking steps per plan, 0 .. 100000; 0 = the paper's single
    /// pass. When an IG is not reached, the planner drops the previous IG's answer and solves
    /// that IG again from a fresh random population (another posture, say the other elbow
    /// branch), then retries; at the first IG it retries that IG from a fresh population
    /// (start-seeded with seed_from_start). A
    /// greedy chain of answers can walk into a posture from which the next IG has no valid
    /// motion; this lets it out. Our extension.
    std::size_t backtracks = 8;
    /// (goal_postures) hga only: when the chain from the start fails, up to this many valid
    /// postures on the goal are searched for (a GA on the goal alone), and from each a chain is
    /// planned back along the IGs until one certified motion joins it to the chain from the
    /// start, as RRTConnect joins its two trees (see hgaplan/planner/chain.hpp). 0 .. 1000;
    /// 0 = the paper's single chain. Our extension.
    std::size_t goal_postures = 4;
    /// (collision_check) See CollisionCheck.
    CollisionCheck collision_check = CollisionCheck::motion;
    /// (ig_spacing) Spacing of the intermediate goals along the route, workspace units, > 0;
    /// unset: half the mean link length.
    std::optional<double> ig_spacing;
    /// (route) See RouteKind.
    RouteKind route = RouteKind::midpoint;
    /// (time_limit) Wall-clock limit of a whole plan, seconds, > 0; unset: none.
    std::optional<double> time_limit;

    /// @throws ScenarioError naming the field ("planner.population") when a value is out of range.
    void validate() const;
};

const char* to_string(GaMode mode);
const char* to_string(CollisionCheck check);
const char* to_string(RouteKind route);

}  // namespace hgaplan
