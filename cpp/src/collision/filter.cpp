#include "filter.hpp"

#include "fast_trig.hpp"

#include <algorithm>
#include <limits>


namespace hgaplan::detail {
namespace {

constexpr double unit_roundoff = 0x1p-53;
/// Bound on the relative rounding of a two-term dot product (gamma_2 with room to spare; it also
/// covers a contracted multiply-add).
constexpr double dot_rounding = 2.5 * unit_roundoff;
constexpr std::size_t chunk = PositionFilter::chunk;

// The forward kinematics is compiled twice on x86-64 Linux, for AVX2 and for the baseline, and
// the loader picks one for the machine (GCC's target_clones): the wheel stays portable and AVX2
// machines do four lanes per instruction instead of two. FMA stays off: not needed, and the
// error bound does not depend on it either way.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define HGAPLAN_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define HGAPLAN_VECTOR_CLONES
#endif

double up(double x) { return std::nextafter(x, std::numeric_limits<double>::infinity()); }
double down(double x) { return std::nextafter(x, -std::numeric_limits<double>::infinity()); }

/// Stack space for common arms, heap beyond (the check stays allocation free and re-entrant).
template <class T, std::size_t N>
class Buffer {
public:
    explicit Buffer(std::size_t n) {
        if (n > N) heap_.resize(n);
    }
    T* data() { return heap_.empty() ? stack_.data() : heap_.data(); }

private:
    std::array<T, N> stack_;
    std::vector<T> heap_;
};

/// Tri-state interval test on one axis: the exact check calls the shapes separated there when
/// ahi < blo or bhi < alo, on values within m / 2 of these (m covers both ends).
Verdict interval_verdict(double alo, double ahi, double blo, double bhi, double m) {
    if (blo - ahi > m || alo - bhi > m) return Verdict::free;
    if (ahi - blo > m && bhi - alo > m) return Verdict::hit;
    return Verdict::unsure;
}

}  // namespace


PositionFilter::PositionFilter(const Robot& robot, const Bounds& bounds, const std::vector<std::vector<Vec2>>& rings,
                               const PieceGrid& grid, std::size_t scan_threshold)
    : self_(robot.self_collision), k_(robot.dof()), scan_threshold_(scan_threshold), base_x_(robot.base.x()),
      base_y_(robot.base.y()), links_(robot.links), grid_(grid) {
    for (const JointLimit& l : robot.limits) {
        limits_.push_back(l.lo);
        limits_.push_back(l.hi);
    }
    if (robot.width > 0.0 || k_ == 0) return;
    // M bounds every coordinate the check meets: joints (within reach of the base), bounds, pieces.
    double reach = 0.0;
    for (double l : links_) reach += l;
    double m = std::max({std::abs(bounds.xmin), std::abs(bounds.ymin), std::abs(bounds.xmax), std::abs(bounds.ymax),
                         std::max(std::abs(base_x_), std::abs(base_y_)) + reach});
    for (const auto& ring : rings)
        for (const Vec2& v : ring) m = std::max({m, std::abs(v.x()), std::abs(v.y())});
    if (!std::isfinite(m)) return;
    m = m * (1.0 + 1e-6) + 1e-300;
    const double u = unit_roundoff;
    // Position error: per link, the cosine's error times the length, and the rounding of the
    // product and of the running sum in both computations (forward_into may contract them).
    double e = 0.0;
    for (double l : links_) e += l * (trig_error + 4.0 * u) + 4.0 * u * m;
    error_ = 1.25 * e;
    slack_ = 1.25 * error_ + 8.0 * u * m;
    // An axis made from a link (d = b - a) is off by dD per coordinate. The test compares
    // projections of two points X, Y (link against piece, or link against link, boxes within 2e
    // of each other, so |X - Y| <= S); the difference is off by at most
    //   2 dD S (the axis) + 2 E |d|_1 (the points) + 4 g M (|d|_1 + dD) (the four roundings).
    const double dd = 2.0 * error_ + 4.0 * u * m;
    double longest = 0.0, widest_piece = 0.0;
    for (double l : links_) longest = std::max(longest, l);
    for (const auto& ring : rings) {
        for (const Vec2& a : ring)
            for (const Vec2& b : ring) widest_piece = std::max({widest_piece, std::abs(a.x() - b.x()), std::abs(a.y() - b.y())});
    }
    const double span_piece = (longest + widest_piece + 4.0 * slack_) * 1.01;
    const double span_pair = (2.0 * longest + 4.0 * slack_) * 1.01;
    axis_c0_piece_ = 1.25 * (2.0 * dd * span_piece + 4.0 * dot_rounding * m * dd);
    axis_c0_pair_ = 1.25 * (2.0 * dd * span_pair + 4.0 * dot_rounding * m * dd);
    axis_c1_ = 1.25 * (2.0 * error_ + 4.0 * dot_rounding * m);
    wall_out_[0] = down(bounds.xmin - slack_);
    wall_out_[1] = down(bounds.ymin - slack_);
    wall_out_[2] = up(bounds.xmax + slack_);
    wall_out_[3] = up(bounds.ymax + slack_);
    wall_in_[0] = up(bounds.xmin + slack_);
    wall_in_[1] = up(bounds.ymin + slack_);
    wall_in_[2] = down(bounds.xmax - slack_);
    wall_in_[3] = down(bounds.ymax - slack_);
    for (const auto& ring : rings) {
        if (ring.size() > 8) return;  // pieces have at most 8 vertices; anything else: exact path
        FPiece p{};
        p.count = static_cast<int>(ring.size());
        p.xmin = p.xmax = ring[0].x();
        p.ymin = p.ymax = ring[0].y();
        for (std::size_t i = 0; i < ring.size(); ++i) {
            // The checker's normal and threshold, computed the same way.
            const Vec2 d = ring[(i + 1) % ring.size()] - ring[i];
            const Vec2 n(d.y(), -d.x());
            const double limit = n.dot(ring[i]);
            const double b = 1.25 * (std::abs(n.x()) + std::abs(n.y())) * (error_ + 3.0 * dot_rounding * m);
            p.vx[i] = ring[i].x();
            p.vy[i] = ring[i].y();
            p.nx[i] = n.x();
            p.ny[i] = n.y();
            p.out[i] = up(limit + b);
            p.in[i] = down(limit - b);
            p.xmin = std::min(p.xmin, ring[i].x());
            p.ymin = std::min(p.ymin, ring[i].y());
            p.xmax = std::max(p.xmax, ring[i].x());
            p.ymax = std::max(p.ymax, ring[i].y());
        }
        pieces_.push_back(p);
    }
    enabled_ = std::isfinite(axis_c0_piece_) && std::isfinite(axis_c0_pair_) && std::isfinite(axis_c1_);
}

/// The running sums x += l cos, y += l sin (as forward_into's, over approximate cosines), and the
/// chunks' boxes and monotone bits on the way: the sums are a chain of dependent additions, and
/// the bookkeeping fills the cycles the chain leaves idle.
void PositionFilter::running_sums(const double* c, const double* s, std::size_t step, double* frame) const {
    const std::size_t k = k_;
    const double e2 = 2.0 * slack_;
    double* px = frame;
    double* py = frame + k + 1;
    double* cd = frame + 2 * (k + 1);
    double x = base_x_, y = base_y_;
    px[0] = x;
    py[0] = y;
    for (std::size_t i0 = 0; i0 < k; i0 += chunk) {
        const std::size_t i1 = std::min(k, i0 + chunk);
        double x0 = x, x1 = x, y0 = y, y1 = y;
        double dxlo = std::numeric_limits<double>::infinity(), dxhi = -dxlo, dylo = dxlo, dyhi = -dxlo;
        for (std::size_t i = i0; i < i1; ++i) {
            const double xn = x + links_[i] * c[i * step];
            const double yn = y + links_[i] * s[i * step];
            const double dx = xn - x, dy = yn - y;
            x0 = std::min(x0, xn);
            x1 = std::max(x1, xn);
            y0 = std::min(y0, yn);
            y1 = std::max(y1, yn);
            dxlo = std::min(dxlo, dx);
            dxhi = std::max(dxhi, dx);
            dylo = std::min(dylo, dy);
            dyhi = std::max(dyhi, dy);
            x = xn;
            y = yn;
            px[i + 1] = x;
            py[i + 1] = y;
        }
        const unsigned monotone = (dxlo > e2) | ((dxhi < -e2) << 1) | ((dylo > e2) << 2) | ((dyhi < -e2) << 3);
        cd[0] = x0;
        cd[1] = y0;
        cd[2] = x1;
        cd[3] = y1;
        cd[4] = static_cast<double>(monotone);
        cd += 5;
    }
}

HGAPLAN_VECTOR_CLONES FrameStatus PositionFilter::positions(const double* q, double* frame) const {
    const std::size_t k = k_;
    Buffer<double, 3 * 128> buffer(3 * k);
    double* h = buffer.data();
    double* c = h + k;
    double* s = c + k;
    // The headings exactly as forward_into sums them; the limits as Robot::within_limits.
    double heading = 0.0, worst = 0.0;
    bool inside = true;
    for (std::size_t i = 0; i < k; ++i) {
        inside &= q[i] >= limits_[2 * i] && q[i] <= limits_[2 * i + 1];  // NaN is outside
        heading += q[i];
        h[i] = heading;
        worst = std::max(worst, std::abs(heading));
    }
    if (!inside) return FrameStatus::outside_limits;
    if (!(worst <= trig_max_argument)) return FrameStatus::out_of_range;
    // Four at a time in vector types (the compiler did not vectorise the plain loop).
    std::size_t i = 0;
    for (; i + 4 <= k; i += 4) fast_sincos4(h + i, s + i, c + i);
    for (; i < k; ++i) fast_sincos(h[i], s[i], c[i]);
    running_sums(c, s, 1, frame);
    return FrameStatus::ok;
}

// The lambdas below take and return f64x4 by value; in the baseline clone GCC warns that such
// a function's ABI differs with AVX (at the end of the file, so the warning is off from here
// on). They are local and inlined, so no ABI is crossed.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"
#endif
HGAPLAN_VECTOR_CLONES void PositionFilter::positions_lanes(const double* q_soa, std::size_t count, std::size_t first,
                                                           double* frames, FrameStatus* status) const {
    const std::size_t k = k_;
#if HGAPLAN_FAST_TRIG_VECTORS
    static_assert(lanes == 4, "one f64x4 per joint");
    // Structure of arrays all the way (issue 22): lane l of every vector is configuration
    // first + l, so the limits, the headings, sin and cos, the running sums and the chunks' boxes
    // and monotone bits are each one vector operation for the four configurations. Lane by lane
    // the arithmetic is positions()'s and running_sums()'s, in the same order (std::min(a, b) is
    // b < a ? b : a, and so on), so each lane's frame is the one positions() makes, bit for bit.
    Buffer<double, 2 * 4 * 128> buffer(2 * lanes * k);
    double* c = buffer.data();
    double* s = c + lanes * k;
    using mask4 = decltype(f64x4{} < f64x4{});
    auto load = [](const double* p) {
        f64x4 v;
        std::memcpy(&v, p, sizeof v);
        return v;
    };
    auto splat = [](double x) { return f64x4{x, x, x, x}; };
    auto vmin = [](f64x4 a, f64x4 b) { return b < a ? b : a; };  // std::min(a, b)
    auto vmax = [](f64x4 a, f64x4 b) { return a < b ? b : a; };  // std::max(a, b)
    f64x4 heading = splat(0.0), worst = splat(0.0);
    mask4 inside = heading == heading;  // all true
    constexpr std::uint64_t magnitude = 0x7fffffffffffffffULL;
    for (std::size_t i = 0; i < k; ++i) {
        const f64x4 qi = load(q_soa + i * count + first);
        // The rows are count doubles apart: k streams, more than the hardware prefetcher follows,
        // so each row's next lanes are asked for two cache lines ahead.
        __builtin_prefetch(q_soa + i * count + first + 16);
        inside &= (qi >= splat(limits_[2 * i])) & (qi <= splat(limits_[2 * i + 1]));  // NaN is outside
        heading += qi;
        u64x4 bits;
        std::memcpy(&bits, &heading, sizeof bits);
        bits &= magnitude;
        f64x4 a;
        std::memcpy(&a, &bits, sizeof a);  // std::abs(heading)
        worst = vmax(worst, a);
        f64x4 sv, cv;
        fast_sincos_of<f64x4, u64x4>(heading, sv, cv);
        std::memcpy(s + lanes * i, &sv, sizeof sv);
        std::memcpy(c + lanes * i, &cv, sizeof cv);
    }
    const mask4 in_range = worst <= splat(trig_max_argument);
    for (std::size_t l = 0; l < lanes; ++l)
        status[l] = !inside[l] ? FrameStatus::outside_limits
                               : (in_range[l] ? FrameStatus::ok : FrameStatus::out_of_range);
    // The running sums of all four lanes at once (lanes that are not ok get a frame nobody reads).
    const std::size_t fs = frame_size();
    const f64x4 e2 = splat(2.0 * slack_);
    f64x4 x = splat(base_x_), y = splat(base_y_);
    for (std::size_t l = 0; l < lanes; ++l) {
        frames[l * fs] = base_x_;
        frames[l * fs + k + 1] = base_y_;
    }
    double* cd = frames + 2 * (k + 1);
    for (std::size_t i0 = 0; i0 < k; i0 += chunk, cd += 5) {
        const std::size_t i1 = std::min(k, i0 + chunk);
        f64x4 x0 = x, x1 = x, y0 = y, y1 = y;
        f64x4 dxlo = splat(std::numeric_limits<double>::infinity()), dxhi = -dxlo, dylo = dxlo, dyhi = -dxlo;
        for (std::size_t i = i0; i < i1; ++i) {
            const f64x4 len = splat(links_[i]);
            const f64x4 xn = x + len * load(c + lanes * i);
            const f64x4 yn = y + len * load(s + lanes * i);
            const f64x4 dx = xn - x, dy = yn - y;
            x0 = vmin(x0, xn);
            x1 = vmax(x1, xn);
            y0 = vmin(y0, yn);
            y1 = vmax(y1, yn);
            dxlo = vmin(dxlo, dx);
            dxhi = vmax(dxhi, dx);
            dylo = vmin(dylo, dy);
            dyhi = vmax(dyhi, dy);
            x = xn;
            y = yn;
            for (std::size_t l = 0; l < lanes; ++l) {
                frames[l * fs + i + 1] = x[l];
                frames[l * fs + k + 2 + i] = y[l];
            }
        }
        // running_sums' four bits, for the four lanes at once (the masks are all ones or zero).
        const mask4 monotone = ((dxlo > e2) & 1) | ((dxhi < -e2) & 2) | ((dylo > e2) & 4) | ((dyhi < -e2) & 8);
        for (std::size_t l = 0; l < lanes; ++l) {
            double* out = cd + l * fs;
            out[0] = x0[l];
            out[1] = y0[l];
            out[2] = x1[l];
            out[3] = y1[l];
            out[4] = static_cast<double>(static_cast<unsigned>(monotone[l]));
        }
    }
#else
    // As positions(), with four lanes in place of four links: headings, then sin and cos of all
    // of them (independent, so they pipeline), then the running sums.
    Buffer<double, 3 * 4 * 128> buffer(3 * lanes * k);
    double* h = buffer.data();
    double* c = h + lanes * k;
    double* s = c + lanes * k;
    double heading[lanes] = {}, worst[lanes] = {};
    bool inside[lanes];
    for (std::size_t l = 0; l < lanes; ++l) inside[l] = true;
    for (std::size_t i = 0; i < k; ++i) {
        const double* qi = q_soa + i * count + first;
        const double lo = limits_[2 * i], hi = limits_[2 * i + 1];
        for (std::size_t l = 0; l < lanes; ++l) {
            inside[l] &= qi[l] >= lo && qi[l] <= hi;
            heading[l] += qi[l];
            h[lanes * i + l] = heading[l];
            worst[l] = std::max(worst[l], std::abs(heading[l]));
        }
    }
    for (std::size_t i = 0; i < k; ++i) fast_sincos4(h + lanes * i, s + lanes * i, c + lanes * i);
    for (std::size_t l = 0; l < lanes; ++l) {
        status[l] = !inside[l] ? FrameStatus::outside_limits
                               : (worst[l] <= trig_max_argument ? FrameStatus::ok : FrameStatus::out_of_range);
        if (status[l] == FrameStatus::ok) running_sums(c + l, s + l, lanes, frames + l * frame_size());
    }
#endif
}
Verdict PositionFilter::segment_piece(double ax, double ay, double bx, double by, const FPiece& p) const {
    // As link_hits_piece: the piece's edge normals, then the segment's own normal.
    bool unsure = false;
    for (int e = 0; e < p.count; ++e) {
        const double pa = p.nx[e] * ax + p.ny[e] * ay;
        const double pb = p.nx[e] * bx + p.ny[e] * by;
        if (pa > p.out[e] && pb > p.out[e]) return Verdict::free;
        if (!(pa <= p.in[e] || pb <= p.in[e])) unsure = true;
    }
    const double dx = bx - ax, dy = by - ay;
    const double la = -dy * ax + dx * ay, lb = -dy * bx + dx * by;
    double plo = -dy * p.vx[0] + dx * p.vy[0], phi = plo;
    for (int v = 1; v < p.count; ++v) {
        const double t = -dy * p.vx[v] + dx * p.vy[v];
        plo = std::min(plo, t);
        phi = std::max(phi, t);
    }
    const Verdict axis = interval_verdict(std::min(la, lb), std::max(la, lb), plo, phi, axis_c0_piece_ + axis_c1_ * (std::abs(dx) + std::abs(dy)));
    if (axis == Verdict::free) return Verdict::free;
    return unsure || axis == Verdict::unsure ? Verdict::unsure : Verdict::hit;
}

Verdict PositionFilter::segments(const double* a, const double* b) const {
    // As links_overlap for two segments (a the lower link): both normals, then a's direction.
    const double adx = a[2] - a[0], ady = a[3] - a[1];
    const double bdx = b[2] - b[0], bdy = b[3] - b[1];
    bool unsure = false;
    auto axis = [&](double ux, double uy, double m) {
        const double a0 = ux * a[0] + uy * a[1], a1 = ux * a[2] + uy * a[3];
        const double b0 = ux * b[0] + uy * b[1], b1 = ux * b[2] + uy * b[3];
        const Verdict v = interval_verdict(std::min(a0, a1), std::max(a0, a1), std::min(b0, b1), std::max(b0, b1), m);
        unsure |= v == Verdict::unsure;
        return v == Verdict::free;
    };
    const double ma = axis_c0_pair_ + axis_c1_ * (std::abs(adx) + std::abs(ady));
    const double mb = axis_c0_pair_ + axis_c1_ * (std::abs(bdx) + std::abs(bdy));
    if (axis(-ady, adx, ma) || axis(-bdy, bdx, mb) || axis(adx, ady, ma)) return Verdict::free;
    return unsure ? Verdict::unsure : Verdict::hit;
}

Verdict PositionFilter::classify(const double* xy) const {
    const std::size_t k = k_;
    const double e = slack_, e2 = 2.0 * e;
    const double* px = xy;
    const double* py = xy + k + 1;
    const std::size_t chunks = (k + chunk - 1) / chunk;
    Buffer<Chunk, 64> chunk_buffer(chunks);
    Chunk* ch = chunk_buffer.data();
    // Walls: a segment leaves the bounds exactly when one of its joints does; the chunks' boxes
    // hold every joint.
    bool out = false, unsure = false;
    const double* cd = xy + 2 * (k + 1);
    for (std::size_t c = 0; c < chunks; ++c, cd += 5) {
        const Chunk b = ch[c] = {cd[0], cd[1], cd[2], cd[3], static_cast<unsigned>(cd[4])};
        out |= (b.xmin < wall_out_[0]) | (b.ymin < wall_out_[1]) | (b.xmax > wall_out_[2]) | (b.ymax > wall_out_[3]);
        unsure |= (b.xmin < wall_in_[0]) | (b.ymin < wall_in_[1]) | (b.xmax > wall_in_[2]) | (b.ymax > wall_in_[3]);
    }
    if (out) {
        // Some joint is certainly outside (the chunk box's extreme is a joint).
        return Verdict::hit;
    }

    // Obstacles: chunk box, then link box, then the separating-axis test.
    auto link_against = [&](std::size_t i0, std::size_t i1, const FPiece& p) {
        for (std::size_t i = i0; i < i1; ++i) {
            const double ax = px[i], ay = py[i], bx = px[i + 1], by = py[i + 1];
            const double lx0 = std::min(ax, bx), lx1 = std::max(ax, bx), ly0 = std::min(ay, by), ly1 = std::max(ay, by);
            // The exact box is within e of this one: apart by more than e, the exact check skips it.
            if (lx0 - e > p.xmax || p.xmin > lx1 + e || ly0 - e > p.ymax || p.ymin > ly1 + e) continue;
            const Verdict v = segment_piece(ax, ay, bx, by, p);
            if (v == Verdict::free) continue;
            const bool box_sure = lx0 + e <= p.xmax && p.xmin <= lx1 - e && ly0 + e <= p.ymax && p.ymin <= ly1 - e;
            if (v == Verdict::hit && box_sure) return true;
            unsure = true;
        }
        return false;
    };
    // The pieces filed in the cells a box (grown by e) meets, each once (up to 32 remembered).
    // cx0..cy1: the cells of the box grown by e.
    auto grid_cells = [&](double x0, double y0, double x1, double y1, int cx0, int cx1, int cy0, int cy1,
                          std::size_t i0, std::size_t i1) {
        std::array<int, 32> seen;
        std::size_t n_seen = 0;
        for (int cy = cy0; cy <= cy1; ++cy) {
            for (int cx = cx0; cx <= cx1; ++cx) {
                const std::size_t cell = static_cast<std::size_t>(cy) * static_cast<std::size_t>(grid_.nx) +
                                         static_cast<std::size_t>(cx);
                for (int n = grid_.start[cell]; n < grid_.start[cell + 1]; ++n) {
                    const int piece = grid_.items[static_cast<std::size_t>(n)];
                    if (std::find(seen.begin(), seen.begin() + n_seen, piece) != seen.begin() + n_seen) continue;
                    if (n_seen < seen.size()) seen[n_seen++] = piece;
                    const FPiece& p = pieces_[static_cast<std::size_t>(piece)];
                    if (x0 - e > p.xmax || p.xmin > x1 + e || y0 - e > p.ymax || p.ymin > y1 + e) continue;
                    if (link_against(i0, i1, p)) return true;
                }
            }
        }
        return false;
    };
    auto grid_pass = [&](double x0, double y0, double x1, double y1, std::size_t i0, std::size_t i1) {
        return grid_cells(x0, y0, x1, y1, grid_.cell_x(x0 - e), grid_.cell_x(x1 + e), grid_.cell_y(y0 - e),
                          grid_.cell_y(y1 + e), i0, i1);
    };
    for (std::size_t c = 0; c < chunks; ++c) {
        const Chunk& b = ch[c];
        const std::size_t i0 = c * chunk, i1 = std::min(k, i0 + chunk);
        auto near_chunk = [&](const FPiece& p) {
            return !(b.xmin - e > p.xmax || p.xmin > b.xmax + e || b.ymin - e > p.ymax || p.ymin > b.ymax + e);
        };
        if (pieces_.size() <= scan_threshold_) {
            for (const FPiece& p : pieces_)
                if (near_chunk(p) && link_against(i0, i1, p)) return Verdict::hit;
            continue;
        }
        // A chunk that spans more than a few cells (long links among small pieces) would meet
        // pieces near none of its links: then link by link.
        const int cx0 = grid_.cell_x(b.xmin - e), cx1 = grid_.cell_x(b.xmax + e);
        const int cy0 = grid_.cell_y(b.ymin - e), cy1 = grid_.cell_y(b.ymax + e);
        const int span = (cx1 - cx0 + 1) * (cy1 - cy0 + 1);
        if (span > 4) {
            for (std::size_t i = i0; i < i1; ++i) {
                if (grid_pass(std::min(px[i], px[i + 1]), std::min(py[i], py[i + 1]), std::max(px[i], px[i + 1]),
                              std::max(py[i], py[i + 1]), i, i + 1))
                    return Verdict::hit;
            }
            continue;
        }
        if (grid_cells(b.xmin, b.ymin, b.xmax, b.ymax, cx0, cx1, cy0, cy1, i0, i1)) return Verdict::hit;
    }

    if (!self_ || k < 3) return unsure ? Verdict::unsure : Verdict::free;
    // Self-collision, pairs of links with at least one link between them.
    auto pairs = [&](std::size_t i0, std::size_t i1, std::size_t j0, std::size_t j1) {
        double a[4], b[4];
        for (std::size_t i = i0; i < i1; ++i) {
            a[0] = px[i], a[1] = py[i], a[2] = px[i + 1], a[3] = py[i + 1];
            const double ax0 = std::min(a[0], a[2]), ax1 = std::max(a[0], a[2]);
            const double ay0 = std::min(a[1], a[3]), ay1 = std::max(a[1], a[3]);
            for (std::size_t j = std::max(j0, i + 2); j < j1; ++j) {
                b[0] = px[j], b[1] = py[j], b[2] = px[j + 1], b[3] = py[j + 1];
                const double bx0 = std::min(b[0], b[2]), bx1 = std::max(b[0], b[2]);
                const double by0 = std::min(b[1], b[3]), by1 = std::max(b[1], b[3]);
                if (ax0 - e2 > bx1 || bx0 > ax1 + e2 || ay0 - e2 > by1 || by0 > ay1 + e2) continue;
                const Verdict v = segments(a, b);
                if (v == Verdict::free) continue;
                const bool box_sure = ax0 + e2 <= bx1 && bx0 <= ax1 - e2 && ay0 + e2 <= by1 && by0 <= ay1 - e2;
                if (v == Verdict::hit && box_sure) return true;
                unsure = true;
            }
        }
        return false;
    };
    for (std::size_t c = 0; c < chunks; ++c) {
        const std::size_t i0 = c * chunk, i1 = std::min(k, i0 + chunk);
        if (ch[c].monotone == 0 && pairs(i0, i1, i0, i1)) return Verdict::hit;
        // Chunks c..d that all advance the same way form one monotone run: no pair in it crosses.
        unsigned run = ch[c].monotone;
        for (std::size_t d = c + 1; d < chunks; ++d) {
            run &= ch[d].monotone;
            if (run != 0) continue;
            const Chunk &a = ch[c], &b = ch[d];
            if (a.xmin - e2 > b.xmax || b.xmin > a.xmax + e2 || a.ymin - e2 > b.ymax || b.ymin > a.ymax + e2) continue;
            const std::size_t j0 = d * chunk, j1 = std::min(k, j0 + chunk);
            if (pairs(i0, i1, j0, j1)) return Verdict::hit;
        }
    }
    return unsure ? Verdict::unsure : Verdict::free;
}

}  // namespace hgaplan::detail
