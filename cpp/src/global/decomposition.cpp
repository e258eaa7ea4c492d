// MAKLINK free-link decomposition (the paper's section 2), exact and robust.
//
// This is the only CGAL translation unit of the global planner. The pipeline:
//  1. Free space = bounds minus the union of the obstacles, with CGAL's Boolean set operations on
//     an exact kernel (overlapping and touching obstacles merge; obstacles may reach the walls;
//     enclosed pockets come out as separate free components). Its boundary rings are converted
//     to double once, oriented with free space on their left.
//  2. Corners: every occurrence of a vertex on a ring with its free wedge, from the outgoing edge
//     counter-clockwise to the next edge at that vertex (at a vertex where the boundary touches
//     itself, e.g. obstacles meeting at a point, the next among all its edges, so wedges never
//     overlap). A corner whose wedge exceeds 180 degrees (a convex corner of an obstacle, seen
//     from free space) needs free links; the rest (reflex obstacle vertices, collinear vertices,
//     wall contacts and bounds corners) do not.
//  3. The paper's rule, corner by corner in boundary order, candidates shortest first (found
//     nearest-first from a vertex grid): the shortest valid link in the corner's wedge is taken;
//     if both outside angles it leaves are at most 180 degrees it is the best free link and the
//     corner is done, otherwise the shortest valid links that divide an angle still over 180
//     degrees are added until none is left. Links other corners already made to this one count.
//     Candidates join the corner to every other free-space vertex
//     (including the same obstacle's: a non-convex obstacle's pocket needs them) and to the
//     perpendicular feet on the four walls. A candidate is valid when its open segment lies
//     strictly inside free space and meets no earlier link: so free links never cross, never run
//     along an edge and never pass through a vertex (exactly aligned vertices are handled by
//     linking to the nearest one).
//  4. Repair: earlier links can hide every phase-3 candidate of a later corner and leave its
//     region non-convex. Such a corner gets the shortest valid links to any vertex of the current
//     arrangement, which includes the wall points of earlier links. This always succeeds: inside
//     the face, the visibility polygon of the corner has a face vertex strictly inside every
//     angle over 180 degrees, and that vertex is a valid candidate. When every corner has all its
//     angles at most 180 degrees, every face is a convex polygon without holes. (In thousands of
//     random scenes step 3 never left a corner to repair; the step keeps the guarantee.)
//  5. Faces of the planar graph (boundary edges, wall edges split at link feet, links) traced
//     with free space on the left are the regions; each link borders two of them.
//
// All orientation and intersection decisions use CGAL's exact predicates on double coordinates
// (Epick): link endpoints are input vertices, union vertices rounded once in step 1, or wall
// feet, which are exact doubles. A uniform grid over the segments keeps candidate tests local.
#include "hgaplan/errors.hpp"
#include "hgaplan/global/global_planner.hpp"

// CGAL's Epic_converter returns std::make_pair(Line_2(), false) for a line it cannot convert: the
// default Line_2's doubles are never set, and GCC 12 (-O2, the sanitizer build) warns that the pair
// copies them (-Wmaybe-uninitialized). They are never read (the false says so), and the code is
// CGAL's, so the warning is silenced for its headers only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_with_holes_2.h>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace hgaplan {
namespace {

using EK = CGAL::Exact_predicates_exact_constructions_kernel;
using IK = CGAL::Exact_predicates_inexact_constructions_kernel;
using EPolygon = CGAL::Polygon_2<EK>;
using EPolygonWithHoles = CGAL::Polygon_with_holes_2<EK>;
using EPolygonSet = CGAL::Polygon_set_2<EK>;
using IPoint = IK::Point_2;
using ISegment = IK::Segment_2;

IPoint ip(const Vec2& v) { return IPoint(v.x(), v.y()); }

int orient(const Vec2& a, const Vec2& b, const Vec2& c) {
    switch (CGAL::orientation(ip(a), ip(b), ip(c))) {
        case CGAL::LEFT_TURN: return 1;
        case CGAL::RIGHT_TURN: return -1;
        default: return 0;
    }
}

int sign_of(double d) { return (d > 0) - (d < 0); }

/// For collinear x, a, b (a, b != x): whether rays xa and xb point the same way. Exact.
bool same_direction(const Vec2& x, const Vec2& a, const Vec2& b) {
    return sign_of(a.x() - x.x()) == sign_of(b.x() - x.x()) && sign_of(a.y() - x.y()) == sign_of(b.y() - x.y());
}

/// The counter-clockwise angle from ray xa to ray xb, classified.
enum class Turn { zero, less, straight, more };
Turn turn(const Vec2& x, const Vec2& a, const Vec2& b) {
    const int o = orient(x, a, b);
    if (o > 0) return Turn::less;
    if (o < 0) return Turn::more;
    return same_direction(x, a, b) ? Turn::zero : Turn::straight;
}

/// Whether ray xr lies strictly inside the counter-clockwise angle from ray xa to ray xb;
/// a zero angle counts as a full turn (a spike).
bool strictly_inside(const Vec2& x, const Vec2& a, const Vec2& b, const Vec2& r) {
    switch (turn(x, a, b)) {
        case Turn::less: return orient(x, a, r) > 0 && orient(x, r, b) > 0;
        case Turn::straight: return orient(x, a, r) > 0;
        case Turn::more: return !(orient(x, b, r) >= 0 && orient(x, r, a) >= 0);
        case Turn::zero: return !(orient(x, a, r) == 0 && same_direction(x, a, r));
    }
    return false;
}

/// Ring vertices without repeats (consecutive or across the wrap).
std::vector<Vec2> without_repeats(const std::vector<Vec2>& ring) {
    std::vector<Vec2> out;
    out.reserve(ring.size());
    for (const Vec2& p : ring)
        if (out.empty() || p != out.back()) out.push_back(p);
    while (out.size() > 1 && out.front() == out.back()) out.pop_back();
    return out;
}

/// Step 1: the boundary rings of the free space, each with free space on its left.
std::vector<std::vector<Vec2>> free_space_rings(const Workspace& ws) {
    const Bounds& b = ws.bounds;
    if (!(b.xmin < b.xmax && b.ymin < b.ymax) || !std::isfinite(b.xmin) || !std::isfinite(b.xmax) ||
        !std::isfinite(b.ymin) || !std::isfinite(b.ymax))
        throw ScenarioError("workspace.bounds: not a rectangle of positive area");
    std::vector<EPolygon> polygons;
    polygons.reserve(ws.obstacles.size());
    for (std::size_t i = 0; i < ws.obstacles.size(); ++i) {
        const std::vector<Vec2> ring = without_repeats(ws.obstacles[i].vertices);
        EPolygon poly;
        for (const Vec2& p : ring) {
            if (!std::isfinite(p.x()) || !std::isfinite(p.y()))
                throw ScenarioError(ws.obstacle_label(i) + ": a vertex is not finite");
            poly.push_back(EK::Point_2(p.x(), p.y()));
        }
        if (ring.size() < 3) throw ScenarioError(ws.obstacle_label(i) + ": fewer than 3 distinct vertices");
        if (!poly.is_simple()) {
            bool collinear = true;
            for (std::size_t k = 2; k < ring.size() && collinear; ++k) collinear = orient(ring[0], ring[1], ring[k]) == 0;
            throw ScenarioError(ws.obstacle_label(i) +
                                (collinear ? ": the polygon has zero area" : ": the polygon is not simple (edges cross)"));
        }
        const CGAL::Orientation o = poly.orientation();
        if (o == CGAL::COLLINEAR) throw ScenarioError(ws.obstacle_label(i) + ": the polygon has zero area");
        if (o == CGAL::CLOCKWISE) poly.reverse_orientation();
        polygons.push_back(std::move(poly));
    }
    EPolygon rect;
    rect.push_back(EK::Point_2(b.xmin, b.ymin));
    rect.push_back(EK::Point_2(b.xmax, b.ymin));
    rect.push_back(EK::Point_2(b.xmax, b.ymax));
    rect.push_back(EK::Point_2(b.xmin, b.ymax));
    EPolygonSet free_set(rect);
    if (!polygons.empty()) {
        EPolygonSet union_set;
        union_set.join(polygons.begin(), polygons.end());
        free_set.difference(union_set);
    }
    std::vector<EPolygonWithHoles> pieces;
    free_set.polygons_with_holes(std::back_inserter(pieces));

    std::vector<std::vector<Vec2>> rings;
    auto convert = [&rings](const EPolygon& poly, bool outer) {
        std::vector<Vec2> ring;
        ring.reserve(poly.size());
        for (auto it = poly.vertices_begin(); it != poly.vertices_end(); ++it)
            ring.emplace_back(CGAL::to_double(it->x()), CGAL::to_double(it->y()));
        ring = without_repeats(ring);
        if (ring.size() < 3) return;
        // Outer boundaries counter-clockwise, holes clockwise: free space on the left. The sign of
        // the exact area (a double shoelace sum is unreliable for tiny rings far from the origin;
        // orientation() would require a simple ring, and rings may touch themselves at a vertex).
        const CGAL::Sign area_sign = CGAL::sign(poly.area());
        if ((outer && area_sign == CGAL::NEGATIVE) || (!outer && area_sign == CGAL::POSITIVE))
            std::reverse(ring.begin(), ring.end());
        rings.push_back(std::move(ring));
    };
    for (const EPolygonWithHoles& piece : pieces) {
        convert(piece.outer_boundary(), true);
        for (auto h = piece.holes_begin(); h != piece.holes_end(); ++h) convert(*h, false);
    }
    return rings;
}

/// A uniform grid of segment ids: each segment is listed in every cell it may touch.
class SegmentGrid {
public:
    SegmentGrid(const Bounds& b, std::size_t expected_segments) : x0_(b.xmin), y0_(b.ymin) {
        const double side = std::sqrt(b.width() * b.height() / static_cast<double>(std::max<std::size_t>(expected_segments, 1)));
        nx_ = std::clamp(static_cast<int>(std::ceil(b.width() / side)), 1, 1024);
        ny_ = std::clamp(static_cast<int>(std::ceil(b.height() / side)), 1, 1024);
        cw_ = b.width() / nx_;
        ch_ = b.height() / ny_;
        pad_ = 1e-9 * b.diagonal();
        cells_.resize(static_cast<std::size_t>(nx_) * ny_);
    }

    void insert(int id, const Vec2& a, const Vec2& b) {
        for_cells(a, b, [&](std::vector<int>& cell) { cell.push_back(id); });
        if (static_cast<std::size_t>(id) >= stamp_.size()) stamp_.resize(id + 1, 0);
    }

    /// Calls f(id) once for each segment that may touch segment ab; stops and returns true when f
    /// does.
    template <class F>
    bool any(const Vec2& a, const Vec2& b, F&& f) {
        ++query_;
        bool hit = false;
        for_cells(a, b, [&](std::vector<int>& cell) {
            if (hit) return;
            for (int id : cell) {
                if (stamp_[id] == query_) continue;
                stamp_[id] = query_;
                if (f(id)) {
                    hit = true;
                    return;
                }
            }
        });
        return hit;
    }

private:
    template <class F>
    void for_cells(const Vec2& a, const Vec2& b, F&& f) {
        const int i0 = cx(std::min(a.x(), b.x()) - pad_), i1 = cx(std::max(a.x(), b.x()) + pad_);
        const int j0 = cy(std::min(a.y(), b.y()) - pad_), j1 = cy(std::max(a.y(), b.y()) + pad_);
        const Vec2 d = b - a;
        for (int j = j0; j <= j1; ++j) {
            for (int i = i0; i <= i1; ++i) {
                if (i1 > i0 && j1 > j0) {
                    // Conservative segment-vs-cell test: the cell's corners all strictly on one
                    // side of the segment's line (by more than the padding) means no contact.
                    const double lx = x0_ + i * cw_ - pad_, hx = x0_ + (i + 1) * cw_ + pad_;
                    const double ly = y0_ + j * ch_ - pad_, hy = y0_ + (j + 1) * ch_ + pad_;
                    const double s1 = d.x() * (ly - a.y()) - d.y() * (lx - a.x());
                    const double s2 = d.x() * (ly - a.y()) - d.y() * (hx - a.x());
                    const double s3 = d.x() * (hy - a.y()) - d.y() * (lx - a.x());
                    const double s4 = d.x() * (hy - a.y()) - d.y() * (hx - a.x());
                    const double tol = 1e-12 * (std::abs(d.x()) + std::abs(d.y())) * (cw_ + ch_ + std::abs(lx) + std::abs(ly));
                    if ((s1 > tol && s2 > tol && s3 > tol && s4 > tol) || (s1 < -tol && s2 < -tol && s3 < -tol && s4 < -tol))
                        continue;
                }
                f(cells_[static_cast<std::size_t>(j) * nx_ + i]);
            }
        }
    }
    int cx(double x) const { return std::clamp(static_cast<int>(std::floor((x - x0_) / cw_)), 0, nx_ - 1); }
    int cy(double y) const { return std::clamp(static_cast<int>(std::floor((y - y0_) / ch_)), 0, ny_ - 1); }

    double x0_, y0_, cw_ = 1, ch_ = 1, pad_ = 0;
    int nx_ = 1, ny_ = 1;
    std::vector<std::vector<int>> cells_;
    std::vector<std::uint32_t> stamp_;
    std::uint32_t query_ = 0;
};

/// A uniform grid of point ids, for nearest-first candidate enumeration.
struct PointGrid {
    void build(const Bounds& b, const std::vector<Vec2>& pts, int n) {
        x0 = b.xmin;
        y0 = b.ymin;
        const double side = std::sqrt(b.width() * b.height() / std::max(1.0, n / 2.0));
        nx = std::clamp(static_cast<int>(std::ceil(b.width() / side)), 1, 2048);
        ny = std::clamp(static_cast<int>(std::ceil(b.height() / side)), 1, 2048);
        cw = b.width() / nx;
        ch = b.height() / ny;
        cells.assign(static_cast<std::size_t>(nx) * ny, {});
        for (int i = 0; i < n; ++i) cells[static_cast<std::size_t>(cy(pts[i].y())) * nx + cx(pts[i].x())].push_back(i);
    }
    int cx(double px) const { return std::clamp(static_cast<int>(std::floor((px - x0) / cw)), 0, nx - 1); }
    int cy(double py) const { return std::clamp(static_cast<int>(std::floor((py - y0) / ch)), 0, ny - 1); }
    double x(int i) const { return x0 + i * cw; }
    double y(int j) const { return y0 + j * ch; }
    const std::vector<int>& cell(int i, int j) const { return cells[static_cast<std::size_t>(j) * nx + i]; }

    double x0 = 0, y0 = 0, cw = 1, ch = 1;
    int nx = 1, ny = 1;
    std::vector<std::vector<int>> cells;
};

/// A free edge lying on a wall, directed with free space on its left.
struct WallEdge {
    int from = -1, to = -1;
    double lo = 0, hi = 0;  // its extent along the wall
};

class Maklink {
public:
    // The grid is sized for the boundary edges plus the links to come (about 3 per edge).
    explicit Maklink(const Workspace& ws)
        : bounds_(ws.bounds), rings_(free_space_rings(ws)), grid_(bounds_, 3 * edge_count(rings_) + 16) {}

    Decomposition run(DecompositionStats& stats) {
        build_boundary();
        std::vector<int> reflex;
        for (std::size_t c = 0; c < corners_.size(); ++c)
            if (!resolved(static_cast<int>(c))) reflex.push_back(static_cast<int>(c));
        stats.corners = corners_.size();
        stats.reflex_corners = reflex.size();
        for (int c : reflex) link_corner(c, /*repair=*/false);
        stats.paper_links = links_.size();
        for (int c : reflex)
            if (!resolved(c)) link_corner(c, /*repair=*/true);
        stats.repair_links = links_.size() - stats.paper_links;
        stats.unresolved_corners = 0;
        for (int c : reflex) stats.unresolved_corners += resolved(c) ? 0 : 1;
        return extract_faces();
    }

private:
    struct Corner {
        int v, next, prev;
        /// Far ends of the links in this wedge, counter-clockwise from `next`.
        std::vector<int> rays;
    };
    struct Segment {
        int a, b;
    };

    int vertex_id(const Vec2& p) {
        const auto key = std::make_pair(p.x() + 0.0, p.y() + 0.0);  // +0.0: -0.0 and 0.0 are one key
        auto it = index_.find(key);
        if (it != index_.end()) return it->second;
        const int id = static_cast<int>(pts_.size());
        pts_.push_back(Vec2(key.first, key.second));
        corners_at_.emplace_back();
        index_.emplace(key, id);
        return id;
    }
    int find_vertex(const Vec2& p) const {
        auto it = index_.find(std::make_pair(p.x() + 0.0, p.y() + 0.0));
        return it == index_.end() ? -1 : it->second;
    }

    /// 0..3: x = xmin, x = xmax, y = ymin, y = ymax; -1 when the segment is not on a wall.
    int wall_of(const Vec2& a, const Vec2& b) const {
        if (a.x() == bounds_.xmin && b.x() == bounds_.xmin) return 0;
        if (a.x() == bounds_.xmax && b.x() == bounds_.xmax) return 1;
        if (a.y() == bounds_.ymin && b.y() == bounds_.ymin) return 2;
        if (a.y() == bounds_.ymax && b.y() == bounds_.ymax) return 3;
        return -1;
    }
    static double along(int wall, const Vec2& p) { return wall < 2 ? p.y() : p.x(); }

    static std::size_t edge_count(const std::vector<std::vector<Vec2>>& rings) {
        std::size_t n = 0;
        for (const auto& ring : rings) n += ring.size();
        return n;
    }

    void build_boundary() {
        for (const auto& ring : rings_) {
            std::vector<int> ids;
            ids.reserve(ring.size());
            for (const Vec2& p : ring) ids.push_back(vertex_id(p));
            const std::size_t n = ids.size();
            for (std::size_t i = 0; i < n; ++i) {
                const int v = ids[i], next = ids[(i + 1) % n], prev = ids[(i + n - 1) % n];
                corners_at_[v].push_back(static_cast<int>(corners_.size()));
                corners_.push_back(Corner{v, next, prev, {}});
                boundary_.push_back(Segment{v, next});
                const int wall = wall_of(pts_[v], pts_[next]);
                if (wall >= 0) {
                    double lo = along(wall, pts_[v]), hi = along(wall, pts_[next]);
                    if (lo > hi) std::swap(lo, hi);
                    walls_[wall].push_back(WallEdge{v, next, lo, hi});
                } else {
                    // Wall edges need no intersection tests: a segment inside the bounds meets a
                    // wall only at an endpoint, and the wedge tests settle those.
                    add_segment(v, next);
                }
            }
        }
        for (auto& w : walls_)
            std::sort(w.begin(), w.end(), [](const WallEdge& a, const WallEdge& b) { return a.lo < b.lo; });
        // Where the boundary passes a vertex more than once (obstacles touching at a point), each
        // ring's own wedge there overlaps the others: the free wedge runs from an outgoing edge to
        // the next edge counter-clockwise among all edges at the vertex.
        for (std::size_t v = 0; v < corners_at_.size(); ++v) {
            if (corners_at_[v].size() < 2) continue;
            struct Ray {
                int to, corner;
                bool out;
            };
            std::vector<Ray> rays;
            for (int c : corners_at_[v]) {
                rays.push_back(Ray{corners_[c].next, c, true});
                rays.push_back(Ray{corners_[c].prev, c, false});
            }
            const Vec2& x = pts_[v];
            auto upper = [&](const Vec2& p) { return p.y() > x.y() || (p.y() == x.y() && p.x() > x.x()); };
            std::sort(rays.begin(), rays.end(), [&](const Ray& r1, const Ray& r2) {
                const Vec2& p1 = pts_[r1.to];
                const Vec2& p2 = pts_[r2.to];
                const bool u1 = upper(p1), u2 = upper(p2);
                if (u1 != u2) return u1;
                const int o = orient(x, p1, p2);
                if (o != 0) return o > 0;
                return !r1.out && r2.out;  // same direction (inconsistent input): incoming first
            });
            for (std::size_t i = 0; i < rays.size(); ++i) {
                const Ray& following = rays[(i + 1) % rays.size()];
                if (rays[i].out && !following.out) corners_[rays[i].corner].prev = following.to;
            }
        }
        n_boundary_vertices_ = static_cast<int>(pts_.size());
        vgrid_.build(bounds_, pts_, n_boundary_vertices_);
    }

    void add_segment(int a, int b) {
        segs_.push_back(Segment{a, b});
        grid_.insert(static_cast<int>(segs_.size()) - 1, pts_[a], pts_[b]);
    }

    /// The gaps of corner c: consecutive rays next, rays..., prev.
    template <class F>
    void for_gaps(int c, F&& f) const {
        const Corner& k = corners_[c];
        int from = k.next;
        for (int r : k.rays) {
            f(from, r);
            from = r;
        }
        f(from, k.prev);
    }

    bool resolved(int c) const {
        bool ok = true;
        const Corner& k = corners_[c];
        const bool single = k.rays.empty();
        for_gaps(c, [&](int a, int b) {
            const Turn t = turn(pts_[k.v], pts_[a], pts_[b]);
            if (t == Turn::more || (t == Turn::zero && single)) ok = false;
        });
        return ok;
    }

    /// Whether ray v->r lies strictly inside a gap of corner c (an angle over 180 degrees only,
    /// when reflex_only).
    bool in_gap(int c, const Vec2& r, bool reflex_only) const {
        const Corner& k = corners_[c];
        const Vec2& x = pts_[k.v];
        bool found = false;
        const bool single = k.rays.empty();
        for_gaps(c, [&](int a, int b) {
            if (found) return;
            const Turn t = turn(x, pts_[a], pts_[b]);
            if (t == Turn::zero && !single) return;  // two rays cannot coincide; defensive
            if (reflex_only && !(t == Turn::more || t == Turn::zero)) return;
            if (strictly_inside(x, pts_[a], pts_[b], r)) found = true;
        });
        return found;
    }

    /// The corner of vertex t whose wedge strictly holds the ray toward p, or -1.
    int corner_toward(int t, const Vec2& p) const {
        for (int c : corners_at_[t])
            if (in_gap(c, p, false)) return c;
        return -1;
    }

    /// Whether the open segment ab meets no boundary edge or link (exact).
    bool segment_clear(const Vec2& a, const Vec2& b) {
        const ISegment s(ip(a), ip(b));
        return !grid_.any(a, b, [&](int id) {
            const Vec2& p = pts_[segs_[id].a];
            const Vec2& q = pts_[segs_[id].b];
            const bool pa = p == a || p == b, qa = q == a || q == b;
            if (pa && qa) return true;  // the same segment
            if (pa || qa) {
                // Sharing one endpoint s: they meet elsewhere only if they overlap.
                const Vec2& shared = pa ? p : q;
                const Vec2& other = pa ? q : p;
                const Vec2& mine = shared == a ? b : a;
                return orient(shared, other, mine) == 0 && same_direction(shared, other, mine);
            }
            return CGAL::do_intersect(s, ISegment(ip(p), ip(q)));
        });
    }

    void insert_ray(int c, int target) {
        Corner& k = corners_[c];
        const Vec2& x = pts_[k.v];
        const Vec2& n = pts_[k.next];
        auto half = [&](const Vec2& r) {
            const int o = orient(x, n, r);
            return (o > 0 || (o == 0 && same_direction(x, n, r))) ? 0 : 1;
        };
        k.rays.push_back(target);
        std::sort(k.rays.begin(), k.rays.end(), [&](int r1, int r2) {
            const int h1 = half(pts_[r1]), h2 = half(pts_[r2]);
            if (h1 != h2) return h1 < h2;
            return orient(x, pts_[r1], pts_[r2]) > 0;
        });
    }

    struct Candidate {
        double d2;
        int target;      // a vertex id, or -1 for a wall foot not yet a vertex
        int wall;        // for a new foot: which wall
        std::size_t wall_edge;
        Vec2 foot;
    };

    /// The free wall edge whose open extent holds foot point f on `wall`, or -1.
    int wall_edge_at(int wall, double t) const {
        const auto& w = walls_[wall];
        auto it = std::upper_bound(w.begin(), w.end(), t, [](double v, const WallEdge& e) { return v < e.lo; });
        if (it == w.begin()) return -1;
        --it;
        return (t > it->lo && t < it->hi) ? static_cast<int>(it - w.begin()) : -1;
    }

    /// Steps 3 (repair false: the paper's rule) and 4 (repair true) for one corner.
    void link_corner(int c, bool repair) {
        if (resolved(c)) return;
        const int v = corners_[c].v;
        const Vec2 x = pts_[v];
        // Candidates come shortest first from a heap fed ring by ring from the vertex grid: a
        // candidate is taken only once every vertex that could be nearer has been pushed.
        std::vector<Candidate> cands;
        const Vec2 feet[4] = {{bounds_.xmin, x.y()}, {bounds_.xmax, x.y()}, {x.x(), bounds_.ymin}, {x.x(), bounds_.ymax}};
        for (int w = 0; w < 4; ++w) {
            if (feet[w] == x) continue;
            const int existing = find_vertex(feet[w]);
            if (existing >= 0) {
                if (existing >= n_boundary_vertices_ && !repair)
                    cands.push_back(Candidate{(feet[w] - x).squaredNorm(), existing, -1, 0, feet[w]});
                continue;
            }
            const int e = wall_edge_at(w, along(w, feet[w]));
            if (e >= 0) cands.push_back(Candidate{(feet[w] - x).squaredNorm(), -1, w, static_cast<std::size_t>(e), feet[w]});
        }
        if (repair)  // the wall feet of earlier links are vertices of the arrangement too
            for (int t = n_boundary_vertices_; t < static_cast<int>(pts_.size()); ++t)
                cands.push_back(Candidate{(pts_[t] - x).squaredNorm(), t, -1, 0, Vec2::Zero()});
        // Shortest first; ties by target id for determinism.
        auto worse = [](const Candidate& a, const Candidate& b) {
            if (a.d2 != b.d2) return a.d2 > b.d2;
            return a.target > b.target;
        };
        std::make_heap(cands.begin(), cands.end(), worse);
        const int ci = vgrid_.cx(x.x()), cj = vgrid_.cy(x.y());
        const int max_ring = std::max({ci, vgrid_.nx - 1 - ci, cj, vgrid_.ny - 1 - cj});
        int ring = -1;
        double safe2 = -1.0;
        auto expand = [&]() {
            ++ring;
            for (int j = cj - ring; j <= cj + ring; ++j) {
                if (j < 0 || j >= vgrid_.ny) continue;
                const bool edge_row = j == cj - ring || j == cj + ring;
                for (int i = ci - ring; i <= ci + ring; i += (edge_row || ring == 0) ? 1 : 2 * ring) {
                    if (i < 0 || i >= vgrid_.nx) continue;
                    for (int t : vgrid_.cell(i, j)) {
                        if (t == v) continue;
                        cands.push_back(Candidate{(pts_[t] - x).squaredNorm(), t, -1, 0, Vec2::Zero()});
                        std::push_heap(cands.begin(), cands.end(), worse);
                    }
                }
            }
            // Every vertex nearer than the covered square's nearest side is in the heap now.
            double safe = std::numeric_limits<double>::infinity();
            if (ci - ring > 0) safe = std::min(safe, x.x() - vgrid_.x(ci - ring));
            if (ci + ring < vgrid_.nx - 1) safe = std::min(safe, vgrid_.x(ci + ring + 1) - x.x());
            if (cj - ring > 0) safe = std::min(safe, x.y() - vgrid_.y(cj - ring));
            if (cj + ring < vgrid_.ny - 1) safe = std::min(safe, vgrid_.y(cj + ring + 1) - x.y());
            safe -= 1e-9 * (vgrid_.cw + vgrid_.ch);
            safe2 = ring >= max_ring ? std::numeric_limits<double>::infinity() : (safe > 0 ? safe * safe : -1.0);
        };
        expand();
        while (!resolved(c)) {
            while (ring < max_ring && (cands.empty() || cands.front().d2 > safe2)) expand();
            if (cands.empty()) break;
            std::pop_heap(cands.begin(), cands.end(), worse);
            const Candidate cand = cands.back();
            cands.pop_back();
            const Vec2 p = cand.target >= 0 ? pts_[cand.target] : cand.foot;
            const bool first = !repair && corners_[c].rays.empty();
            if (!in_gap(c, p, !first)) continue;
            int far_corner = -1;
            if (cand.target >= 0) {
                far_corner = corner_toward(cand.target, x);
                if (far_corner < 0) continue;
            } else {
                const WallEdge& we = walls_[cand.wall][cand.wall_edge];
                if (orient(p, pts_[we.to], x) <= 0) continue;  // cannot happen inside the bounds
            }
            if (!segment_clear(x, p)) continue;
            int t = cand.target;
            if (t < 0) {
                // A new wall foot: a vertex on the wall edge, its wedge the half-plane inside.
                const WallEdge& we = walls_[cand.wall][cand.wall_edge];
                t = vertex_id(p);
                far_corner = static_cast<int>(corners_.size());
                corners_at_[t].push_back(far_corner);
                corners_.push_back(Corner{t, we.to, we.from, {}});
                feet_.push_back({t, {we.from, we.to}});
            }
            links_.push_back(Segment{v, t});
            add_segment(v, t);
            insert_ray(c, t);
            insert_ray(far_corner, v);
        }
    }

    Decomposition extract_faces() {
        Decomposition out;
        // Undirected edges as half-edge pairs (2e: as stored, 2e+1: reversed). Boundary edges are
        // stored with free space on the left; links are free on both sides.
        std::vector<Segment> half;
        std::vector<char> free_side;
        auto add_edge = [&](int a, int b, bool both) {
            half.push_back(Segment{a, b});
            half.push_back(Segment{b, a});
            free_side.push_back(1);
            free_side.push_back(both ? 1 : 0);
        };
        // Wall edges split at the feet of links on them.
        std::map<std::pair<int, int>, std::vector<int>> feet_on;
        for (const auto& f : feet_) feet_on[f.second].push_back(f.first);
        for (const Segment& s : boundary_) {
            auto it = feet_on.find({s.a, s.b});
            if (it == feet_on.end()) {
                add_edge(s.a, s.b, false);
                continue;
            }
            std::vector<int> chain = it->second;
            // Order along the wall from s.a to s.b (exact: compare the coordinate that varies).
            const int w = wall_of(pts_[s.a], pts_[s.b]);
            const bool up = along(w, pts_[s.b]) > along(w, pts_[s.a]);
            std::sort(chain.begin(), chain.end(), [&](int a, int b) {
                return up ? along(w, pts_[a]) < along(w, pts_[b]) : along(w, pts_[a]) > along(w, pts_[b]);
            });
            int prev = s.a;
            for (int f : chain) {
                add_edge(prev, f, false);
                prev = f;
            }
            add_edge(prev, s.b, false);
        }
        const int first_link_half = static_cast<int>(half.size());
        for (const Segment& l : links_) add_edge(l.a, l.b, true);

        // Outgoing half-edges around each vertex, counter-clockwise (exact).
        const std::size_t nv = pts_.size();
        std::vector<std::vector<int>> around(nv);
        for (std::size_t h = 0; h < half.size(); ++h) around[half[h].a].push_back(static_cast<int>(h));
        std::vector<int> pos(half.size(), 0);
        for (std::size_t v = 0; v < nv; ++v) {
            const Vec2& x = pts_[v];
            auto upper = [&](const Vec2& p) { return p.y() > x.y() || (p.y() == x.y() && p.x() > x.x()); };
            std::sort(around[v].begin(), around[v].end(), [&](int h1, int h2) {
                const Vec2& p1 = pts_[half[h1].b];
                const Vec2& p2 = pts_[half[h2].b];
                const bool u1 = upper(p1), u2 = upper(p2);
                if (u1 != u2) return u1;
                return orient(x, p1, p2) > 0;
            });
            for (std::size_t i = 0; i < around[v].size(); ++i) pos[around[v][i]] = static_cast<int>(i);
        }
        // Face on the left: after arriving at x along h, leave by the edge just clockwise of h's twin.
        auto next_of = [&](int h) {
            const int twin = h ^ 1;
            const auto& ring = around[half[h].b];
            const int i = pos[twin];
            return ring[(i + static_cast<int>(ring.size()) - 1) % static_cast<int>(ring.size())];
        };
        std::vector<int> face(half.size(), -1);
        for (std::size_t h0 = 0; h0 < half.size(); ++h0) {
            if (!free_side[h0] || face[h0] != -1) continue;
            std::vector<int> cycle;
            bool all_free = true;
            int h = static_cast<int>(h0);
            const int id = static_cast<int>(out.regions.size());
            do {
                face[h] = id;
                cycle.push_back(h);
                all_free = all_free && free_side[h];
                h = next_of(h);
            } while (h != static_cast<int>(h0) && cycle.size() <= half.size());
            std::vector<Vec2> poly;
            poly.reserve(cycle.size());
            for (int e : cycle) poly.push_back(pts_[half[e].a]);
            // Consistent input gives only closed counter-clockwise cycles of free half-edges; a
            // clockwise one would be an obstacle left without links. Orientation exactly, at the
            // lowest-leftmost vertex (a convex corner of any cycle).
            bool ccw = false;
            if (poly.size() >= 3) {
                const std::size_t n = poly.size();
                std::size_t lo = 0;
                for (std::size_t i = 1; i < n; ++i)
                    if (poly[i].x() < poly[lo].x() || (poly[i].x() == poly[lo].x() && poly[i].y() < poly[lo].y())) lo = i;
                ccw = orient(poly[(lo + n - 1) % n], poly[lo], poly[(lo + 1) % n]) > 0;
            }
            if (!all_free || h != static_cast<int>(h0) || !ccw) {
                for (int e : cycle) face[e] = -2;  // not a region (cannot happen with consistent input)
                continue;
            }
            out.regions.push_back(std::move(poly));
        }
        for (std::size_t l = 0; l < links_.size(); ++l) {
            const int h = first_link_half + 2 * static_cast<int>(l);
            out.free_links.push_back(FreeLink{pts_[links_[l].a], pts_[links_[l].b]});
            const int fa = std::max(face[h], -1), fb = std::max(face[h + 1], -1);
            out.edges.push_back(RegionEdge{std::min(fa, fb), std::max(fa, fb), static_cast<int>(l)});
        }
        out.index_regions();
        return out;
    }

    Bounds bounds_;
    std::vector<std::vector<Vec2>> rings_;
    std::vector<Vec2> pts_;
    std::map<std::pair<double, double>, int> index_;
    std::vector<std::vector<int>> corners_at_;
    std::vector<Corner> corners_;
    std::vector<Segment> boundary_;
    std::vector<WallEdge> walls_[4];
    std::vector<Segment> segs_;
    std::vector<Segment> links_;
    /// Wall feet created for links: (vertex, the wall edge (from, to) it splits).
    std::vector<std::pair<int, std::pair<int, int>>> feet_;
    // A plain member built in the constructor: as a std::optional emplaced in build_boundary, GCC 12
    // at -O2 with ASan warned (-Wmaybe-uninitialized) about destroying the never-engaged optional.
    SegmentGrid grid_;
    PointGrid vgrid_;
    int n_boundary_vertices_ = 0;
};

}  // namespace

Decomposition decompose(const Workspace& workspace, DecompositionStats& stats) {
    stats = DecompositionStats{};
    return Maklink(workspace).run(stats);
}

Decomposition decompose(const Workspace& workspace) {
    DecompositionStats stats;
    return decompose(workspace, stats);
}

namespace {

// A coordinate's cell: clamp(floor((v - lo) * scale), 0, n - 1). Monotone in v (each step is),
// so a value within [a, b] falls in a cell within [cell(a), cell(b)]. NaN goes to cell 0.
int grid_cell(double v, double lo, double scale, int n) {
    const double f = std::floor((v - lo) * scale);
    if (!(f >= 0.0)) return 0;
    return f >= static_cast<double>(n - 1) ? n - 1 : static_cast<int>(f);
}

}  // namespace

void Decomposition::index_regions() {
    region_boxes.clear();
    for (const auto& poly : regions) {
        Bounds box{poly[0].x(), poly[0].y(), poly[0].x(), poly[0].y()};
        for (const Vec2& v : poly) {
            box.xmin = std::min(box.xmin, v.x());
            box.ymin = std::min(box.ymin, v.y());
            box.xmax = std::max(box.xmax, v.x());
            box.ymax = std::max(box.ymax, v.y());
        }
        region_boxes.push_back(box);
    }
    grid = LocateGrid{};
    if (regions.empty()) return;
    Bounds area = region_boxes[0];
    for (const Bounds& b : region_boxes) {
        area.xmin = std::min(area.xmin, b.xmin);
        area.ymin = std::min(area.ymin, b.ymin);
        area.xmax = std::max(area.xmax, b.xmax);
        area.ymax = std::max(area.ymax, b.ymax);
    }
    const double w = area.xmax - area.xmin, h = area.ymax - area.ymin;
    if (!(w > 0.0) || !(h > 0.0) || !std::isfinite(w) || !std::isfinite(h)) return;
    // About two cells a region, square cells, at most 128 a side.
    const double cells = 2.0 * static_cast<double>(regions.size());
    const double side = std::sqrt(w * h / cells);
    grid.nx = std::clamp(static_cast<int>(std::ceil(w / side)), 1, 128);
    grid.ny = std::clamp(static_cast<int>(std::ceil(h / side)), 1, 128);
    grid.sx = static_cast<double>(grid.nx) / w;
    grid.sy = static_cast<double>(grid.ny) / h;
    grid.area = area;
    grid.regions = regions.size();
    const std::size_t n = static_cast<std::size_t>(grid.nx) * static_cast<std::size_t>(grid.ny);
    std::vector<int> count(n + 1, 0);
    auto each_cell = [&](const Bounds& b, auto&& f) {
        const int x0 = grid_cell(b.xmin, area.xmin, grid.sx, grid.nx), x1 = grid_cell(b.xmax, area.xmin, grid.sx, grid.nx);
        const int y0 = grid_cell(b.ymin, area.ymin, grid.sy, grid.ny), y1 = grid_cell(b.ymax, area.ymin, grid.sy, grid.ny);
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) f(static_cast<std::size_t>(y) * static_cast<std::size_t>(grid.nx) + static_cast<std::size_t>(x));
    };
    for (const Bounds& b : region_boxes) each_cell(b, [&](std::size_t c) { ++count[c + 1]; });
    for (std::size_t c = 0; c < n; ++c) count[c + 1] += count[c];
    grid.start = count;
    grid.items.assign(static_cast<std::size_t>(count[n]), 0);
    for (std::size_t r = 0; r < region_boxes.size(); ++r)  // in index order: each cell's list is sorted
        each_cell(region_boxes[r], [&](std::size_t c) { grid.items[static_cast<std::size_t>(count[c]++)] = static_cast<int>(r); });
}

int Decomposition::locate(const Vec2& p) const {
    const bool boxed = region_boxes.size() == regions.size();
    auto holds = [&](std::size_t r) {
        if (boxed) {  // exact: a point outside a region's box is outside the region
            const Bounds& b = region_boxes[r];
            if (p.x() < b.xmin || p.x() > b.xmax || p.y() < b.ymin || p.y() > b.ymax) return false;
        }
        const auto& poly = regions[r];
        bool inside = true;
        for (std::size_t i = 0, n = poly.size(); i < n && inside; ++i)
            inside = orient(poly[i], poly[(i + 1) % n], p) >= 0;
        return inside;
    };
    if (boxed && grid.nx > 0 && grid.regions == regions.size()) {
        // Only the regions listed in p's cell can hold it (their boxes are the only ones that
        // can), in index order: the first that holds it is the linear scan's answer.
        const std::size_t c = static_cast<std::size_t>(grid_cell(p.y(), grid.area.ymin, grid.sy, grid.ny)) *
                                  static_cast<std::size_t>(grid.nx) +
                              static_cast<std::size_t>(grid_cell(p.x(), grid.area.xmin, grid.sx, grid.nx));
        for (int i = grid.start[c]; i < grid.start[c + 1]; ++i)
            if (holds(static_cast<std::size_t>(grid.items[static_cast<std::size_t>(i)]))) return grid.items[static_cast<std::size_t>(i)];
        return -1;
    }
    for (std::size_t r = 0; r < regions.size(); ++r)
        if (holds(r)) return static_cast<int>(r);
    return -1;
}

}  // namespace hgaplan
