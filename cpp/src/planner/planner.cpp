#include "hgaplan/planner/planner.hpp"

#include "clock.hpp"

#include "hgaplan/collision/checker.hpp"
#include "hgaplan/collision/motion.hpp"
#include "hgaplan/connect/direct.hpp"
#include "hgaplan/connect/walk.hpp"
#include "hgaplan/errors.hpp"
#include "hgaplan/planner/chain.hpp"
#include "hgaplan/planner/global_stage.hpp"
#include "hgaplan/planner/trajectory.hpp"
#include "hgaplan/global/backbone.hpp"
#include "hgaplan/global/global_planner.hpp"
#include "hgaplan/kinematics/forward.hpp"
#include "hgaplan/refine/refine.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <limits>
#include <mutex>
#include <sstream>
#include <thread>

namespace hgaplan {

namespace {

using detail::Clock;
using detail::fmt;
using detail::seconds_since;

// Adds the generations and evaluations of a dropped chain to `into`'s last row, so that the plan
// counts all work done (none when `into` broke at IG 1: the start has no row of its own).
void add_dropped_work(ChainResult& into, const ChainResult& dropped) {
    if (into.per_goal.empty()) return;
    for (const GoalStats& g : dropped.per_goal) {
        into.per_goal.back().generations += g.generations;
        into.per_goal.back().evaluations += g.evaluations;
    }
}

// Retract first (see Planner::plan): arms of this many links or more, the tip to this share of
// the reach from the base.
constexpr std::size_t via_min_links = 17;
constexpr double via_reach_share = 0.15;

// The direct connections' budget: a few long motions, never much against a plan.
DirectOptions direct_options(const PlannerOptions& o, std::size_t links) {
    DirectOptions d;
    d.seed = o.genetic.seed;
    // A certified motion of a long arm needs more distance queries: beyond 200 links the budgets
    // grow with the arm (a posts-500 swing needs 5000).
    d.motion_queries = std::max(d.motion_queries, MotionCheckOptions::min_queries_per_link * links);
    d.max_queries = std::max(d.max_queries, 5 * d.motion_queries);
    return d;
}

// The walk's budget: that of a direct connection, each motion as long (a walk's moves are short:
// most are certified in a few queries).
WalkOptions walk_options(const PlannerOptions& o, std::size_t links) {
    const DirectOptions d = direct_options(o, links);
    WalkOptions w;
    w.motion_queries = d.motion_queries;
    w.max_queries = d.max_queries;
    return w;
}

// Whether every row lies on the segment from the first to the last, in order (a straight motion
// certified in pieces): each row's offset from the first is t times the whole, t rising.
bool straight_in_pieces(const Path& path) {
    const std::size_t k = path.front().size();
    std::vector<double> d(k);
    double whole = 0.0;
    for (std::size_t i = 0; i < k; ++i) {
        d[i] = path.back()[i] - path.front()[i];
        whole += d[i] * d[i];
    }
    if (!(whole > 0.0)) return false;
    double last_t = 0.0;
    for (const std::vector<double>& q : path) {
        double along = 0.0;
        for (std::size_t i = 0; i < k; ++i) along += (q[i] - path.front()[i]) * d[i];
        const double t = along / whole;
        double off = 0.0;
        for (std::size_t i = 0; i < k; ++i) {
            const double e = q[i] - path.front()[i] - t * d[i];
            off += e * e;
        }
        if (t < last_t || off > 1e-18 * whole) return false;
        last_t = t;
    }
    return true;
}

Clock::time_point after(Clock::time_point t0, double seconds) {
    if (!std::isfinite(seconds)) return Clock::time_point::max();
    return t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
}

}  // namespace

// Why no certified motion can leave the start, or empty: conservative advancement steps by the
// current distances, so a start at zero distance (within the checker's tolerance) from an
// obstacle, a wall or another link never moves (a segment arm's fixed base on a wall is left out
// of link 1's distance, see CollisionChecker::link_clearance).
std::string stuck_start(const CollisionChecker& checker, const std::vector<double>& start) {
    const Robot& robot = checker.robot();
    const std::size_t k = robot.dof();
    const double tol = checker.tolerance();
    std::vector<double> xy(2 * (k + 1));
    forward_into(robot, start.data(), xy.data());
    const std::string advice =
        " (zero clearance): a certified motion cannot leave a contact; start the arm clear of it, or plan with "
        "collision_check = \"configuration\"";
    for (std::size_t j = 0; j < k; ++j) {
        if (checker.link_clearance(xy.data(), j) > tol) continue;
        const bool on_wall = checker.link_wall_distance(xy.data(), j) <= tol;
        return "start: link " + std::to_string(j + 1) + " touches " + (on_wall ? "a wall" : "an obstacle") + advice;
    }
    if (!robot.self_collision || k < 3) return {};
    // The non-adjacent pairs, first in the order (0,2), (0,3), ..., (1,3), ...: only those whose
    // boxes, grown by the bar's half width and a margin far above a distance's rounding, overlap
    // can be within the tolerance (the gap between two boxes bounds their links' distance from
    // below). All (k-1)(k-2)/2 pairs measured were half a 1500-link plan's instructions (issue 22).
    struct Box {
        double xmin, xmax, ymin, ymax;
    };
    const double grow = 0.5 * robot.width + 1e3 * tol;
    std::vector<Box> box(k);
    for (std::size_t j = 0; j < k; ++j) {
        box[j] = {std::min(xy[2 * j], xy[2 * j + 2]) - grow, std::max(xy[2 * j], xy[2 * j + 2]) + grow,
                  std::min(xy[2 * j + 1], xy[2 * j + 3]) - grow, std::max(xy[2 * j + 1], xy[2 * j + 3]) + grow};
    }
    std::vector<std::size_t> by_x(k);
    for (std::size_t j = 0; j < k; ++j) by_x[j] = j;
    std::sort(by_x.begin(), by_x.end(), [&](std::size_t a, std::size_t b) { return box[a].xmin < box[b].xmin; });
    std::vector<std::pair<std::size_t, std::size_t>> near;
    for (std::size_t u = 0; u < k; ++u) {
        const Box& p = box[by_x[u]];
        for (std::size_t v = u + 1; v < k && box[by_x[v]].xmin <= p.xmax; ++v) {
            const Box& o = box[by_x[v]];
            if (o.ymin > p.ymax || o.ymax < p.ymin) continue;
            const std::size_t a = std::min(by_x[u], by_x[v]), c = std::max(by_x[u], by_x[v]);
            if (c >= a + 2) near.emplace_back(a, c);
        }
    }
    std::sort(near.begin(), near.end());
    for (const auto& [a, c] : near) {
        if (checker.link_pair_distance(xy.data(), a, c) <= tol)
            return "start: links " + std::to_string(a + 1) + " and " + std::to_string(c + 1) + " touch" + advice;
    }
    return {};
}

PlannerOptions resolve_options(const PlannerOptions& options, const Robot& robot) {
    PlannerOptions o = options;
    if (!o.genetic.goal_tolerance) o.genetic.goal_tolerance = 0.02 * robot.shortest_link();
    o.global.ig_spacing = resolved_ig_spacing(o, robot);
    o.validate();
    return o;
}

Planner::Planner(PlannerOptions options) : options_(std::move(options)) {
    options_.validate();
    pool_ = std::make_unique<ThreadPool>(options_.genetic.threads);
}

Planner::~Planner() = default;

Plan Planner::plan(const Scenario& scenario, const PlanControl& control) { return plan(Problem(scenario), control); }

Plan Planner::plan(const Problem& problem, const PlanControl& control) {
    std::lock_guard<std::mutex> lock(mutex_);
    const Clock::time_point t0 = Clock::now();
    const Scenario& scenario = problem.scenario();
    const CollisionChecker& checker = problem.checker();
    const Robot& robot = scenario.robot;
    const std::size_t k = robot.dof();

    Plan plan;
    plan.options = resolve_options(options_, robot);
    const PlannerOptions& opts = plan.options;
    const double time_limit = opts.time_limit.value_or(std::numeric_limits<double>::infinity());

    std::vector<std::vector<double>> configs{scenario.start};
    const std::vector<double>* given = scenario.goal_configuration ? &*scenario.goal_configuration : nullptr;
    const double tolerance = *opts.genetic.goal_tolerance;
    const Clock::time_point deadline = after(t0, time_limit);
    // No certified motion leaves a start in contact (the configuration check still plans from it).
    const std::string stuck = stuck_start(checker, scenario.start);
    auto cancelled = [&] { return control.cancel && control.cancel->load(std::memory_order_relaxed); };

    // The cheap thing first (our extension, PlannerOptions::direct): one straight motion, or two,
    // from the start to a goal posture. Where it works the global stage is not needed at all.
    // Threads and their scratches for the direct connections' and the re-check's motion pieces.
    MotionWorkers workers(pool_.get());
    DirectConnector direct(checker, direct_options(opts, robot.dof()), &workers);
    std::uint64_t direct_attempts = 0;
    std::optional<Path> shortcut;
    if (opts.direct && stuck.empty()) {
        const Clock::time_point td = Clock::now();
        shortcut = direct.connect(scenario.start, scenario.goal, tolerance, given, direct_attempts++, deadline);
        plan.timings.direct_seconds = seconds_since(td);
    }

    Progress progress;
    auto report = [&](Progress::Event event) {
        if (!control.progress) return;
        progress.event = event;
        progress.elapsed = seconds_since(t0);
        control.progress(progress);
    };
    // Progress: the goal (the last IG) is reached by a direct connection ending in `last`, from
    // the chain or from the walk.
    auto report_connection = [&](const std::vector<double>& last) {
        progress.goal_index = progress.goal_count > 0 ? progress.goal_count - 1 : 0;
        progress.reached = progress.best_valid = true;
        progress.best_distance = (end_effector(robot, last.data()) - scenario.goal).norm();
        progress.generation = 0;
        progress.connected = true;
        report(Progress::Event::goal_finished);
        progress.connected = false;
    };

    std::string reason;
    PlanStatus status = PlanStatus::success;
    if (shortcut) {
        configs = std::move(*shortcut);
        plan.connection_rows = configs.size() - 1;
        plan.method = "direct";
        report(Progress::Event::global_done);
    }
    const Clock::time_point tg = Clock::now();
    DecompositionCache& decompositions = problem.decompositions();
    GlobalStage stage = shortcut ? GlobalStage{} : plan_tip_stage(scenario, opts, &decompositions);
    double global_seconds = seconds_since(tg);
    // The second cheap try (our extension, PlannerOptions::walk): the tip's route walked without a
    // GA. Only where it gives up are the body's route and the chain paid for. (Going on with the
    // chain from where the walk stopped was tried and dropped: from a stuck posture the chain
    // mostly failed too, after a GA run per IG, and the plan then began again from the start.)
    Walk walk;
    double walk_seconds = 0.0;
    if (!shortcut && opts.direct && opts.walk && opts.genetic.mode == GaMode::hga && stuck.empty() && stage.path.found()) {
        const Clock::time_point tw = Clock::now();
        walk = walk_route(checker, scenario.start, stage.path.intermediate_goals,
                          route_backbones(stage.path, start_joints(scenario)), tolerance, given, &direct,
                          direct_attempts, walk_options(opts, k), deadline);
        walk_seconds = seconds_since(tw);
    }
    if (!shortcut && !walk.success) {
        const Clock::time_point tb = Clock::now();
        add_body_guide(stage, scenario, opts, &decompositions);
        global_seconds += seconds_since(tb);
    }
    const GlobalPath& global = stage.path;
    const BodyGuide& guide = stage.guide;
    if (!shortcut) {
        plan.timings.global_seconds = global_seconds;
        plan.free_links = global.decomposition.free_links;
        plan.route = global.route.points;
        plan.intermediate_goals = global.intermediate_goals;
        progress.goal_count = plan.intermediate_goals.size();
        report(Progress::Event::global_done);
    }

    const Clock::time_point tl = Clock::now();
    if (shortcut) {
        // planned
    } else if (walk.success) {
        configs = std::move(walk.path);
        plan.connection_rows = walk.connection_rows;
        plan.method = walk.connection_rows > 0 ? "walk+direct" : "walk";
        std::vector<Vec2> goals;
        for (std::size_t g : walk.goal_of_row) {
            goals.push_back(plan.intermediate_goals[g]);
            GoalStats stats;
            stats.valid = stats.reached = true;
            stats.distance = (end_effector(robot, configs[goals.size()].data()) - plan.intermediate_goals[g]).norm();
            plan.per_goal.push_back(stats);
            // Progress: each IG the walk reached, as the chain's are told (generation 0: no GA).
            progress.goal_index = g;
            progress.generation = 0;
            progress.reached = progress.best_valid = true;
            progress.best_distance = stats.distance;
            report(Progress::Event::goal_finished);
        }
        if (walk.connection_rows > 0) report_connection(configs.back());
        plan.intermediate_goals = std::move(goals);
    } else if (!global.found()) {
        status = PlanStatus::no_route;
        reason = "no route: the goal's free region (" + std::to_string(global.goal_region) +
                 ") is not connected to the start's (" + std::to_string(global.start_region) + ")";
    } else if (opts.genetic.collision_check == CollisionCheck::motion && !(reason = stuck).empty()) {
        status = PlanStatus::invalid_start;
    } else if (!guide.unreachable.empty()) {
        status = PlanStatus::unreachable;
        reason = guide.unreachable;
    } else {
        ChainHooks hooks;
        hooks.keep_going = [&] {
            if (cancelled()) throw Cancelled();
            return seconds_since(t0) < time_limit;
        };
        hooks.report = [&](ChainHooks::Event event, std::size_t goal, std::size_t generation, const Evaluation* best,
                           bool reached) {
            progress.goal_index = goal;
            progress.generation = generation;
            progress.reached = reached;
            if (best) {
                progress.best_distance = best->distance;
                progress.best_valid = best->valid;
            }
            report(event == ChainHooks::Event::goal_started ? Progress::Event::goal_started
                   : event == ChainHooks::Event::generation ? Progress::Event::generation
                                                            : Progress::Event::goal_finished);
        };
        if (opts.direct && stuck.empty()) {
            hooks.finish = [&](const std::vector<double>& from, std::size_t) {
                std::optional<Path> path = direct.connect(from, scenario.goal, tolerance, given, direct_attempts++, deadline);
                if (path) report_connection(path->back());
                return path;
            };
        }
        ChainPlanner chains(checker, opts, *pool_);
        // With a time limit and another route to try, each forward chain has a share of the time:
        // the route's until half the limit, the other routes' until three quarters, the backward
        // search the rest. A chain stopped by its share ends as goals_not_reached. The other
        // route is looked for when the first chain reaches its share (not before: an easy plan
        // would pay for the search), and where there is none (a corridor) the chain keeps the
        // whole limit: a long arm's chain can need most of it.
        std::vector<BodyGuide> tried{guide};
        std::optional<GlobalStage> next_route;
        bool looked = false;
        auto other_route_exists = [&] {
            if (!looked) {
                looked = true;
                next_route = plan_alternative_stage(scenario, opts, stage, tried, &decompositions);
            }
            return next_route.has_value();
        };
        const bool shares = opts.time_limit && opts.routes > 1;
        auto forward_until = [&](double fraction, const GlobalStage& on) {
            ChainHooks phase = hooks;
            const double until = fraction * time_limit;
            const bool first = &on == &stage;
            if (shares) {
                phase.keep_going = [&hooks, &t0, &other_route_exists, until, first] {
                    return hooks.keep_going() && (seconds_since(t0) < until || (first && !other_route_exists()));
                };
                phase.stopped_by = [&t0, time_limit, until] {
                    return seconds_since(t0) < time_limit ? "its share of the time limit (" + fmt(until) + " s)"
                                                          : std::string();
                };
            }
            ChainResult c = chains.forward(scenario.start, on.path.intermediate_goals, on.guide.backbones, phase, given);
            if (shares && c.status == PlanStatus::time_limit && seconds_since(t0) < time_limit)
                c.status = PlanStatus::goals_not_reached;
            return c;
        };
        ChainResult chain = forward_until(0.5, stage);
        // Other routes before the goal postures (our extension, PlannerOptions::routes): a chain
        // mostly fails for its route's class, and a forward chain on another class is quick
        // where it works.
        while (ChainPlanner::mendable(chain) && tried.size() < opts.routes && hooks.keep_going()) {
            std::optional<GlobalStage> other;
            if (tried.size() == 1 && looked)
                other = std::move(next_route);  // the one looked for at the first chain's share
            else
                other = plan_alternative_stage(scenario, opts, stage, tried, &decompositions);
            next_route.reset();
            if (!other) break;
            tried.push_back(other->guide);
            if (!other->guide.unreachable.empty()) continue;
            ChainResult c = forward_until(0.75, *other);
            if (c.status == PlanStatus::success) {
                add_dropped_work(c, chain);
                chain = std::move(c);
                plan.route = other->path.route.points;
                plan.intermediate_goals = other->path.intermediate_goals;
                break;
            }
            add_dropped_work(chain, c);
            if (c.status == PlanStatus::time_limit) {
                chain.status = PlanStatus::time_limit;
                chain.reason += "; time limit of " + fmt(time_limit) + " s reached on route " +
                                std::to_string(tried.size()) + " (another class of the body)";
            }
        }
        // Retract first (our extension, issue 22): a long arm whose chains failed on every route
        // plans the tip to a point near its base, toward the goal, and from the posture it gets
        // there to the goal: two chains, each on its own body route. A long arm coils up near
        // its base where the open space is; from there it unrolls toward the goal. The route of
        // the first chain avoids a disc about the base (see guide_body), so that a chain swinging
        // a long body past a post has to carry the body round it: on posts-100-6 every route failed
        // at every seed (60 s too) where these two chains plan in under a second. It has a share
        // of the limit, from the routes' to seven eighths; the goal postures get the rest.
        bool via_used = false;
        const Vec2 to_goal = scenario.goal - robot.base;
        const double via_radius = via_reach_share * robot.reach();
        // Only for a chain stuck short of the last quarter of its IGs: one that got near the
        // goal is the goal postures' to mend (a comb's teeth: the last IG missed by a hair).
        std::size_t reached_prefix = 0;
        while (reached_prefix < chain.per_goal.size() && chain.per_goal[reached_prefix].reached) ++reached_prefix;
        const bool stuck_early = 4 * reached_prefix < 3 * plan.intermediate_goals.size();
        if (ChainPlanner::mendable(chain) && stuck_early && !given && k >= via_min_links &&
            opts.genetic.mode == GaMode::hga && opts.body_guidance && opts.direct &&
            to_goal.norm() > 2.0 * via_radius && hooks.keep_going()) {
            ChainHooks phase = hooks;
            const double until = 0.875 * time_limit;
            if (shares) {
                phase.keep_going = [&hooks, &t0, until] { return hooks.keep_going() && seconds_since(t0) < until; };
                phase.stopped_by = [&t0, time_limit, until] {
                    return seconds_since(t0) < time_limit ? "its share of the time limit (" + fmt(until) + " s)"
                                                          : std::string();
                };
            }
            Scenario near = scenario;
            near.goal = robot.base + (via_radius / to_goal.norm()) * to_goal;
            std::optional<ChainResult> joined;
            std::vector<Vec2> via_goals, via_route;
            bool via_tried = false;
            // Its direct connections' own numbers (the chains before it made a number of them that
            // depends on how far their shares of the time took them).
            std::uint64_t via_attempt = std::uint64_t{1} << 32;
            if (!scenario.workspace.point_in_obstacle(near.goal)) {
                GlobalStage s1 = plan_tip_stage(near, opts, &decompositions);
                if (s1.path.found()) add_body_guide(s1, near, opts, &decompositions);
                if (s1.path.found() && s1.guide.unreachable.empty()) {
                    via_tried = true;
                    // The first chain's direct connections aim at the point near the base.
                    ChainHooks to_near = phase;
                    to_near.finish = [&](const std::vector<double>& from, std::size_t) {
                        return direct.connect(from, near.goal, tolerance, nullptr, via_attempt++, deadline);
                    };
                    // Each of the two starts with a direct connection, as a plan does.
                    auto direct_first = [&](const std::vector<double>& from,
                                            const Vec2& to) -> std::optional<ChainResult> {
                        std::optional<Path> d = direct.connect(from, to, tolerance, nullptr, via_attempt++, deadline);
                        if (!d) return std::nullopt;
                        ChainResult c;
                        c.configs = std::move(*d);
                        c.connection_rows = c.configs.size() - 1;
                        return c;
                    };
                    std::optional<ChainResult> d1 = direct_first(near.start, near.goal);
                    ChainResult c1 = d1 ? std::move(*d1)
                                        : chains.forward(near.start, s1.path.intermediate_goals,
                                                         s1.guide.backbones, to_near);
                    for (std::size_t g : c1.goal_of_row) via_goals.push_back(s1.path.intermediate_goals[g]);
                    via_route = s1.path.route.points;
                    if (c1.status == PlanStatus::success) {
                        Scenario from = scenario;
                        from.start = c1.configs.back();
                        GlobalStage s2 = plan_tip_stage(from, opts, &decompositions);
                        if (s2.path.found()) add_body_guide(s2, from, opts, &decompositions);
                        if (s2.path.found() && s2.guide.unreachable.empty()) {
                            std::optional<ChainResult> d2 = direct_first(from.start, scenario.goal);
                            ChainHooks to_goal = phase;
                            to_goal.finish = [&](const std::vector<double>& q, std::size_t) {
                                std::optional<Path> path =
                                    direct.connect(q, scenario.goal, tolerance, nullptr, via_attempt++, deadline);
                                if (path) report_connection(path->back());
                                return path;
                            };
                            ChainResult c2 = d2 ? std::move(*d2)
                                                : chains.forward(from.start, s2.path.intermediate_goals,
                                                                 s2.guide.backbones, to_goal);
                            if (c2.status == PlanStatus::success) {
                                for (std::size_t g : c2.goal_of_row) via_goals.push_back(s2.path.intermediate_goals[g]);
                                via_route.insert(via_route.end(), s2.path.route.points.begin(),
                                                 s2.path.route.points.end());
                                for (std::size_t r = 1; r < c2.configs.size(); ++r)
                                    c1.configs.push_back(std::move(c2.configs[r]));
                                for (GoalStats& g : c2.per_goal) c1.per_goal.push_back(g);
                                c1.connection_rows = c2.connection_rows;
                                c1.backtracks += c2.backtracks;
                                joined = std::move(c1);
                            } else {
                                add_dropped_work(chain, c2);
                            }
                        }
                    }
                    if (!joined) add_dropped_work(chain, c1);
                }
            }
            if (joined) {
                add_dropped_work(*joined, chain);
                chain = std::move(*joined);
                via_used = true;
                plan.route = std::move(via_route);
                plan.intermediate_goals = std::move(via_goals);
            } else if (via_tried) {
                chain.reason += "; retracting the tip near the base first did not plan";
            }
        }
        if (ChainPlanner::mendable(chain)) chains.meet(chain, plan.intermediate_goals, guide.backbones, hooks, given);
        if (!chain.reason.empty() && tried.size() > 1)
            chain.reason += "; routes of " + std::to_string(tried.size()) + " classes of the body tried";
        configs = std::move(chain.configs);
        plan.per_goal = std::move(chain.per_goal);
        plan.metrics.backtracks = chain.backtracks;
        status = chain.status;
        reason = chain.reason;
        if (chain.connection_rows > 0) plan.method = "chain+direct";
        plan.connection_rows = chain.connection_rows;
        if (!via_used && (chain.met || chain.connection_rows > 0)) {
            // The plan's IGs are those its rows are on: the forward ones, then the backward ones
            // (none for the rows of a direct connection).
            std::vector<Vec2> goals;
            for (std::size_t g : chain.goal_of_row) goals.push_back(plan.intermediate_goals[g]);
            plan.intermediate_goals = std::move(goals);
        }
    }
    plan.timings.local_seconds = walk_seconds + seconds_since(tl);

    // Refinement (our extension, PlannerOptions::refine): a shorter path through certified
    // motions, never longer in total joint change, from the same start to the same goal.
    const Path chain_path = configs;
    // A single straight motion is refined no further: to goal_configuration it is the shortest
    // path; to a point goal it leads to the nearest valid goal posture the connection found. So is
    // one certified in collinear pieces (a long arm's direct connection): refinement spent 39 of a
    // corridor-200 plan's 62 ms on such rows without shortening them.
    if (opts.refine && status == PlanStatus::success && configs.size() >= 3 && !straight_in_pieces(configs)) {
        const double left = time_limit - seconds_since(t0);
        if (left > 0.0) {
            const Clock::time_point tr = Clock::now();
            RefineOptions ro;
            ro.seed = opts.genetic.seed;
            if (!given) {
                ro.goal = scenario.goal;
                ro.goal_tolerance = tolerance;
            }
            ro.time_limit = std::min(opts.refine_time, left);
            const RefineResult refined = refine_path(checker, configs, ro);
            configs = refined.path;
            RefinementReport& r = plan.refinement;
            r.ran = true;
            r.attempts = refined.stats.attempts;
            r.accepted = refined.stats.accepted;
            r.motion_checks = refined.stats.motion_checks;
            r.queries = refined.stats.queries;
            r.rounds = refined.stats.rounds;
            r.timed_out = refined.stats.timed_out;
            plan.timings.refine_seconds = seconds_since(tr);
        }
    }

    const Clock::time_point tv = Clock::now();
    // The re-check may overrun the limit by a quarter of it plus 0.25 s, so that a plan stopped
    // by the limit still has its partial trajectory re-checked; what is left then counts invalid.
    const Clock::time_point recheck_deadline =
        opts.time_limit ? t0 + std::chrono::duration_cast<Clock::duration>(
                                   std::chrono::duration<double>(1.25 * *opts.time_limit + 0.25))
                        : Clock::time_point::max();
    const std::size_t unchecked = measure_trajectory(checker, configs, plan.metrics, recheck_deadline, &workers);
    plan.metrics.before_refinement = plan.refinement.ran ? path_quality(robot, chain_path) : path_quality(robot, configs);
    auto batch = [k](const Path& path) {
        ConfigurationBatch out(static_cast<Eigen::Index>(path.size()), static_cast<Eigen::Index>(k));
        for (std::size_t r = 0; r < path.size(); ++r)
            for (std::size_t i = 0; i < k; ++i) out(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(i)) = path[r][i];
        return out;
    };
    plan.configurations = batch(configs);
    plan.chain_configurations = batch(chain_path);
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
        if (status == PlanStatus::success) status = PlanStatus::time_limit;
        const std::string note = "time limit of " + fmt(time_limit) + " s reached while re-checking: " +
                                 std::to_string(unchecked) + " motions not re-checked (counted invalid)";
        reason = reason.empty() ? note : reason + "; " + note;
    }
    // The path must end on the goal: the refined last posture is checked as the chain's was.
    if (status == PlanStatus::success && !configs.empty()) {
        const double off = (end_effector(robot, configs.back().data()) - scenario.goal).norm();
        if (given ? configs.back() != *given : off > tolerance) {
            status = PlanStatus::invalid_on_recheck;
            reason = given ? "the path does not end in goal_configuration"
                           : "the path ends " + fmt(off) + " from the goal, more than the goal tolerance " + fmt(tolerance);
        }
    }
    if (reason.empty() && (m.invalid_configurations > 0 || m.invalid_motions > 0)) {
        status = PlanStatus::invalid_on_recheck;
        reason = std::to_string(m.invalid_configurations) + " configurations and " + std::to_string(m.invalid_motions) +
                 " motions are invalid on re-check";
        if (opts.genetic.collision_check == CollisionCheck::configuration)
            reason += " (collision_check = \"configuration\" does not check motions while planning)";
    }
    plan.success = status == PlanStatus::success;
    plan.status = status;
    plan.reason = reason;
    plan.timings.total_seconds = seconds_since(t0);
    progress.elapsed = plan.timings.total_seconds;
    report(Progress::Event::verified);
    return plan;
}

std::vector<Plan> Planner::plan_many(const Problem& problem, const std::vector<Goal>& goals, const PlanControl& control) {
    // Every goal validated first, so that a bad one is refused before hours of planning.
    std::vector<Problem> problems;
    problems.reserve(goals.size());
    for (std::size_t g = 0; g < goals.size(); ++g) {
        try {
            problems.push_back(problem.with_goal(goals[g].point, goals[g].configuration));
        } catch (const ScenarioError& e) {
            throw ScenarioError("goals[" + std::to_string(g) + "]: " + e.what());
        }
    }
    const std::size_t workers = std::min<std::size_t>(pool_->size(), problems.size());
    if (workers <= 1) {
        std::vector<Plan> plans;
        plans.reserve(goals.size());
        for (const Problem& p : problems) plans.push_back(plan(p, control));
        return plans;
    }
    // Both cores (our extension): whole goals planned side by side, each by a planner of one
    // thread. A plan is the same for any thread count, so these are the plans of separate calls.
    PlannerOptions single = options_;
    single.genetic.threads = 1;
    std::vector<Plan> plans(problems.size());
    std::exception_ptr failed;  // the first error, in time (later plans are then cancelled)
    std::vector<char> finished(problems.size(), 0);
    std::atomic<std::size_t> next{0};
    std::atomic<bool> stop{false};
    std::mutex m;
    std::condition_variable changed;
    std::size_t running = workers;
    auto work = [&] {
        Planner planner(single);
        PlanControl own;
        own.cancel = &stop;
        for (std::size_t i; !stop.load() && (i = next.fetch_add(1)) < problems.size();) {
            std::exception_ptr error;
            try {
                plans[i] = planner.plan(problems[i], own);
            } catch (...) {
                error = std::current_exception();
            }
            std::lock_guard<std::mutex> lock(m);
            if (error && !failed) failed = error;
            if (error) stop = true;
            finished[i] = 1;
            changed.notify_all();
        }
        std::lock_guard<std::mutex> lock(m);
        --running;
        changed.notify_all();
    };
    std::vector<std::thread> threads;
    for (std::size_t w = 0; w < workers; ++w) threads.emplace_back(work);
    // The calling thread reports (the hooks' contract: progress is called on it alone) and
    // watches for cancellation: each finished plan's verified event, in the goals' order as they
    // finish, and every 20 ms a generation event, so that the caller may throw to stop.
    std::exception_ptr caller;
    std::size_t reported = 0;
    const Clock::time_point t0 = Clock::now();
    auto tell = [&](Progress::Event event, std::size_t goal) {
        if (!control.progress || caller) return;
        Progress p;
        p.event = event;
        p.goal_index = goal;
        p.goal_count = problems.size();
        p.elapsed = seconds_since(t0);
        try {
            control.progress(p);
        } catch (...) {
            caller = std::current_exception();
            stop = true;
        }
    };
    for (;;) {
        std::vector<std::size_t> done;
        bool all_stopped;
        {
            std::unique_lock<std::mutex> lock(m);
            changed.wait_for(lock, std::chrono::milliseconds(20));
            while (reported < problems.size() && finished[reported]) done.push_back(reported++);
            all_stopped = running == 0;
        }
        for (std::size_t i : done) tell(Progress::Event::verified, i);
        if (all_stopped) break;
        tell(Progress::Event::generation, reported);
        if (control.cancel && control.cancel->load(std::memory_order_relaxed)) stop = true;
    }
    for (std::thread& t : threads) t.join();
    if (caller) std::rethrow_exception(caller);
    if (control.cancel && control.cancel->load()) throw Cancelled();
    if (failed) std::rethrow_exception(failed);
    return plans;
}

Plan plan(const Scenario& scenario, const PlanControl& control) {
    Planner planner(scenario.options);
    return planner.plan(scenario, control);
}

}  // namespace hgaplan
