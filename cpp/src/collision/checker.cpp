#include "hgaplan/collision/checker.hpp"
#include "hgaplan/collision/reference.hpp"

#include "filter.hpp"

#include "hgaplan/geometry/polygon_ops.hpp"
#include "hgaplan/kinematics/forward.hpp"

#include <box2d/b2_collision.h>
#include <box2d/b2_dynamic_tree.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>

namespace hgaplan {
namespace {

double infinity() { return std::numeric_limits<double>::infinity(); }

struct Box {
    double xmin, ymin, xmax, ymax;
    bool overlaps(const Box& o) const { return xmin <= o.xmax && o.xmin <= xmax && ymin <= o.ymax && o.ymin <= ymax; }
    /// Distance between two boxes (0 when they overlap): a lower bound for any shapes inside.
    double distance(const Box& o) const {
        const double dx = std::max({0.0, o.xmin - xmax, xmin - o.xmax});
        const double dy = std::max({0.0, o.ymin - ymax, ymin - o.ymax});
        return std::hypot(dx, dy);
    }
    Box inflated(double r) const { return {xmin - r, ymin - r, xmax + r, ymax + r}; }
};

/// A convex obstacle piece, counter-clockwise, with its outward edge normals (not normalised:
/// the separating-axis test only compares projections on the same axis).
struct Piece {
    std::vector<Vec2> vertices;
    std::vector<Vec2> normals;
    Box box;
    int owner;
};

/// A link's outline: 2 points (a segment) or 4 corners of a bar, counter-clockwise.
struct LinkShape {
    std::array<Vec2, 4> points;
    int count;  // no default: an array of shapes must cost nothing to create (link_shape sets it)
    Box box;
};

LinkShape link_shape(const double* xy, std::size_t link, double half_width) {
    LinkShape s;
    const Vec2 a(xy[2 * link], xy[2 * link + 1]);
    const Vec2 b(xy[2 * link + 2], xy[2 * link + 3]);
    if (half_width > 0.0) {
        Vec2 d = b - a;
        const double len = d.norm();
        const Vec2 n = len > 0 ? Vec2(-d.y(), d.x()) * (half_width / len) : Vec2(0.0, half_width);
        s.points = {a - n, b - n, b + n, a + n};
        s.count = 4;
    } else {
        s.points[0] = a;
        s.points[1] = b;
        s.count = 2;
    }
    s.box = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
             -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
    for (int i = 0; i < s.count; ++i) {
        s.box.xmin = std::min(s.box.xmin, s.points[i].x());
        s.box.ymin = std::min(s.box.ymin, s.points[i].y());
        s.box.xmax = std::max(s.box.xmax, s.points[i].x());
        s.box.ymax = std::max(s.box.ymax, s.points[i].y());
    }
    return s;
}

/// Scratch space on the stack for arms of up to N links, on the heap beyond: the hot queries
/// then allocate nothing for common arms and stay re-entrant (no thread_local state).
template <class T, std::size_t N>
class Scratch {
public:
    explicit Scratch(std::size_t n) {
        if (n > N) heap_.resize(n);
    }
    T* data() { return heap_.empty() ? stack_.data() : heap_.data(); }

private:
    std::array<T, N> stack_;
    std::vector<T> heap_;
};

/// Projection interval of points on axis.
inline void project(const Vec2* pts, int count, const Vec2& axis, double& lo, double& hi) {
    lo = hi = pts[0].dot(axis);
    for (int i = 1; i < count; ++i) {
        const double v = pts[i].dot(axis);
        lo = std::min(lo, v);
        hi = std::max(hi, v);
    }
}

/// Separating-axis test between two convex point sets given with the normals to test.
/// Closed: shapes that touch overlap. `a_normals` may be empty for a segment's own axis handled
/// through `extra_axes`.
bool convex_overlap(const Vec2* a, int na, const Vec2* b, int nb, const Vec2* axes, int naxes) {
    for (int i = 0; i < naxes; ++i) {
        double alo, ahi, blo, bhi;
        project(a, na, axes[i], alo, ahi);
        project(b, nb, axes[i], blo, bhi);
        if (ahi < blo || bhi < alo) return false;
    }
    return true;
}

bool link_hits_piece(const LinkShape& link, const Piece& piece) {
    const int nv = static_cast<int>(piece.vertices.size());
    // Piece edge normals: the link is separated when all its points lie strictly outside one edge.
    for (int e = 0; e < nv; ++e) {
        const Vec2& n = piece.normals[e];
        const double limit = n.dot(piece.vertices[e]);
        bool outside = true;
        for (int i = 0; i < link.count && outside; ++i) outside = n.dot(link.points[i]) > limit;
        if (outside) return false;
    }
    // The link's own axes: one for a segment, two for a bar.
    const int link_axes = link.count == 2 ? 1 : 2;
    for (int k = 0; k < link_axes; ++k) {
        const Vec2 d = link.points[k + 1] - link.points[k];
        const Vec2 axis(-d.y(), d.x());
        double llo, lhi, plo, phi;
        project(link.points.data(), link.count, axis, llo, lhi);
        project(piece.vertices.data(), nv, axis, plo, phi);
        if (lhi < plo || phi < llo) return false;
    }
    return true;
}

bool links_overlap(const LinkShape& a, const LinkShape& b) {
    std::array<Vec2, 4> axes;
    int n = 0;
    for (const LinkShape* s : {&a, &b}) {
        const int count = s->count == 2 ? 1 : 2;
        for (int k = 0; k < count; ++k) {
            const Vec2 d = s->points[k + 1] - s->points[k];
            axes[n++] = Vec2(-d.y(), d.x());
        }
    }
    if (!convex_overlap(a.points.data(), a.count, b.points.data(), b.count, axes.data(), n)) return false;
    if (a.count == 2 && b.count == 2) {
        // Two segments on one line pass both normal tests; their direction decides.
        const Vec2 d = a.points[1] - a.points[0];
        double alo, ahi, blo, bhi;
        project(a.points.data(), 2, d, alo, ahi);
        project(b.points.data(), 2, d, blo, bhi);
        if (ahi < blo || bhi < alo) return false;
    }
    return true;
}

/// The squared distance from p to segment ab.
double point_segment_distance2(const Vec2& p, const Vec2& a, const Vec2& b) {
    const Vec2 d = b - a;
    const double len2 = d.squaredNorm();
    double t = len2 > 0 ? (p - a).dot(d) / len2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    return (p - (a + t * d)).squaredNorm();
}

/// Distance between two disjoint convex outlines: the closest pair of edges. The square root is
/// taken once, of the smallest square: sqrt is monotone and correctly rounded, so this is
/// exactly the minimum of the edge pairs' distances.
double outline_distance(const Vec2* a, int na, const Vec2* b, int nb) {
    if (na == 2 && nb == 2) {
        // Two segments (issue 22: the motion start measures every link pair): the loops below
        // make these four calls; min is exact, so the answer is theirs bit for bit.
        const double da = std::min(point_segment_distance2(a[0], b[0], b[1]), point_segment_distance2(a[1], b[0], b[1]));
        const double db = std::min(point_segment_distance2(b[0], a[0], a[1]), point_segment_distance2(b[1], a[0], a[1]));
        const double d = std::min(da, db);
        return std::sqrt(d);
    }
    double best = std::numeric_limits<double>::infinity();
    const int ea = na == 2 ? 1 : na;
    const int eb = nb == 2 ? 1 : nb;
    // Every vertex of each outline against every edge of the other: the same distances as edge
    // pair by edge pair, each computed once.
    for (int j = 0; j < eb; ++j)
        for (int v = 0; v < na; ++v) best = std::min(best, point_segment_distance2(a[v], b[j], b[(j + 1) % nb]));
    for (int i = 0; i < ea; ++i)
        for (int v = 0; v < nb; ++v) best = std::min(best, point_segment_distance2(b[v], a[i], a[(i + 1) % na]));
    return std::sqrt(best);
}

// The distance helpers as they were before issue 11 (the reference checks use them).
double point_segment_distance_reference(const Vec2& p, const Vec2& a, const Vec2& b) {
    const Vec2 d = b - a;
    const double len2 = d.squaredNorm();
    double t = len2 > 0 ? (p - a).dot(d) / len2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    return (p - (a + t * d)).norm();
}

double segment_distance_reference(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
    return std::min({point_segment_distance_reference(a, c, d), point_segment_distance_reference(b, c, d), point_segment_distance_reference(c, a, b),
                     point_segment_distance_reference(d, a, b)});
}

/// Distance between two disjoint convex outlines: the closest pair of edges.
double outline_distance_reference(const Vec2* a, int na, const Vec2* b, int nb) {
    double best = std::numeric_limits<double>::infinity();
    const int ea = na == 2 ? 1 : na;
    const int eb = nb == 2 ? 1 : nb;
    for (int i = 0; i < ea; ++i) {
        for (int j = 0; j < eb; ++j) {
            best = std::min(best, segment_distance_reference(a[i], a[(i + 1) % na], b[j], b[(j + 1) % nb]));
        }
    }
    return best;
}

}  // namespace

struct CollisionChecker::Impl {
    Workspace workspace;
    Robot robot;
    double half_width = 0.0;
    double tolerance = 0.0;
    std::vector<Piece> pieces;
    std::vector<std::vector<Vec2>> piece_rings;
    std::vector<int> owners;

    // Broadphase: Box2D's dynamic AABB tree, used when there are many pieces. Box2D stores
    // floats, so coordinates are mapped to a box of about 100 units around the scene centre and
    // every AABB is padded: the tree may report extra candidates, never miss one.
    bool use_tree = false;
    b2DynamicTree tree;
    Vec2 centre = Vec2::Zero();
    double scale = 1.0;
    double pad = 0.0;

    static constexpr std::size_t tree_threshold = 24;

    // The configuration check's broadphase (issue 11): a uniform grid over the pieces' boxes
    // (cell -> pieces whose box meets the cell, in CSR form), and the boxes again as arrays.
    // Cells are found with one monotone formula for links and pieces, so a link box that
    // overlaps a piece box always shares a cell with it: the grid drops only pairs whose boxes
    // are apart, and the answers are those of the all-pairs scan.
    double grid_x0 = 0.0, grid_y0 = 0.0, grid_inv = 1.0;
    int grid_nx = 1, grid_ny = 1;
    std::vector<int> cell_start, cell_items;
    /// Self-collision: arms of at least this many links sort their links into strips (below).
    static constexpr std::size_t strip_threshold = 12;
    /// Up to this many pieces the configuration check scans their boxes instead of the grid.
    static constexpr std::size_t scan_threshold = 8;
    std::vector<Box> piece_boxes;
    /// collides()'s fast path: approximate positions, every test with a proven margin (filter.hpp).
    detail::PositionFilter filter;

    // The filter's formula (detail::grid_cell), so both file and look up pieces alike.
    int cell_x(double x) const { return detail::grid_cell(x, grid_x0, grid_inv, grid_nx); }
    int cell_y(double y) const { return detail::grid_cell(y, grid_y0, grid_inv, grid_ny); }
    std::size_t cell_index(int cx, int cy) const {
        return static_cast<std::size_t>(cy) * static_cast<std::size_t>(grid_nx) + static_cast<std::size_t>(cx);
    }

    void build_grid() {
        piece_boxes.clear();
        for (const Piece& p : pieces) piece_boxes.push_back(p.box);
        const Bounds& b = workspace.bounds;
        double x0 = b.xmin, y0 = b.ymin, x1 = b.xmax, y1 = b.ymax;
        for (const Piece& p : pieces) {
            x0 = std::min(x0, p.box.xmin);
            y0 = std::min(y0, p.box.ymin);
            x1 = std::max(x1, p.box.xmax);
            y1 = std::max(y1, p.box.ymax);
        }
        // About four cells per piece, square, at most 2^16 cells.
        const double target = std::clamp(4.0 * static_cast<double>(pieces.size()), 1.0, 65536.0);
        const double w = std::max(x1 - x0, 1e-300), h = std::max(y1 - y0, 1e-300);
        const double cell = std::sqrt(w * h / target);
        grid_x0 = x0;
        grid_y0 = y0;
        grid_inv = 1.0 / cell;
        grid_nx = static_cast<int>(std::clamp(std::ceil(w / cell), 1.0, 65536.0));
        grid_ny = static_cast<int>(std::clamp(std::ceil(h / cell), 1.0, 65536.0));
        const std::size_t cells = static_cast<std::size_t>(grid_nx) * static_cast<std::size_t>(grid_ny);
        std::vector<std::vector<int>> lists(cells);
        for (std::size_t i = 0; i < pieces.size(); ++i) {
            const Box& pb = pieces[i].box;
            for (int cy = cell_y(pb.ymin); cy <= cell_y(pb.ymax); ++cy)
                for (int cx = cell_x(pb.xmin); cx <= cell_x(pb.xmax); ++cx)
                    lists[cell_index(cx, cy)].push_back(static_cast<int>(i));
        }
        cell_start.assign(cells + 1, 0);
        cell_items.clear();
        for (std::size_t c = 0; c < cells; ++c) {
            cell_items.insert(cell_items.end(), lists[c].begin(), lists[c].end());
            cell_start[c + 1] = static_cast<int>(cell_items.size());
        }
    }

    /// Any crossing of non-adjacent links, all pairs with a box test first (short arms). `links`
    /// gives box(i) and shape(i).
    template <class Links>
    static bool self_all_pairs(const Links& links, std::size_t k) {
        for (std::size_t i = 0; i + 2 < k; ++i) {
            const Box bi = links.box(i);
            for (std::size_t j = i + 2; j < k; ++j) {
                if (bi.overlaps(links.box(j)) && links_overlap(links.shape(i), links.shape(j))) return true;
            }
        }
        return false;
    }

    /// The same answer as self_all_pairs with a broadphase: the links are sorted into vertical
    /// strips of width W (a little more than the widest link box) by their boxes' xmin, with a
    /// counting sort. Two boxes that overlap have xmin less than W apart, so they lie in the same
    /// or neighbouring strips; only those pairs get the box test. O(k + strips + close pairs).
    template <class Links>
    static bool self_strips(const Links& links, std::size_t k) {
        double x0 = links.box(0).xmin, x1 = x0, widest = 0.0;
        for (std::size_t i = 0; i < k; ++i) {
            const Box bi = links.box(i);
            x0 = std::min(x0, bi.xmin);
            x1 = std::max(x1, bi.xmin);
            widest = std::max(widest, bi.xmax - bi.xmin);
        }
        // The margin covers the rounding of the widths and of the strip formula (relative 1e-16
        // per strip, at most 4k strips).
        const double w = widest * (1.0 + 1e-9) + 1e-300;
        const double strips_needed = std::floor((x1 - x0) / w) + 1.0;
        const std::size_t strips = static_cast<std::size_t>(std::min(strips_needed, 4.0 * static_cast<double>(k)));
        if (strips <= 2) return self_all_pairs(links, k);
        const double inv = 1.0 / w;
        Scratch<int, 512> strip_of(k), count(strips + 1), order(k);
        int* so = strip_of.data();
        int* cnt = count.data();
        int* ord = order.data();
        std::fill(cnt, cnt + strips + 1, 0);
        for (std::size_t i = 0; i < k; ++i) {
            const double f = std::floor((links.box(i).xmin - x0) * inv);
            so[i] = static_cast<int>(std::min(f, static_cast<double>(strips - 1)));
            ++cnt[so[i] + 1];
        }
        for (std::size_t s = 0; s < strips; ++s) cnt[s + 1] += cnt[s];
        // cnt[s] is now where strip s begins in `order`; fill, then restore the starts.
        for (std::size_t i = 0; i < k; ++i) ord[cnt[so[i]]++] = static_cast<int>(i);
        for (std::size_t s = strips; s > 0; --s) cnt[s] = cnt[s - 1];
        cnt[0] = 0;
        for (std::size_t s = 0; s < strips; ++s) {
            const int end = cnt[std::min(s + 2, strips)];  // the rest of strip s and all of s + 1
            for (int u = cnt[s]; u < cnt[s + 1]; ++u) {
                const std::size_t i = static_cast<std::size_t>(ord[u]);
                const Box bi = links.box(i);
                for (int v = u + 1; v < end; ++v) {
                    const std::size_t j = static_cast<std::size_t>(ord[v]);
                    if ((i > j ? i - j : j - i) < 2 || !bi.overlaps(links.box(j))) continue;
                    // links_overlap in the all-pairs scan's argument order: near touching, its
                    // rounding depends on which link comes first.
                    const bool cross = i < j ? links_overlap(links.shape(i), links.shape(j))
                                             : links_overlap(links.shape(j), links.shape(i));
                    if (cross) return true;
                }
            }
        }
        return false;
    }

    /// Segment links seen through their boxes, kept as arrays; shapes are built only for the
    /// narrow phase (most pairs never get there).
    struct SegmentLinks {
        const double* xy;
        const double *x0, *y0, *x1, *y1;
        Box box(std::size_t i) const { return {x0[i], y0[i], x1[i], y1[i]}; }
        LinkShape shape(std::size_t i) const { return link_shape(xy, i, 0.0); }
    };
    struct ShapeLinks {
        const LinkShape* shapes;
        const Box& box(std::size_t i) const { return shapes[i].box; }
        const LinkShape& shape(std::size_t i) const { return shapes[i]; }
    };

    template <class Links>
    bool self_hit(const Links& links, std::size_t k) const {
        if (!robot.self_collision || k < 3) return false;
        return k >= strip_threshold ? self_strips(links, k) : self_all_pairs(links, k);
    }

    template <class Links>
    bool obstacles_or_self(const Links& links, std::size_t k, bool self_first = false) const {
        if (self_first && self_hit(links, k)) return true;
        if (pieces.size() <= scan_threshold) {
            // Few pieces: their boxes, one after the other, beat any index.
            const std::size_t np = pieces.size();
            for (std::size_t i = 0; i < k; ++i) {
                const Box bi = links.box(i);
                for (std::size_t n = 0; n < np; ++n) {
                    if (piece_boxes[n].overlaps(bi) && link_hits_piece(links.shape(i), pieces[n])) return true;
                }
            }
        } else {
            if (grid_obstacles(links, k)) return true;
        }
        return !self_first && self_hit(links, k);
    }

    template <class Links>
    bool grid_obstacles(const Links& links, std::size_t k) const {
        for (std::size_t i = 0; i < k; ++i) {
            const Box bi = links.box(i);
            const int cx0 = cell_x(bi.xmin), cx1 = cell_x(bi.xmax);
            const int cy0 = cell_y(bi.ymin), cy1 = cell_y(bi.ymax);
            for (int cy = cy0; cy <= cy1; ++cy) {
                const std::size_t row = static_cast<std::size_t>(cy) * static_cast<std::size_t>(grid_nx);
                for (int cx = cx0; cx <= cx1; ++cx) {
                    const std::size_t c = row + static_cast<std::size_t>(cx);
                    for (int n = cell_start[c]; n < cell_start[c + 1]; ++n) {
                        const Piece& p = pieces[static_cast<std::size_t>(cell_items[static_cast<std::size_t>(n)])];
                        if (p.box.overlaps(bi) && link_hits_piece(links.shape(i), p)) return true;
                    }
                }
            }
        }
        return false;
    }

    /// collides_positions: the same answer as first_contact(xy).collides(), with the grid for the
    /// obstacles and the strips for self-collision; walls, then obstacles, then self.
    bool collides_fast(const double* xy, bool self_first = false) const {
        const std::size_t k = robot.dof();
        const Bounds& b = workspace.bounds;
        if (half_width == 0.0) {
            // A segment leaves the (convex) bounds exactly when one of its ends does.
            bool out = false;
            for (std::size_t i = 0; i <= k; ++i) {
                const double x = xy[2 * i], y = xy[2 * i + 1];
                out |= (x < b.xmin) | (y < b.ymin) | (x > b.xmax) | (y > b.ymax);
            }
            if (out) return true;
            Scratch<double, 4 * 128> boxes(4 * k);
            double* x0 = boxes.data();
            double* y0 = x0 + k;
            double* x1 = y0 + k;
            double* y1 = x1 + k;
            // As link_shape computes its box (same min/max, same order).
            for (std::size_t i = 0; i < k; ++i) {
                x0[i] = std::min(xy[2 * i], xy[2 * i + 2]);
                x1[i] = std::max(xy[2 * i], xy[2 * i + 2]);
                y0[i] = std::min(xy[2 * i + 1], xy[2 * i + 3]);
                y1[i] = std::max(xy[2 * i + 1], xy[2 * i + 3]);
            }
            return obstacles_or_self(SegmentLinks{xy, x0, y0, x1, y1}, k, self_first);
        }
        Scratch<LinkShape, 64> scratch(k);
        LinkShape* shapes = scratch.data();
        for (std::size_t i = 0; i < k; ++i) {
            shapes[i] = link_shape(xy, i, half_width);
            if (outside_bounds(shapes[i])) return true;
        }
        return obstacles_or_self(ShapeLinks{shapes}, k, self_first);
    }

    b2AABB to_tree_box(const Box& b) const {
        b2AABB out;
        out.lowerBound.Set(static_cast<float>((b.xmin - centre.x()) * scale - pad),
                           static_cast<float>((b.ymin - centre.y()) * scale - pad));
        out.upperBound.Set(static_cast<float>((b.xmax - centre.x()) * scale + pad),
                           static_cast<float>((b.ymax - centre.y()) * scale + pad));
        return out;
    }

    /// Calls f(piece index) for each piece whose box may overlap `box`; f returns false to stop.
    /// Returns false when f stopped the scan.
    template <class F>
    bool for_candidates(const Box& box, F&& f) const {
        if (!use_tree) {
            for (std::size_t i = 0; i < pieces.size(); ++i) {
                if (pieces[i].box.overlaps(box) && !f(i)) return false;
            }
            return true;
        }
        struct Callback {
            const Impl* impl;
            const Box* box;
            F* f;
            bool stopped = false;
            bool QueryCallback(int32 proxy) {
                const auto index = reinterpret_cast<std::uintptr_t>(impl->tree.GetUserData(proxy));
                if (!impl->pieces[index].box.overlaps(*box)) return true;
                if (!(*f)(static_cast<std::size_t>(index))) {
                    stopped = true;
                    return false;
                }
                return true;
            }
        } callback{this, &box, &f};
        tree.Query(&callback, to_tree_box(box));
        return !callback.stopped;
    }

    bool outside_bounds(const LinkShape& s) const {
        const Bounds& b = workspace.bounds;
        return s.box.xmin < b.xmin || s.box.ymin < b.ymin || s.box.xmax > b.xmax || s.box.ymax > b.ymax;
    }

    double wall_distance(const LinkShape& s) const {
        const Bounds& b = workspace.bounds;
        return std::max(0.0, std::min({s.box.xmin - b.xmin, s.box.ymin - b.ymin, b.xmax - s.box.xmax,
                                       b.ymax - s.box.ymax}));
    }

    /// First obstacle piece hit by the link, or -1.
    int piece_hit(const LinkShape& s) const {
        int hit = -1;
        for_candidates(s.box, [&](std::size_t i) {
            if (link_hits_piece(s, pieces[i])) {
                hit = static_cast<int>(i);
                return false;
            }
            return true;
        });
        return hit;
    }

    /// Walls, obstacles, then self-collision; the first problem found.
    Contact first_contact(const double* xy) const {
        const std::size_t k = robot.dof();
        Scratch<LinkShape, 32> scratch(k);
        LinkShape* shapes = scratch.data();
        for (std::size_t i = 0; i < k; ++i) {
            shapes[i] = link_shape(xy, i, half_width);
            if (outside_bounds(shapes[i])) return {Contact::Kind::wall, static_cast<int>(i), -1};
        }
        for (std::size_t i = 0; i < k; ++i) {
            const int piece = piece_hit(shapes[i]);
            if (piece >= 0) return {Contact::Kind::obstacle, static_cast<int>(i), pieces[piece].owner};
        }
        if (robot.self_collision) {
            for (std::size_t i = 0; i + 2 < k; ++i) {
                for (std::size_t j = i + 2; j < k; ++j) {
                    if (shapes[i].box.overlaps(shapes[j].box) && links_overlap(shapes[i], shapes[j])) {
                        return {Contact::Kind::self, static_cast<int>(i), static_cast<int>(j)};
                    }
                }
            }
        }
        return {};
    }

    /// The pre-issue-11 first_contact, the reference (see reference.hpp): first_contact itself,
    /// which issue 11 left unchanged (check() keeps the all-pairs order it reports contacts in).
    Contact first_contact_reference(const double* xy) const { return first_contact(xy); }

    /// `moving_points_only`: for link 0 of a segment arm, measure the wall distance from its far
    /// end alone. The base never moves and lies in the closed bounds, and a segment from a point
    /// inside a convex region stays inside while its other end does, so the far end's distance to
    /// the walls bounds how far the link can move before it leaves them; with the base itself
    /// counted, a base on a wall would have distance 0 and block every certified motion.
    double link_wall_distance(const LinkShape& s, std::size_t link, bool moving_points_only) const {
        if (outside_bounds(s)) return 0.0;
        if (moving_points_only && link == 0 && half_width == 0.0) {
            const Bounds& b = workspace.bounds;
            const Vec2& tip = s.points[1];
            return std::max(0.0, std::min({tip.x() - b.xmin, tip.y() - b.ymin, b.xmax - tip.x(), b.ymax - tip.y()}));
        }
        return wall_distance(s);
    }

    double link_clearance(const double* xy, std::size_t link, bool moving_points_only) const {
        const LinkShape s = link_shape(xy, link, half_width);
        double best = link_wall_distance(s, link, moving_points_only);
        if (best <= 0.0) return 0.0;
        // Only pieces within the current best distance can improve it.
        // A piece met again (it spans several cells, or the full search finds it again) is not
        // measured twice: up to 16 are remembered.
        std::array<std::size_t, 16> seen;
        std::size_t n_seen = 0;
        auto visit = [&](std::size_t i) {
            for (std::size_t n = 0; n < n_seen; ++n)
                if (seen[n] == i) return true;
            if (n_seen < seen.size()) seen[n_seen++] = i;
            const Piece& p = pieces[i];
            if (p.box.distance(s.box) >= best) return true;
            if (link_hits_piece(s, p)) {
                best = 0.0;
                return false;
            }
            best = std::min(best, outline_distance(s.points.data(), s.count, p.vertices.data(),
                                                   static_cast<int>(p.vertices.size())));
            return true;
        };
        // Nearest box first (issue 11): the walls are usually far, and the exact distance to the
        // nearest piece lets the box test skip most others (the exact distances are the costly
        // part). The pieces in and around the link's grid cells are looked at first; the full
        // search follows. The result is the same minimum whatever the order.
        auto nearest_first = [&](auto&& each_candidate) {
            double nearest = std::numeric_limits<double>::infinity();
            std::size_t which = pieces.size();
            each_candidate([&](std::size_t i) {
                const double d = pieces[i].box.distance(s.box);
                if (d < nearest) {
                    nearest = d;
                    which = i;
                }
            });
            return which;
        };
        if (pieces.size() > scan_threshold) {
            const int cx0 = std::max(0, cell_x(s.box.xmin) - 1), cx1 = std::min(grid_nx - 1, cell_x(s.box.xmax) + 1);
            const int cy0 = std::max(0, cell_y(s.box.ymin) - 1), cy1 = std::min(grid_ny - 1, cell_y(s.box.ymax) + 1);
            auto around = [&](auto&& f) {
                for (int cy = cy0; cy <= cy1; ++cy) {
                    for (int cx = cx0; cx <= cx1; ++cx) {
                        const std::size_t c = cell_index(cx, cy);
                        for (int n = cell_start[c]; n < cell_start[c + 1]; ++n)
                            f(static_cast<std::size_t>(cell_items[static_cast<std::size_t>(n)]));
                    }
                }
            };
            const std::size_t first = nearest_first(around);
            if (first < pieces.size() && !visit(first)) return 0.0;
            bool stopped = false;
            around([&](std::size_t i) {
                if (!stopped && !visit(i)) stopped = true;
            });
            if (stopped) return 0.0;
            // Every piece nearer than `best` has a box that meets the link's box grown by best;
            // when that box's cells (the same monotone formula the pieces were filed with) are
            // among those just visited, the full search has nothing left to find.
            // (best is padded against the rounding of the box gaps.)
            const double r = best * (1.0 + 1e-9);
            if (cell_x(s.box.xmin - r) >= cx0 && cell_x(s.box.xmax + r) <= cx1 && cell_y(s.box.ymin - r) >= cy0 &&
                cell_y(s.box.ymax + r) <= cy1)
                return best <= tolerance ? 0.0 : best;
        } else {
            const std::size_t first = nearest_first([&](auto&& f) {
                for (std::size_t i = 0; i < pieces.size(); ++i) f(i);
            });
            if (first < pieces.size() && !visit(first)) return 0.0;
        }
        for_candidates(s.box.inflated(best), [&](std::size_t i) { return visit(i); });
        return best <= tolerance ? 0.0 : best;
    }
    /// link_clearance for the directional motion step (CollisionChecker::link_clearance_directional).
    LinkClearance link_clearance_directional(const double* xy, std::size_t link, double radius) const {
        LinkClearance out;
        const LinkShape s = link_shape(xy, link, half_width);
        const double wall = link_wall_distance(s, link, true);
        if (wall <= 0.0) return out;
        // Pieces whose box is r or more away cannot matter: they are at least r away.
        const double r = std::min(wall, radius);
        double d1 = infinity(), d2 = infinity();
        std::size_t p1 = pieces.size();
        const bool clear = for_candidates(s.box.inflated(r), [&](std::size_t i) {
            const Piece& p = pieces[i];
            const double bd = p.box.distance(s.box);
            if (bd >= r || bd >= d2) return true;  // neither the nearest nor the second within r
            if (link_hits_piece(s, p)) return false;
            const double d = outline_distance(s.points.data(), s.count, p.vertices.data(),
                                              static_cast<int>(p.vertices.size()));
            if (d < d1) {
                d2 = d1;
                d1 = d;
                p1 = i;
            } else {
                d2 = std::min(d2, d);
            }
            return true;
        });
        if (!clear) return out;
        const double distance = std::min({wall, d1, r});
        if (distance <= tolerance) return out;
        out.distance = distance;
        out.others = std::min({wall, d2, r});
        if (p1 < pieces.size() && d1 < r) out.piece = static_cast<int>(p1);
        return out;
    }

    /// The half-plane of piece out.piece for link_clearance_directional's answer (see there).
    void nearest_half_plane(const double* xy, std::size_t link, LinkClearance& out) const {
        out.has_plane = false;
        if (out.piece < 0 || static_cast<std::size_t>(out.piece) >= pieces.size()) return;
        const LinkShape s = link_shape(xy, link, half_width);
        // Of the axes that could separate (the piece's edge normals, the link's normals both
        // ways, and the closest vertex pair), the one with the widest gap. Any unit direction
        // is sound; the widest makes the longest steps.
        const Piece& p = pieces[static_cast<std::size_t>(out.piece)];
        const int nv = static_cast<int>(p.vertices.size());
        double best_gap = -infinity();
        auto consider = [&](Vec2 n) {
            const double len = n.norm();
            if (!(len > 0.0)) return;
            n /= len;
            double lo = n.dot(s.points[0]), hi = n.dot(p.vertices[0]);
            for (int i = 1; i < s.count; ++i) lo = std::min(lo, n.dot(s.points[i]));
            for (int v = 1; v < nv; ++v) hi = std::max(hi, n.dot(p.vertices[v]));
            if (lo - hi > best_gap) {
                best_gap = lo - hi;
                out.normal = n;
                out.support = hi;
            }
        };
        for (int e = 0; e < nv; ++e) consider(p.normals[e]);
        const int link_axes = s.count == 2 ? 1 : 2;
        for (int a = 0; a < link_axes; ++a) {
            const Vec2 d = s.points[a + 1] - s.points[a];
            consider(Vec2(-d.y(), d.x()));
            consider(Vec2(d.y(), -d.x()));
        }
        double closest = infinity();
        Vec2 pair = Vec2::Zero();
        for (int i = 0; i < s.count; ++i) {
            for (int v = 0; v < nv; ++v) {
                const Vec2 d = s.points[i] - p.vertices[v];
                if (d.squaredNorm() < closest) {
                    closest = d.squaredNorm();
                    pair = d;
                }
            }
        }
        consider(pair);
        out.has_plane = best_gap > 0.0;
    }

    /// The pre-issue-11 link_clearance (reference.hpp).
    double link_clearance_reference(const double* xy, std::size_t link, bool moving_points_only) const {
        const LinkShape s = link_shape(xy, link, half_width);
        double best = link_wall_distance(s, link, moving_points_only);
        if (best <= 0.0) return 0.0;
        // Only pieces within the current best distance can improve it.
        for_candidates(s.box.inflated(best), [&](std::size_t i) {
            const Piece& p = pieces[i];
            if (p.box.distance(s.box) >= best) return true;
            if (link_hits_piece(s, p)) {
                best = 0.0;
                return false;
            }
            best = std::min(best, outline_distance_reference(s.points.data(), s.count, p.vertices.data(),
                                                   static_cast<int>(p.vertices.size())));
            return true;
        });
        return best <= tolerance ? 0.0 : best;
    }
};

CollisionChecker::CollisionChecker(const Workspace& workspace, const Robot& robot) : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.workspace = workspace;
    m.robot = robot;
    m.half_width = 0.5 * robot.width;
    m.tolerance = 1e-12 * workspace.bounds.diagonal();
    for (std::size_t o = 0; o < workspace.obstacles.size(); ++o) {
        for (std::vector<Vec2>& ring : convex_partition(workspace.obstacles[o].vertices, b2_maxPolygonVertices)) {
            Piece piece;
            piece.owner = static_cast<int>(o);
            piece.box = {ring[0].x(), ring[0].y(), ring[0].x(), ring[0].y()};
            for (std::size_t i = 0; i < ring.size(); ++i) {
                const Vec2 d = ring[(i + 1) % ring.size()] - ring[i];
                piece.normals.emplace_back(d.y(), -d.x());  // outward for counter-clockwise rings
                piece.box.xmin = std::min(piece.box.xmin, ring[i].x());
                piece.box.ymin = std::min(piece.box.ymin, ring[i].y());
                piece.box.xmax = std::max(piece.box.xmax, ring[i].x());
                piece.box.ymax = std::max(piece.box.ymax, ring[i].y());
            }
            piece.vertices = ring;
            m.piece_rings.push_back(std::move(ring));
            m.owners.push_back(piece.owner);
            m.pieces.push_back(std::move(piece));
        }
    }
    m.build_grid();
    detail::PieceGrid grid;
    grid.x0 = m.grid_x0;
    grid.y0 = m.grid_y0;
    grid.inv = m.grid_inv;
    grid.nx = m.grid_nx;
    grid.ny = m.grid_ny;
    grid.start = m.cell_start;
    grid.items = m.cell_items;
    // Measured (benchmarks/bench_collision.py): the filter pays on arms of 12 links or more, and
    // on short arms among few pieces (no grid); short arms among many pieces gain nothing from
    // its chunks and pay for its margins (0.85x at 6 links among 30), so they keep the exact path.
    if (robot.dof() >= 12 || m.pieces.size() <= Impl::scan_threshold)
        m.filter = detail::PositionFilter(robot, workspace.bounds, m.piece_rings, grid, Impl::scan_threshold);
    m.use_tree = m.pieces.size() > Impl::tree_threshold;
    if (m.use_tree) {
        const Bounds& b = workspace.bounds;
        m.centre = Vec2(0.5 * (b.xmin + b.xmax), 0.5 * (b.ymin + b.ymax));
        m.scale = 100.0 / std::max(b.width(), b.height());
        m.pad = 1e-3;  // float rounding at |x| <= 100 is ~1e-5
        for (std::size_t i = 0; i < m.pieces.size(); ++i) {
            m.tree.CreateProxy(m.to_tree_box(m.pieces[i].box), reinterpret_cast<void*>(static_cast<std::uintptr_t>(i)));
        }
    }
}

CollisionChecker::~CollisionChecker() = default;
CollisionChecker::CollisionChecker(CollisionChecker&&) noexcept = default;
CollisionChecker& CollisionChecker::operator=(CollisionChecker&&) noexcept = default;

const Workspace& CollisionChecker::workspace() const { return impl_->workspace; }
const Robot& CollisionChecker::robot() const { return impl_->robot; }
std::size_t CollisionChecker::piece_count() const { return impl_->pieces.size(); }
const std::vector<std::vector<Vec2>>& CollisionChecker::pieces() const { return impl_->piece_rings; }
const std::vector<int>& CollisionChecker::piece_owner() const { return impl_->owners; }
double CollisionChecker::tolerance() const { return impl_->tolerance; }

bool CollisionChecker::collides_positions(const double* xy) const { return impl_->collides_fast(xy); }

bool CollisionChecker::collides(const double* q) const {
    const Impl& m = *impl_;
    const Robot& robot = m.robot;
    Scratch<double, 338> xy(m.filter.enabled() ? m.filter.frame_size() : 2 * (robot.dof() + 1));
    if (m.filter.enabled()) {
        const detail::FrameStatus status = m.filter.positions(q, xy.data());
        if (status == detail::FrameStatus::outside_limits) return true;
        if (status == detail::FrameStatus::ok) {
            const detail::Verdict v = m.filter.classify(xy.data());
            if (v != detail::Verdict::unsure) return v == detail::Verdict::hit;
        }
    } else if (!robot.within_limits(q)) {
        return true;
    }
    forward_into(robot, q, xy.data());
    return m.collides_fast(xy.data());
}

void CollisionChecker::collides_batch(const double* q_soa, std::size_t count, std::uint8_t* out) const {
    const Impl& m = *impl_;
    const Robot& robot = m.robot;
    const std::size_t k = robot.dof(), stride = 2 * (k + 1);
    constexpr std::size_t lanes = detail::PositionFilter::lanes;
    Scratch<double, 258> q(k), xy(stride);
    auto gather = [&](std::size_t n) {
        for (std::size_t i = 0; i < k; ++i) q.data()[i] = q_soa[i * count + n];
        return q.data();
    };
    std::size_t n = 0;
    if (m.filter.enabled()) {
        const std::size_t frame = m.filter.frame_size();
        Scratch<double, 4 * 338> frames(lanes * frame);
        for (; n + lanes <= count; n += lanes) {
            detail::FrameStatus status[lanes];
            m.filter.positions_lanes(q_soa, count, n, frames.data(), status);
            for (std::size_t l = 0; l < lanes; ++l) {
                if (status[l] == detail::FrameStatus::outside_limits) {
                    out[n + l] = 1;
                    continue;
                }
                const detail::Verdict v = status[l] == detail::FrameStatus::ok ? m.filter.classify(frames.data() + l * frame)
                                                                              : detail::Verdict::unsure;
                if (v != detail::Verdict::unsure) {
                    out[n + l] = v == detail::Verdict::hit;
                    continue;
                }
                const double* ql = gather(n + l);
                forward_into(robot, ql, xy.data());
                out[n + l] = m.collides_fast(xy.data());
            }
        }
    }
    for (; n < count; ++n) out[n] = collides(gather(n));
}

Contact CollisionChecker::check(const double* q) const {
    const Robot& robot = impl_->robot;
    for (std::size_t i = 0; i < robot.dof(); ++i) {
        if (!(q[i] >= robot.limits[i].lo && q[i] <= robot.limits[i].hi)) {
            return {Contact::Kind::limits, static_cast<int>(i), -1};
        }
    }
    Scratch<double, 66> xy(2 * (robot.dof() + 1));
    forward_into(robot, q, xy.data());
    return impl_->first_contact(xy.data());
}

std::string CollisionChecker::describe(const Contact& c) const {
    const std::string link = "link " + std::to_string(c.link + 1);
    switch (c.kind) {
        case Contact::Kind::none: return "no collision";
        case Contact::Kind::wall: return link + " leaves the workspace bounds";
        case Contact::Kind::obstacle: return link + " hits " + impl_->workspace.obstacle_label(c.other);
        case Contact::Kind::self: return link + " crosses link " + std::to_string(c.other + 1);
        case Contact::Kind::limits: return "joint " + std::to_string(c.link + 1) + " is outside its limits";
    }
    return "unknown";
}

double CollisionChecker::clearance(const double* q) const {
    const Robot& robot = impl_->robot;
    Scratch<double, 66> xy(2 * (robot.dof() + 1));
    forward_into(robot, q, xy.data());
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < robot.dof() && best > 0.0; ++i) best = std::min(best, impl_->link_clearance(xy.data(), i, false));
    return best;
}

double CollisionChecker::link_clearance(const double* xy, std::size_t link) const {
    return impl_->link_clearance(xy, link, true);
}

LinkClearance CollisionChecker::link_clearance_directional(const double* xy, std::size_t link, double radius,
                                                           bool with_plane) const {
    LinkClearance out = impl_->link_clearance_directional(xy, link, radius);
    if (with_plane) impl_->nearest_half_plane(xy, link, out);
    return out;
}

void CollisionChecker::nearest_half_plane(const double* xy, std::size_t link, LinkClearance& clearance) const {
    impl_->nearest_half_plane(xy, link, clearance);
}

double CollisionChecker::link_wall_distance(const double* xy, std::size_t link) const {
    return impl_->link_wall_distance(link_shape(xy, link, impl_->half_width), link, true);
}

bool CollisionChecker::link_collides(const double* xy, std::size_t link) const {
    const Impl& m = *impl_;
    const LinkShape shape = link_shape(xy, link, m.half_width);
    if (m.outside_bounds(shape)) return true;
    // One link through the configuration check's broadphase.
    struct One {
        const LinkShape* s;
        const Box& box(std::size_t) const { return s->box; }
        const LinkShape& shape(std::size_t) const { return *s; }
    };
    const One one{&shape};
    if (m.pieces.size() <= Impl::scan_threshold) {
        for (std::size_t n = 0; n < m.pieces.size(); ++n)
            if (m.piece_boxes[n].overlaps(shape.box) && link_hits_piece(shape, m.pieces[n])) return true;
        return false;
    }
    return m.grid_obstacles(one, 1);
}

bool CollisionChecker::links_cross(const double* xy, std::size_t a, std::size_t b) const {
    if (a > b) std::swap(a, b);  // the all-pairs scan's argument order
    const LinkShape sa = link_shape(xy, a, impl_->half_width);
    const LinkShape sb = link_shape(xy, b, impl_->half_width);
    return sa.box.overlaps(sb.box) && links_overlap(sa, sb);
}

#if defined(__GNUC__)  // GCC and Clang vector extensions (see fast_trig.hpp)
namespace {

// Two lanes: one SSE2 register on the baseline x86-64 target (four spilled registers and had
// their selects split into scalar code there).
constexpr std::size_t pair_lanes = 2;
typedef double pair_f64x4 __attribute__((vector_size(8 * pair_lanes)));

/// point_segment_distance2 with four lanes: the same operations in the same order per lane (as
/// Eigen evaluates them on Vec2: x first, then + y), so the same bits.
inline pair_f64x4 point_segment_distance2x4(pair_f64x4 px, pair_f64x4 py, pair_f64x4 ax, pair_f64x4 ay,
                                             pair_f64x4 bx, pair_f64x4 by) {
    const pair_f64x4 dx = bx - ax, dy = by - ay;
    const pair_f64x4 len2 = dx * dx + dy * dy;
    const pair_f64x4 zero{}, one = zero + 1.0;
    pair_f64x4 t = len2 > zero ? ((px - ax) * dx + (py - ay) * dy) / len2 : zero;
    t = t < zero ? zero : (one < t ? one : t);  // std::clamp(t, 0, 1)
    const pair_f64x4 ex = px - (ax + t * dx), ey = py - (ay + t * dy);
    return ex * ex + ey * ey;
}

/// Whether the projections of segments a (lane-invariant) and b on axis (ux, uy) are apart, as
/// convex_overlap tests one axis.
inline auto apart_on(pair_f64x4 ux, pair_f64x4 uy, pair_f64x4 a0x, pair_f64x4 a0y, pair_f64x4 a1x, pair_f64x4 a1y,
                     pair_f64x4 b0x, pair_f64x4 b0y, pair_f64x4 b1x, pair_f64x4 b1y) {
    const pair_f64x4 pa0 = a0x * ux + a0y * uy, pa1 = a1x * ux + a1y * uy;
    const pair_f64x4 pb0 = b0x * ux + b0y * uy, pb1 = b1x * ux + b1y * uy;
    const pair_f64x4 alo = pa1 < pa0 ? pa1 : pa0, ahi = pa0 < pa1 ? pa1 : pa0;
    const pair_f64x4 blo = pb1 < pb0 ? pb1 : pb0, bhi = pb0 < pb1 ? pb1 : pb0;
    return (ahi < blo) | (bhi < alo);
}

}  // namespace
#endif

void CollisionChecker::link_pair_distances(const double* xy, double* out) const {
    const Impl& m = *impl_;
    const std::size_t k = m.robot.dof();
#if defined(__GNUC__)
    if (m.half_width == 0.0 && k >= 3) {
        // Segments: row a against four links b at a time (structure of arrays, issue 22), the
        // steps of links_overlap (both normals, then a's direction) and of outline_distance's
        // four point-segment distances, lane by lane the scalar arithmetic; the tail scalar.
        Scratch<double, 2 * 132> joints(2 * (k + 1));
        double* X = joints.data();
        double* Y = X + (k + 1);
        for (std::size_t i = 0; i <= k; ++i) {
            X[i] = xy[2 * i];
            Y[i] = xy[2 * i + 1];
        }
        auto load = [](const double* p) {
            pair_f64x4 v;
            std::memcpy(&v, p, sizeof v);
            return v;
        };
        auto splat = [](double x) {
            pair_f64x4 v;
            for (std::size_t l = 0; l < pair_lanes; ++l) v[l] = x;
            return v;
        };
        for (std::size_t a = 0; a + 2 < k; ++a) {
            const double a0x = X[a], a0y = Y[a], a1x = X[a + 1], a1y = Y[a + 1];
            const double dax = a1x - a0x, day = a1y - a0y;
            const pair_f64x4 A0x = splat(a0x), A0y = splat(a0y), A1x = splat(a1x), A1y = splat(a1y);
            const pair_f64x4 Nx = splat(-day), Ny = splat(dax), Dx = splat(dax), Dy = splat(day);
            std::size_t b = a + 2;
            for (; b + pair_lanes <= k; b += pair_lanes, out += pair_lanes) {
                const pair_f64x4 B0x = load(X + b), B0y = load(Y + b), B1x = load(X + b + 1), B1y = load(Y + b + 1);
                const pair_f64x4 dbx = B1x - B0x, dby = B1y - B0y;
                const auto apart = apart_on(Nx, Ny, A0x, A0y, A1x, A1y, B0x, B0y, B1x, B1y) |
                                   apart_on(-dby, dbx, A0x, A0y, A1x, A1y, B0x, B0y, B1x, B1y) |
                                   apart_on(Dx, Dy, A0x, A0y, A1x, A1y, B0x, B0y, B1x, B1y);
                const pair_f64x4 d1 = point_segment_distance2x4(A0x, A0y, B0x, B0y, B1x, B1y);
                const pair_f64x4 d2 = point_segment_distance2x4(A1x, A1y, B0x, B0y, B1x, B1y);
                const pair_f64x4 d3 = point_segment_distance2x4(B0x, B0y, A0x, A0y, A1x, A1y);
                const pair_f64x4 d4 = point_segment_distance2x4(B1x, B1y, A0x, A0y, A1x, A1y);
                const pair_f64x4 m12 = d2 < d1 ? d2 : d1, m34 = d4 < d3 ? d4 : d3;
                const pair_f64x4 best = m34 < m12 ? m34 : m12;  // std::min(std::min(d1, d2), std::min(d3, d4))
                for (std::size_t l = 0; l < pair_lanes; ++l) {
                    double d = 0.0;
                    if (apart[l]) {
                        d = std::sqrt(best[l]);
                        if (d <= m.tolerance) d = 0.0;
                    }
                    out[l] = d;
                }
            }
            for (; b < k; ++b) {
                const LinkShape sa = link_shape(xy, a, 0.0), sb = link_shape(xy, b, 0.0);
                double d = 0.0;
                if (!links_overlap(sa, sb)) {
                    d = outline_distance(sa.points.data(), sa.count, sb.points.data(), sb.count);
                    if (d <= m.tolerance) d = 0.0;
                }
                *out++ = d;
            }
        }
        return;
    }
#endif
    Scratch<LinkShape, 128> scratch(k);
    LinkShape* shapes = scratch.data();
    for (std::size_t i = 0; i < k; ++i) shapes[i] = link_shape(xy, i, m.half_width);
    // link_pair_distance's steps on the same shapes (link_shape is a function of xy alone).
    for (std::size_t a = 0; a + 2 < k; ++a) {
        const LinkShape& sa = shapes[a];
        for (std::size_t b = a + 2; b < k; ++b) {
            const LinkShape& sb = shapes[b];
            double d = 0.0;
            if (!links_overlap(sa, sb)) {
                d = outline_distance(sa.points.data(), sa.count, sb.points.data(), sb.count);
                if (d <= m.tolerance) d = 0.0;
            }
            *out++ = d;
        }
    }
}

double CollisionChecker::link_pair_distance(const double* xy, std::size_t a, std::size_t b) const {
    const LinkShape sa = link_shape(xy, a, impl_->half_width);
    const LinkShape sb = link_shape(xy, b, impl_->half_width);
    if (links_overlap(sa, sb)) return 0.0;
    const double d = outline_distance(sa.points.data(), sa.count, sb.points.data(), sb.count);
    return d <= impl_->tolerance ? 0.0 : d;
}

bool collides_positions_reference(const CollisionChecker& checker, const double* xy) {
    return checker.impl_->first_contact_reference(xy).collides();
}

double link_clearance_reference(const CollisionChecker& checker, const double* xy, std::size_t link) {
    return checker.impl_->link_clearance_reference(xy, link, true);
}

double link_pair_distance_reference(const CollisionChecker& checker, const double* xy, std::size_t a, std::size_t b) {
    const LinkShape sa = link_shape(xy, a, checker.impl_->half_width);
    const LinkShape sb = link_shape(xy, b, checker.impl_->half_width);
    if (links_overlap(sa, sb)) return 0.0;
    const double d = outline_distance_reference(sa.points.data(), sa.count, sb.points.data(), sb.count);
    return d <= checker.impl_->tolerance ? 0.0 : d;
}

int collides_filter_verdict(const CollisionChecker& checker, const double* q) {
    const CollisionChecker::Impl& m = *checker.impl_;
    if (!m.filter.enabled()) return 3;
    std::vector<double> frame(m.filter.frame_size());
    if (m.filter.positions(q, frame.data()) != detail::FrameStatus::ok) return 2;
    return static_cast<int>(m.filter.classify(frame.data()));
}

double filter_position_error(const CollisionChecker& checker) { return checker.impl_->filter.position_error(); }

bool collides_positions_self_first(const CollisionChecker& checker, const double* xy) {
    return checker.impl_->collides_fast(xy, true);
}

bool collides_reference(const CollisionChecker& checker, const double* q) {
    const Robot& robot = checker.robot();
    if (!robot.within_limits(q)) return true;
    Scratch<double, 66> xy(2 * (robot.dof() + 1));
    forward_into(robot, q, xy.data());
    return collides_positions_reference(checker, xy.data());
}

}  // namespace hgaplan
