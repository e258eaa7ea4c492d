#pragma once
/// @file
/// Forward kinematics of the planar arm (the paper's equation (3)).
#include "hgaplan/robot/robot.hpp"

#include <Eigen/Core>

namespace hgaplan {

/// Joint positions, one row per joint plus the end effector: (k+1) x 2.
using JointPositions = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;
/// A batch of configurations, one per row: N x k.
using ConfigurationBatch = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Joint positions of configuration q (size k). Row 0 is the base, row k the end effector.
/// @throws ScenarioError when q has the wrong size.
JointPositions forward(const Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q);

/// Allocation-free form for hot loops: writes 2(k+1) doubles x0 y0 x1 y1 ... into xy.
void forward_into(const Robot& robot, const double* q, double* xy);

/// forward_into that also writes the k link headings (the running sums q_0 + ... + q_i, as
/// forward_into sums them) into heading: the state forward_update starts from.
void forward_into(const Robot& robot, const double* q, double* xy, double* heading);

/// Incremental forward kinematics (issue 22): xy and heading hold forward_into(robot, p, xy,
/// heading) of a configuration p that agrees with q in joints 0..first-1; only the tip side,
/// joints first..k-1, is computed again (k - first sin/cos pairs instead of k). The base-side
/// prefix of the headings and positions is the same sum in the same order either way, so xy and
/// heading end up bit for bit forward_into(robot, q, ...)'s. first >= k leaves them unchanged.
void forward_update(const Robot& robot, const double* q, std::size_t first, double* xy, double* heading);

/// End-effector position of q (the last joint position).
Vec2 end_effector(const Robot& robot, const double* q);

/// Batch form: row n of the result holds the 2(k+1) coordinates of configuration n.
/// @throws ScenarioError when Q has the wrong number of columns.
Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> forward_batch(
    const Robot& robot, const Eigen::Ref<const ConfigurationBatch>& Q);

}  // namespace hgaplan
