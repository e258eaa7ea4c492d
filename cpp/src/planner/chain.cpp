#include "hgaplan/planner/chain.hpp"

#include "clock.hpp"

#include "hgaplan/collision/motion.hpp"
#include "hgaplan/kinematics/forward.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <sstream>

namespace hgaplan {

namespace {

using detail::Clock;
using detail::fmt;
using detail::seconds_since;
using Work = std::pair<std::size_t, std::size_t>;  // generations, evaluations

Work work_of(const std::vector<GoalStats>& goals) {
    Work w{0, 0};
    for (const GoalStats& g : goals) {
        w.first += g.generations;
        w.second += g.evaluations;
    }
    return w;
}

GoalStats stats_of(const GoalResult& r, Work undone, Clock::time_point ti) {
    GoalStats stats;
    stats.generations = r.generations + undone.first;
    stats.evaluations = r.evaluations + undone.second;
    stats.best_fitness = r.best_evaluation.fitness;
    stats.distance = r.best_evaluation.distance;
    stats.valid = r.best_evaluation.valid;
    stats.reached = r.reached;
    stats.seconds = seconds_since(ti);
    return stats;
}

// Random streams of the backward search, apart from every forward attempt (backtracking counts
// those from 0 and is capped at 100000 steps).
constexpr std::size_t goal_posture_attempt = std::size_t{1} << 20;
// Goal postures of one backward search differ by at least this mean joint angle, radians. Without
// it the four postures of a failed wrap-around plan were one and the same; 0.2 rad a joint is
// well apart and still near enough for the searches drawn toward the forward chain.
constexpr double distinct_posture_radius = 0.2;

// The forward chain: the paper's greedy pass along the IGs, with backtracking
// (PlannerOptions::backtracks).
class ForwardChain {
public:
    ForwardChain(GeneticSolver& solver, const PlannerOptions& options, const std::vector<Vec2>& goals,
                 const std::vector<std::vector<Vec2>>& backbones, const ChainHooks& hooks, ChainResult& out)
        : solver_(solver), options_(options), goals_(goals), backbones_(backbones), hooks_(hooks), out_(out),
          attempts_(goals.size(), 0), spent_(goals.size(), {0, 0}) {}

    // Fills out_ (configs from row 0, which must hold the start): status success or why not.
    void run();

private:
    // Appends IG i's answer; false when the chain of motions is broken there.
    bool commit(std::size_t i, const GoalStats& stats, const std::vector<double>& best);
    // Puts the checkpoint back; `extra` is work of the cascade not yet in per_goal or spent.
    // Returns the IG to go on with.
    std::size_t put_back(Work extra);
    // Asks hooks_.finish for a direct connection from the last row (the chain going on with IG
    // `next`); true when one ended the chain. `extra`: work of the run that failed at `next`.
    bool finished(std::size_t next, Work extra = {0, 0});
    GoalStats take_stats(const GoalResult& r, std::size_t i, Clock::time_point ti) {
        const GoalStats s = stats_of(r, spent_[i], ti);
        spent_[i] = {0, 0};
        return s;
    }

    GeneticSolver& solver_;
    const PlannerOptions& options_;
    const std::vector<Vec2>& goals_;
    const std::vector<std::vector<Vec2>>& backbones_;
    const ChainHooks& hooks_;
    ChainResult& out_;
    bool all_reached_ = true;
    // attempts_[i] numbers the runs of IG i, spent_[i] holds the generations and evaluations of
    // its runs that were undone, so per_goal counts all work.
    std::vector<std::size_t> attempts_;
    std::vector<Work> spent_;
    // Backtracking is tentative: the chain before the first step of a cascade is kept as a
    // checkpoint. The cascade steps back one IG per unreached re-solve while budget is left; it
    // ends when the chain gets past the IG that failed, or, when the budget runs out first, by
    // putting the checkpoint back (with the failed IG's best answer as it was, all work of the
    // cascade counted on it). So backtracking never leaves a plan worse than the single pass; it
    // can only cost time.
    struct Checkpoint {
        std::size_t failed = 0;
        GoalStats failed_stats;
        std::vector<double> failed_best;
        std::vector<GoalStats> per_goal;
        std::vector<std::vector<double>> configs;
        GeneticSolver::Snapshot population;  // after the failed IG's run
    };
    std::optional<Checkpoint> checkpoint_;
};

bool ForwardChain::commit(std::size_t i, const GoalStats& stats, const std::vector<double>& best) {
    out_.per_goal.push_back(stats);
    out_.configs.push_back(best);
    out_.goal_of_row.push_back(i);
    if (stats.reached) return true;
    all_reached_ = false;
    // Without a valid configuration the chain of motions is broken: stop. With one (valid but
    // not within tolerance) go on, as the paper's conventional GA did, and report the failure
    // at the end.
    if (stats.valid) return true;
    out_.status = PlanStatus::no_valid_configuration;
    out_.reason = "IG " + std::to_string(i + 1) + " of " + std::to_string(goals_.size()) +
                  " not reached: no valid configuration found in " + std::to_string(stats.generations) +
                  " generations";
    return false;
}

std::size_t ForwardChain::put_back(Work extra) {
    Checkpoint& c = *checkpoint_;
    Work total = work_of(out_.per_goal);
    for (Work& w : spent_) {
        total.first += w.first;
        total.second += w.second;
        w = {0, 0};
    }
    const Work kept = work_of(c.per_goal);
    c.failed_stats.generations = total.first + extra.first - kept.first;
    c.failed_stats.evaluations = total.second + extra.second - kept.second;
    out_.per_goal = std::move(c.per_goal);
    out_.configs = std::move(c.configs);
    out_.goal_of_row.resize(out_.per_goal.size());
    solver_.restore(c.population);
    const std::size_t failed = c.failed;
    const bool go_on = commit(failed, c.failed_stats, c.failed_best);
    checkpoint_.reset();
    return go_on ? failed + 1 : failed;
}

bool ForwardChain::finished(std::size_t next, Work extra) {
    if (!hooks_.finish || next >= goals_.size()) return false;
    std::optional<Path> path = hooks_.finish(out_.configs.back(), next);
    if (!path) return false;
    for (std::size_t r = 1; r < path->size(); ++r) out_.configs.push_back(std::move((*path)[r]));
    out_.connection_rows = path->size() - 1;
    // Work undone by backtracking, and the failed run's, counted on the last row (none when the
    // chain ends at the start: it has no row of its own).
    for (const Work& w : spent_) {
        extra.first += w.first;
        extra.second += w.second;
    }
    if (!out_.per_goal.empty()) {
        out_.per_goal.back().generations += extra.first;
        out_.per_goal.back().evaluations += extra.second;
    }
    checkpoint_.reset();
    return true;
}

void ForwardChain::run() {
    const std::size_t n = goals_.size();
    std::size_t backtracks_left = options_.backtracks;
    bool fresh = false;
    bool timed_out = false;
    // Direct connections along the chain: every eighth of the IGs, and once where each IG is
    // first not reached.
    const std::size_t finish_stride = std::max<std::size_t>(1, n / 8);
    std::vector<char> finish_tried(n, 0);
    for (std::size_t i = 0; i < n && out_.reason.empty();) {
        if (!hooks_.keep_going()) {
            timed_out = true;
        } else {
            if (hooks_.report) hooks_.report(ChainHooks::Event::goal_started, i, 0, nullptr, false);
            const Clock::time_point ti = Clock::now();
            GoalQuery query;
            query.target = goals_[i];
            query.previous = out_.configs.back().data();
            query.index = i;
            query.attempt = attempts_[i];
            query.fresh = fresh;
            if (i < backbones_.size()) query.backbone = &backbones_[i];
            fresh = false;
            auto hook = [&](std::size_t generation, const Evaluation& best) {
                if (!hooks_.keep_going()) return false;
                if (hooks_.report) hooks_.report(ChainHooks::Event::generation, i, generation, &best, false);
                return true;
            };
            GoalResult r = solver_.solve(query, hook);
            if (r.stopped) {
                timed_out = true;
            } else {
                if (hooks_.report)
                    hooks_.report(ChainHooks::Event::goal_finished, i, r.generations, &r.best_evaluation, r.reached);
                if (r.reached) {
                    commit(i, take_stats(r, i, ti), r.best);
                    ++i;
                    if (checkpoint_ && i > checkpoint_->failed) checkpoint_.reset();  // past it
                    if (i % finish_stride == 0 && !finish_tried[std::min(i, n - 1)]) {
                        finish_tried[std::min(i, n - 1)] = 1;
                        if (finished(i)) break;
                    }
                    continue;
                }
                if (!finish_tried[i]) {
                    finish_tried[i] = 1;
                    if (finished(i, {r.generations, r.evaluations})) break;
                }
                if (backtracks_left > 0) {
                    // Drop the previous IG's answer and solve that IG again from a fresh
                    // population; at IG 1 retry IG 1 itself from one.
                    --backtracks_left;
                    ++out_.backtracks;
                    if (!checkpoint_) {
                        checkpoint_ = Checkpoint{i, take_stats(r, i, ti), r.best, out_.per_goal, out_.configs,
                                                 solver_.snapshot()};
                        spent_[i] = {checkpoint_->failed_stats.generations, checkpoint_->failed_stats.evaluations};
                    } else {
                        spent_[i].first += r.generations;
                        spent_[i].second += r.evaluations;
                    }
                    ++attempts_[i];
                    if (i > 0) {
                        --i;
                        spent_[i].first += out_.per_goal.back().generations;
                        spent_[i].second += out_.per_goal.back().evaluations;
                        out_.per_goal.pop_back();
                        out_.configs.pop_back();
                        out_.goal_of_row.pop_back();
                        ++attempts_[i];
                    }
                    fresh = true;
                    continue;
                }
                if (checkpoint_) {
                    i = put_back({r.generations, r.evaluations});
                    continue;
                }
                if (commit(i, take_stats(r, i, ti), r.best)) ++i;
            }
        }
        if (timed_out) {
            all_reached_ = false;
            if (checkpoint_) {
                // Out of time in a backtracking cascade: keep the chain as it was before it.
                const std::size_t failed = checkpoint_->failed;
                put_back({0, 0});
                i = failed;
            }
            out_.status = PlanStatus::time_limit;
            std::string limit = hooks_.stopped_by ? hooks_.stopped_by() : std::string();
            if (limit.empty()) limit = "time limit of " + fmt(options_.time_limit.value_or(0.0)) + " s";
            out_.reason = limit + " reached at IG " +
                          std::to_string(i + 1) + " of " + std::to_string(n);
        }
    }
    if (out_.reason.empty() && !all_reached_) {
        std::size_t missed = 0, first = 0;
        for (std::size_t r = out_.per_goal.size(); r-- > 0;) {
            if (!out_.per_goal[r].reached) {
                ++missed;
                first = r;
            }
        }
        out_.status = PlanStatus::goals_not_reached;
        const std::string budget = std::to_string(options_.genetic.max_generations) + " generations";
        out_.reason = std::to_string(missed) + " of " + std::to_string(n) + " IGs not reached within " +
                      (options_.genetic.stall_window > 0 ? budget + " or before their progress stalled" : budget) +
                      " (first: IG " +
                      std::to_string(out_.goal_of_row[first] + 1) + ", distance " +
                      fmt(out_.per_goal[first].distance) + ")";
    }
}

// The backward search: goal postures, and from each a chain back along the IGs that tries to
// meet the forward chain's reached prefix.
class BackwardSearch {
public:
    BackwardSearch(const CollisionChecker& checker, const PlannerOptions& options, ThreadPool& pool,
                   const std::vector<Vec2>& goals, const std::vector<std::vector<Vec2>>& backbones,
                   const ChainHooks& hooks, const std::vector<double>* goal_configuration)
        : checker_(checker), options_(options), pool_(pool), goals_(goals), backbones_(backbones), hooks_(hooks),
          given_(goal_configuration), posture_solver_(checker, posture_options(options), pool),
          back_solver_(checker, options.genetic, pool) {}

    // Tries to join the reached prefix of `forward` to a backward chain; on success replaces its
    // rows and sets met, otherwise leaves its rows and adds the search's work to its last row.
    // Returns whether the time limit stopped it; `note` says how it failed.
    bool run(ChainResult& forward, std::string& note);

private:
    // Rows of one chain, in the order planned, with the IG and the statistics of each.
    struct Rows {
        std::vector<std::vector<double>> configs;
        std::vector<std::size_t> goals;
        std::vector<GoalStats> stats;
        void push(std::vector<double> q, std::size_t goal, const GoalStats& s) {
            configs.push_back(std::move(q));
            goals.push_back(goal);
            stats.push_back(s);
        }
    };

    // A goal posture must only be valid: the motion to it is planned later. Near full reach few
    // postures touch the goal, and moving offspring onto it (approach_target) finds them where
    // selection alone does not.
    static GeneticOptions posture_options(const PlannerOptions& options) {
        GeneticOptions o = options.genetic;
        o.collision_check = CollisionCheck::configuration;
        o.approach_rate = std::max(o.approach_rate, 0.5);
        return o;
    }
    // The search's GA hook: the time limit and the progress report of IG `goal`.
    GenerationHook hook_for(std::size_t goal) {
        return [this, goal](std::size_t generation, const Evaluation& best) {
            if (!hooks_.keep_going()) return false;
            if (hooks_.report) hooks_.report(ChainHooks::Event::generation, goal, generation, &best, false);
            return true;
        };
    }
    // Runs one GA; a run that did not reach its IG (or was stopped) adds its work to extra_.
    std::optional<GoalResult> solve(GeneticSolver& solver, const GoalQuery& query) {
        GoalResult r = solver.solve(query, hook_for(query.index));
        if (r.stopped) stopped_ = true;
        if (r.stopped || !r.reached) {
            extra_.first += r.generations;
            extra_.second += r.evaluations;
            return std::nullopt;
        }
        return r;
    }
    // Attempt a's posture on the goal (the given one, or a GA's), or none.
    std::optional<GoalResult> goal_posture(const ChainResult& forward, std::size_t a);
    // Walks back from the posture (back's only row) until a row meets the forward prefix; returns
    // the forward row it meets, or none with back holding the chain down to its lowest IG.
    std::optional<std::size_t> walk_back(const ChainResult& forward, std::size_t a, Rows& back);
    // Where the chains overlap without a joining motion: walks the forward chain on from the row
    // before the overlap, each step drawn toward the backward posture on its IG, until one joins.
    // On success `walk` holds the new forward rows (from start_row on) and back is cut to the rows
    // from the joined IG to the goal.
    bool morph(const ChainResult& forward, std::size_t a, std::size_t start_row, Rows& back, Rows& walk);
    // The first prefix row (searching from the one on IG m + 2 down to the one on IG m - 2)
    // that one certified motion joins to q, or none.
    std::optional<std::size_t> meeting_row(const ChainResult& forward, std::size_t m,
                                           const std::vector<double>& q) const;
    bool joined(const std::vector<double>& a, const std::vector<double>& b) const {
        if (options_.genetic.collision_check == CollisionCheck::configuration) return true;
        // The full budget of the final re-check: a joint accepted here must pass it.
        return check_motion(checker_, a.data(), b.data(), MotionCheckOptions{}, &scratch_).free();
    }

    const CollisionChecker& checker_;
    const PlannerOptions& options_;
    ThreadPool& pool_;
    const std::vector<Vec2>& goals_;
    const std::vector<std::vector<Vec2>>& backbones_;
    const ChainHooks& hooks_;
    const std::vector<double>* given_;  // the scenario's goal_configuration, or null
    GeneticSolver posture_solver_;
    GeneticSolver back_solver_;
    std::vector<std::vector<double>> tried_;  // the goal postures found so far
    mutable MotionScratch scratch_;
    std::size_t prefix_ = 0;    // the forward chain's reached rows: 0..prefix_, row r on IG r - 1
    std::size_t lowest_ = 0;    // the lowest IG any backward chain reached
    Work extra_{0, 0};          // work of attempts that did not meet, counted on the last row
    bool stopped_ = false;      // the time limit (or the caller) stopped the search
};

std::optional<std::size_t> BackwardSearch::meeting_row(const ChainResult& forward, std::size_t m,
                                                       const std::vector<double>& q) const {
    const std::size_t hi = std::min(prefix_, m + 3);
    const std::size_t lo = m >= 1 ? m - 1 : 0;
    for (std::size_t r = hi + 1; r-- > lo;) {
        if (joined(forward.configs[r], q)) return r;
    }
    return std::nullopt;
}

std::optional<GoalResult> BackwardSearch::goal_posture(const ChainResult& forward, std::size_t a) {
    const std::size_t n = goals_.size();
    if (given_) {
        GoalResult g;
        g.best = *given_;
        g.reached = true;
        g.best_evaluation.valid = true;
        g.best_evaluation.distance = (end_effector(checker_.robot(), given_->data()) - goals_[n - 1]).norm();
        back_solver_.reset();
        return g;
    }
    GoalQuery query;
    query.target = goals_[n - 1];
    query.previous = forward.configs[prefix_].data();
    query.index = n - 1;
    query.attempt = goal_posture_attempt + 3 * a;
    // Every other search starts from the forward chain: its population is seeded like IG 1's
    // from the start (the chain's last posture and perturbed copies of it, moved onto the goal),
    // and it is drawn toward a posture of the chain (its last reached row, then rows further
    // back), so that a goal posture in the chain's own class, one the chains can meet from, is
    // found. Without the seeds a long arm's search had only the backbone fits (on clutter at 16
    // links all four searches found no posture). The others are random and free, for a posture
    // of another class, which a short arm's search needs.
    const bool from_forward = a % 2 == 0;
    if (from_forward) posture_solver_.reset();
    query.fresh = !from_forward;
    if (n - 1 < backbones_.size()) query.backbone = &backbones_[n - 1];
    const std::size_t pull = 4 * (a / 2);
    if (from_forward && pull <= prefix_) query.posture = forward.configs[prefix_ - pull].data();
    // Never near a posture tried before: the fitted and blended seeds are deterministic, so
    // without this every attempt drawn the same way found the same posture and walked back the
    // same chain that did not meet (measured on the suite's clutter and wrap-around scenes).
    if (!tried_.empty()) {
        query.avoid = &tried_;
        query.avoid_radius = distinct_posture_radius;
    }
    if (hooks_.report) hooks_.report(ChainHooks::Event::goal_started, n - 1, 0, nullptr, false);
    std::optional<GoalResult> g = solve(posture_solver_, query);
    if (g) {
        back_solver_.restore(posture_solver_.snapshot());
        tried_.push_back(g->best);
    }
    return g;
}

std::optional<std::size_t> BackwardSearch::walk_back(const ChainResult& forward, std::size_t a, Rows& back) {
    std::optional<std::size_t> row = meeting_row(forward, back.goals.back(), back.configs.back());
    for (std::size_t m = back.goals.back(); !row && m-- > 0;) {
        if (!hooks_.keep_going()) {
            stopped_ = true;
            break;
        }
        const Clock::time_point ti = Clock::now();
        GoalQuery step;
        step.target = goals_[m];
        step.previous = back.configs.back().data();
        step.index = m;
        step.attempt = goal_posture_attempt + 3 * a + 1;
        if (m < backbones_.size()) step.backbone = &backbones_[m];
        // Over the forward chain's reached part, drawn toward its posture on the same IG
        // (RRTConnect's connect step: grow toward the other tree).
        if (m + 1 <= prefix_) step.posture = forward.configs[m + 1].data();
        if (hooks_.report) hooks_.report(ChainHooks::Event::goal_started, m, 0, nullptr, false);
        std::optional<GoalResult> r = solve(back_solver_, step);
        if (hooks_.report && !stopped_)
            hooks_.report(ChainHooks::Event::goal_finished, m, r ? r->generations : 0, r ? &r->best_evaluation : nullptr,
                          r.has_value());
        if (!r) break;
        back.push(r->best, m, stats_of(*r, {0, 0}, ti));
        lowest_ = std::min(lowest_, m);
        row = meeting_row(forward, m, r->best);
    }
    return row;
}

bool BackwardSearch::morph(const ChainResult& forward, std::size_t a, std::size_t start_row, Rows& back, Rows& walk) {
    const std::size_t n = goals_.size();
    const std::size_t low = back.goals.back();
    GeneticSolver solver(checker_, options_.genetic, pool_);
    for (std::size_t m = low; m < n; ++m) {
        if (!hooks_.keep_going()) {
            stopped_ = true;
            return false;
        }
        // back.configs[b] is on IG n - 1 - b.
        const std::vector<double>& toward = back.configs[n - 1 - m];
        const Clock::time_point ti = Clock::now();
        GoalQuery step;
        step.target = goals_[m];
        step.previous = walk.configs.empty() ? forward.configs[start_row].data() : walk.configs.back().data();
        step.index = m;
        step.attempt = goal_posture_attempt + 3 * a + 2;
        step.posture = toward.data();
        if (m < backbones_.size()) step.backbone = &backbones_[m];
        std::optional<GoalResult> r = solve(solver, step);
        if (!r) return false;
        walk.push(r->best, m, stats_of(*r, {0, 0}, ti));
        if (joined(walk.configs.back(), toward)) {
            back.configs.resize(n - m);
            back.goals.resize(n - m);
            back.stats.resize(n - m);
            return true;
        }
    }
    return false;
}

bool BackwardSearch::run(ChainResult& forward, std::string& note) {
    const std::size_t n = goals_.size();
    while (prefix_ < forward.per_goal.size() && forward.per_goal[prefix_].reached) ++prefix_;
    lowest_ = n - 1;
    std::size_t postures = 0;
    // With a goal_configuration every attempt starts from it (at least one attempt).
    const std::size_t attempts = given_ ? std::max<std::size_t>(1, options_.goal_postures) : options_.goal_postures;
    for (std::size_t a = 0; a < attempts && !stopped_; ++a) {
        if (!hooks_.keep_going()) {
            stopped_ = true;
            break;
        }
        const Clock::time_point tg = Clock::now();
        const std::optional<GoalResult> g = goal_posture(forward, a);
        if (!g) continue;
        ++postures;
        Rows back, walk;
        back.push(g->best, n - 1, stats_of(*g, {0, 0}, tg));
        std::optional<std::size_t> row = walk_back(forward, a, back);
        const std::size_t low = back.goals.back();
        if (!row && !stopped_ && low <= prefix_ && morph(forward, a, low, back, walk)) row = low;
        if (row) {
            // Forward rows 0..row, the morph walk if any, then the backward chain from the
            // meeting posture to the goal.
            forward.configs.resize(*row + 1);
            forward.per_goal.resize(*row);
            forward.goal_of_row.resize(*row);
            for (std::size_t w = 0; w < walk.configs.size(); ++w) {
                forward.configs.push_back(std::move(walk.configs[w]));
                forward.goal_of_row.push_back(walk.goals[w]);
                forward.per_goal.push_back(walk.stats[w]);
            }
            for (std::size_t b = back.configs.size(); b-- > 0;) {
                forward.configs.push_back(std::move(back.configs[b]));
                forward.goal_of_row.push_back(back.goals[b]);
                forward.per_goal.push_back(back.stats[b]);
            }
            forward.per_goal.back().generations += extra_.first;
            forward.per_goal.back().evaluations += extra_.second;
            forward.goal_postures = postures;
            forward.met = true;
            return false;
        }
        for (const Rows* rows : {&back, &walk}) {
            const Work w = work_of(rows->stats);
            extra_.first += w.first;
            extra_.second += w.second;
        }
    }
    // Not met: the forward chain stays as it was, with the backward search's work on its last
    // row (none when it broke at IG 1: the start has no row of its own).
    if (!forward.per_goal.empty()) {
        forward.per_goal.back().generations += extra_.first;
        forward.per_goal.back().evaluations += extra_.second;
    }
    forward.goal_postures = postures;
    if (postures == 0) {
        note = std::to_string(options_.goal_postures) + " searches found no valid posture on the goal";
    } else {
        note = std::to_string(postures) + " goal postures tried; the chains back from them got down to IG " +
               std::to_string(lowest_ + 1) + " without meeting the chain from the start (reached up to IG " +
               std::to_string(prefix_) + ")";
    }
    return stopped_;
}

}  // namespace

ChainPlanner::ChainPlanner(const CollisionChecker& checker, const PlannerOptions& options, ThreadPool& pool)
    : checker_(checker), options_(options), pool_(pool) {}

ChainResult ChainPlanner::run(const std::vector<double>& start, const std::vector<Vec2>& goals,
                              const std::vector<std::vector<Vec2>>& backbones, const ChainHooks& hooks,
                              const std::vector<double>* goal_configuration) {
    ChainResult out = forward(start, goals, backbones, hooks, goal_configuration);
    meet(out, goals, backbones, hooks, goal_configuration);
    return out;
}

ChainResult ChainPlanner::forward(const std::vector<double>& start, const std::vector<Vec2>& goals,
                                  const std::vector<std::vector<Vec2>>& backbones, const ChainHooks& hooks,
                                  const std::vector<double>* goal_configuration) {
    ChainResult out;
    out.configs.push_back(start);
    GeneticSolver solver(checker_, options_.genetic, pool_);
    ForwardChain(solver, options_, goals, backbones, hooks, out).run();
    if (!goals.empty() && goal_configuration && out.status == PlanStatus::success &&
        out.configs.back() != *goal_configuration) {
        // On the goal, but in another posture than the one asked for: the backward search
        // from that posture joins it (at once when one motion does).
        out.status = PlanStatus::goals_not_reached;
        out.reason = "the chain reached the goal in another posture than goal_configuration";
    }
    return out;
}

bool ChainPlanner::mendable(const ChainResult& chain) {
    return chain.status == PlanStatus::goals_not_reached || chain.status == PlanStatus::no_valid_configuration;
}

void ChainPlanner::meet(ChainResult& out, const std::vector<Vec2>& goals,
                        const std::vector<std::vector<Vec2>>& backbones, const ChainHooks& hooks,
                        const std::vector<double>* goal_configuration) {
    if (goals.empty() || !mendable(out)) return;
    if (!goal_configuration && (options_.genetic.mode != GaMode::hga || options_.goal_postures == 0)) return;
    const std::string forward_reason = out.reason;
    std::string note;
    const bool stopped =
        BackwardSearch(checker_, options_, pool_, goals, backbones, hooks, goal_configuration).run(out, note);
    if (out.met) {
        out.status = PlanStatus::success;
        out.reason.clear();
    } else if (stopped) {
        out.status = PlanStatus::time_limit;
        out.reason = forward_reason + "; time limit of " + fmt(options_.time_limit.value_or(0.0)) +
                     " s reached while planning back from the goal";
    } else {
        if (out.goal_postures == 0) out.status = PlanStatus::no_goal_posture;
        out.reason = forward_reason + "; " + note;
    }
}

}  // namespace hgaplan
