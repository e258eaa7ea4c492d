#include "hgaplan/planner/planner.hpp"

#include "hgaplan/collision/checker.hpp"
#include "hgaplan/collision/motion.hpp"
#include "hgaplan/errors.hpp"
#include "hgaplan/genetic/genetic.hpp"
#include "hgaplan/global/backbone.hpp"
#include "hgaplan/global/global_planner.hpp"
#include "hgaplan/kinematics/forward.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

namespace hgaplan {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string fmt(double v, int precision = 4) {
    std::ostringstream s;
    s.precision(precision);
    s << v;
    return s.str();
}

// Re-checks the trajectory independently of how it was planned and fills the metrics. Motions
// still unchecked at `deadline` (the time limit) count as invalid; returns how many those are.
std::size_t verify(const CollisionChecker& checker, const std::vector<std::vector<double>>& configs, Plan& plan,
                   Clock::time_point deadline) {
    const Robot& robot = checker.robot();
    const std::size_t k = robot.dof();
    PlanMetrics& m = plan.metrics;
    m.min_clearance = std::numeric_limits<double>::infinity();
    m.invalid_configurations = 0;
    m.invalid_motions = 0;
    for (const auto& q : configs) {
        if (checker.collides(q.data())) {
            ++m.invalid_configurations;
            m.min_clearance = 0.0;
        } else {
            m.min_clearance = std::min(m.min_clearance, checker.clearance(q.data()));
        }
    }
    if (configs.empty()) m.min_clearance = 0.0;
    MotionScratch scratch;
    std::size_t unchecked = 0;
    m.link_variation.assign(configs.size() > 1 ? k : 0, 0.0);
    m.joint_variation.assign(configs.size() > 1 ? k : 0, 0.0);
    m.total_joint_change = 0.0;
    m.max_joint_change = 0.0;
    m.end_effector_path_length = 0.0;
    for (std::size_t r = 1; r < configs.size(); ++r) {
        const auto& a = configs[r - 1];
        const auto& b = configs[r];
        if (Clock::now() >= deadline) {
            ++unchecked;
            ++m.invalid_motions;
        } else if (!check_motion(checker, a.data(), b.data(), MotionCheckOptions{}, &scratch).free()) {
            ++m.invalid_motions;
        }
        double theta_a = 0.0, theta_b = 0.0;
        for (std::size_t i = 0; i < k; ++i) {
            const double dq = std::fabs(b[i] - a[i]);
            theta_a += a[i];
            theta_b += b[i];
            m.link_variation[i] += std::fabs(theta_b - theta_a);
            m.joint_variation[i] += dq;
            m.total_joint_change += dq;
            m.max_joint_change = std::max(m.max_joint_change, dq);
        }
        m.end_effector_path_length += (end_effector(robot, b.data()) - end_effector(robot, a.data())).norm();
    }
    if (configs.size() > 1) {
        const double motions = static_cast<double>(configs.size() - 1);
        double sum = 0.0;
        for (std::size_t i = 0; i < k; ++i) {
            m.link_variation[i] /= motions;
            m.joint_variation[i] /= motions;
            sum += m.link_variation[i];
        }
        m.average_variation = k ? sum / static_cast<double>(k) : 0.0;
    }
    return unchecked;
}

}  // namespace

// Why no certified motion can leave the start, or empty: conservative advancement steps by the
// current distances, so a start at zero distance (within the checker's tolerance) from an
// obstacle, a wall or another link never moves (a segment arm's fixed base on a wall is left out
// of link 1's distance, see CollisionChecker::link_clearance).
std::string stuck_start(const CollisionChecker& checker, const std::vector<double>& start) {
    const Robot& robot = checker.robot();
    const std::size_t k = robot.dof();
    const MotionStart ms = prepare_motion_start(checker, start.data());
    const double tol = checker.tolerance();
    std::vector<double> xy(2 * (k + 1));
    forward_into(robot, start.data(), xy.data());
    const std::string advice =
        " (zero clearance): a certified motion cannot leave a contact; start the arm clear of it, or plan with "
        "collision_check = \"configuration\"";
    for (std::size_t j = 0; j < k && j < ms.distance.size(); ++j) {
        if (ms.distance[j] > tol) continue;
        const bool on_wall = checker.link_wall_distance(xy.data(), j) <= tol;
        return "start: link " + std::to_string(j + 1) + " touches " + (on_wall ? "a wall" : "an obstacle") + advice;
    }
    std::size_t index = k;
    for (std::size_t a = 0; a < k; ++a) {
        for (std::size_t c = a + 2; c < k; ++c, ++index) {
            if (index < ms.distance.size() && ms.distance[index] <= tol)
                return "start: links " + std::to_string(a + 1) + " and " + std::to_string(c + 1) + " touch" + advice;
        }
    }
    return {};
}

PlannerOptions resolve_options(const PlannerOptions& options, const Robot& robot) {
    PlannerOptions o = options;
    if (!o.genetic.goal_tolerance) o.genetic.goal_tolerance = 0.02 * robot.shortest_link();
    if (!o.global.ig_spacing) o.global.ig_spacing = 0.5 * robot.mean_link();
    o.validate();
    return o;
}

Planner::Planner(PlannerOptions options) : options_(std::move(options)) {
    options_.validate();
    pool_ = std::make_unique<ThreadPool>(options_.genetic.threads);
}

Planner::~Planner() = default;

Plan Planner::plan(const Scenario& scenario, const PlanControl& control) {
    std::lock_guard<std::mutex> lock(mutex_);
    const Clock::time_point t0 = Clock::now();
    validate_scenario(scenario);
    const Robot& robot = scenario.robot;
    const std::size_t k = robot.dof();

    Plan plan;
    plan.options = resolve_options(options_, robot);
    const PlannerOptions& opts = plan.options;
    const double time_limit = opts.time_limit.value_or(std::numeric_limits<double>::infinity());

    CollisionChecker checker(scenario.workspace, robot);
    std::vector<std::vector<double>> configs{scenario.start};

    const Vec2 start_point = end_effector(robot, scenario.start.data());
    const Clock::time_point tg = Clock::now();
    GlobalPath global = plan_global_path(scenario.workspace, start_point, scenario.goal, opts.global.route, *opts.global.ig_spacing);
    BodyGuide guide;
    if (opts.body_guidance && opts.genetic.mode == GaMode::hga) {
        std::vector<double> xy(2 * (k + 1));
        forward_into(robot, scenario.start.data(), xy.data());
        std::vector<Vec2> joints;
        for (std::size_t j = 0; j <= k; ++j) joints.emplace_back(xy[2 * j], xy[2 * j + 1]);
        guide = guide_body(global, scenario.workspace, robot, joints, opts.global.route, *opts.global.ig_spacing);
    }
    plan.timings.global_seconds = seconds_since(tg);
    plan.free_links = global.decomposition.free_links;
    plan.route = global.route.points;
    plan.intermediate_goals = global.intermediate_goals;
    const std::size_t n = plan.intermediate_goals.size();

    Progress progress;
    progress.goal_count = n;
    auto report = [&](Progress::Event event) {
        if (!control.progress) return;
        progress.event = event;
        progress.elapsed = seconds_since(t0);
        control.progress(progress);
    };
    auto cancelled = [&] { return control.cancel && control.cancel->load(std::memory_order_relaxed); };
    report(Progress::Event::global_done);

    std::string reason;
    bool all_reached = true;
    const Clock::time_point tl = Clock::now();
    if (!global.found()) {
        reason = "no route: the goal's free region (" + std::to_string(global.goal_region) +
                 ") is not connected to the start's (" + std::to_string(global.start_region) + ")";
        all_reached = false;
    } else if (opts.genetic.collision_check == CollisionCheck::motion && !(reason = stuck_start(checker, scenario.start)).empty()) {
        all_reached = false;
    } else if (!guide.unreachable.empty()) {
        reason = guide.unreachable;
        all_reached = false;
    } else {
        GeneticSolver solver(checker, opts.genetic, *pool_);
        bool timed_out = false;
        // Backtracking (opts.backtracks): attempts[i] numbers the runs of IG i, spent[i] holds the
        // generations and evaluations of its runs that were undone, so per_goal counts all work.
        std::vector<std::size_t> attempts(n, 0);
        std::vector<std::pair<std::size_t, std::size_t>> spent(n, {0, 0});
        std::size_t backtracks_left = opts.backtracks;
        // Backtracking is tentative: the chain before the first step of a cascade is kept as a
        // checkpoint. The cascade steps back one IG per unreached re-solve while budget is left;
        // it ends when the chain gets past the IG that failed, or, when the budget runs out
        // first, by putting the checkpoint back (with the failed IG's best answer as it was, all
        // work of the cascade counted on it). So backtracking never leaves a plan worse than the
        // single pass; it can only cost time.
        struct Checkpoint {
            std::size_t failed = 0;
            GoalStats failed_stats;
            std::vector<double> failed_best;
            std::vector<GoalStats> per_goal;
            std::vector<std::vector<double>> configs;
            GeneticSolver::Snapshot population;  // after the failed IG's run
        };
        std::optional<Checkpoint> checkpoint;
        auto work = [](const std::vector<GoalStats>& goals) {
            std::pair<std::size_t, std::size_t> w{0, 0};
            for (const GoalStats& g : goals) {
                w.first += g.generations;
                w.second += g.evaluations;
            }
            return w;
        };
        auto stats_of = [&](const GoalResult& r, std::size_t i, Clock::time_point ti) {
            GoalStats stats;
            stats.generations = r.generations + spent[i].first;
            stats.evaluations = r.evaluations + spent[i].second;
            spent[i] = {0, 0};
            stats.best_fitness = r.best_evaluation.fitness;
            stats.distance = r.best_evaluation.distance;
            stats.valid = r.best_evaluation.valid;
            stats.reached = r.reached;
            stats.seconds = seconds_since(ti);
            return stats;
        };
        // Appends IG i's answer; false when the chain of motions is broken there.
        auto commit = [&](std::size_t i, const GoalStats& stats, const std::vector<double>& best) {
            plan.per_goal.push_back(stats);
            configs.push_back(best);
            if (stats.reached) return true;
            all_reached = false;
            // Without a valid configuration the chain of motions is broken: stop. With one
            // (valid but not within tolerance) go on, as the paper's conventional GA did, and
            // report the failure at the end.
            if (stats.valid) return true;
            reason = "IG " + std::to_string(i + 1) + " of " + std::to_string(n) +
                     " not reached: no valid configuration found in " + std::to_string(stats.generations) +
                     " generations";
            return false;
        };
        // Puts the checkpoint back; `extra` is work of the cascade not yet in per_goal or spent.
        // Returns the IG to go on with.
        auto put_back = [&](std::pair<std::size_t, std::size_t> extra) {
            Checkpoint& c = *checkpoint;
            std::pair<std::size_t, std::size_t> total = work(plan.per_goal);
            for (auto& w : spent) {
                total.first += w.first;
                total.second += w.second;
                w = {0, 0};
            }
            const auto kept = work(c.per_goal);
            c.failed_stats.generations = total.first + extra.first - kept.first;
            c.failed_stats.evaluations = total.second + extra.second - kept.second;
            plan.per_goal = std::move(c.per_goal);
            configs = std::move(c.configs);
            solver.restore(c.population);
            const std::size_t failed = c.failed;
            const bool go_on = commit(failed, c.failed_stats, c.failed_best);
            checkpoint.reset();
            return go_on ? failed + 1 : failed;
        };
        bool fresh = false;
        for (std::size_t i = 0; i < n && reason.empty();) {
            if (cancelled()) throw Cancelled();
            if (seconds_since(t0) >= time_limit) {
                timed_out = true;
            } else {
                progress.goal_index = i;
                progress.generation = 0;
                progress.reached = false;
                report(Progress::Event::goal_started);
                const Clock::time_point ti = Clock::now();
                GoalQuery query;
                query.target = plan.intermediate_goals[i];
                query.previous = configs.back().data();
                query.index = i;
                query.attempt = attempts[i];
                query.fresh = fresh;
                if (i < guide.backbones.size()) query.backbone = &guide.backbones[i];
                fresh = false;
                auto hook = [&](std::size_t generation, const Evaluation& best) {
                    if (cancelled()) throw Cancelled();
                    if (seconds_since(t0) >= time_limit) return false;
                    progress.generation = generation;
                    progress.best_distance = best.distance;
                    progress.best_valid = best.valid;
                    report(Progress::Event::generation);
                    return true;
                };
                GoalResult r = solver.solve(query, hook);
                if (r.stopped) {
                    timed_out = true;
                } else {
                    progress.generation = r.generations;
                    progress.best_distance = r.best_evaluation.distance;
                    progress.best_valid = r.best_evaluation.valid;
                    progress.reached = r.reached;
                    report(Progress::Event::goal_finished);
                    if (r.reached) {
                        commit(i, stats_of(r, i, ti), r.best);
                        ++i;
                        if (checkpoint && i > checkpoint->failed) checkpoint.reset();  // past it
                        continue;
                    }
                    if (backtracks_left > 0) {
                        // Drop the previous IG's answer and solve that IG again from a fresh
                        // population; at IG 1 retry IG 1 itself from one.
                        --backtracks_left;
                        ++plan.metrics.backtracks;
                        if (!checkpoint) {
                            checkpoint = Checkpoint{i, stats_of(r, i, ti), r.best, plan.per_goal, configs,
                                                    solver.snapshot()};
                            spent[i] = {checkpoint->failed_stats.generations, checkpoint->failed_stats.evaluations};
                        } else {
                            spent[i].first += r.generations;
                            spent[i].second += r.evaluations;
                        }
                        ++attempts[i];
                        if (i > 0) {
                            --i;
                            spent[i].first += plan.per_goal.back().generations;
                            spent[i].second += plan.per_goal.back().evaluations;
                            plan.per_goal.pop_back();
                            configs.pop_back();
                            ++attempts[i];
                        }
                        fresh = true;
                        continue;
                    }
                    if (checkpoint) {
                        i = put_back({r.generations, r.evaluations});
                        continue;
                    }
                    if (commit(i, stats_of(r, i, ti), r.best)) ++i;
                }
            }
            if (timed_out) {
                all_reached = false;
                if (checkpoint) {
                    // Out of time in a backtracking cascade: keep the chain as it was before it.
                    const std::size_t failed = checkpoint->failed;
                    put_back({0, 0});
                    i = failed;
                }
                reason = "time limit of " + fmt(time_limit) + " s reached at IG " + std::to_string(i + 1) + " of " +
                         std::to_string(n);
            }
        }
        if (reason.empty() && !all_reached) {
            std::size_t missed = 0, first = 0;
            for (std::size_t i = plan.per_goal.size(); i-- > 0;) {
                if (!plan.per_goal[i].reached) {
                    ++missed;
                    first = i;
                }
            }
            reason = std::to_string(missed) + " of " + std::to_string(n) + " IGs not reached within " +
                     std::to_string(opts.genetic.max_generations) + " generations (first: IG " + std::to_string(first + 1) +
                     ", distance " + fmt(plan.per_goal[first].distance) + ")";
        }
    }
    plan.timings.local_seconds = seconds_since(tl);

    const Clock::time_point tv = Clock::now();
    // The re-check may overrun the limit by a quarter of it plus 0.25 s, so that a plan stopped
    // by the limit still has its partial trajectory re-checked; what is left then counts invalid.
    const Clock::time_point deadline =
        opts.time_limit ? t0 + std::chrono::duration_cast<Clock::duration>(
                                   std::chrono::duration<double>(1.25 * *opts.time_limit + 0.25))
                        : Clock::time_point::max();
    const std::size_t unchecked = verify(checker, configs, plan, deadline);
    plan.configurations.resize(static_cast<Eigen::Index>(configs.size()), static_cast<Eigen::Index>(k));
    for (std::size_t r = 0; r < configs.size(); ++r)
        for (std::size_t i = 0; i < k; ++i)
            plan.configurations(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(i)) = configs[r][i];
    PlanMetrics& m = plan.metrics;
    for (const GoalStats& g : plan.per_goal) {
        m.goals_reached += g.reached ? 1 : 0;
        m.total_generations += g.generations;
        m.total_evaluations += g.evaluations;
    }
    m.evaluations_per_second = plan.timings.local_seconds > 0.0
                                   ? static_cast<double>(m.total_evaluations) / plan.timings.local_seconds
                                   : 0.0;
    plan.timings.verify_seconds = seconds_since(tv);

    if (unchecked > 0) {
        const std::string note = "time limit of " + fmt(time_limit) + " s reached while re-checking: " +
                                 std::to_string(unchecked) + " motions not re-checked (counted invalid)";
        reason = reason.empty() ? note : reason + "; " + note;
    }
    if (reason.empty() && (m.invalid_configurations > 0 || m.invalid_motions > 0)) {
        reason = std::to_string(m.invalid_configurations) + " configurations and " + std::to_string(m.invalid_motions) +
                 " motions are invalid on re-check";
        if (opts.genetic.collision_check == CollisionCheck::configuration)
            reason += " (collision_check = \"configuration\" does not check motions while planning)";
    }
    plan.success = reason.empty() && all_reached;
    plan.reason = reason;
    plan.timings.total_seconds = seconds_since(t0);
    progress.elapsed = plan.timings.total_seconds;
    report(Progress::Event::verified);
    return plan;
}

Plan plan(const Scenario& scenario, const PlanControl& control) {
    Planner planner(scenario.options);
    return planner.plan(scenario, control);
}

}  // namespace hgaplan
