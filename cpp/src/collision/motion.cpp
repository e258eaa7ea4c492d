#include "hgaplan/collision/motion.hpp"

#include "hgaplan/kinematics/forward.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hgaplan {

namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();

Contact limits_contact(const Robot& robot, const double* q) {
    Contact c;
    for (std::size_t i = 0; i < robot.dof(); ++i) {
        if (!(q[i] >= robot.limits[i].lo && q[i] <= robot.limits[i].hi)) {
            c.kind = Contact::Kind::limits;
            c.link = static_cast<int>(i);
            return c;
        }
    }
    return c;
}

}  // namespace

MotionResult check_motion(const CollisionChecker& checker, const double* q0, const double* q1,
                          const MotionCheckOptions& options, MotionScratch* scratch) {
    const Robot& robot = checker.robot();
    const std::size_t k = robot.dof();
    MotionScratch local;
    MotionScratch& s = scratch ? *scratch : local;
    MotionResult result;

    for (const double* end : {q0, q1}) {
        if (!robot.within_limits(end)) {
            result.status = MotionStatus::contact;
            result.t = end == q0 ? 0.0 : 1.0;
            result.contact = limits_contact(robot, end);
            return result;
        }
    }

    // Constraints: link j against obstacles and walls (j < k), then non-adjacent link pairs.
    s.pair_a.clear();
    s.pair_b.clear();
    if (robot.self_collision) {
        for (std::size_t a = 0; a < k; ++a) {
            for (std::size_t b = a + 2; b < k; ++b) {
                s.pair_a.push_back(static_cast<int>(a));
                s.pair_b.push_back(static_cast<int>(b));
            }
        }
    }
    const std::size_t m = k + s.pair_a.size();
    s.q.resize(k);
    s.xy.resize(2 * (k + 1));
    s.dq.resize(k);
    s.bound.resize(m);
    s.horizon.resize(m);

    for (std::size_t i = 0; i < k; ++i) s.dq[i] = q1[i] - q0[i];
    const double half_width = 0.5 * robot.width;
    // R(i, j) = l_i + ... + l_j + w/2: no point of link j is farther from joint i.
    auto reach_bound = [&](std::size_t i, std::size_t j) {
        double r = half_width;
        for (std::size_t mm = i; mm <= j; ++mm) r += robot.links[mm];
        return r;
    };
    for (std::size_t j = 0; j < k; ++j) {
        double b = 0.0;
        for (std::size_t i = 0; i <= j; ++i) b += reach_bound(i, j) * std::fabs(s.dq[i]);
        s.bound[j] = b;
    }
    for (std::size_t p = 0; p < s.pair_a.size(); ++p) {
        const auto a = static_cast<std::size_t>(s.pair_a[p]);
        const auto b = static_cast<std::size_t>(s.pair_b[p]);
        double bb = 0.0;
        for (std::size_t i = a + 1; i <= b; ++i) bb += reach_bound(i, b) * std::fabs(s.dq[i]);
        s.bound[k + p] = bb;
    }

    const double tol = checker.tolerance();
    auto measure = [&](std::size_t c) {
        ++result.queries;
        if (c < k) return checker.link_clearance(s.xy.data(), c);
        return checker.link_pair_distance(s.xy.data(), static_cast<std::size_t>(s.pair_a[c - k]),
                                          static_cast<std::size_t>(s.pair_b[c - k]));
    };
    auto fail = [&](double t, std::size_t c) {
        result.status = MotionStatus::contact;
        result.t = t;
        result.contact = checker.check(s.q.data());
        if (!result.contact.collides()) {
            // Within the tolerance but not overlapping: name the constraint.
            if (c < k) {
                result.contact.kind = Contact::Kind::obstacle;
                result.contact.link = static_cast<int>(c);
            } else {
                result.contact.kind = Contact::Kind::self;
                result.contact.link = s.pair_a[c - k];
                result.contact.other = s.pair_b[c - k];
            }
        }
        return result;
    };

    double t = 0.0;
    std::copy(q0, q0 + k, s.q.begin());
    forward_into(robot, s.q.data(), s.xy.data());
    for (std::size_t c = 0; c < m; ++c) {
        const double d = measure(c);
        if (!(d > tol)) return fail(0.0, c);
        s.horizon[c] = s.bound[c] > 0.0 ? d / s.bound[c] : infinity;
    }

    for (;;) {
        t = *std::min_element(s.horizon.begin(), s.horizon.end());
        if (t >= 1.0) break;
        for (std::size_t i = 0; i < k; ++i) s.q[i] = q0[i] + t * s.dq[i];
        forward_into(robot, s.q.data(), s.xy.data());
        for (std::size_t c = 0; c < m; ++c) {
            if (s.horizon[c] > t) continue;
            if (result.queries >= options.max_queries) {
                result.status = MotionStatus::budget;
                result.t = t;
                return result;
            }
            const double d = measure(c);
            if (!(d > tol)) return fail(t, c);
            // Strictly increasing: d > tol > 0 and bound > 0 (a zero bound never expires).
            s.horizon[c] = t + d / s.bound[c];
        }
    }
    result.status = MotionStatus::free;
    result.t = 1.0;
    return result;
}

bool motion_free(const CollisionChecker& checker, const double* q0, const double* q1, MotionScratch* scratch) {
    return check_motion(checker, q0, q1, MotionCheckOptions{}, scratch).free();
}

}  // namespace hgaplan
