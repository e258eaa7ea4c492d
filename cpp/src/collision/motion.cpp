#include "hgaplan/collision/motion.hpp"

#include "hgaplan/kinematics/forward.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

namespace hgaplan {

namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();
constexpr std::size_t block = MotionStart::pair_block;
constexpr std::size_t quad = MotionStart::pair_quad;
/// Up to this many links the second, quadratic safe step is used (its table is k x k).
constexpr std::size_t quadratic_links = 128;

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

// The constraints: link j against obstacles and walls (j < k), then non-adjacent link pairs
// (a, b), b >= a + 2, listed (0,2), (0,3), ..., (1,3), ...; offset[a] is the index of (a, a + 2).
// One table per arm size, made on first use and shared by every scratch (see MotionPairs).
std::shared_ptr<const MotionPairs> pair_table(std::size_t k, bool self_collision) {
    static std::mutex mutex;
    static std::map<std::pair<std::size_t, bool>, std::shared_ptr<const MotionPairs>> tables;
    std::lock_guard<std::mutex> lock(mutex);
    std::shared_ptr<const MotionPairs>& slot = tables[{k, self_collision}];
    if (slot) return slot;
    auto t = std::make_shared<MotionPairs>();
    t->offset.assign(k, 0);
    const std::size_t pairs = self_collision && k >= 2 ? (k - 1) * (k - 2) / 2 : 0;
    // Default-initialised (not zeroed): every entry is written below.
    t->a.reset(new int[pairs]);
    t->b.reset(new int[pairs]);
    t->count = pairs;
    if (self_collision) {
        std::size_t p = 0;
        for (std::size_t a = 0; a < k; ++a) {
            t->offset[a] = p;
            for (std::size_t b = a + 2; b < k; ++b, ++p) {
                t->a[p] = static_cast<int>(a);
                t->b[p] = static_cast<int>(b);
            }
        }
    }
    slot = t;
    return slot;
}

void list_pairs(const Robot& robot, MotionScratch& s) {
    const std::size_t k = robot.dof();
    const std::size_t pairs = robot.self_collision && k >= 2 ? (k - 1) * (k - 2) / 2 : 0;
    if (s.pairs && s.pairs->count == pairs && s.pairs->offset.size() == k) return;
    s.pairs = pair_table(k, robot.self_collision);
}

// The cosine and sine of each link's absolute angle at q (the running sum of the joints), as
// forward_into sums them: a prepared start and a check without one must agree to the bit.
void link_directions(const double* q, std::size_t k, std::vector<double>& c, std::vector<double>& s) {
    c.resize(k);
    s.resize(k);
    double heading = 0.0;
    for (std::size_t l = 0; l < k; ++l) {
        heading += q[l];
        c[l] = std::cos(heading);
        s[l] = std::sin(heading);
    }
}

std::size_t blocks_of_row(std::size_t k, std::size_t a) { return k > a + 2 ? (k - a - 2 + block - 1) / block : 0; }

// A lower bound of the distance between links a and b (segments, or bars of full width w): the
// midpoints' distance minus both half-lengths and the width.
double pair_lower_bound(const Robot& robot, const double* xy, std::size_t a, std::size_t b) {
    const double ax = 0.5 * (xy[2 * a] + xy[2 * a + 2]), ay = 0.5 * (xy[2 * a + 1] + xy[2 * a + 3]);
    const double bx = 0.5 * (xy[2 * b] + xy[2 * b + 2]), by = 0.5 * (xy[2 * b + 1] + xy[2 * b + 3]);
    return std::hypot(ax - bx, ay - by) - 0.5 * (robot.links[a] + robot.links[b]) - robot.width;
}

/// cos and sin of a small angle (|u| <= 0.8) by their Taylor series to u^18 and u^17: the
/// remainders are below 1e-19, under the rounding of the sums.
inline void small_sincos(double u, double& c, double& s) {
    const double u2 = u * u;
    double pc = 1.0 / 6402373705728000.0, ps = 1.0 / 355687428096000.0;  // 1/18!, 1/17!
    constexpr double fc[] = {1.0 / 20922789888000.0, 1.0 / 87178291200.0, 1.0 / 479001600.0, 1.0 / 3628800.0,
                             1.0 / 40320.0,          1.0 / 720.0,         1.0 / 24.0,        1.0 / 2.0};
    constexpr double fs[] = {1.0 / 1307674368000.0, 1.0 / 6227020800.0, 1.0 / 39916800.0, 1.0 / 362880.0,
                             1.0 / 5040.0,          1.0 / 120.0,        1.0 / 6.0,        1.0};
    for (int i = 0; i < 8; ++i) {
        pc = fc[i] - u2 * pc;
        ps = fs[i] - u2 * ps;
    }
    c = 1.0 - u2 * pc;
    s = u * ps;
}

/// The arm along the motion q(t) = q0 + t dq, link by link only as far as asked: the motion
/// check's constraints at one t rarely need the whole arm. Link l's heading is H_l(t) =
/// H_l(0) + t dH_l (dH_l = dq_0 + ... + dq_l), and its direction comes from q0's (cos, sin)
/// H_l(0), computed once, turned by t dH_l, whose cos and sin are a short series while the
/// turn is small: no libm call per link and step. (The positions then differ from
/// forward_into's in the last bits, far below the checker's tolerance, which is what the
/// certificate allows for.) Beside the positions it keeps the joints' velocities,
/// d/dt of joint m = sum_{l < m} i L_l dH_l e^{i H_l}, two multiply-adds a link.
struct ArmAlong {
    const Robot* robot = nullptr;
    const double *c0 = nullptr, *s0 = nullptr, *rate = nullptr;  // per link: cos, sin H_l(0); dH_l
    double* xy = nullptr;
    double* vel = nullptr;
    double t = 0.0;
    std::size_t done = 0;  // links whose far joint is in xy
    double x = 0.0, y = 0.0, vx = 0.0, vy = 0.0;

    void reset(double at) {
        t = at;
        done = 0;
        x = robot->base.x();
        y = robot->base.y();
        vx = vy = 0.0;
        xy[0] = x;
        xy[1] = y;
        vel[0] = vel[1] = 0.0;
    }
    /// Makes joints 0..link+1 (both ends of `link`) available.
    void upto(std::size_t link) {
        for (; done <= link; ++done) {
            const std::size_t l = done;
            double c = c0[l], s = s0[l];
            const double u = t * rate[l];
            if (u != 0.0) {
                double cu, su;
                if (std::fabs(u) <= 0.8) {
                    small_sincos(u, cu, su);
                } else {
                    cu = std::cos(u);
                    su = std::sin(u);
                }
                const double cn = c * cu - s * su;
                s = s * cu + c * su;
                c = cn;
            }
            const double len = robot->links[l];
            x += len * c;
            y += len * s;
            vx -= len * rate[l] * s;
            vy += len * rate[l] * c;
            xy[2 * l + 2] = x;
            xy[2 * l + 3] = y;
            vel[2 * l + 2] = vx;
            vel[2 * l + 3] = vy;
        }
    }
};

}  // namespace

MotionStart prepare_motion_start(const CollisionChecker& checker, const double* q0) {
    const Robot& robot = checker.robot();
    const std::size_t k = robot.dof();
    MotionStart start;
    start.q.assign(q0, q0 + k);
    MotionScratch s;
    list_pairs(robot, s);
    std::vector<double>& xy = start.xy;
    xy.resize(2 * (k + 1));
    forward_into(robot, q0, xy.data());
    link_directions(q0, k, start.heading_cos, start.heading_sin);
    start.distance.resize(k + s.pairs->count);
    for (std::size_t j = 0; j < k; ++j) start.distance[j] = checker.link_clearance(xy.data(), j);
    start.planes.resize(k);
    for (std::size_t j = 0; j < k; ++j) start.planes[j] = checker.link_clearance_directional(xy.data(), j, infinity);
    // Every pair at once, in list_pairs' order: link_pair_distance's values, outlines built once.
    if (s.pairs->count > 0) checker.link_pair_distances(xy.data(), start.distance.data() + k);
    if (robot.self_collision) {
        for (std::size_t a = 0; a < k; ++a) {
            const std::size_t n = k > a + 2 ? k - a - 2 : 0;
            for (std::size_t first = 0; first < n; first += block) {
                const double* d = start.distance.data() + k + s.pairs->offset[a] + first;
                start.pair_block_min.push_back(*std::min_element(d, d + std::min(block, n - first)));
            }
            for (std::size_t first = 0; first < n; first += quad) {
                const double* d = start.distance.data() + k + s.pairs->offset[a] + first;
                start.pair_quad_min.push_back(*std::min_element(d, d + std::min(quad, n - first)));
            }
        }
    }
    return start;
}

MotionResult check_motion(const CollisionChecker& checker, const double* q0, const double* q1,
                          const MotionCheckOptions& options, MotionScratch* scratch, const MotionStart* start) {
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

    list_pairs(robot, s);
    const int* pair_a = s.pairs->a.get();
    const int* pair_b = s.pairs->b.get();
    const std::vector<std::size_t>& offset = s.pairs->offset;
    const std::size_t m = k + s.pairs->count;
    s.q.resize(k);
    s.xy.resize(2 * (k + 1));
    s.dq.resize(k);
    s.bound.resize(k);
    s.vel.resize(2 * (k + 1));
    s.sharp_acc.resize(k + 1);
    s.sharp_margin.resize(k + 1);
    s.rate_up.resize(k);

    const double half_width = 0.5 * robot.width;
    // R(i, j) = l_i + ... + l_j + w/2 = cum[j+1] - cum[i] + w/2: no point of link j is farther
    // from joint i. The bound of link j is B_j = sum_{i <= j} R(i, j) |dq_i|, of pair (a, b)
    // B_ab = sum_{a < i <= b} R(i, b) |dq_i|. With prefix sums A_j = sum_{i <= j} |dq_i| and
    // C_j = sum_{i <= j} cum[i] |dq_i| both are O(1): B_ab = (cum[b+1] + w/2)(A_b - A_a) -
    // (C_b - C_a). The differences cancel, so each bound gets 1e-12 (cum[b+1] + w/2) A_b + C_b)
    // added: more than the rounding of sums of up to 2000 terms (the size limit; n eps is
    // 4.4e-13), so the bound is never below the exact one (a larger bound only shortens steps).
    s.cum.resize(k + 1);
    s.prefix_a.resize(k + 1);
    s.prefix_c.resize(k + 1);
    s.cum[0] = 0.0;
    s.prefix_a[0] = 0.0;  // prefix_a[i + 1] = A_i, so prefix_a[a + 1] = A_a and prefix_a[0] = A_{-1}
    s.prefix_c[0] = 0.0;
    for (std::size_t i = 0; i < k; ++i) {
        s.dq[i] = q1[i] - q0[i];
        s.cum[i + 1] = s.cum[i] + robot.links[i];
        const double ad = std::fabs(s.dq[i]);
        s.prefix_a[i + 1] = s.prefix_a[i] + ad;
        s.prefix_c[i + 1] = s.prefix_c[i] + s.cum[i] * ad;
    }
    // Joints first..b move link b: the bound of link b (first = 0) or of pair (first - 1, b).
    auto reach_sum = [&](std::size_t first, std::size_t b) {
        const double cb = s.cum[b + 1] + half_width;
        const double da = s.prefix_a[b + 1] - s.prefix_a[first];
        const double dc = s.prefix_c[b + 1] - s.prefix_c[first];
        return std::max(0.0, cb * da - dc) + 1e-12 * (cb * s.prefix_a[b + 1] + s.prefix_c[b + 1]);
    };
    for (std::size_t j = 0; j < k; ++j) s.bound[j] = reach_sum(0, j);
    // Constraint c's bound: a link's as stored, a pair's (a, b) reach_sum(a + 1, b), the same
    // number wherever it is computed.
    auto bound_of = [&](std::size_t c) {
        return c < k ? s.bound[c]
                     : reach_sum(static_cast<std::size_t>(pair_a[c - k]) + 1, static_cast<std::size_t>(pair_b[c - k]));
    };
    // The sharper step of a link (issue 11): a point p of link j moves at velocity
    // v_p(t) = sum_{l <= j} i L_l dH_l e^{i H_l(t)} (up to the fraction of link j it lies along),
    // a vector sum whose terms largely cancel on a coordinated motion, and its acceleration is
    // at most A_j = sum_{l <= j} L_l dH_l^2 at every t (plus w/2 dH_j^2 for a bar's edge, whose
    // speed gains w/2 |dH_j|). So over [t, t + h] no point moves more than V h + A_j h^2 / 2,
    // V = max(|v| at the link's two joints) + w/2 |dH_j|. sharp_margin covers the rounding of
    // the velocity sums (1e-12 of the sum of the terms' sizes) and of dH itself.
    {
        double rate = 0.0, acc = 0.0, size = 0.0;
        s.sharp_acc[0] = s.sharp_margin[0] = 0.0;
        for (std::size_t l = 0; l < k; ++l) {
            rate += s.dq[l];
            const double up = std::fabs(rate) + 1e-14 * s.prefix_a[l + 1];  // |dH_l| from above
            s.rate_up[l] = up;
            acc += robot.links[l] * up * up;
            size += robot.links[l] * up;
            s.sharp_acc[l + 1] = acc * (1.0 + 1e-12);
            s.sharp_margin[l + 1] = 1e-12 * size;
        }
    }
    // Link j's bounds (V, A): every point of it moves at most V h + A h^2 / 2 over a step of h.
    auto sharp_bounds = [&](std::size_t j) {
        const double* v = s.vel.data();
        const double up = s.rate_up[j];
        const double v0 = std::hypot(v[2 * j], v[2 * j + 1]), v1 = std::hypot(v[2 * j + 2], v[2 * j + 3]);
        const double V =
            std::max(v0, v1) * (1.0 + 1e-12) + half_width * up * (1.0 + 1e-12) + s.sharp_margin[j + 1];
        const double A = s.sharp_acc[j + 1] + half_width * up * up * (1.0 + 1e-12);
        return std::pair<double, double>(V, A);
    };
    auto sharp_step = [&](std::size_t j, double d) {
        const auto [V, A] = sharp_bounds(j);
        if (A > 0.0) return 2.0 * d / (V + std::sqrt(V * V + 2.0 * A * d));
        return V > 0.0 ? d / V : infinity;
    };

    // The directional step (issue 11) of link j from the nearest piece's half-plane
    // {x : n . x <= support}: a vertex e of the link (its ends, or a bar's corners; every point
    // of the link is a fixed convex combination of them) keeps n . e(t + h) >= n . e(t) +
    // h n . e'(t) - A_j h^2 / 2, so the link stays beyond the half-plane while every vertex's
    // g + w h - A h^2 / 2 > 0 (g its gap, w its speed along n). A link moving away or along the
    // piece (w >= 0) is held back only by its acceleration: a grazing link no longer needs
    // log(final / initial gap) steps. The other pieces and the walls take the sharp step from
    // their own (larger) distance. Margins: 2 tolerances on the gaps (rounding of positions and
    // support), the velocity sums' rounding on w, 1e-9 on A and on the step.
    auto plane_step = [&](std::size_t j, const LinkClearance& lc) {
        const double* xy = s.xy.data();
        const double* v = s.vel.data();
        const double up = s.rate_up[j];
        const double A = (s.sharp_acc[j + 1] + half_width * up * up * (1.0 + 1e-12)) * (1.0 + 1e-9);
        const double margin_w = s.sharp_margin[j + 1] + half_width * up * 1e-12;
        const double nx = lc.normal.x(), ny = lc.normal.y();
        double h = infinity;
        auto vertex = [&](double px, double py, double vx, double vy) {
            const double g = nx * px + ny * py - lc.support - 2.0 * checker.tolerance();
            const double w = nx * vx + ny * vy - margin_w - 1e-12 * (std::fabs(vx) + std::fabs(vy));
            if (!(g > 0.0)) {
                h = 0.0;
                return;
            }
            double he;
            if (A > 0.0) {
                const double root = std::sqrt(w * w + 2.0 * A * g);
                he = w >= 0.0 ? (w + root) / A : 2.0 * g / (root - w);
            } else {
                he = w >= 0.0 ? infinity : g / -w;
            }
            h = std::min(h, he);
        };
        const double ax = xy[2 * j], ay = xy[2 * j + 1], bx = xy[2 * j + 2], by = xy[2 * j + 3];
        const double vax = v[2 * j], vay = v[2 * j + 1], vbx = v[2 * j + 2], vby = v[2 * j + 3];
        if (half_width == 0.0) {
            vertex(ax, ay, vax, vay);
            vertex(bx, by, vbx, vby);
        } else {
            // Corners e +- w/2 perp(u) as link_shape builds them; perp(u) turns at the link's
            // heading rate, so their velocity is e' -+ w/2 dH_j u.
            const double len = std::hypot(bx - ax, by - ay);
            if (!(len > 0.0)) return 0.0;
            const double ux = (bx - ax) / len, uy = (by - ay) / len;
            const double ox = -uy * half_width, oy = ux * half_width;
            const double turn = half_width * s.heading_rate[j];
            for (const double sign : {-1.0, 1.0}) {
                vertex(ax + sign * ox, ay + sign * oy, vax - sign * turn * ux, vay - sign * turn * uy);
                vertex(bx + sign * ox, by + sign * oy, vbx - sign * turn * ux, vby - sign * turn * uy);
            }
        }
        return h * (1.0 - 1e-9);
    };
    // How far link j's points can move over a step of h (the distance that certifies h).
    auto sharp_reach = [&](std::size_t j, double h) {
        const auto [V, A] = sharp_bounds(j);
        return (V * h + 0.5 * A * h * h) * 1.01;
    };

    // The quadratic safe step (arms up to quadratic_links): tail(j, i) = sum_{i <= m <= j}
    // |dq_m| G(m, j), G(m, j) = sum_{m < l <= j} R(l, j) |dq_l| being the rate at which the
    // distance from joint m to link j can grow. Row j is filled the first time it is needed.
    const bool quadratic = k <= quadratic_links;
    if (quadratic) {
        s.tail.resize(k * k);
        s.tail_done.assign(k, 0);
    }
    auto tail_row = [&](std::size_t j) {
        double* row = s.tail.data() + j * k;
        if (!s.tail_done[j]) {
            double g = 0.0, t_sum = 0.0;
            for (std::size_t i = j + 1; i-- > 0;) {
                if (i < j) g += (s.cum[j + 1] - s.cum[i + 1] + half_width) * std::fabs(s.dq[i + 1]);
                t_sum += std::fabs(s.dq[i]) * g;
                row[i] = t_sum;
            }
            s.tail_done[j] = 1;
        }
        return row;
    };
    // q0's link directions: from the prepared start, or computed here as forward_into does.
    ArmAlong fk;
    s.heading_rate.resize(k);
    {
        double rate = 0.0;
        for (std::size_t l = 0; l < k; ++l) s.heading_rate[l] = rate += s.dq[l];
    }
    const bool start_directions = start && start->q.size() == k && start->heading_cos.size() == k &&
                                  start->heading_sin.size() == k && std::equal(q0, q0 + k, start->q.begin());
    if (!start_directions) link_directions(q0, k, s.heading_cos, s.heading_sin);
    fk.robot = &robot;
    fk.c0 = start_directions ? start->heading_cos.data() : s.heading_cos.data();
    fk.s0 = start_directions ? start->heading_sin.data() : s.heading_sin.data();
    fk.rate = s.heading_rate.data();
    fk.xy = s.xy.data();
    fk.vel = s.vel.data();
    // sum_{first <= i <= j} |dq_i| r_ij(t), r_ij the current largest distance from joint i to
    // link j's ends, plus w/2 (positions at the current t, up to link j, in s.xy).
    auto current_rate = [&](std::size_t first, std::size_t j) {
        const double* xy = s.xy.data();
        const double xa = xy[2 * j], ya = xy[2 * j + 1], xb = xy[2 * j + 2], yb = xy[2 * j + 3];
        double b = 0.0;
        for (std::size_t i = first; i <= j; ++i) {
            const double ad = std::fabs(s.dq[i]);
            const double r0 = (xa - xy[2 * i]) * (xa - xy[2 * i]) + (ya - xy[2 * i + 1]) * (ya - xy[2 * i + 1]);
            const double r1 = (xb - xy[2 * i]) * (xb - xy[2 * i]) + (yb - xy[2 * i + 1]) * (yb - xy[2 * i + 1]);
            b += ad * (std::sqrt(std::max(r0, r1)) + half_width);
        }
        return b;
    };
    // The safe step for constraint c at distance d: the larger of d / B and the root h of
    // b h + a h^2 = d; both bound the displacement over h. `positions` says whether s.xy holds
    // the configuration the distance was measured at (the quadratic step needs it).
    // B: the constraint's bound, bound_of(c).
    auto safe_step = [&](std::size_t c, double d, bool positions, double B) {
        if (!(B > 0.0)) return infinity;
        const double linear = d / B;
        if (linear >= 1.0 || !positions) return linear;
        double sharp = 0.0;
        if (c < k) {
            sharp = sharp_step(c, d);
            if (sharp >= 1.0) return sharp;
        }
        if (!quadratic) return std::max(linear, sharp);
        const std::size_t first = c < k ? 0 : static_cast<std::size_t>(pair_a[c - k]) + 1;
        const std::size_t j = c < k ? c : static_cast<std::size_t>(pair_b[c - k]);
        const double b = current_rate(first, j);
        const double a = 0.5 * tail_row(j)[first];
        const double h2 = a > 0.0 ? 2.0 * d / (b + std::sqrt(b * b + 4.0 * a * d)) : (b > 0.0 ? d / b : infinity);
        return std::max({linear, h2, sharp});
    };

    const double tol = checker.tolerance();
    // The distance of constraint c at the current t: exact, or for a link pair a cheap lower
    // bound when that already certifies the rest of the motion.
    auto measure = [&](std::size_t c, double t_now, double B) {
        ++result.queries;
        if (c < k) {
            fk.upto(c);
            return checker.link_clearance(s.xy.data(), c);
        }
        const auto a = static_cast<std::size_t>(pair_a[c - k]);
        const auto b = static_cast<std::size_t>(pair_b[c - k]);
        fk.upto(b);
        const double lower = pair_lower_bound(robot, s.xy.data(), a, b);
        if (lower > tol && lower >= B * (1.0 - t_now)) return lower;
        return checker.link_pair_distance(s.xy.data(), a, b);
    };
    // A link's clearance at t with its nearest piece's half-plane (for directional_step); pieces
    // farther than what certifies the rest of the motion are not measured.
    auto measure_link = [&](std::size_t c, double t_now) {
        ++result.queries;
        fk.upto(c);
        return checker.link_clearance_directional(s.xy.data(), c, std::max(sharp_reach(c, 1.0 - t_now), 4.0 * tol),
                                                  false);
    };
    // The directional step: the nearest piece by plane_step, everything else by the sharp step
    // (the half-plane is found only now, when the other steps fall short).
    auto directional_step = [&](std::size_t c, LinkClearance& lc) {
        if (!lc.has_plane) checker.nearest_half_plane(s.xy.data(), c, lc);
        return lc.has_plane ? std::min(plane_step(c, lc), sharp_step(c, lc.others)) : 0.0;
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
                result.contact.link = pair_a[c - k];
                result.contact.other = pair_b[c - k];
            }
        }
        return result;
    };

    // Step 1, the constraints at t = 0. A constraint whose distance is at least its bound is
    // certified for the whole motion and never looked at again; the others go into a min-heap of
    // (horizon, constraint), so each later step costs O(log m) however many constraints there
    // are (a long arm has k + (k-1)(k-2)/2 of them). With a prepared start, whole blocks of
    // pairs are certified at once: their bounds grow with b, so the block's last bound bounds
    // all of them.
    std::copy(q0, q0 + k, s.q.begin());
    fk.reset(0.0);
    const bool have_start = start && start->distance.size() == m && start->q.size() == k;
    std::size_t n_blocks = 0;
    if (have_start && robot.self_collision)
        for (std::size_t a = 0; a < k; ++a) n_blocks += blocks_of_row(k, a);
    std::size_t n_quads = 0;
    if (have_start && robot.self_collision)
        for (std::size_t a = 0; a < k; ++a) n_quads += k > a + 2 ? (k - a - 2 + quad - 1) / quad : 0;
    const bool have_blocks =
        have_start && start->pair_block_min.size() == n_blocks && start->pair_quad_min.size() == n_quads;
    auto later = [](const std::pair<double, std::size_t>& x, const std::pair<double, std::size_t>& y) {
        return x.first > y.first || (x.first == y.first && x.second > y.second);
    };
    auto& heap = s.heap;
    heap.clear();
    bool out_of_budget = false;
    auto consider = [&](std::size_t c, double d, LinkClearance* plane, double B) {
        if (!(d > tol)) return false;
        double h = safe_step(c, d, false, B);
        if (h < 1.0) {
            fk.upto(c < k ? c : static_cast<std::size_t>(pair_b[c - k]));
            // The O(1) steps first: the quadratic one sums over the chain (a square root a joint).
            if (c < k) h = std::max(h, sharp_step(c, d));
            if (h < 1.0 && plane) h = std::max(h, directional_step(c, *plane));
            if (h < 1.0) h = std::max(h, safe_step(c, d, true, B));
        }
        if (h < 1.0) heap.emplace_back(h, c);
        return true;
    };
    const bool start_planes = have_start && options.directional && start->planes.size() == k;
    for (std::size_t j = 0; j < k; ++j) {
        if (!have_start && result.queries >= options.max_queries) {
            out_of_budget = true;
            break;
        }
        if (!have_start && options.directional) {
            LinkClearance lc = measure_link(j, 0.0);
            if (!consider(j, lc.distance, &lc, s.bound[j])) return fail(0.0, j);
            continue;
        }
        const double d = have_start ? start->distance[j] : measure(j, 0.0, s.bound[j]);
        LinkClearance plane;
        if (start_planes) plane = start->planes[j];
        if (!consider(j, d, start_planes ? &plane : nullptr, s.bound[j])) return fail(0.0, j);
    }
    if (robot.self_collision && !out_of_budget && !have_blocks) {
        // No prepared start: q0's link boxes, and boxes of fixed blocks of 16 links. A block whose
        // box is at least the pair bound away from link a's box (the bound grows with b, so the
        // block's last one bounds all) is certified without measuring its pairs.
        fk.upto(k - 1);
        const std::size_t n_groups = (k + block - 1) / block;
        s.link_box.resize(4 * k);
        s.group_box.assign(4 * n_groups, 0.0);
        const double* p = s.xy.data();
        for (std::size_t l = 0; l < k; ++l) {
            double* bx = s.link_box.data() + 4 * l;
            bx[0] = std::min(p[2 * l], p[2 * l + 2]) - half_width;
            bx[1] = std::min(p[2 * l + 1], p[2 * l + 3]) - half_width;
            bx[2] = std::max(p[2 * l], p[2 * l + 2]) + half_width;
            bx[3] = std::max(p[2 * l + 1], p[2 * l + 3]) + half_width;
            double* gb = s.group_box.data() + 4 * (l / block);
            if (l % block == 0) {
                std::copy(bx, bx + 4, gb);
            } else {
                gb[0] = std::min(gb[0], bx[0]);
                gb[1] = std::min(gb[1], bx[1]);
                gb[2] = std::max(gb[2], bx[2]);
                gb[3] = std::max(gb[3], bx[3]);
            }
        }
        auto box_gap = [](const double* u, const double* v) {
            const double dx = std::max({0.0, v[0] - u[2], u[0] - v[2]});
            const double dy = std::max({0.0, v[1] - u[3], u[1] - v[3]});
            return std::hypot(dx, dy);
        };
        for (std::size_t a = 0; a + 2 < k && !out_of_budget; ++a) {
            const std::size_t row = k + offset[a];
            const double* ba = s.link_box.data() + 4 * a;
            for (std::size_t b = a + 2; b < k;) {
                if (b % block == 0) {
                    const std::size_t last = std::min(k, b + block) - 1;
                    const double gap = box_gap(ba, s.group_box.data() + 4 * (b / block));
                    if (gap > tol && gap >= reach_sum(a + 1, last)) {
                        b = last + 1;
                        continue;
                    }
                }
                const std::size_t c = row + (b - a - 2);
                if (!have_start && result.queries >= options.max_queries) {
                    out_of_budget = true;
                    break;
                }
                const double bc = reach_sum(a + 1, b);
                const double d = have_start ? start->distance[c] : measure(c, 0.0, bc);
                if (!consider(c, d, nullptr, bc)) return fail(0.0, c);
                ++b;
            }
        }
    }
    if (robot.self_collision && !out_of_budget && have_blocks) {
        std::size_t block_index = 0, quad_base = 0;
        for (std::size_t a = 0; a + 2 < k && !out_of_budget; ++a) {
            const std::size_t row = k + offset[a];
            for (std::size_t first = a + 2; first < k && !out_of_budget; first += block, ++block_index) {
                const std::size_t last = std::min(k, first + block) - 1;
                if (have_blocks && start->pair_block_min[block_index] >= reach_sum(a + 1, last) &&
                    start->pair_block_min[block_index] > tol) {
                    continue;  // the whole block is certified for t in [0, 1]
                }
                for (std::size_t qfirst = first; qfirst <= last && !out_of_budget; qfirst += quad) {
                    const std::size_t qlast = std::min(last, qfirst + quad - 1);
                    if (have_blocks) {
                        const double qmin = start->pair_quad_min[quad_base + (qfirst - a - 2) / quad];
                        if (qmin >= reach_sum(a + 1, qlast) && qmin > tol) continue;  // likewise, 4 pairs
                    }
                    for (std::size_t b = qfirst; b <= qlast; ++b) {
                        const std::size_t c = row + (b - a - 2);
                        const double bc = reach_sum(a + 1, b);
                        double d;
                        if (have_start) {
                            d = start->distance[c];
                            if (d >= bc && d > tol) continue;  // certified for the whole motion
                        } else {
                            if (result.queries >= options.max_queries) {
                                out_of_budget = true;
                                break;
                            }
                            d = measure(c, 0.0, bc);
                        }
                        if (!consider(c, d, nullptr, bc)) return fail(0.0, c);
                    }
                }
            }
            quad_base += k > a + 2 ? (k - a - 2 + quad - 1) / quad : 0;
        }
    }
    if (out_of_budget) {
        result.status = MotionStatus::budget;
        result.t = 0.0;
        return result;
    }
    if (heap.empty()) return result;  // every constraint is certified for the whole motion

    // Step 2, fast rejection: a collision found at a sample is a real one, and most motions that
    // collide do so at one of a few samples. The samples follow the van der Corput sequence (1/2,
    // 1/4, 3/4, 1/8, ...) and end at t = 1: 2 for a motion whose tip moves at most one shortest
    // link, more for longer sweeps, at most 16. Only the constraints step 1 left are tested at a
    // sample, and only those whose first horizon is before it (the others are certified there):
    // a link against the obstacles and walls, a pair against each other, with the configuration
    // check's own tests.
    const double sweep = k ? s.bound[k - 1] : 0.0;  // the tip's bound is the largest
    const std::size_t max_probes = options.max_probes;
    std::size_t probes = std::min<std::size_t>(2, max_probes);
    while (probes < max_probes && static_cast<double>(probes) * 0.5 * robot.shortest_link() < sweep)
        probes = std::min(2 * probes, max_probes);
    std::size_t reach = 0;  // the farthest link any left constraint needs
    for (const auto& e : heap)
        reach = std::max(reach, e.second < k ? e.second : static_cast<std::size_t>(pair_b[e.second - k]));
    for (std::size_t n = 1; n <= probes; ++n) {
        const double tp = n < probes ? van_der_corput(n) : 1.0;
        for (std::size_t i = 0; i < k; ++i) s.q[i] = q0[i] + tp * s.dq[i];
        fk.reset(tp);
        fk.upto(reach);
        ++result.queries;
        for (const auto& e : heap) {
            if (e.first >= tp) continue;
            const std::size_t c = e.second;
            const bool hit = c < k ? checker.link_collides(s.xy.data(), c)
                                   : checker.links_cross(s.xy.data(), static_cast<std::size_t>(pair_a[c - k]),
                                                         static_cast<std::size_t>(pair_b[c - k]));
            if (hit) return fail(tp, c);  // fail() names the constraint if check() sees only a graze
        }
    }

    // Step 3, conservative advancement of the remaining constraints.
    std::make_heap(heap.begin(), heap.end(), later);
    while (!heap.empty()) {
        const double t = heap.front().first;
        for (std::size_t i = 0; i < k; ++i) s.q[i] = q0[i] + t * s.dq[i];
        fk.reset(t);
        while (!heap.empty() && heap.front().first <= t) {
            std::pop_heap(heap.begin(), heap.end(), later);
            const std::size_t c = heap.back().second;
            heap.pop_back();
            if (result.queries >= options.max_queries) {
                result.status = MotionStatus::budget;
                result.t = t;
                return result;
            }
            double step;
            if (c < k && options.directional) {
                // Links against obstacles: the nearest piece as a half-plane (plane_step).
                LinkClearance lc = measure_link(c, t);
                if (!(lc.distance > tol)) return fail(t, c);
                // The O(1) steps first, the quadratic one (a sum over the chain) only if short.
                step = std::max(safe_step(c, lc.distance, false, s.bound[c]), sharp_step(c, lc.distance));
                if (step < 1.0 - t) step = std::max(step, directional_step(c, lc));
                if (step < 1.0 - t) step = std::max(step, safe_step(c, lc.distance, true, s.bound[c]));
            } else {
                const double bc = bound_of(c);
                const double d = measure(c, t, bc);
                if (!(d > tol)) return fail(t, c);
                step = safe_step(c, d, true, bc);
            }
            // d > tol > 0 and the bound > 0: the horizon moves on (if rounding stalls it at t,
            // the constraint is measured again and the budget ends it).
            const double h = t + step;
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

bool motion_free(const CollisionChecker& checker, const double* q0, const double* q1, MotionScratch* scratch) {
    return check_motion(checker, q0, q1, MotionCheckOptions{}, scratch, nullptr).free();
}

}  // namespace hgaplan
