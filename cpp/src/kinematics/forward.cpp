#include "hgaplan/kinematics/forward.hpp"

#include "hgaplan/errors.hpp"

#include <cmath>
#include <string>

namespace hgaplan {

void forward_into(const Robot& robot, const double* q, double* xy) {
    double x = robot.base.x();
    double y = robot.base.y();
    double heading = 0.0;  // the absolute link angle: the running sum of relative joint angles
    xy[0] = x;
    xy[1] = y;
    const std::size_t k = robot.links.size();
    for (std::size_t i = 0; i < k; ++i) {
        heading += q[i];
        x += robot.links[i] * std::cos(heading);
        y += robot.links[i] * std::sin(heading);
        xy[2 * i + 2] = x;
        xy[2 * i + 3] = y;
    }
}

void forward_into(const Robot& robot, const double* q, double* xy, double* heading) {
    xy[0] = robot.base.x();
    xy[1] = robot.base.y();
    forward_update(robot, q, 0, xy, heading);
}

void forward_update(const Robot& robot, const double* q, std::size_t first, double* xy, double* heading) {
    const std::size_t k = robot.links.size();
    if (first >= k) return;
    // forward_into's loop from joint `first` on, started from its own state there: the position
    // of joint `first` and the heading of link first - 1 (0 before link 0).
    double x = first == 0 ? robot.base.x() : xy[2 * first];
    double y = first == 0 ? robot.base.y() : xy[2 * first + 1];
    double h = first == 0 ? 0.0 : heading[first - 1];
    for (std::size_t i = first; i < k; ++i) {
        h += q[i];
        heading[i] = h;
        x += robot.links[i] * std::cos(h);
        y += robot.links[i] * std::sin(h);
        xy[2 * i + 2] = x;
        xy[2 * i + 3] = y;
    }
}

Vec2 end_effector(const Robot& robot, const double* q) {
    double x = robot.base.x();
    double y = robot.base.y();
    double heading = 0.0;
    for (std::size_t i = 0; i < robot.links.size(); ++i) {
        heading += q[i];
        x += robot.links[i] * std::cos(heading);
        y += robot.links[i] * std::sin(heading);
    }
    return {x, y};
}

JointPositions forward(const Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q) {
    if (static_cast<std::size_t>(q.size()) != robot.dof()) {
        throw ScenarioError("configuration has " + std::to_string(q.size()) + " joint angles, the robot has " +
                            std::to_string(robot.dof()) + " joints");
    }
    JointPositions positions(robot.dof() + 1, 2);
    const Eigen::VectorXd contiguous = q;  // Ref may be strided
    forward_into(robot, contiguous.data(), positions.data());
    return positions;
}

Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> forward_batch(
    const Robot& robot, const Eigen::Ref<const ConfigurationBatch>& Q) {
    if (static_cast<std::size_t>(Q.cols()) != robot.dof()) {
        throw ScenarioError("configurations have " + std::to_string(Q.cols()) + " columns, the robot has " +
                            std::to_string(robot.dof()) + " joints");
    }
    const Eigen::Index k = static_cast<Eigen::Index>(robot.dof());
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> out(Q.rows(), 2 * (k + 1));
    Eigen::VectorXd row(k);
    for (Eigen::Index n = 0; n < Q.rows(); ++n) {
        row = Q.row(n).transpose();
        forward_into(robot, row.data(), out.row(n).data());
    }
    return out;
}

}  // namespace hgaplan
