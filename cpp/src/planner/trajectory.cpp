#include "hgaplan/planner/trajectory.hpp"

#include "hgaplan/collision/motion.hpp"
#include "hgaplan/connect/motion_workers.hpp"
#include "hgaplan/kinematics/forward.hpp"
#include "hgaplan/path/path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hgaplan {

namespace {

// A plan of few motions (a long arm's direct connection is one or two) has its motions re-checked
// in this many equal pieces each, so that both threads have work; a plan of more motions has
// them checked whole. The split depends on the plan alone, never on the thread count.
constexpr std::size_t few_motions = 4;
constexpr std::size_t pieces_of_few = 4;

// What one task of the re-check found: a configuration's test, or one piece of one motion.
struct Outcome {
    bool checked = false;  // false: the deadline came first
    MotionStatus status = MotionStatus::free;
    bool collides = false;
    double clearance = 0.0;
};

}  // namespace

std::size_t measure_trajectory(const CollisionChecker& checker, const std::vector<std::vector<double>>& configs,
                               PlanMetrics& m, std::chrono::steady_clock::time_point deadline, MotionWorkers* workers) {
    using Clock = std::chrono::steady_clock;
    const Robot& robot = checker.robot();
    const std::size_t k = robot.dof();
    m.min_clearance = std::numeric_limits<double>::infinity();
    m.invalid_configurations = 0;
    m.invalid_motions = 0;
    // At least what the planner's stages give a motion (MotionCheckOptions::min_queries_per_link).
    MotionCheckOptions certify;
    certify.max_queries = std::max(certify.max_queries, MotionCheckOptions::min_queries_per_link * k);

    // The tasks: every configuration, then every motion's pieces (each piece certified on its
    // own, so a motion whose pieces all are is certified). Each is a pure function of the plan,
    // run on any thread; the counts below read them in order.
    const std::size_t n = configs.size();
    const std::size_t motions = n > 1 ? n - 1 : 0;
    const std::size_t pieces = motions < few_motions ? pieces_of_few : 1;
    std::vector<Outcome> outcome(n + motions * pieces);
    auto piece_end = [&](const std::vector<double>& a, const std::vector<double>& b, std::size_t p,
                         std::vector<double>& out) {
        if (p == 0) {
            out = a;
        } else if (p == pieces) {
            out = b;
        } else {
            const double t = static_cast<double>(p) / static_cast<double>(pieces);
            out.resize(k);
            for (std::size_t i = 0; i < k; ++i) out[i] = a[i] + t * (b[i] - a[i]);
        }
    };
    MotionWorkers alone;
    MotionWorkers& threads = workers ? *workers : alone;
    auto run = [&](std::size_t task, MotionScratch& scratch) {
        Outcome& o = outcome[task];
        if (task < n) {
            const double* q = configs[task].data();
            o.checked = true;
            o.collides = checker.collides(q);
            if (!o.collides) o.clearance = checker.clearance(q);
            return;
        }
        if (Clock::now() >= deadline) return;
        const std::size_t r = (task - n) / pieces + 1, p = (task - n) % pieces;
        std::vector<double> from, to;
        piece_end(configs[r - 1], configs[r], p, from);
        piece_end(configs[r - 1], configs[r], p + 1, to);
        o.checked = true;
        o.status = check_motion(checker, from.data(), to.data(), certify, &scratch).status;
    };
    // The path's quality (a forward pass per row, for the end effector's path) is one more task.
    PathQuality quality;
    threads.for_each(outcome.size() + 1, [&](std::size_t task, MotionScratch& scratch) {
        if (task == 0)
            quality = path_quality(robot, configs);
        else
            run(task - 1, scratch);
    });

    for (std::size_t r = 0; r < n; ++r) {
        if (outcome[r].collides) {
            ++m.invalid_configurations;
            m.min_clearance = 0.0;
        } else {
            m.min_clearance = std::min(m.min_clearance, outcome[r].clearance);
        }
    }
    if (configs.empty()) m.min_clearance = 0.0;
    std::size_t unchecked = 0;
    MotionScratch& scratch = threads.own();
    m.link_variation.assign(n > 1 ? k : 0, 0.0);
    m.joint_variation.assign(n > 1 ? k : 0, 0.0);
    for (std::size_t r = 1; r < n; ++r) {
        const auto& a = configs[r - 1];
        const auto& b = configs[r];
        bool all_checked = true, all_free = true, contact = false;
        for (std::size_t p = 0; p < pieces; ++p) {
            const Outcome& o = outcome[n + (r - 1) * pieces + p];
            all_checked = all_checked && o.checked;
            all_free = all_free && o.checked && o.status == MotionStatus::free;
            contact = contact || (o.checked && o.status == MotionStatus::contact);
        }
        if (!all_free && !contact && all_checked) {
            // A piece the check gave up on for want of queries (no contact found): the motion
            // whole, as before the pieces, is the other certificate it may have.
            all_free = check_motion(checker, a.data(), b.data(), certify, &scratch).free();
        }
        if (!all_checked && !contact) {
            ++unchecked;
            ++m.invalid_motions;
        } else if (!all_free) {
            ++m.invalid_motions;
        }
        double theta_a = 0.0, theta_b = 0.0;
        for (std::size_t i = 0; i < k; ++i) {
            theta_a += a[i];
            theta_b += b[i];
            m.link_variation[i] += std::fabs(theta_b - theta_a);
            m.joint_variation[i] += std::fabs(b[i] - a[i]);
        }
    }
    if (n > 1) {
        const double count = static_cast<double>(n - 1);
        for (std::size_t i = 0; i < k; ++i) {
            m.link_variation[i] /= count;
            m.joint_variation[i] /= count;
        }
    }
    // The sums and the largest step by the one definition the refinement and reports share.
    m.total_joint_change = quality.total_joint_change;
    m.joint_path_length = quality.joint_path_length;
    m.max_joint_change = quality.max_joint_change;
    m.end_effector_path_length = quality.end_effector_path_length;
    m.average_variation = quality.average_variation;
    return unchecked;
}

}  // namespace hgaplan
