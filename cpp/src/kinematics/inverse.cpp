#include "hgaplan/kinematics/inverse.hpp"

#include "hgaplan/kinematics/forward.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace hgaplan {

double approach_target(const Robot& robot, double* q, const Vec2& target, const ApproachOptions& options,
                       double* xy) {
    const std::size_t k = robot.dof();
    const double lambda = options.damping * robot.reach();
    forward_into(robot, q, xy);
    double ex = target.x() - xy[2 * k];
    double ey = target.y() - xy[2 * k + 1];
    double distance = std::hypot(ex, ey);
    std::vector<double> step(k), before(q, q + k);
    for (std::size_t it = 0; it < options.iterations && distance > options.tolerance; ++it) {
        // Column j of the 2 x k Jacobian: joint j turns everything beyond it about its own
        // position (row j of xy), so d(end effector)/dq_j = perp(end effector - joint j).
        const double px = xy[2 * k], py = xy[2 * k + 1];
        double a = lambda * lambda, b = 0.0, d = lambda * lambda;  // J J^T + lambda^2 I = [a b; b d]
        for (std::size_t j = 0; j < k; ++j) {
            const double jx = -(py - xy[2 * j + 1]);
            const double jy = px - xy[2 * j];
            a += jx * jx;
            b += jx * jy;
            d += jy * jy;
        }
        const double det = a * d - b * b;
        if (!(det > 0.0)) break;
        const double ux = (d * ex - b * ey) / det;
        const double uy = (a * ey - b * ex) / det;
        double largest = 0.0;
        for (std::size_t j = 0; j < k; ++j) {
            step[j] = -(py - xy[2 * j + 1]) * ux + (px - xy[2 * j]) * uy;
            largest = std::max(largest, std::fabs(step[j]));
        }
        const double scale = largest > options.max_joint_step ? options.max_joint_step / largest : 1.0;
        std::copy(q, q + k, before.begin());
        for (std::size_t j = 0; j < k; ++j)
            q[j] = std::clamp(q[j] + scale * step[j], robot.limits[j].lo, robot.limits[j].hi);
        forward_into(robot, q, xy);
        const double nx = target.x() - xy[2 * k];
        const double ny = target.y() - xy[2 * k + 1];
        const double next = std::hypot(nx, ny);
        if (!(next < distance)) {
            std::copy(before.begin(), before.end(), q);
            forward_into(robot, q, xy);
            break;
        }
        ex = nx;
        ey = ny;
        distance = next;
    }
    return distance;
}

}  // namespace hgaplan
