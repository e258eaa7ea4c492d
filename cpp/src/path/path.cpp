#include "hgaplan/path/path.hpp"

#include "hgaplan/kinematics/forward.hpp"

#include <algorithm>
#include <cmath>

namespace hgaplan {

double joint_distance_l1(const double* a, const double* b, std::size_t k) {
    double sum = 0.0;
    for (std::size_t i = 0; i < k; ++i) sum += std::fabs(b[i] - a[i]);
    return sum;
}

double total_joint_change(const Path& path) {
    double sum = 0.0;
    for (std::size_t r = 1; r < path.size(); ++r)
        sum += joint_distance_l1(path[r - 1].data(), path[r].data(), path[r].size());
    return sum;
}

double end_effector_motion_length(const Robot& robot, const double* a, const double* b) {
    const std::size_t k = robot.dof();
    // The tip moves at most sum_i (l_i + ... + l_k) |dq_i| over the motion; sample so that it
    // moves at most reach / 64 between samples (a chord of an arc of radius r and length s errs
    // by about s^2 / (24 r^2): under 0.1% for r above a tenth of the reach), and at most 1024
    // samples a motion.
    double sweep = 0.0, beyond = robot.reach();
    for (std::size_t i = 0; i < k; ++i) {
        sweep += beyond * std::fabs(b[i] - a[i]);
        beyond -= robot.links[i];
    }
    const std::size_t samples =
        std::clamp<std::size_t>(static_cast<std::size_t>(std::ceil(sweep / (robot.reach() / 64.0))), 1, 1024);
    // Along the motion link j's heading is H_j(0) + t dH_j: each sample turns every link by the
    // same angle dH_j / samples, a rotation applied by one complex product instead of a sine and
    // a cosine (the rounding this accumulates over 1024 steps is far below the chord's error).
    std::vector<double> c(k), s(k), rc(k), rs(k);
    double heading = 0.0, turn = 0.0;
    for (std::size_t j = 0; j < k; ++j) {
        heading += a[j];
        turn += b[j] - a[j];
        c[j] = std::cos(heading);
        s[j] = std::sin(heading);
        rc[j] = std::cos(turn / static_cast<double>(samples));
        rs[j] = std::sin(turn / static_cast<double>(samples));
    }
    auto tip = [&] {
        Vec2 p = robot.base;
        for (std::size_t j = 0; j < k; ++j) p += robot.links[j] * Vec2(c[j], s[j]);
        return p;
    };
    Vec2 previous = tip();
    double length = 0.0;
    for (std::size_t n = 1; n <= samples; ++n) {
        for (std::size_t j = 0; j < k; ++j) {
            const double cj = c[j] * rc[j] - s[j] * rs[j];
            s[j] = s[j] * rc[j] + c[j] * rs[j];
            c[j] = cj;
        }
        const Vec2 p = n == samples ? end_effector(robot, b) : tip();
        length += (p - previous).norm();
        previous = p;
    }
    return length;
}

PathQuality path_quality(const Robot& robot, const Path& path) {
    PathQuality out;
    const std::size_t k = robot.dof();
    out.waypoints = path.size();
    if (path.size() < 2) return out;
    std::vector<double> link_variation(k, 0.0);
    for (std::size_t r = 1; r < path.size(); ++r) {
        const std::vector<double>& a = path[r - 1];
        const std::vector<double>& b = path[r];
        double theta_a = 0.0, theta_b = 0.0, squares = 0.0;
        for (std::size_t i = 0; i < k; ++i) {
            const double dq = std::fabs(b[i] - a[i]);
            theta_a += a[i];
            theta_b += b[i];
            link_variation[i] += std::fabs(theta_b - theta_a);
            out.total_joint_change += dq;
            squares += dq * dq;
            out.max_joint_change = std::max(out.max_joint_change, dq);
        }
        out.joint_path_length += std::sqrt(squares);
        out.end_effector_path_length += end_effector_motion_length(robot, a.data(), b.data());
    }
    const double motions = static_cast<double>(path.size() - 1);
    double sum = 0.0;
    for (double v : link_variation) sum += v / motions;
    out.average_variation = k ? sum / static_cast<double>(k) : 0.0;
    return out;
}

}  // namespace hgaplan
