#include "hgaplan/planner/trajectory.hpp"

#include "hgaplan/collision/motion.hpp"
#include "hgaplan/kinematics/forward.hpp"
#include "hgaplan/path/path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hgaplan {

std::size_t measure_trajectory(const CollisionChecker& checker, const std::vector<std::vector<double>>& configs,
                               PlanMetrics& m, std::chrono::steady_clock::time_point deadline) {
    using Clock = std::chrono::steady_clock;
    const Robot& robot = checker.robot();
    const std::size_t k = robot.dof();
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
    // At least what the planner's stages give a motion (MotionCheckOptions::min_queries_per_link).
    MotionCheckOptions certify;
    certify.max_queries = std::max(certify.max_queries, MotionCheckOptions::min_queries_per_link * k);
    std::size_t unchecked = 0;
    m.link_variation.assign(configs.size() > 1 ? k : 0, 0.0);
    m.joint_variation.assign(configs.size() > 1 ? k : 0, 0.0);
    for (std::size_t r = 1; r < configs.size(); ++r) {
        const auto& a = configs[r - 1];
        const auto& b = configs[r];
        if (Clock::now() >= deadline) {
            ++unchecked;
            ++m.invalid_motions;
        } else if (!check_motion(checker, a.data(), b.data(), certify, &scratch).free()) {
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
    if (configs.size() > 1) {
        const double motions = static_cast<double>(configs.size() - 1);
        for (std::size_t i = 0; i < k; ++i) {
            m.link_variation[i] /= motions;
            m.joint_variation[i] /= motions;
        }
    }
    // The sums and the largest step by the one definition the refinement and reports share.
    const PathQuality quality = path_quality(robot, configs);
    m.total_joint_change = quality.total_joint_change;
    m.joint_path_length = quality.joint_path_length;
    m.max_joint_change = quality.max_joint_change;
    m.end_effector_path_length = quality.end_effector_path_length;
    m.average_variation = quality.average_variation;
    return unchecked;
}

}  // namespace hgaplan
