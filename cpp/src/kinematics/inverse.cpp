#include "hgaplan/kinematics/inverse.hpp"

#include "hgaplan/kinematics/forward.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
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

namespace hgaplan {

namespace {

// The step of the l1 projection: min sum |dq_i| subject to sum_i J_i dq_i = e over the moving
// joints, J_i = perp(tip - joint i). Its optimum is a basic solution with at most two joints, so
// every pair (i, j) is solved as the 2 x 2 system [J_i J_j] (a, b) = e and the cheapest kept
// (a single joint is the limit of its pairs). Pairs whose columns are nearly parallel are left
// out: they need huge turns for a small move. O(m^2) for m moving joints; on long arms every
// ceil(m / 32)-th joint is paired with every ceil(m / 128)-th, at most 4096 pairs a step.
void l1_step(const Robot& robot, const double* xy, std::size_t first, double ex, double ey, double* step) {
    const std::size_t k = robot.dof();
    const double px = xy[2 * k], py = xy[2 * k + 1];
    const double reach = robot.reach();
    std::fill(step + first, step + k, 0.0);
    const std::size_t m = k - first;
    const std::size_t stride_i = (m + 31) / 32, stride_j = (m + 127) / 128;
    double best = std::numeric_limits<double>::infinity();
    std::size_t bi = k, bj = k;
    double ba = 0.0, bb = 0.0;
    for (std::size_t i = first; i < k; i += stride_i) {
        const double ix = -(py - xy[2 * i + 1]), iy = px - xy[2 * i];
        for (std::size_t j = first; j < k; j += stride_j) {
            if (j == i) continue;
            const double jx = -(py - xy[2 * j + 1]), jy = px - xy[2 * j];
            const double det = ix * jy - iy * jx;
            if (!(std::fabs(det) > 1e-6 * reach * reach)) continue;
            const double a = (ex * jy - ey * jx) / det;
            const double b = (ix * ey - iy * ex) / det;
            const double cost = std::fabs(a) + std::fabs(b);
            if (cost < best) {
                best = cost;
                bi = i;
                bj = j;
                ba = a;
                bb = b;
            }
        }
    }
    if (bi < k) {
        step[bi] = ba;
        step[bj] = bb;
    }
}

void l2_step(const Robot& robot, const double* xy, std::size_t first, double lambda, double ex, double ey,
             double* step) {
    const std::size_t k = robot.dof();
    const double px = xy[2 * k], py = xy[2 * k + 1];
    double a = lambda * lambda, b = 0.0, d = lambda * lambda;
    for (std::size_t j = first; j < k; ++j) {
        const double jx = -(py - xy[2 * j + 1]), jy = px - xy[2 * j];
        a += jx * jx;
        b += jx * jy;
        d += jy * jy;
    }
    const double det = a * d - b * b;
    std::fill(step, step + k, 0.0);
    if (!(det > 0.0)) return;
    const double ux = (d * ex - b * ey) / det, uy = (a * ey - b * ex) / det;
    for (std::size_t j = first; j < k; ++j) step[j] = -(py - xy[2 * j + 1]) * ux + (px - xy[2 * j]) * uy;
}

}  // namespace

double project_to_target(const Robot& robot, double* q, const Vec2& target, const ProjectionOptions& options,
                         double* xy) {
    const std::size_t k = robot.dof();
    const std::size_t first = std::min(options.first_joint, k);
    forward_into(robot, q, xy);
    double ex = target.x() - xy[2 * k], ey = target.y() - xy[2 * k + 1];
    double distance = std::hypot(ex, ey);
    if (first >= k) return distance;
    std::vector<double> step(k, 0.0), before(q, q + k);
    const double lambda = options.damping * robot.reach();
    for (std::size_t it = 0; it < options.iterations && distance > options.tolerance; ++it) {
        if (options.norm == ProjectionNorm::l1)
            l1_step(robot, xy, first, ex, ey, step.data());
        else
            l2_step(robot, xy, first, lambda, ex, ey, step.data());
        double largest = 0.0;
        for (std::size_t j = first; j < k; ++j) largest = std::max(largest, std::fabs(step[j]));
        if (!(largest > 0.0)) break;
        double scale = largest > options.max_joint_step ? options.max_joint_step / largest : 1.0;
        std::copy(q, q + k, before.begin());
        bool better = false;
        for (int halving = 0; halving < 3 && !better; ++halving, scale *= 0.5) {
            for (std::size_t j = first; j < k; ++j)
                q[j] = std::clamp(before[j] + scale * step[j], robot.limits[j].lo, robot.limits[j].hi);
            forward_into(robot, q, xy);
            const double nx = target.x() - xy[2 * k], ny = target.y() - xy[2 * k + 1];
            const double next = std::hypot(nx, ny);
            if (next < distance) {
                better = true;
                ex = nx;
                ey = ny;
                distance = next;
            }
        }
        if (!better) {
            std::copy(before.begin(), before.end(), q);
            forward_into(robot, q, xy);
            break;
        }
    }
    return distance;
}

namespace {

constexpr double two_pi = 6.283185307179586476925;

// The turn d (d, d - 2 pi or d + 2 pi) that keeps q + d within [lo, hi] and is smallest, or NaN.
double smallest_turn(double q, double d, const JointLimit& limit) {
    double best = std::numeric_limits<double>::quiet_NaN();
    for (double c : {d, d - two_pi, d + two_pi}) {
        if (q + c < limit.lo || q + c > limit.hi) continue;
        if (std::isnan(best) || std::fabs(c) < std::fabs(best)) best = c;
    }
    return best;
}

double wrapped(double a) { return std::remainder(a, two_pi); }

}  // namespace

std::vector<std::vector<double>> two_joint_postures(const Robot& robot, const std::vector<double>& q,
                                                    const Vec2& target, std::size_t most) {
    const std::size_t k = robot.dof();
    std::vector<double> xy(2 * (k + 1));
    forward_into(robot, q.data(), xy.data());
    const Vec2 tip(xy[2 * k], xy[2 * k + 1]);
    std::vector<std::size_t> joints;
    const std::size_t spread = 96;
    for (std::size_t n = 0; n < std::min(k, spread); ++n)
        joints.push_back(k <= spread ? n : n * (k - 1) / (spread - 1));
    struct Found {
        double cost;
        std::size_t i, j;
        double di, dj;
    };
    std::vector<Found> found;
    for (std::size_t a = 0; a < joints.size(); ++a) {
        const std::size_t i = joints[a];
        const Vec2 pi_(xy[2 * i], xy[2 * i + 1]);
        const double d = (target - pi_).norm();
        for (std::size_t b = a + 1; b < joints.size(); ++b) {
            const std::size_t j = joints[b];
            const Vec2 pj(xy[2 * j], xy[2 * j + 1]);
            const Vec2 u = pj - pi_, w = tip - pj;
            const double la = u.norm(), lb = w.norm();
            if (!(la > 0.0) || !(lb > 0.0)) continue;
            // |u + R(beta) w| = d: the angle phi between u and the turned w has
            // cos(phi) = (d^2 - la^2 - lb^2) / (2 la lb), and beta = +-phi - phi0.
            const double c = (d * d - la * la - lb * lb) / (2.0 * la * lb);
            if (c < -1.0 - 1e-12 || c > 1.0 + 1e-12) continue;
            const double phi = std::acos(std::clamp(c, -1.0, 1.0));
            const double phi0 = std::atan2(u.x() * w.y() - u.y() * w.x(), u.dot(w));
            for (double branch : {phi, -phi}) {
                const double beta = wrapped(branch - phi0);
                const double cb = std::cos(beta), sb = std::sin(beta);
                const Vec2 v = u + Vec2(cb * w.x() - sb * w.y(), sb * w.x() + cb * w.y());
                const Vec2 g = target - pi_;
                const double alpha = wrapped(std::atan2(v.x() * g.y() - v.y() * g.x(), v.dot(g)));
                const double di = smallest_turn(q[i], alpha, robot.limits[i]);
                const double dj = smallest_turn(q[j], beta, robot.limits[j]);
                if (std::isnan(di) || std::isnan(dj)) continue;
                found.push_back({std::fabs(di) + std::fabs(dj), i, j, di, dj});
                if (phi == 0.0) break;  // one branch
            }
        }
    }
    std::sort(found.begin(), found.end(), [](const Found& x, const Found& y) {
        if (x.cost != y.cost) return x.cost < y.cost;
        return x.i != y.i ? x.i < y.i : x.j < y.j;
    });
    std::vector<std::vector<double>> out;
    for (const Found& f : found) {
        if (out.size() >= most) break;
        std::vector<double> p = q;
        p[f.i] += f.di;
        p[f.j] += f.dj;
        out.push_back(std::move(p));
    }
    return out;
}

}  // namespace hgaplan
