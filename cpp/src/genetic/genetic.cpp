#include "hgaplan/genetic/genetic.hpp"

#include "hgaplan/errors.hpp"
#include "hgaplan/global/backbone.hpp"
#include "hgaplan/kinematics/forward.hpp"
#include "hgaplan/kinematics/inverse.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace hgaplan {

namespace {

// Stream purposes: the third position coordinate of derive_seed.
constexpr std::uint64_t initial_stream = 0;  // generation 0: the initial population
constexpr std::uint64_t start_stream = 1;    // with initial_stream: perturbed copies of the start

double reflect_into(double x, double lo, double hi) {
    if (!(hi > lo)) return lo;
    const double w = hi - lo;
    double y = std::fmod(x - lo, 2.0 * w);
    if (y < 0.0) y += 2.0 * w;
    if (y > w) y = 2.0 * w - y;
    return std::clamp(lo + y, lo, hi);
}

// sum_i |a_i - b_i| over k joints, radians: the joint change, and the distance to a posture to
// move toward or to avoid.
double joint_distance(const double* a, const double* b, std::size_t k) {
    double sum = 0.0;
    for (std::size_t i = 0; i < k; ++i) sum += std::fabs(a[i] - b[i]);
    return sum;
}

// GeneticOptions::stall_window's rule after generation g = size - 1: no valid chromosome for two
// windows, or, while more than three tolerances off the IG, a window that brought the nearest
// valid one less than 2% nearer. Fitted on traces of the general suite's runs without it: IGs
// that were reached later plateau close to the IG (the last tolerances) or for under a window;
// the stuck ones sit at many tolerances for hundreds of generations.
bool stalled_at(const std::vector<double>& best, std::size_t window, double tolerance) {
    const std::size_t g = best.size() - 1;
    if (g < window) return false;
    const double now = best[g];
    if (!std::isfinite(now)) return g >= 2 * window;
    return now > 3.0 * tolerance && best[g - window] - now <= 0.02 * now;
}

}  // namespace

bool ranks_before(const Evaluation& a, std::size_t index_a, const Evaluation& b, std::size_t index_b) {
    if (a.valid != b.valid) return a.valid;
    if (a.fitness != b.fitness) return a.fitness < b.fitness;
    return index_a < index_b;
}

std::vector<std::size_t> rank_order(const std::vector<Evaluation>& evaluations) {
    std::vector<std::size_t> order(evaluations.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
        return ranks_before(evaluations[x], x, evaluations[y], y);
    });
    return order;
}

std::size_t biased_rank(std::size_t kept, Rng& rng) {
    const double u = rng.uniform();
    return std::min(kept - 1, static_cast<std::size_t>(static_cast<double>(kept) * u * u));
}

std::size_t survivor_count(std::size_t n) { return std::max<std::size_t>(1, n / 2); }

std::vector<std::size_t> select_better_half(const std::vector<Evaluation>& evaluations) {
    std::vector<std::size_t> order = rank_order(evaluations);
    order.resize(std::min(order.size(), survivor_count(evaluations.size())));
    return order;
}

std::vector<double> mutation_rates(std::size_t k, double base, double tip) {
    std::vector<double> rates(k, base);
    for (std::size_t i = 0; i < k && k > 1; ++i)
        rates[i] = base + (tip - base) * static_cast<double>(i) / static_cast<double>(k - 1);
    return rates;
}

void random_genes(double* genes, const std::vector<JointLimit>& limits, Rng& rng) {
    for (std::size_t i = 0; i < limits.size(); ++i) genes[i] = rng.uniform(limits[i].lo, limits[i].hi);
}

void crossover_genes(double* a, double* b, std::size_t k, double rate, Rng& rng) {
    if (!rng.bernoulli(rate)) return;
    for (std::size_t i = 0; i < k; ++i) {
        if (rng.next() >> 63) std::swap(a[i], b[i]);
    }
}

void mutate_genes(double* genes, const std::vector<JointLimit>& limits, const std::vector<double>& rates,
                  double step, Rng& rng, const std::vector<double>* min_steps) {
    for (std::size_t i = 0; i < limits.size(); ++i) {
        // Draw the same numbers for every gene, mutated or not, so that one gene's outcome never
        // shifts the stream of the next.
        const bool mutate = rng.bernoulli(rates[i]);
        double sigma = step;
        const double u = rng.uniform();
        if (min_steps && (*min_steps)[i] < step) sigma = step * std::pow((*min_steps)[i] / step, u);
        const double delta = sigma * rng.normal();
        if (mutate) genes[i] = reflect_into(genes[i] + delta, limits[i].lo, limits[i].hi);
    }
}

GeneticSolver::GeneticSolver(const CollisionChecker& checker, const GeneticOptions& options, ThreadPool& pool)
    : checker_(checker), options_(options), pool_(pool), k_(checker.robot().dof()) {
    options_.validate();
    if (!options_.goal_tolerance) throw ScenarioError("planner.goal_tolerance: must be resolved before solving");
    tolerance_ = *options_.goal_tolerance;
    motion_options_.max_queries = motion_query_budget;
    rates_ = mutation_rates(k_, options_.mutation_rate_base, options_.mutation_rate_tip);
    // The smallest useful step of joint i turns the rest of the arm (at most R_i long) so that the
    // end effector moves by one goal tolerance.
    const Robot& robot = checker.robot();
    min_steps_.assign(k_, options_.mutation_step);
    double rest = 0.0;
    for (std::size_t i = k_; i-- > 0;) {
        rest += robot.links[i];
        min_steps_[i] = std::min(options_.mutation_step, tolerance_ / rest);
    }
    genes_.assign(options_.population * k_, 0.0);
    evals_.assign(options_.population, Evaluation{});
}

void GeneticSolver::reset() { has_generation_ = false; }

Evaluation GeneticSolver::evaluate(const double* q, const GoalQuery& query, MotionScratch& scratch,
                                   std::vector<double>& xy, double survival_bound, std::size_t budget) const {
    const Robot& robot = checker_.robot();
    Evaluation e;
    xy.resize(2 * (k_ + 1));
    forward_into(robot, q, xy.data());
    e.distance = std::hypot(xy[2 * k_] - query.target.x(), xy[2 * k_ + 1] - query.target.y());
    const double change = joint_distance(q, query.previous, k_);
    e.joint_change = change;
    if (query.backbone) {
        double body = 0.0;
        for (std::size_t j = 1; j < k_; ++j)
            body += distance_to_polyline(Vec2(xy[2 * j], xy[2 * j + 1]), *query.backbone);
        e.body = k_ > 1 ? body / static_cast<double>(k_ - 1) : 0.0;
    }
    if (query.posture) e.posture = joint_distance(q, query.posture, k_) / static_cast<double>(k_);
    // The body and posture terms stay below one goal tolerance together, so they order
    // chromosomes on the IG (whose distances differ by less) without ever outweighing a tolerance
    // of distance to it.
    const double share = query.backbone && query.posture ? 0.5 : 1.0;
    double extra = options_.smoothness_weight * change;
    if (query.backbone) extra += share * tolerance_ * e.body / (e.body + checker_.robot().mean_link());
    if (query.posture) extra += share * tolerance_ * e.posture / (e.posture + 0.1);
    e.valid = robot.within_limits(q) && !checker_.collides_positions(xy.data());
    if (e.valid && query.avoid) {
        for (const std::vector<double>& a : *query.avoid) {
            if (joint_distance(q, a.data(), k_) < query.avoid_radius * static_cast<double>(k_)) {
                e.valid = false;
                break;
            }
        }
    }
    if (e.valid && options_.collision_check == CollisionCheck::motion) {
        // A chromosome that could not survive selection even if valid is not worth the motion
        // certificate (the expensive part): it is recorded as unchecked and ranked invalid. It
        // must also be outside the tolerance, so the reached test never misses it.
        const double fitness_if_valid = e.distance + extra;
        if (fitness_if_valid >= survival_bound && e.distance > tolerance_) {
            e.valid = false;
            e.motion_checked = false;
        } else {
            MotionCheckOptions motion = motion_options_;
            motion.max_queries = budget;
            e.valid = check_motion(checker_, query.previous, q, motion, &scratch, &motion_start_).free();
        }
    }
    e.fitness = (e.valid ? 1.0 : options_.punishment) * e.distance + extra;
    return e;
}

void GeneticSolver::sort_population() {
    const std::size_t n = options_.population;
    const std::vector<std::size_t> order = rank_order(evals_);
    scratch_genes_.resize(genes_.size());
    scratch_evals_.resize(n);
    for (std::size_t r = 0; r < n; ++r) {
        std::copy_n(genes_.begin() + static_cast<std::ptrdiff_t>(order[r] * k_), k_,
                    scratch_genes_.begin() + static_cast<std::ptrdiff_t>(r * k_));
        scratch_evals_[r] = evals_[order[r]];
    }
    genes_.swap(scratch_genes_);
    evals_.swap(scratch_evals_);
}

bool GeneticSolver::reached_index(std::size_t& index) const {
    // In rank order, the first valid chromosome within tolerance. With smoothness_weight = 0 this
    // is "the best chromosome is valid and within tolerance", the paper's rule: valid ones are
    // sorted by distance, so if the best valid one is not within tolerance, none is.
    for (std::size_t r = 0; r < evals_.size(); ++r) {
        if (!evals_[r].valid) return false;
        if (evals_[r].distance <= tolerance_) {
            index = r;
            return true;
        }
    }
    return false;
}

GoalResult GeneticSolver::solve(const GoalQuery& query, const GenerationHook& hook) {
    if (query.previous == nullptr) throw ScenarioError("GoalQuery.previous: the previous configuration is required");
    const std::size_t n = options_.population;
    const std::vector<JointLimit>& limits = checker_.robot().limits;
    const std::uint64_t seed = options_.seed;
    const std::uint64_t goal = static_cast<std::uint64_t>(query.index) + (static_cast<std::uint64_t>(query.attempt) << 32);
    if (query.fresh) has_generation_ = false;
    const std::size_t threads = pool_.size();
    GoalResult result;
    if (options_.collision_check == CollisionCheck::motion) motion_start_ = prepare_motion_start(checker_, query.previous);

    // Step 0: the initial population. hga: the best inherit_fraction of the last generation
    // (already sorted best first) keeps its slots; the rest is random.
    std::size_t inherited = 0;
    if (options_.mode == GaMode::hga && has_generation_)
        inherited = std::min(n, static_cast<std::size_t>(std::llround(options_.inherit_fraction * static_cast<double>(n))));
    // seed_from_start (hga, IG_1 only): the start configuration stands in for the "previous
    // generation": slot 0 is the start itself, the next slots up to inherit_fraction of the
    // population are the start with every joint moved by a normal step of a random scale up to
    // mutation_step. A long random chain is almost never valid, so without this a 25+-link arm
    // finds no valid chromosome for IG_1 at all.
    std::size_t from_start = 0;
    if (options_.mode == GaMode::hga && !has_generation_ && options_.seed_from_start &&
        (!query.fresh || query.index == 0))
        from_start = std::min(n, std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(
                                                               options_.inherit_fraction * static_cast<double>(n)))));
    // shift_inherited: the next `shifted` slots hold copies of the seeded ones moved toward this
    // IG by damped least squares (the first-order change that carries the previous answer to the
    // new goal), so the inherited basin starts on the goal instead of one IG spacing away. The
    // seeded ones stay as they were: when a moved copy collides, the GA still has them.
    const std::size_t seeded = std::max(inherited, from_start);
    const std::size_t shifted =
        (options_.mode == GaMode::hga && options_.shift_inherited) ? std::min(seeded, n - seeded) : 0;
    // Body guidance: the next slots hold postures fitted along the backbone, blended from the
    // previous configuration by these shares and moved onto the IG (deterministic, no draws).
    // Five fits: the slack as an arc bulging to the side the previous posture turns to, to the
    // other side, kept as the previous posture has it, as a zig-zag, and as the previous
    // posture's slack shrunk where it lay.
    static constexpr double guided_shares[] = {1.0, 0.5, 0.25};
    static constexpr Slack slacks[] = {Slack::arc, Slack::arc_flipped, Slack::keep, Slack::zigzag, Slack::shrink};
    constexpr std::size_t fits = std::size(slacks);
    // A posture to move toward (GoalQuery::posture) is one more fit, blended the same way.
    std::vector<double> fitted;
    if (options_.mode == GaMode::hga && query.backbone) {
        fitted.resize(fits * k_);
        for (std::size_t f = 0; f < fits; ++f)
            fit_backbone(checker_.robot(), *query.backbone, fitted.data() + f * k_, query.previous, slacks[f]);
    }
    if (options_.mode == GaMode::hga && query.posture) fitted.insert(fitted.begin(), query.posture, query.posture + k_);
    const std::size_t guided =
        std::min<std::size_t>((fitted.size() / std::max<std::size_t>(k_, 1)) * std::size(guided_shares), n - seeded - shifted);
    ApproachOptions approach;
    approach.tolerance = 0.25 * tolerance_;
    // Slot i < seeded as Step 0 makes it: kept from the last generation (already in genes_), or
    // the start and perturbed copies of it. A pure function of the slot, so a shifted copy can
    // rebuild its source without reading a slot another thread is writing.
    auto seed_slot = [&](std::size_t i, double* g) {
        if (i < inherited) {
            if (g != genes_.data() + i * k_) std::copy_n(genes_.data() + i * k_, k_, g);
            return;
        }
        std::copy(query.previous, query.previous + k_, g);
        if (i > 0) {
            Rng rng(derive_seed(seed, goal, initial_stream, i, start_stream));
            const double sigma = options_.mutation_step * rng.uniform();
            for (std::size_t j = 0; j < k_; ++j) g[j] = reflect_into(g[j] + sigma * rng.normal(), limits[j].lo, limits[j].hi);
        }
    };
    // With body guidance the initial population is scored in tiers, and once a tier holds a
    // chromosome on the IG the rest is drawn but not scored (it ranks last). Tier 1: the best
    // kept chromosome, its moved copy and the fitted ones, of which one is on the IG at most
    // IGs of a long arm; tier 2: the other kept and moved ones; tier 3: the random part, whose
    // chains on a long arm are never valid. Scoring everything was most of a long arm's cost.
    const bool tiered = query.backbone || query.posture;
    std::vector<std::size_t> order;  // slots in scoring order
    std::size_t tier0 = n, tier1 = n, tier2 = n;
    if (tiered) {
        if (seeded > 0) order.push_back(0);
        if (shifted > 0) order.push_back(seeded);
        tier0 = order.size();
        for (std::size_t i = seeded + shifted; i < seeded + shifted + guided; ++i) order.push_back(i);
        tier1 = order.size();
        for (std::size_t i = 1; i < seeded + shifted; ++i)
            if (i != seeded) order.push_back(i);
        tier2 = order.size();
    }
    for (std::size_t i = seeded + shifted + guided; i < n; ++i) order.push_back(i);
    if (!tiered) {
        order.clear();
        for (std::size_t i = 0; i < n; ++i) order.push_back(i);
    }
    bool evaluate_all = true;
    auto initial = [&](std::size_t begin, std::size_t end) {
        MotionScratch scratch;
        std::vector<double> xy(2 * (k_ + 1));
        for (std::size_t at = begin; at < end; ++at) {
            const std::size_t i = order[at];
            double* g = genes_.data() + i * k_;
            if (!evaluate_all) {
                if (i < seeded + shifted) {
                    seed_slot(i < seeded ? i : i - seeded, g);
                } else {
                    Rng rng(derive_seed(seed, goal, initial_stream, i));
                    random_genes(g, limits, rng);
                }
                Evaluation skipped;
                skipped.fitness = skipped.distance = std::numeric_limits<double>::infinity();
                skipped.motion_checked = false;
                evals_[i] = skipped;
                continue;
            }
            if (i < seeded) {
                seed_slot(i, g);
            } else if (i < seeded + shifted) {
                seed_slot(i - seeded, g);
                approach_target(checker_.robot(), g, query.target, approach, xy.data());
            } else if (i < seeded + shifted + guided) {
                const std::size_t slot = i - seeded - shifted;
                const double share = guided_shares[slot % std::size(guided_shares)];
                const double* fit = fitted.data() + (slot / std::size(guided_shares)) * k_;
                for (std::size_t j = 0; j < k_; ++j) {
                    const double step = std::remainder(fit[j] - query.previous[j], 2.0 * 3.14159265358979323846);
                    g[j] = std::clamp(query.previous[j] + share * step, limits[j].lo, limits[j].hi);
                }
                approach_target(checker_.robot(), g, query.target, approach, xy.data());
            } else {
                Rng rng(derive_seed(seed, goal, initial_stream, i));
                random_genes(g, limits, rng);
            }
            const bool fitted_seed = i >= seeded + shifted && i < seeded + shifted + guided;
            evals_[i] = evaluate(g, query, scratch, xy, std::numeric_limits<double>::infinity(),
                                 fitted_seed ? fitted_query_budget : motion_query_budget);
        }
    };
    // Scores order[begin, end) in parallel (or draws it, once a tier reached the IG). The kept
    // posture's tier counts as reaching only when its body lies along the backbone no worse than
    // the previous posture's did (by 5% of a link): a posture that drifts off the body's
    // corridor step by step hooks a wall later, so then the fitted ones are scored too.
    double drift_bound = std::numeric_limits<double>::infinity();
    if (query.backbone && k_ > 1) {
        std::vector<double> xy(2 * (k_ + 1));
        forward_into(checker_.robot(), query.previous, xy.data());
        double body = 0.0;
        for (std::size_t j = 1; j < k_; ++j) body += distance_to_polyline(Vec2(xy[2 * j], xy[2 * j + 1]), *query.backbone);
        drift_bound = 1.25 * body / static_cast<double>(k_ - 1) + 0.05 * checker_.robot().mean_link();
    }
    auto run_tier = [&](std::size_t begin, std::size_t end, double body_bound) {
        if (end <= begin) return;
        pool_.parallel_for(end - begin, std::max<std::size_t>(1, (end - begin) / (4 * threads)),
                           [&](std::size_t b, std::size_t e) { initial(begin + b, begin + e); });
        if (evaluate_all) result.evaluations += end - begin;
        for (std::size_t at = begin; at < end && evaluate_all; ++at) {
            const Evaluation& e = evals_[order[at]];
            if (e.valid && e.distance <= tolerance_ && e.body <= body_bound) evaluate_all = false;
        }
    };
    const double anywhere = std::numeric_limits<double>::infinity();
    run_tier(0, std::min(tier0, n), drift_bound);
    run_tier(std::min(tier0, n), std::min(tier1, n), anywhere);
    run_tier(std::min(tier1, n), std::min(tier2, n), anywhere);
    run_tier(std::min(tier2, n), n, anywhere);
    has_generation_ = true;
    sort_population();

    const std::size_t kept = survivor_count(n);
    const std::size_t children = n - kept;
    const std::size_t pairs = (children + 1) / 2;
    std::size_t chosen = 0;
    // best_distance[g]: the nearest valid chromosome after generation g (infinite when none is
    // valid), for the stall rule. Long arms improve in rarer steps (fewer offspring are valid),
    // so their window grows with the links.
    std::vector<double> best_distance;
    const std::size_t window = options_.stall_window == 0 ? 0 : std::max(options_.stall_window, 5 * k_);
    auto nearest_valid = [&] {
        double d = std::numeric_limits<double>::infinity();
        for (const Evaluation& e : evals_)
            if (e.valid) d = std::min(d, e.distance);
        return d;
    };
    if (window > 0) best_distance.push_back(nearest_valid());
    while (!reached_index(chosen)) {
        if (result.generations >= options_.max_generations) break;
        if (window > 0 && stalled_at(best_distance, window, tolerance_)) {
            result.stalled = true;
            break;
        }
        if (hook && !hook(result.generations + 1, evals_.front())) {
            result.stopped = true;
            break;
        }
        const std::uint64_t generation = ++result.generations;
        // With every kept parent valid, an offspring no better than the worst of them cannot be
        // among the next `kept` (ties go to the parents' lower slots).
        const double survival_bound =
            evals_[kept - 1].valid ? evals_[kept - 1].fitness : std::numeric_limits<double>::infinity();
        // Steps 1-3: the kept parents stay in slots [0, kept) (sorted best first); offspring
        // pair p fills slots kept + 2p and kept + 2p + 1.
        auto breed = [&](std::size_t begin, std::size_t end) {
            MotionScratch scratch;
            std::vector<double> xy(2 * (k_ + 1));
            std::vector<double> a(k_), b(k_);
            for (std::size_t p = begin; p < end; ++p) {
                Rng rng(derive_seed(seed, goal, generation, p));
                const std::size_t pa = biased_rank(kept, rng);
                const std::size_t pb = biased_rank(kept, rng);
                std::copy_n(genes_.data() + pa * k_, k_, a.data());
                std::copy_n(genes_.data() + pb * k_, k_, b.data());
                crossover_genes(a.data(), b.data(), k_, options_.crossover_rate, rng);
                mutate_genes(a.data(), limits, rates_, options_.mutation_step, rng, &min_steps_);
                mutate_genes(b.data(), limits, rates_, options_.mutation_step, rng, &min_steps_);
                // Both draws are made whatever their outcome, so one never shifts the stream.
                const bool approach_a = rng.bernoulli(options_.approach_rate);
                const bool approach_b = rng.bernoulli(options_.approach_rate);
                if (approach_a) approach_target(checker_.robot(), a.data(), query.target, approach, xy.data());
                if (approach_b) approach_target(checker_.robot(), b.data(), query.target, approach, xy.data());
                const std::size_t s0 = kept + 2 * p;
                std::copy_n(a.data(), k_, genes_.data() + s0 * k_);
                evals_[s0] = evaluate(a.data(), query, scratch, xy, survival_bound);
                if (s0 + 1 < n) {
                    std::copy_n(b.data(), k_, genes_.data() + (s0 + 1) * k_);
                    evals_[s0 + 1] = evaluate(b.data(), query, scratch, xy, survival_bound);
                }
            }
        };
        pool_.parallel_for(pairs, std::max<std::size_t>(1, pairs / (4 * threads)), breed);
        result.evaluations += children;
        sort_population();
        if (window > 0) best_distance.push_back(nearest_valid());
    }

    result.reached = reached_index(chosen);
    if (!result.reached) chosen = 0;
    result.best.assign(genes_.begin() + static_cast<std::ptrdiff_t>(chosen * k_),
                       genes_.begin() + static_cast<std::ptrdiff_t>((chosen + 1) * k_));
    result.best_evaluation = evals_[chosen];
    return result;
}

}  // namespace hgaplan
