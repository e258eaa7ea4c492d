#pragma once
/// @file
/// The genetic algorithm's options: one run per intermediate goal (see genetic.hpp). Nested in
/// PlannerOptions as `genetic`; the scenario's "planner" block, the keyword arguments and
/// hga_plan's flags set them by the names in parentheses (the option table,
/// hgaplan/options/options.hpp, holds their ranges and defaults).
#include <cstddef>
#include <cstdint>
#include <optional>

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

struct GeneticOptions {
    /// (mode) See GaMode.
    GaMode mode = GaMode::hga;
    /// (population) Individuals per generation, 2 .. 100000.
    std::size_t population = 100;
    /// (max_generations) Generations allowed per intermediate goal, 1 .. 100000000.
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
    /// > 0; unset: 2% of the shortest link (the Planner resolves it before solving).
    std::optional<double> goal_tolerance;
    /// (seed) Master seed: every random choice derives from it.
    std::uint64_t seed = 1;
    /// (threads) Worker threads for fitness evaluation, 0 .. 1024; 0 = all cores. Results never
    /// depend on it.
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
    /// (approach_rate) Probability that an offspring, after mutation, is moved toward the IG
    /// by damped-least-squares steps (approach_target), 0..1; 0 (default) = the paper's
    /// operators. Mutation then explores postures while the step puts the end effector back on
    /// the goal: a Lamarckian operator (our extension), in both modes. Measured: it cuts the
    /// generations of both modes (the conventional GA's most) but makes the hga's trajectories
    /// less smooth, as any posture on the goal is as fit as the one nearest the last.
    double approach_rate = 0.0;
    /// (collision_check) See CollisionCheck.
    CollisionCheck collision_check = CollisionCheck::motion;
    /// (stall_window) An IG is given up before max_generations when it stalls: over a window of
    /// max(stall_window, 5 x links) generations its nearest valid chromosome, still more than
    /// three tolerances away, came less than 2% nearer, or no chromosome was valid for two
    /// windows. Backtracking and the other searches get the generations left (our extension;
    /// 0 = off, the paper's fixed budget), 0 .. 100000000.
    std::size_t stall_window = 50;

    /// Checks every field against the option table's range.
    /// @throws ScenarioError naming the field ("planner.population") when a value is out of range.
    void validate() const;
};

const char* to_string(GaMode mode);
const char* to_string(CollisionCheck check);

}  // namespace hgaplan
