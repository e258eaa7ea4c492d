#pragma once
/// @file
/// The local motion planner's genetic algorithm (the paper's section 3): one run per
/// intermediate goal (IG), a chromosome being the k joint angles.
///
/// Fitness (minimised), the paper's equation (1): F = f_collision * D_s, D_s the end-effector
/// distance to the IG, f_collision = 1 for a valid chromosome and V_max (`punishment`) otherwise,
/// plus `smoothness_weight` times the joint change sum_i |q_i - p_i| from the previous
/// configuration p (our extension; 0 by default). Taken literally, F lets a colliding chromosome
/// very close to the IG (small D_s) outrank a valid one farther away whenever V_max * D_invalid <
/// D_valid. The ranking therefore compares validity first: every valid chromosome ranks above
/// every invalid one, valid ones by F, invalid ones by F (so by D_s), ties by slot index. For any
/// V_max large enough that the literal formula never inverts a valid/invalid pair, this is the
/// same order; the reported fitness is still the paper's F.
///
/// One generation: sort, keep the better half (the paper's top-50% selection), refill the other
/// half with offspring. The paper leaves open how parents are drawn from the kept half; here each
/// parent is the kept one of rank floor(kept * u^2), u uniform, so better ranks breed more (the
/// best about 1/sqrt(r) times as often as rank r). Against uniform draws this halved the
/// generations on the two-obstacle example and kept an inherited basin from being swamped by the
/// random part of an hga population. Pairs of parents exchange same-position genes (Figure 6) with
/// probability `crossover_rate`, then each gene mutates with a probability rising linearly from
/// `mutation_rate_base` at the base joint to `mutation_rate_tip` at the distal joint: a normal
/// step reflected into the joint limits, whose standard deviation is drawn log-uniformly between
/// `mutation_step` and the angle that moves the end effector by one goal tolerance (multi-scale:
/// one generation both explores and refines; a fixed step either cannot reach the tolerance
/// quickly or cannot leave a basin).
///
/// Motion checks (collision_check = motion) dominate the cost. Three things keep them cheap
/// without changing which chromosomes are valid: the distances at the previous configuration
/// are measured once per IG, a few samples reject most colliding motions before the certificate,
/// and an offspring that could not survive selection even if valid is not checked at all. A
/// motion needing more than motion_query_budget distance queries counts as invalid.
#include "hgaplan/collision/checker.hpp"
#include "hgaplan/collision/motion.hpp"
#include "hgaplan/genetic/random.hpp"
#include "hgaplan/genetic/thread_pool.hpp"
#include "hgaplan/genetic/options.hpp"

#include <cstddef>
#include <functional>
#include <limits>
#include <vector>

namespace hgaplan {

/// The score of one chromosome for one IG.
struct Evaluation {
    /// F: (valid ? 1 : V_max) * distance + smoothness_weight * joint_change, plus with a backbone
    /// tolerance * body / (body + mean link): less than one goal tolerance, so among chromosomes on
    /// the IG the one nearest the backbone ranks first while it never outweighs distance to the IG.
    double fitness = 0.0;
    /// D_s: end-effector distance to the IG, workspace units.
    double distance = 0.0;
    /// sum_i |q_i - p_i| from the previous configuration, radians.
    double joint_change = 0.0;
    /// Inside the limits and collision-free (and, with collision_check = motion, the certified
    /// straight motion from the previous configuration is collision-free), and not near a posture
    /// the query avoids (GoalQuery::avoid).
    bool valid = false;
    /// False when the motion check was skipped because the chromosome could not survive
    /// selection (see GeneticSolver::evaluate); it then counts as invalid.
    bool motion_checked = true;
    /// With a backbone (GoalQuery::backbone): the mean distance of the joints between base and
    /// tip from it, workspace units; 0 without one.
    double body = 0.0;
    /// With a posture (GoalQuery::posture): the mean |q_i - posture_i|, radians; 0 without one.
    double posture = 0.0;
};

/// True when a ranks strictly before b (valid first, then lower fitness, then lower index).
bool ranks_before(const Evaluation& a, std::size_t index_a, const Evaluation& b, std::size_t index_b);

/// Indices 0..n-1 sorted best first by ranks_before.
std::vector<std::size_t> rank_order(const std::vector<Evaluation>& evaluations);

/// A parent's rank among `kept` survivors: floor(kept * u^2), biased to the best (rank 0).
std::size_t biased_rank(std::size_t kept, Rng& rng);

/// How many survive selection out of a population of n: n / 2, at least 1.
std::size_t survivor_count(std::size_t n);

/// The paper's top-50% selection: the indices of the better half (survivor_count), best first.
std::vector<std::size_t> select_better_half(const std::vector<Evaluation>& evaluations);

/// Per-gene mutation probabilities, rising linearly from `base` (joint 1) to `tip` (joint k).
std::vector<double> mutation_rates(std::size_t k, double base, double tip);

/// Uniform random genes within the limits.
void random_genes(double* genes, const std::vector<JointLimit>& limits, Rng& rng);

/// The paper's crossover (Figure 6): with probability `rate` the pair exchanges genes, each
/// position independently with probability 1/2; gene i only ever moves between a[i] and b[i].
void crossover_genes(double* a, double* b, std::size_t k, double rate, Rng& rng);

/// Mutation: gene i, with probability rates[i], moves by a normal step, reflected back into
/// [lo, hi]; genes stay within the limits. The step's standard deviation is `step`, or, with
/// `min_steps`, drawn log-uniformly between (*min_steps)[i] and `step` for each gene: a
/// multi-scale mutation that explores and refines in the same generation.
void mutate_genes(double* genes, const std::vector<JointLimit>& limits, const std::vector<double>& rates,
                  double step, Rng& rng, const std::vector<double>* min_steps = nullptr);

/// One IG to solve.
struct GoalQuery {
    /// The IG: the end-effector target, workspace units.
    Vec2 target = Vec2::Zero();
    /// The previous configuration (k angles): where the motion to the answer starts and what the
    /// smoothness term measures from. Must stay alive during solve().
    const double* previous = nullptr;
    /// The IG's 0-based index: part of every random stream's position.
    std::size_t index = 0;
    /// How many times this IG was solved before in the same plan (backtracking): also part of
    /// every stream's position, so a retry draws new numbers. 0 keeps the streams of a plan
    /// without backtracking.
    std::size_t attempt = 0;
    /// Forget the last generation: start from a random population, with seed_from_start the
    /// start-seeded one (a retry after backtracking looks for another posture; at IG 1 the
    /// start stays in, the only configuration a long arm is sure to find valid).
    bool fresh = false;
    /// Body guidance (our extension; PlannerOptions::body_guidance): the backbone the body should
    /// lie along for this IG, base first, the IG last (see hgaplan/global/backbone.hpp). With one,
    /// F gains a term for the joints' mean distance from it (see Evaluation::fitness), and the hga's initial
    /// population gains postures fitted along it (fit_backbone), blended from the previous
    /// configuration and moved onto the IG. Null: the paper's fitness. Must outlive solve().
    const std::vector<Vec2>* backbone = nullptr;
    /// A posture to move toward (our extension: the chain from the start meeting one planned
    /// back from the goal, see hgaplan/planner/chain.hpp), k angles. With one, F gains a term for
    /// the mean joint distance from it, of the same kind and bound as the backbone's (the two
    /// share one tolerance when both are set), and the hga's initial population gains the
    /// posture blended from the previous configuration, moved onto the IG. Must outlive solve().
    const double* posture = nullptr;
    /// Postures the answer must stay away from (our extension: the backward search's goal
    /// postures already tried, so that every attempt starts from a new one), k angles each. A
    /// chromosome whose mean |q_i - a_i| to one of them is below `avoid_radius` radians counts
    /// as invalid. Null: none. Must outlive solve().
    const std::vector<std::vector<double>>* avoid = nullptr;
    double avoid_radius = 0.0;
};

/// The answer for one IG.
struct GoalResult {
    /// The chosen chromosome (k angles): the best valid one within tolerance when reached,
    /// otherwise the best-ranked one.
    std::vector<double> best;
    Evaluation best_evaluation;
    bool reached = false;
    /// Generations of selection, crossover and mutation run (0: the initial population already
    /// reached the IG).
    std::size_t generations = 0;
    /// Fitness evaluations, the initial population included.
    std::size_t evaluations = 0;
    /// The hook asked to stop (time limit, cancellation) before the IG was reached.
    bool stopped = false;
    /// Given up before max_generations by GeneticOptions::stall_window (not reached, not stopped).
    bool stalled = false;
};

/// Called on the solving thread before each generation (generation = 1, 2, ...) with the current
/// best; return false to stop the run. It may throw (the exception leaves solve()).
using GenerationHook = std::function<bool(std::size_t generation, const Evaluation& best)>;

/// The genetic solver. It keeps the last generation of the previous IG, which seeds the next
/// one in GaMode::hga.
///
/// Determinism: each individual of the initial population draws from the stream at position
/// (seed, IG, 0, slot), each offspring pair from (seed, IG, generation, pair); evaluation is a
/// pure function of the chromosome; sorting breaks ties by slot. So the same options and seed
/// give bit-identical results for any number of threads.
///
/// Thread safety: none (one solve at a time); it uses the pool for evaluation.
class GeneticSolver {
public:
    /// `options` must be validated with goal_tolerance set (the Planner resolves it). The checker
    /// and the pool must outlive the solver.
    /// @throws ScenarioError when options are invalid or goal_tolerance is unset.
    GeneticSolver(const CollisionChecker& checker, const GeneticOptions& options, ThreadPool& pool);

    /// Runs the GA for one IG, starting from a population seeded according to the mode.
    GoalResult solve(const GoalQuery& query, const GenerationHook& hook = {});

    /// Forgets the last generation: the next solve starts from a random population.
    void reset();

    /// The last generation, to put back with restore() (backtracking that found nothing better).
    struct Snapshot {
        std::vector<double> genes;
        std::vector<Evaluation> evaluations;
        bool has_generation = false;
    };
    Snapshot snapshot() const { return {genes_, evals_, has_generation_}; }
    void restore(const Snapshot& s) {
        genes_ = s.genes;
        evals_ = s.evaluations;
        has_generation_ = s.has_generation;
    }

    /// The last generation, best first: population() x k genes, row-major, and their scores.
    const std::vector<double>& genes() const { return genes_; }
    const std::vector<Evaluation>& evaluations() const { return evals_; }
    std::size_t population() const { return options_.population; }
    std::size_t dof() const { return k_; }

    /// Distance queries one candidate's motion check may spend. A motion that needs more (a long
    /// sweep, or one grazing an obstacle) counts as invalid: such candidates cost up to a thousand
    /// queries each and make poor trajectories anyway. The planner's final re-check uses the full
    /// MotionCheckOptions budget.
    static constexpr std::size_t motion_query_budget = 300;



    /// Scores chromosome q for `query` (thread-safe; `scratch` one per thread). With
    /// collision_check = motion, a collision-free chromosome outside the tolerance whose fitness
    /// would be >= `survival_bound` even if valid skips the motion check: it is marked invalid
    /// with motion_checked = false, as it cannot survive selection either way.
    /// `budget` is the motion check's query budget (motion_query_budget unless given).
    Evaluation evaluate(const double* q, const GoalQuery& query, MotionScratch& scratch, std::vector<double>& xy,
                        double survival_bound = std::numeric_limits<double>::infinity(),
                        std::size_t budget = motion_query_budget) const;

    /// Query budget of a fitted seed's motion (body guidance): a fit is a posture the body can
    /// take at this IG, often a long sweep from the previous one; there are few of them, so they
    /// may spend what a long certified motion needs.
    static constexpr std::size_t fitted_query_budget = 4000;

private:
    void sort_population();
    bool reached_index(std::size_t& index) const;

    const CollisionChecker& checker_;
    GeneticOptions options_;
    MotionCheckOptions motion_options_;
    MotionStart motion_start_;  // distances at query.previous, for every candidate's motion
    ThreadPool& pool_;
    std::size_t k_;
    double tolerance_;
    std::vector<double> rates_;
    std::vector<double> min_steps_;
    std::vector<double> genes_;
    std::vector<Evaluation> evals_;
    std::vector<double> scratch_genes_;
    std::vector<Evaluation> scratch_evals_;
    bool has_generation_ = false;
};

}  // namespace hgaplan
