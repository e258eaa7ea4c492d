#pragma once
/// @file
/// The planar serial arm: a fixed base, revolute joints, straight links.
#include "hgaplan/geometry/types.hpp"

#include <vector>

namespace hgaplan {

/// Range of one joint, in radians: lo <= q <= hi.
struct JointLimit {
    double lo = -3.14159265358979323846;
    double hi = 3.14159265358979323846;
};

/// A planar arm of k links. Joint angles are relative: joint i is measured from link i-1's
/// direction, joint 1 from +x, in radians (the paper's absolute angles are their running sums).
struct Robot {
    /// Position of joint 1, in workspace units.
    Vec2 base = Vec2::Zero();
    /// Link lengths, each > 0.
    std::vector<double> links;
    /// 0: links are segments; > 0: links are bars of this full width.
    double width = 0.0;
    /// One limit per joint (the scenario's single limit is expanded to all joints).
    std::vector<JointLimit> limits;
    /// Non-adjacent links may not cross each other.
    bool self_collision = true;
    /// Joint velocity limits, rad/s, one per joint, each finite and > 0; empty when the scenario
    /// gives none (the scenario's single value is expanded to all joints). The planner does not
    /// use them: they are what a timed trajectory (Python's hgaplan.timing) is held to.
    std::vector<double> max_velocity;
    /// Joint acceleration limits, rad/s^2, as max_velocity.
    std::vector<double> max_acceleration;

    std::size_t dof() const { return links.size(); }
    /// Sum of the link lengths: no point of the arm is farther from the base.
    double reach() const;
    double shortest_link() const;
    double mean_link() const;
    /// True when every q[i] is within limits[i].
    bool within_limits(const double* q) const;
};

}  // namespace hgaplan
