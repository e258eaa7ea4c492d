#pragma once
/// @file
/// Damped-least-squares steps that move a configuration's end effector toward a target: the
/// first-order prediction the hga uses to carry an inherited population from one intermediate
/// goal to the next (see PlannerOptions::shift_inherited).
#include "hgaplan/robot/robot.hpp"

#include <cstddef>

namespace hgaplan {

struct ApproachOptions {
    /// Steps at most; each costs one forward-kinematics pass.
    std::size_t iterations = 6;
    /// Stop once the end effector is this close to the target, workspace units.
    double tolerance = 0.0;
    /// Damping, as a fraction of the arm's reach: lambda = damping * reach. Keeps the step
    /// bounded near singular (stretched or folded) configurations.
    double damping = 0.05;
    /// Largest change of any one joint in one step, radians: a step is scaled down to it, so a
    /// prediction never jumps to a far branch of the inverse kinematics.
    double max_joint_step = 0.5;
};

/// Moves q (robot.dof() angles, in place) toward putting the end effector on `target`: each step
/// is dq = J^T (J J^T + lambda^2 I)^-1 (target - x(q)), the smallest joint change that removes
/// the residual to first order, capped by max_joint_step and clamped into the joint limits. A
/// step that does not bring the end effector closer is undone and ends the approach. `xy` is
/// scratch of 2 (dof + 1) doubles. Returns the final end-effector distance to the target.
/// Collisions are not considered: the caller scores the result.
double approach_target(const Robot& robot, double* q, const Vec2& target, const ApproachOptions& options, double* xy);

}  // namespace hgaplan
