#pragma once
/// @file
/// Damped-least-squares steps that move a configuration's end effector toward a target: the
/// first-order prediction the hga uses to carry an inherited population from one intermediate
/// goal to the next (see PlannerOptions::shift_inherited), and projections of a configuration onto
/// the postures that put the end effector on a point (the arm's self-motion manifold), which
/// direct connections and refinement use to choose a goal posture near a given one.
#include "hgaplan/robot/robot.hpp"

#include <cstddef>
#include <vector>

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

/// Which joint change project_to_target makes as small as it can, step by step.
enum class ProjectionNorm {
    /// The Euclidean norm: damped least squares, every moving joint turns a little.
    l2,
    /// The sum of |dq_i|: each step solves min |dq|_1 subject to J dq = e, a linear program with
    /// two equality constraints whose optimum turns at most two joints; so the posture reached
    /// differs from the given one in few joints (a door's links stay still while one joint beyond
    /// it swings).
    l1,
};

struct ProjectionOptions {
    /// Steps at most.
    std::size_t iterations = 40;
    /// Stop once the end effector is this close to the target, workspace units (> 0).
    double tolerance = 1e-6;
    /// l2: damping as a fraction of the reach (see ApproachOptions::damping).
    double damping = 0.01;
    /// Largest change of any one joint in one step, radians.
    double max_joint_step = 0.3;
    /// Only joints first_joint .. k-1 move (0: all); the others keep their angles.
    std::size_t first_joint = 0;
    ProjectionNorm norm = ProjectionNorm::l2;
};

/// Moves q (in place, within the joint limits) onto putting the end effector on `target` by
/// small steps, each the smallest change in `options.norm` of the moving joints that removes the
/// residual to first order, scaled down to max_joint_step. A step that does not bring the end
/// effector closer is halved (up to twice), then ends the projection. `xy` is scratch of
/// 2 (dof + 1) doubles. Returns the final end-effector distance to the target. Collisions are not
/// considered: the caller checks the posture and the motion to it.
double project_to_target(const Robot& robot, double* q, const Vec2& target, const ProjectionOptions& options,
                         double* xy);

/// Postures that put the end effector on `target` by turning only two joints i < j of q, each
/// pair solved in closed form: turning joint j moves the tip on a circle about joint j, turning
/// joint i then swings that about joint i, so the pair is a two-link arm from joint i (the
/// triangle of joint i, joint j and the tip; both elbow branches). A posture that needs one joint
/// only is the pair solution whose other turn is 0. Each turn is the smallest that keeps the joint
/// within its limits; pairs out of reach or out of limits are left out. Sorted by |dq_i| + |dq_j|
/// (ties by i, then j), at most `most`. On long arms (over 96 joints) the pairs are formed from
/// 96 joints spread along the arm. Collisions are not considered.
std::vector<std::vector<double>> two_joint_postures(const Robot& robot, const std::vector<double>& q,
                                                    const Vec2& target, std::size_t most);

}  // namespace hgaplan
