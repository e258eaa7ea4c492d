#pragma once
/// @file
/// A path in joint space: configurations joined by straight joint-space motions (the only motion
/// the certified check proves free), and the measures of its quality that the planner reports
/// before and after refinement and the benchmarks compare across planners.
#include "hgaplan/robot/robot.hpp"

#include <cstddef>
#include <vector>

namespace hgaplan {

/// Rows of k relative joint angles (radians), the start first; row r and r + 1 are joined by the
/// straight motion q(t) = q_r + t (q_{r+1} - q_r).
using Path = std::vector<std::vector<double>>;

/// How long and how smooth a path is. Every measure is of the motions themselves, so paths with
/// few long motions (a simplified path) and many short ones (the paper's chain) compare fairly.
struct PathQuality {
    /// L1: the sum over motions and joints of |dq|, radians ("total joint change", the paper's
    /// joint variation summed). The measure refinement never increases.
    double total_joint_change = 0.0;
    /// L2: the sum over motions of the Euclidean norm of dq, radians (OMPL's path length in a
    /// real vector space).
    double joint_path_length = 0.0;
    /// Length of the curve the end effector follows along the motions (not the chord polyline
    /// through the waypoints' tips, which under-measures long motions), workspace units; each
    /// motion is sampled finely enough that the tip moves at most 1/64 of the reach between
    /// samples (at most 1024 samples a motion).
    double end_effector_path_length = 0.0;
    /// The largest |dq_i| of one joint in one motion, radians.
    double max_joint_change = 0.0;
    /// The paper's average link variation (Figures 8, 9, 12): the mean over links of the mean
    /// absolute change of the link's absolute angle between contiguous configurations, radians.
    double average_variation = 0.0;
    /// Configurations (rows).
    std::size_t waypoints = 0;
};

/// The measures of `path` (each row robot.dof() angles).
PathQuality path_quality(const Robot& robot, const Path& path);

/// sum_i |b_i - a_i| over k joints.
double joint_distance_l1(const double* a, const double* b, std::size_t k);

/// The L1 measure alone: sum over motions of joint_distance_l1.
double total_joint_change(const Path& path);

/// Length of the end effector's curve along the straight motion from a to b (see PathQuality).
double end_effector_motion_length(const Robot& robot, const double* a, const double* b);

}  // namespace hgaplan
