#include "hgaplan/collision/reference.hpp"

#include "hgaplan/kinematics/forward.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

// The motion check as it was before issue 11 (see reference.hpp), unchanged but for its name.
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

namespace {

// The reference's buffers: a MotionScratch's, and its own list of every pair and its bounds
// (the fast check shares one pair table between scratches and keeps only the links' bounds).
struct ReferenceScratch : MotionScratch {
    std::vector<int> pair_a, pair_b;
    std::vector<std::size_t> offset;
};

// The constraints: link j against obstacles and walls (j < k), then non-adjacent link pairs.
void list_pairs(const Robot& robot, ReferenceScratch& s) {
    const std::size_t k = robot.dof();
    s.pair_a.clear();
    s.pair_b.clear();
    if (!robot.self_collision) return;
    for (std::size_t a = 0; a < k; ++a) {
        for (std::size_t b = a + 2; b < k; ++b) {
            s.pair_a.push_back(static_cast<int>(a));
            s.pair_b.push_back(static_cast<int>(b));
        }
    }
}

// A lower bound of the distance between links a and b (segments, or bars of full width w): the
// midpoints' distance minus both half-lengths and the width.
double pair_lower_bound(const Robot& robot, const double* xy, std::size_t a, std::size_t b) {
    const double ax = 0.5 * (xy[2 * a] + xy[2 * a + 2]), ay = 0.5 * (xy[2 * a + 1] + xy[2 * a + 3]);
    const double bx = 0.5 * (xy[2 * b] + xy[2 * b + 2]), by = 0.5 * (xy[2 * b + 1] + xy[2 * b + 3]);
    return std::hypot(ax - bx, ay - by) - 0.5 * (robot.links[a] + robot.links[b]) - robot.width;
}

}  // namespace

MotionResult check_motion_reference(const CollisionChecker& checker, const double* q0, const double* q1,
                          const MotionCheckOptions& options, MotionScratch* scratch, const MotionStart* start) {
    const Robot& robot = checker.robot();
    const std::size_t k = robot.dof();
    (void)scratch;  // the reference's buffers are its own (see ReferenceScratch)
    ReferenceScratch s;
    MotionResult result;

    for (const double* end : {q0, q1}) {
        if (!robot.within_limits(end)) {
            result.status = MotionStatus::contact;
            result.t = end == q0 ? 0.0 : 1.0;
            result.contact = limits_contact(robot, end);
            return result;
        }
    }

    list_pairs(robot, s);
    const std::size_t m = k + s.pair_a.size();
    s.q.resize(k);
    s.xy.resize(2 * (k + 1));
    s.dq.resize(k);
    s.bound.resize(m);

    for (std::size_t i = 0; i < k; ++i) s.dq[i] = q1[i] - q0[i];
    const double half_width = 0.5 * robot.width;
    // R(i, j) = l_i + ... + l_j + w/2: no point of link j is farther from joint i.
    // R(i, j) = l_i + ... + l_j + w/2: no point of link j is farther from joint i.
    s.cum.assign(k + 1, 0.0);
    for (std::size_t i = 0; i < k; ++i) s.cum[i + 1] = s.cum[i] + robot.links[i];
    auto reach_bound = [&](std::size_t i, std::size_t j) { return s.cum[j + 1] - s.cum[i] + half_width; };
    // Up to 64 links the bounds are summed term by term, O(k^3), and the second, quadratic safe
    // step below is used; beyond, the bounds come from suffix sums S_j(i) =
    // sum_{i <= l <= j} R(l, j) |dq_l|, O(k^2) (link j: S_j(0), pair (a, j): S_j(a + 1)), and
    // the step is d / B alone.
    const bool small = k <= 64;
    if (small) {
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
        // tail(m, j) = sum_{m <= i <= j} |dq_i| G(i, j), G(i, j) = sum_{i < l <= j} R(l, j) |dq_l|
        // being the rate at which the distance from joint i to link j can grow (k x k, row j).
        s.tail.assign(k * k, 0.0);
        for (std::size_t j = 0; j < k; ++j) {
            double g = 0.0, t_sum = 0.0;
            for (std::size_t i = j + 1; i-- > 0;) {
                if (i < j) g += reach_bound(i + 1, j) * std::fabs(s.dq[i + 1]);
                t_sum += std::fabs(s.dq[i]) * g;
                s.tail[j * k + i] = t_sum;
            }
        }
    } else {
        s.suffix.assign(k + 1, 0.0);
        // offset[a]: index of pair (a, a + 2) among the pairs, listed (0,2), (0,3), ..., (1,3), ...
        s.offset.assign(k, 0);
        for (std::size_t a = 1; a < k; ++a) s.offset[a] = s.offset[a - 1] + (k > a + 1 ? k - a - 1 : 0);
        for (std::size_t j = 0; j < k; ++j) {
            double acc = 0.0;
            for (std::size_t i = j + 1; i-- > 0;) {
                acc += reach_bound(i, j) * std::fabs(s.dq[i]);
                s.suffix[i] = acc;
            }
            s.bound[j] = s.suffix[0];
            if (robot.self_collision) {
                for (std::size_t a = 0; a + 2 <= j; ++a) s.bound[k + s.offset[a] + (j - a - 2)] = s.suffix[a + 1];
            }
        }
    }
    // sum_{first <= i <= j} |dq_i| r_ij(t), r_ij the current largest distance from joint i to
    // link j's ends, plus w/2.
    auto current_rate = [&](std::size_t first, std::size_t j) {
        const double* xy = s.xy.data();
        double b = 0.0;
        for (std::size_t i = first; i <= j; ++i) {
            const double ad = std::fabs(s.dq[i]);
            if (ad == 0.0) continue;
            const double r0 = std::hypot(xy[2 * j] - xy[2 * i], xy[2 * j + 1] - xy[2 * i + 1]);
            const double r1 = std::hypot(xy[2 * j + 2] - xy[2 * i], xy[2 * j + 3] - xy[2 * i + 1]);
            b += ad * (std::max(r0, r1) + half_width);
        }
        return b;
    };
    // The safe step for constraint c at distance d (positions at the current t in s.xy): the
    // larger of d / B and the root h of b h + a h^2 = d; both bound the displacement over h.
    auto safe_step = [&](std::size_t c, double d) {
        const double B = s.bound[c];
        if (!(B > 0.0)) return infinity;
        if (!small) return d / B;
        const std::size_t first = c < k ? 0 : static_cast<std::size_t>(s.pair_a[c - k]) + 1;
        const std::size_t j = c < k ? c : static_cast<std::size_t>(s.pair_b[c - k]);
        const double b = current_rate(first, j);
        const double a = 0.5 * s.tail[j * k + first];
        const double h2 = a > 0.0 ? 2.0 * d / (b + std::sqrt(b * b + 4.0 * a * d)) : (b > 0.0 ? d / b : infinity);
        return std::max(d / B, h2);
    };

    // Fast rejection: a collision found at a sample is a real one, and most motions that collide
    // do so at one of a few samples. The samples follow the van der Corput sequence (1/2, 1/4,
    // 3/4, 1/8, ...) and end at t = 1: 2 for a motion whose tip moves at most one shortest
    // link, more for longer sweeps, at most 16. Only a motion whose samples are all free pays for
    // the certificate below.
    const double sweep = k ? s.bound[k - 1] : 0.0;  // the tip's bound is the largest
    constexpr std::size_t max_probes = 16;
    std::size_t probes = 2;
    while (probes < max_probes && static_cast<double>(probes) * 0.5 * robot.shortest_link() < sweep) probes *= 2;
    for (std::size_t n = 1; n <= probes; ++n) {
        double tp = 1.0;
        if (n < probes) {
            tp = 0.0;
            double f = 0.5;
            for (std::size_t b = n; b; b >>= 1, f *= 0.5)
                if (b & 1) tp += f;
        }
        for (std::size_t i = 0; i < k; ++i) s.q[i] = q0[i] + tp * s.dq[i];
        forward_into(robot, s.q.data(), s.xy.data());
        ++result.queries;
        if (collides_positions_reference(checker, s.xy.data())) {
            result.status = MotionStatus::contact;
            result.t = tp;
            result.contact = checker.check(s.q.data());
            return result;
        }
    }

    const double tol = checker.tolerance();
    // The distance of constraint c at the current t: exact, or for a link pair a cheap lower
    // bound when that already certifies the rest of the motion.
    auto measure = [&](std::size_t c, double t_now) {
        ++result.queries;
        if (c < k) return link_clearance_reference(checker, s.xy.data(), c);
        const auto a = static_cast<std::size_t>(s.pair_a[c - k]);
        const auto b = static_cast<std::size_t>(s.pair_b[c - k]);
        const double lower = pair_lower_bound(robot, s.xy.data(), a, b);
        if (lower > tol && lower >= s.bound[c] * (1.0 - t_now)) return lower;
        return link_pair_distance_reference(checker, s.xy.data(), a, b);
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

    std::copy(q0, q0 + k, s.q.begin());
    forward_into(robot, s.q.data(), s.xy.data());
    const bool have_start = start && start->distance.size() == m && start->q.size() == k;
    // A min-heap of (horizon, constraint): only constraints whose horizon is before t = 1 are
    // kept, and each step costs O(log m) however many constraints there are (a long arm has
    // k + (k-1)(k-2)/2 of them).
    auto later = [](const std::pair<double, std::size_t>& x, const std::pair<double, std::size_t>& y) {
        return x.first > y.first || (x.first == y.first && x.second > y.second);
    };
    auto& heap = s.heap;
    heap.clear();
    for (std::size_t c = 0; c < m; ++c) {
        if (!have_start && result.queries >= options.max_queries) {
            result.status = MotionStatus::budget;
            result.t = 0.0;
            return result;
        }
        const double d = have_start ? start->distance[c] : measure(c, 0.0);
        if (!(d > tol)) return fail(0.0, c);
        const double h = safe_step(c, d);
        if (h < 1.0) heap.emplace_back(h, c);
    }
    std::make_heap(heap.begin(), heap.end(), later);

    while (!heap.empty()) {
        const double t = heap.front().first;
        for (std::size_t i = 0; i < k; ++i) s.q[i] = q0[i] + t * s.dq[i];
        forward_into(robot, s.q.data(), s.xy.data());
        while (!heap.empty() && heap.front().first <= t) {
            std::pop_heap(heap.begin(), heap.end(), later);
            const std::size_t c = heap.back().second;
            heap.pop_back();
            if (result.queries >= options.max_queries) {
                result.status = MotionStatus::budget;
                result.t = t;
                return result;
            }
            const double d = measure(c, t);
            if (!(d > tol)) return fail(t, c);
            // d > tol > 0 and the bound > 0: the horizon moves on (if rounding stalls it at t,
            // the constraint is measured again and the budget ends it).
            const double h = t + safe_step(c, d);
            if (h < 1.0) {
                heap.emplace_back(h, c);
                std::push_heap(heap.begin(), heap.end(), later);
            }
        }
    }
    result.status = MotionStatus::free;
    result.t = 1.0;
    return result;
}

}  // namespace hgaplan
