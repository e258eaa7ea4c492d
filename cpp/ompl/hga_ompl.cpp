// hga_ompl SCENARIO.json: plans a scenario with one of OMPL's planners, as the benchmarks' peer.
//
// Both sides pay for the same geometry: OMPL's state validity checker is hgaplan's
// CollisionChecker::collides and its motion validator is hgaplan's certified check_motion. The
// space is a RealVectorStateSpace bounded by the joint limits (no wrapping). The goal is the
// scenario's end-effector point, given to OMPL as a GoalLazySamples region whose samples are valid
// inverse-kinematics solutions (random restarts + damped least squares); a state satisfies it when
// its end effector is within the goal tolerance hgaplan uses. The path is simplified with OMPL's
// PathSimplifier, then every waypoint and motion is re-checked independently.
//
// Only APIs common to OMPL 1.5 (Debian 12) and 1.6/1.7 (Debian 13) are used.
#include "hgaplan/collision/checker.hpp"
#include "hgaplan/collision/motion.hpp"
#include "hgaplan/errors.hpp"
#include "hgaplan/kinematics/forward.hpp"
#include "hgaplan/planner/planner.hpp"
#include "hgaplan/planner/trajectory.hpp"
#include "hgaplan/scenario/scenario.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <ompl/base/MotionValidator.h>
#include <ompl/config.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/goals/GoalLazySamples.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/informedtrees/ABITstar.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/stride/STRIDE.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <limits>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace ob = ompl::base;
namespace og = ompl::geometric;
using json = nlohmann::json;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

constexpr const char* description = R"(Plans SCENARIO with an OMPL planner, using hgaplan's collision checker and certified motion check,
a goal region of inverse-kinematics solutions for the scenario's end-effector goal, and OMPL's path
simplifier. Writes a JSON result (success, configurations, metrics, timings).)";

constexpr const char* footer = "exit codes: 0 success, 1 planning failed (the result is still written), 2 bad input";

const std::vector<std::string> planners = {"rrtconnect", "kpiece1", "prm", "stride", "est", "bitstar", "abitstar", "rrtstar"};

struct Arguments {
    std::string scenario, output, planner = "rrtconnect";
    double time_limit = 10.0, simplify_time = 1.0, range = 0.0;
    std::uint32_t seed = 1;
    unsigned ik_solutions = 8;
    bool quiet = false, verbose = false;
};

// A flag's value as a non-negative number, or a ScenarioError naming the flag.
double non_negative(const std::string& flag, const std::string& text) {
    try {
        std::size_t used = 0;
        const double v = std::stod(text, &used);
        if (used != text.size() || !std::isfinite(v) || v < 0) throw std::invalid_argument(text);
        return v;
    } catch (const std::exception&) {
        throw hgaplan::ScenarioError(flag + " must be a non-negative number, while \"" + text + "\" was given");
    }
}

// The command line, parsed by CLI11 (as hga_plan's). The numbers are taken as text and converted
// here, so that a bad one is named in our words ("--seed must be a non-negative number, ...").
// Returns false when --help was given (the help is then printed).
// @throws ScenarioError naming the flag.
bool parse_arguments(int argc, char** argv, Arguments& a) {
    CLI::App app(description, "hga_ompl");
    app.footer(footer);
    app.allow_extras();
    app.set_help_flag("-h,--help", "this help");
    std::string time_limit, simplify_time, seed, range, ik_solutions;
    app.add_option("scenario", a.scenario, "the scenario (format v1 JSON)")->type_name("SCENARIO.json");
    app.add_option("-o,--output", a.output, "write the result JSON to FILE ('-': stdout)")->type_name("FILE");
    app.add_option("--planner", a.planner,
                   "rrtconnect (default), kpiece1, prm, stride, est; or an optimising planner, bitstar, abitstar, "
                   "rrtstar, which minimises the joint-space path length and so uses the whole time limit")
        ->type_name("NAME");
    app.add_option("--time-limit", time_limit, "seconds for IK + planning (default 10)")->type_name("S");
    app.add_option("--simplify-time", simplify_time, "seconds for OMPL's path simplifier (default 1)")->type_name("S");
    app.add_option("--seed", seed, "seed of OMPL's and the IK's random numbers (default 1)")->type_name("N");
    app.add_option("--range", range, "the planner's range (default: OMPL's, 0.2 of the space's extent)")->type_name("R");
    app.add_option("--ik-solutions", ik_solutions, "goal samples the IK thread produces before it stops (default 8)")
        ->type_name("N");
    app.add_flag("-q,--quiet", a.quiet, "no summary on stderr");
    app.add_flag("-v,--verbose", a.verbose, "OMPL's own log messages");

    // CLI11 takes whatever follows a flag as its value, so a value can only be missing at the end.
    if (argc > 1) {
        const std::string last = argv[argc - 1];
        const CLI::Option* option = last.rfind("-", 0) == 0 ? app.get_option_no_throw(last) : nullptr;
        if (option && option->get_expected_min() > 0) throw hgaplan::ScenarioError(last + " needs a value");
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp&) {
        std::cout << app.help();
        return false;
    } catch (const CLI::ParseError& e) {
        throw hgaplan::ScenarioError(e.what());
    }
    for (const std::string& extra : app.remaining()) {
        if (extra.size() > 1 && extra[0] == '-') throw hgaplan::ScenarioError("unknown option " + extra);
        throw hgaplan::ScenarioError("more than one scenario given");
    }
    if (!time_limit.empty()) a.time_limit = non_negative("--time-limit", time_limit);
    if (!simplify_time.empty()) a.simplify_time = non_negative("--simplify-time", simplify_time);
    if (!range.empty()) a.range = non_negative("--range", range);
    if (!seed.empty()) a.seed = static_cast<std::uint32_t>(non_negative("--seed", seed));
    if (!ik_solutions.empty())
        a.ik_solutions = static_cast<unsigned>(std::max(1.0, non_negative("--ik-solutions", ik_solutions)));
    if (a.scenario.empty()) throw hgaplan::ScenarioError("no scenario given");
    if (a.time_limit <= 0) throw hgaplan::ScenarioError("--time-limit must be > 0");
    if (std::find(planners.begin(), planners.end(), a.planner) == planners.end())
        throw hgaplan::ScenarioError(
            "--planner must be one of rrtconnect, kpiece1, prm, stride, est, bitstar, abitstar, rrtstar; \"" +
            a.planner + "\" was given");
    return true;
}

const double* values(const ob::State* s) { return s->as<ob::RealVectorStateSpace::StateType>()->values; }
double* values(ob::State* s) { return s->as<ob::RealVectorStateSpace::StateType>()->values; }

// Counts of the geometry both sides pay for.
struct Counters {
    std::atomic<std::uint64_t> states{0}, motions{0};
};

// OMPL calls isValid from the planner and from the goal-sampling thread: CollisionChecker's const
// members are thread safe.
class HgaValidityChecker : public ob::StateValidityChecker {
public:
    HgaValidityChecker(const ob::SpaceInformationPtr& si, const hgaplan::CollisionChecker& checker, Counters& counters)
        : ob::StateValidityChecker(si), checker_(checker), counters_(counters) {}
    bool isValid(const ob::State* state) const override {
        ++counters_.states;
        return !checker_.collides(values(state));
    }
    double clearance(const ob::State* state) const override { return checker_.clearance(values(state)); }

private:
    const hgaplan::CollisionChecker& checker_;
    Counters& counters_;
};

// The certified motion check. PRM adds goal states from another thread than the one that grows the
// roadmap, so the scratch buffers are per thread.
class HgaMotionValidator : public ob::MotionValidator {
public:
    HgaMotionValidator(const ob::SpaceInformationPtr& si, const hgaplan::CollisionChecker& checker, Counters& counters)
        : ob::MotionValidator(si), checker_(checker), counters_(counters) {}

    bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
        const bool ok = run(s1, s2).free();
        count(ok);
        return ok;
    }

    // KPIECE1 keeps the valid part of a failed motion: the certificate covers [0, t) before a contact
    // at t (and [0, t] before the budget ran out), so a state a little before t is valid; it is
    // checked anyway, and the start state is the fallback.
    bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override {
        const hgaplan::MotionResult r = run(s1, s2);
        const bool ok = r.free();
        count(ok);
        if (ok) return true;
        double t = std::max(0.0, r.t * (1.0 - 1e-6));
        if (last_valid.first) {
            si_->getStateSpace()->interpolate(s1, s2, t, last_valid.first);
            if (checker_.collides(values(last_valid.first))) {
                t = 0.0;
                si_->copyState(last_valid.first, s1);
            }
        }
        last_valid.second = t;
        return false;
    }

private:
    hgaplan::MotionResult run(const ob::State* s1, const ob::State* s2) const {
        thread_local hgaplan::MotionScratch scratch;
        return hgaplan::check_motion(checker_, values(s1), values(s2), hgaplan::MotionCheckOptions{}, &scratch);
    }
    void count(bool ok) const {
        ++counters_.motions;
        if (ok)
            ++valid_;
        else
            ++invalid_;
    }
    const hgaplan::CollisionChecker& checker_;
    Counters& counters_;
};

// Inverse kinematics of a planar chain for an end-effector point: random restarts, damped least
// squares on the 2 x k position Jacobian, joints clamped to their limits, and only collision-free
// solutions returned.
class InverseKinematics {
public:
    InverseKinematics(const hgaplan::CollisionChecker& checker, hgaplan::Vec2 goal, double tolerance, std::uint64_t seed)
        : checker_(checker), robot_(checker.robot()), goal_(goal), tolerance_(tolerance), rng_(seed) {}

    // One attempt from a random configuration; true when q is a valid solution.
    bool attempt(std::vector<double>& q) {
        const std::size_t k = robot_.dof();
        q.resize(k);
        xy_.resize(2 * (k + 1));
        for (std::size_t i = 0; i < k; ++i)
            q[i] = std::uniform_real_distribution<double>(robot_.limits[i].lo, robot_.limits[i].hi)(rng_);
        const double damping = 1e-2 * robot_.reach();
        const double max_step = 0.5;  // radians of joint change per iteration, in norm
        for (int it = 0; it < 300; ++it) {
            hgaplan::forward_into(robot_, q.data(), xy_.data());
            const double ex = goal_.x() - xy_[2 * k], ey = goal_.y() - xy_[2 * k + 1];
            if (std::hypot(ex, ey) <= 0.5 * tolerance_) return !checker_.collides(q.data());
            // J column i = perpendicular of (end effector - joint i); A = J J^T + lambda^2 I.
            double a11 = damping * damping, a12 = 0.0, a22 = damping * damping;
            for (std::size_t i = 0; i < k; ++i) {
                const double jx = -(xy_[2 * k + 1] - xy_[2 * i + 1]), jy = xy_[2 * k] - xy_[2 * i];
                a11 += jx * jx;
                a12 += jx * jy;
                a22 += jy * jy;
            }
            const double det = a11 * a22 - a12 * a12;
            const double wx = (a22 * ex - a12 * ey) / det, wy = (a11 * ey - a12 * ex) / det;
            double norm = 0.0;
            dq_.resize(k);
            for (std::size_t i = 0; i < k; ++i) {
                const double jx = -(xy_[2 * k + 1] - xy_[2 * i + 1]), jy = xy_[2 * k] - xy_[2 * i];
                dq_[i] = jx * wx + jy * wy;
                norm += dq_[i] * dq_[i];
            }
            norm = std::sqrt(norm);
            const double scale = norm > max_step ? max_step / norm : 1.0;
            for (std::size_t i = 0; i < k; ++i)
                q[i] = std::clamp(q[i] + scale * dq_[i], robot_.limits[i].lo, robot_.limits[i].hi);
        }
        return false;
    }

private:
    const hgaplan::CollisionChecker& checker_;
    const hgaplan::Robot& robot_;
    hgaplan::Vec2 goal_;
    double tolerance_;
    std::mt19937_64 rng_;
    std::vector<double> xy_, dq_;
};

// The goal: IK samples for the planners that grow trees from goal states (RRTConnect, PRM), and
// "end effector within tolerance of the point" for those that test states (KPIECE1, EST, STRIDE).
class EndEffectorGoal : public ob::GoalLazySamples {
public:
    EndEffectorGoal(const ob::SpaceInformationPtr& si, ob::GoalSamplingFn fn, const hgaplan::Robot& robot,
                    hgaplan::Vec2 point, double tolerance)
        : ob::GoalLazySamples(si, std::move(fn), false), robot_(robot), point_(point), tolerance_(tolerance) {}

    bool stopping() const { return terminateSamplingThread_; }

    bool isSatisfied(const ob::State* st) const override { return isSatisfied(st, nullptr); }
    bool isSatisfied(const ob::State* st, double* distance) const override {
        const double d = (hgaplan::end_effector(robot_, values(st)) - point_).norm();
        if (distance) *distance = d;
        return d <= tolerance_;
    }

private:
    const hgaplan::Robot& robot_;
    hgaplan::Vec2 point_;
    double tolerance_;
};

// The asymptotically optimal planners: they refine their solution until the time limit.
bool optimising(const std::string& name) { return name == "bitstar" || name == "abitstar" || name == "rrtstar"; }

ob::PlannerPtr make_planner(const std::string& name, const ob::SpaceInformationPtr& si, double range) {
    if (name == "bitstar") return std::make_shared<og::BITstar>(si);
    if (name == "abitstar") return std::make_shared<og::ABITstar>(si);
    if (name == "rrtstar") {
        auto p = std::make_shared<og::RRTstar>(si);
        if (range > 0) p->setRange(range);
        return p;
    }
    if (name == "rrtconnect") {
        auto p = std::make_shared<og::RRTConnect>(si);
        if (range > 0) p->setRange(range);
        return p;
    }
    if (name == "kpiece1") {
        auto p = std::make_shared<og::KPIECE1>(si);
        if (range > 0) p->setRange(range);
        return p;
    }
    if (name == "stride") {
        auto p = std::make_shared<og::STRIDE>(si);
        if (range > 0) p->setRange(range);
        return p;
    }
    if (name == "est") {
        auto p = std::make_shared<og::EST>(si);
        if (range > 0) p->setRange(range);
        return p;
    }
    return std::make_shared<og::PRM>(si);
}

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// The metrics of hgaplan's Plan (the same JSON, from the core), by the planner's own re-check
// (measure_trajectory), and the waypoint count.
json metrics(const hgaplan::CollisionChecker& checker, const std::vector<std::vector<double>>& configs) {
    hgaplan::PlanMetrics m;
    hgaplan::measure_trajectory(checker, configs, m);
    json doc = json::parse(hgaplan::trajectory_metrics_json(m));
    doc["waypoints"] = configs.size();
    return doc;
}

int run(const Arguments& args) {
    const Clock::time_point t0 = Clock::now();
    if (!args.verbose) ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    // Before any OMPL random number generator exists.
    ompl::RNG::setSeed(args.seed);

    const hgaplan::Scenario scenario = hgaplan::load_scenario(args.scenario);
    const hgaplan::Robot& robot = scenario.robot;
    const std::size_t k = robot.dof();
    const double tolerance = *hgaplan::resolve_options(scenario.options, robot).genetic.goal_tolerance;
    const hgaplan::CollisionChecker checker(scenario.workspace, robot);
    Counters counters;

    auto space = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned>(k));
    ob::RealVectorBounds bounds(static_cast<unsigned>(k));
    for (std::size_t i = 0; i < k; ++i) {
        bounds.setLow(static_cast<unsigned>(i), robot.limits[i].lo);
        bounds.setHigh(static_cast<unsigned>(i), robot.limits[i].hi);
    }
    space->setBounds(bounds);
    og::SimpleSetup ss(space);
    const ob::SpaceInformationPtr si = ss.getSpaceInformation();
    ss.setStateValidityChecker(std::make_shared<HgaValidityChecker>(si, checker, counters));
    si->setMotionValidator(std::make_shared<HgaMotionValidator>(si, checker, counters));

    ob::ScopedState<ob::RealVectorStateSpace> start(space);
    for (std::size_t i = 0; i < k; ++i) start[static_cast<unsigned>(i)] = scenario.start[i];
    ss.setStartState(start);

    // The IK runs in GoalLazySamples' thread; its time is accumulated here.
    InverseKinematics ik(checker, scenario.goal, tolerance, args.seed ^ 0x9e3779b97f4a7c15ULL);
    std::atomic<double> ik_seconds{0.0};
    std::atomic<unsigned> ik_found{0};
    std::atomic<std::uint64_t> ik_attempts{0};
    std::mutex ik_mutex;
    const Clock::time_point deadline = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(args.time_limit));
    EndEffectorGoal* goal_ptr = nullptr;
    auto sampler = [&](const ob::GoalLazySamples*, ob::State* st) -> bool {
        if (ik_found >= args.ik_solutions) return false;
        std::lock_guard<std::mutex> lock(ik_mutex);
        const Clock::time_point ts = Clock::now();
        std::vector<double> q;
        bool found = false;
        while (!found && !goal_ptr->stopping() && Clock::now() < deadline) {
            ++ik_attempts;
            found = ik.attempt(q);
        }
        ik_seconds = ik_seconds + seconds_since(ts);
        if (!found) return false;
        std::copy(q.begin(), q.end(), values(st));
        ++ik_found;
        return true;
    };
    auto goal = std::make_shared<EndEffectorGoal>(si, sampler, robot, scenario.goal, tolerance);
    goal_ptr = goal.get();
    ss.setGoal(goal);
    // Path length in joint space (the L2 norm), the cost the optimising planners minimise.
    if (optimising(args.planner)) ss.setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
    ss.setPlanner(make_planner(args.planner, si, args.range));
    ss.setup();
    const double setup_seconds = seconds_since(t0);

    // Wait for the first goal sample, so that the IK's share of the time is visible.
    const Clock::time_point tik = Clock::now();
    goal->startSampling();
    while (!goal->hasStates() && goal->isSampling() && Clock::now() < deadline)
        std::this_thread::sleep_for(std::chrono::microseconds(200));
    const double ik_first_seconds = seconds_since(tik);

    json result;
    std::string reason;
    std::vector<std::vector<double>> configs;
    double solve_seconds = 0.0, simplify_seconds = 0.0, time_to_solution = std::numeric_limits<double>::quiet_NaN();
    std::size_t raw_waypoints = 0;
    bool solved = false;
    if (!goal->hasStates()) {
        reason = "no valid inverse-kinematics solution found within the time limit";
    } else {
        const double remaining = args.time_limit - seconds_since(t0);
        const Clock::time_point ts = Clock::now();
        const ob::PlannerStatus status = remaining > 0 ? ss.solve(remaining) : ob::PlannerStatus(ob::PlannerStatus::TIMEOUT);
        solve_seconds = seconds_since(ts);
        solved = status == ob::PlannerStatus::EXACT_SOLUTION;
        if (!solved) reason = std::string("OMPL: ") + status.asString() + " within the time limit";
    }
    goal->stopSampling();
    if (solved) {
        og::PathGeometric path = ss.getSolutionPath();
        raw_waypoints = path.getStateCount();
        const Clock::time_point tsimp = Clock::now();
        og::PathSimplifier simplifier(si, goal);
        if (args.simplify_time > 0) simplifier.simplify(path, args.simplify_time);
        simplify_seconds = seconds_since(tsimp);
        time_to_solution = seconds_since(t0);
        for (std::size_t r = 0; r < path.getStateCount(); ++r) {
            const double* v = values(path.getState(static_cast<unsigned>(r)));
            configs.emplace_back(v, v + k);
        }
        if (!goal->isSatisfied(path.getStates().back())) reason = "the simplified path does not end at the goal";
    }
    const double total_seconds = seconds_since(t0);

    const Clock::time_point tv = Clock::now();
    result["metrics"] = metrics(checker, configs);
    const double verify_seconds = seconds_since(tv);
    const auto& m = result["metrics"];
    if (reason.empty() && (m["invalid_configurations"].get<std::size_t>() > 0 || m["invalid_motions"].get<std::size_t>() > 0))
        reason = "invalid configurations or motions on re-check";
    if (reason.empty() && total_seconds > args.time_limit + args.simplify_time)
        reason = "over the time limit";
    const bool success = solved && reason.empty();

    result["success"] = success;
    result["reason"] = reason;
    result["planner"] = args.planner;
    result["ompl_version"] = std::to_string(OMPL_MAJOR_VERSION) + "." + std::to_string(OMPL_MINOR_VERSION) + "." +
                             std::to_string(OMPL_PATCH_VERSION);
    result["configurations"] = configs;
    result["goal_tolerance"] = tolerance;
    result["timings"] = {{"setup_seconds", setup_seconds},
                         {"ik_first_seconds", ik_first_seconds},
                         {"ik_seconds", ik_seconds.load()},
                         {"solve_seconds", solve_seconds},
                         {"simplify_seconds", simplify_seconds},
                         {"time_to_solution", number(time_to_solution)},
                         {"verify_seconds", verify_seconds},
                         {"total_seconds", total_seconds}};
    result["counts"] = {{"state_checks", counters.states.load()},
                        {"motion_checks", counters.motions.load()},
                        {"ik_attempts", ik_attempts.load()},
                        {"ik_solutions", ik_found.load()},
                        {"raw_waypoints", raw_waypoints}};
    result["options"] = {{"planner", args.planner},
                         {"time_limit", args.time_limit},
                         {"simplify_time", args.simplify_time},
                         {"seed", args.seed},
                         {"range", ss.getPlanner()->params().hasParam("range")
                                       ? json(ss.getPlanner()->params().getParam("range")->getValue())
                                       : json(nullptr)},
                         {"ik_solutions", args.ik_solutions}};

    const std::string text = result.dump(2) + "\n";
    if (args.output == "-") {
        std::cout << text;
    } else if (!args.output.empty()) {
        std::ofstream out(args.output);
        if (!out) throw hgaplan::ScenarioError("cannot write " + args.output);
        out << text;
    }
    if (!args.quiet) {
        std::ostream& log = args.output == "-" ? std::cerr : std::cout;
        log << args.planner << ": " << (success ? "success" : "failed: " + reason) << ", " << configs.size()
            << " waypoints, " << total_seconds << " s (IK " << ik_seconds.load() << " s)\n";
    }
    return success ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        Arguments args;
        if (!parse_arguments(argc, argv, args)) return 0;
        return run(args);
    } catch (const hgaplan::ScenarioError& e) {
        std::cerr << "hga_ompl: " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "hga_ompl: " << e.what() << "\n";
        return 2;
    }
}
