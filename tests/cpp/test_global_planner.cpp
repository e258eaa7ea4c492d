// Tests of the global path planner (hgaplan/global/global_planner.hpp): the invariants of the
// decomposition on hand-made degenerate scenes and seeded random ones, the route and the IGs.
// The references are independent of the code under test: point-in-polygon of the input
// obstacles, sampled points, and areas of disjoint obstacles.
#include "hgaplan/errors.hpp"
#include "hgaplan/global/backbone.hpp"
#include "hgaplan/global/global_planner.hpp"

#include "../../cpp/src/global/funnel.hpp"  // detail::PortalTable, private to the library

#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <cmath>
#include <numeric>
#include <random>
#include <set>
#include <vector>

using hgaplan::Bounds;
using hgaplan::Decomposition;
using hgaplan::Polygon;
using hgaplan::Route;
using hgaplan::RouteKind;
using hgaplan::Vec2;
using hgaplan::Workspace;

namespace {

double cross(const Vec2& o, const Vec2& a, const Vec2& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

double area(const std::vector<Vec2>& ring) { return 0.5 * hgaplan::twice_signed_area(ring); }

Workspace make_ws(Bounds b, std::vector<std::vector<Vec2>> obstacles) {
    Workspace ws;
    ws.bounds = b;
    for (std::size_t i = 0; i < obstacles.size(); ++i)
        ws.obstacles.push_back(Polygon{"O" + std::to_string(i), std::move(obstacles[i])});
    return ws;
}

std::vector<Vec2> box(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

double dist_to_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
    const Vec2 d = b - a;
    const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
    return (a + t * d - p).norm();
}

/// Strictly inside some obstacle (by more than tol from its boundary).
bool deep_in_obstacle(const Workspace& ws, const Vec2& p, double tol) {
    for (const auto& o : ws.obstacles) {
        if (!hgaplan::point_in_polygon(o.vertices, p)) continue;
        double dmin = 1e300;
        for (std::size_t i = 0, n = o.vertices.size(); i < n; ++i)
            dmin = std::min(dmin, dist_to_segment(p, o.vertices[i], o.vertices[(i + 1) % n]));
        if (dmin > tol) return true;
    }
    return false;
}

bool strictly_in_region(const std::vector<Vec2>& poly, const Vec2& p, double tol) {
    for (std::size_t i = 0, n = poly.size(); i < n; ++i) {
        const Vec2& a = poly[i];
        const Vec2& b = poly[(i + 1) % n];
        if (cross(a, b, p) <= tol * (b - a).norm()) return false;
    }
    return true;
}

int components(const Decomposition& d) {
    std::vector<int> parent(d.regions.size());
    std::iota(parent.begin(), parent.end(), 0);
    std::function<int(int)> find = [&](int x) { return parent[x] == x ? x : parent[x] = find(parent[x]); };
    for (const auto& e : d.edges) parent[find(e.region_a)] = find(e.region_b);
    std::set<int> roots;
    for (std::size_t r = 0; r < d.regions.size(); ++r) roots.insert(find(static_cast<int>(r)));
    return static_cast<int>(roots.size());
}

/// Every invariant of the issue that can be checked without a polygon-union reference.
/// disjoint_area: the obstacles do not overlap, so the free area is the bounds minus their sum.
void check_invariants(const Workspace& ws, const Decomposition& d, bool disjoint_area, unsigned seed = 1,
                      int samples = 4000) {
    const double scale = ws.bounds.diagonal();
    const double tol = 1e-9 * scale;
    REQUIRE(d.edges.size() == d.free_links.size());
    // Convex, counter-clockwise, positive area.
    for (const auto& poly : d.regions) {
        REQUIRE(poly.size() >= 3);
        CHECK(area(poly) > 0.0);
        for (std::size_t i = 0, n = poly.size(); i < n; ++i)
            CHECK(cross(poly[i], poly[(i + 1) % n], poly[(i + 2) % n]) >= -1e-12 * scale * scale);
    }
    // Each free link is an edge of the two distinct regions it separates, and lies in free space.
    for (std::size_t l = 0; l < d.free_links.size(); ++l) {
        const auto& e = d.edges[l];
        CHECK(e.link == static_cast<int>(l));
        REQUIRE(e.region_a >= 0);
        REQUIRE(e.region_b >= 0);
        CHECK(e.region_a != e.region_b);
        const auto& fl = d.free_links[l];
        CHECK((fl.b - fl.a).norm() > 0.0);
        for (int r : {e.region_a, e.region_b}) {
            const auto& poly = d.regions[r];
            bool found = false;
            for (std::size_t i = 0, n = poly.size(); i < n; ++i) {
                const Vec2& a = poly[i];
                const Vec2& b = poly[(i + 1) % n];
                found = found || (a == fl.a && b == fl.b) || (a == fl.b && b == fl.a);
            }
            CHECK(found);
        }
        for (int k = 1; k < 64; ++k) CHECK_FALSE(deep_in_obstacle(ws, fl.a + (k / 64.0) * (fl.b - fl.a), tol));
    }
    // Every obstacle vertex on the free-space boundary is a region vertex: no obstacle is left
    // as a hole inside a region, however small.
    std::set<std::pair<double, double>> region_vertices;
    for (const auto& poly : d.regions)
        for (const Vec2& p : poly) region_vertices.insert({p.x(), p.y()});
    auto touches_free_space = [&](const Vec2& p) {
        for (int k = 0; k < 32; ++k) {
            const double a = (k + 0.5) * M_PI / 16;
            const Vec2 q = p + 1e-7 * scale * Vec2(std::cos(a), std::sin(a));
            if (ws.bounds.strictly_contains(q) && !ws.point_in_obstacle(q)) return true;
        }
        return false;
    };
    for (const auto& o : ws.obstacles)
        for (const Vec2& p : o.vertices)
            if (ws.bounds.contains(p) && !deep_in_obstacle(ws, p, 0.0) && touches_free_space(p))
                CHECK(region_vertices.count({p.x(), p.y()}) == 1);
    // Free links never cross (proper crossings of their open segments).
    for (std::size_t i = 0; i < d.free_links.size(); ++i) {
        for (std::size_t j = i + 1; j < d.free_links.size(); ++j) {
            const auto& p = d.free_links[i];
            const auto& q = d.free_links[j];
            const double d1 = cross(p.a, p.b, q.a), d2 = cross(p.a, p.b, q.b);
            const double d3 = cross(q.a, q.b, p.a), d4 = cross(q.a, q.b, p.b);
            const bool proper = ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
            CHECK_FALSE(proper);
        }
    }
    // Areas add up to the free area.
    double sum = 0.0;
    for (const auto& poly : d.regions) sum += area(poly);
    if (disjoint_area) {
        double free_area = ws.bounds.width() * ws.bounds.height();
        for (const auto& o : ws.obstacles) free_area -= std::abs(area(o.vertices));
        CHECK(sum == doctest::Approx(free_area).epsilon(1e-9));
    }
    // Sampled points: a point in free space lies in a region, in at most one region's interior,
    // and a point in a region's interior is in no obstacle.
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> ux(ws.bounds.xmin, ws.bounds.xmax), uy(ws.bounds.ymin, ws.bounds.ymax);
    for (int s = 0; s < samples; ++s) {
        const Vec2 p(ux(rng), uy(rng));
        const bool in_obstacle = ws.point_in_obstacle(p);
        int strict = 0;
        for (const auto& poly : d.regions) strict += strictly_in_region(poly, p, tol) ? 1 : 0;
        CHECK(strict <= 1);
        if (strict == 1) CHECK_FALSE(in_obstacle);
        if (!in_obstacle) CHECK(d.locate(p) >= 0);
        if (in_obstacle && deep_in_obstacle(ws, p, tol)) CHECK(d.locate(p) == -1);
    }
}

void check_route(const Workspace& ws, const Decomposition& d, const Route& r, const Vec2& start, const Vec2& goal) {
    const double tol = 1e-9 * ws.bounds.diagonal();
    REQUIRE(r.points.size() == r.links.size() + 2);
    CHECK(r.regions.size() == r.links.size() + 1);
    CHECK(r.points.front() == start);
    CHECK(r.points.back() == goal);
    double len = 0.0;
    for (std::size_t i = 1; i < r.points.size(); ++i) {
        len += (r.points[i] - r.points[i - 1]).norm();
        for (int k = 0; k <= 32; ++k)
            CHECK_FALSE(deep_in_obstacle(ws, r.points[i - 1] + (k / 32.0) * (r.points[i] - r.points[i - 1]), tol));
    }
    CHECK(r.length == doctest::Approx(len).epsilon(1e-12));
    for (std::size_t i = 0; i < r.links.size(); ++i) {
        const auto& fl = d.free_links[r.links[i]];
        CHECK(dist_to_segment(r.points[i + 1], fl.a, fl.b) <= tol);
        const auto& e = d.edges[r.links[i]];
        const int from = r.regions[i], to = r.regions[i + 1];
        CHECK(((e.region_a == from && e.region_b == to) || (e.region_a == to && e.region_b == from)));
    }
}

Bounds paper_bounds() { return Bounds{-7.0, -1.0, 7.0, 7.0}; }

Workspace paper_scene() {
    return make_ws(paper_bounds(), {box(-5, 2, -3, 4), {{-1, 3}, {1, 3}, {0, 5.5}}, box(2, 1, 4, 3)});
}

/// A random simple polygon: star-shaped around c (non-convex when jagged), or convex.
std::vector<Vec2> random_polygon(std::mt19937_64& rng, const Vec2& c, double radius, bool convex, int n) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    // Jittered even angles: every angular gap is under 180 degrees, so the ring is simple.
    std::vector<double> angles(n);
    const double phase = u(rng) * 2.0 * M_PI;
    for (int i = 0; i < n; ++i) angles[i] = phase + (i + 0.8 * u(rng)) * 2.0 * M_PI / n;
    std::vector<Vec2> ring;
    for (int i = 0; i < n; ++i) {
        const double r = convex ? radius : radius * (0.3 + 0.7 * u(rng));
        ring.push_back(c + r * Vec2(std::cos(angles[i]), std::sin(angles[i])));
    }
    if (u(rng) < 0.5) std::reverse(ring.begin(), ring.end());
    return ring;
}

Workspace random_scene(unsigned seed, int n_obstacles, bool allow_overlap, double radius = 0.8) {
    std::mt19937_64 rng(seed);
    Bounds b{0.0, 0.0, 10.0, 8.0};
    std::uniform_real_distribution<double> ux(b.xmin + radius, b.xmax - radius), uy(b.ymin + radius, b.ymax - radius);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<std::vector<Vec2>> obstacles;
    std::vector<std::pair<Vec2, double>> discs;
    int tries = 0;
    while (static_cast<int>(obstacles.size()) < n_obstacles && tries++ < 10000) {
        const double r = radius * (0.4 + 0.6 * u(rng));
        const Vec2 c(ux(rng), uy(rng));
        bool clash = false;
        for (const auto& [c2, r2] : discs) clash = clash || (c - c2).norm() < r + r2;
        if (clash && !allow_overlap) continue;
        discs.push_back({c, r});
        obstacles.push_back(random_polygon(rng, c, r, u(rng) < 0.5, 3 + static_cast<int>(u(rng) * 9)));
    }
    return make_ws(b, obstacles);
}

}  // namespace

TEST_CASE("empty workspace is one region without links") {
    const Workspace ws = make_ws(paper_bounds(), {});
    const Decomposition d = hgaplan::decompose(ws);
    CHECK(d.free_links.empty());
    REQUIRE(d.regions.size() == 1);
    CHECK(area(d.regions[0]) == doctest::Approx(14.0 * 8.0));
    CHECK(d.locate({0, 0}) == 0);
    CHECK(d.locate({7, 7}) == 0);  // the boundary counts
    CHECK(d.locate({8, 0}) == -1);
}

TEST_CASE("paper-like scene with three obstacles") {
    const Workspace ws = paper_scene();
    const Decomposition d = hgaplan::decompose(ws);
    check_invariants(ws, d, true);
    CHECK(components(d) == 1);
    CHECK(d.locate({-4, 3}) == -1);
    const Vec2 start(0.3, 0.1), goal(-3.5, 4.5);
    for (RouteKind kind : {RouteKind::midpoint, RouteKind::optimised}) {
        const auto r = hgaplan::find_route(d, start, goal, kind);
        REQUIRE(r.has_value());
        check_route(ws, d, *r, start, goal);
    }
    const auto mid = hgaplan::find_route(d, start, goal, RouteKind::midpoint);
    const auto opt = hgaplan::find_route(d, start, goal, RouteKind::optimised);
    CHECK(opt->links == mid->links);
    CHECK(opt->length <= mid->length);
    CHECK(opt->length >= (goal - start).norm());
}

TEST_CASE("each convex obstacle corner gets a link, reflex and collinear vertices need none") {
    SUBCASE("U-shaped obstacle") {
        const Workspace ws = make_ws(paper_bounds(), {{{-2, 1}, {2, 1}, {2, 4}, {1, 4}, {1, 2}, {-1, 2}, {-1, 4}, {-2, 4}}});
        const Decomposition d = hgaplan::decompose(ws);
        check_invariants(ws, d, true);
        // The pocket between the arms is closed by the link between the arm tips (same obstacle).
        bool pocket = false;
        for (const auto& l : d.free_links)
            pocket = pocket || ((l.a == Vec2(1, 4) && l.b == Vec2(-1, 4)) || (l.b == Vec2(1, 4) && l.a == Vec2(-1, 4)));
        CHECK(pocket);
        CHECK(d.locate({0, 3}) >= 0);
        const auto r = hgaplan::find_route(d, {0, 3}, {0, 6}, RouteKind::optimised);
        REQUIRE(r);
        check_route(ws, d, *r, {0, 3}, {0, 6});
    }
    SUBCASE("collinear vertices on the edges") {
        const Workspace ws = make_ws(paper_bounds(), {{{0, 0}, {1, 0}, {2, 0}, {2, 1}, {2, 2}, {1, 2}, {0, 2}, {0, 1}}});
        const Decomposition d = hgaplan::decompose(ws);
        check_invariants(ws, d, true);
        for (const auto& l : d.free_links) {  // only the four corners carry links
            const Vec2& v = (l.a.x() >= 0 && l.a.x() <= 2 && l.a.y() >= 0 && l.a.y() <= 2) ? l.a : l.b;
            CHECK(((v.x() == 0 || v.x() == 2) && (v.y() == 0 || v.y() == 2)));
        }
    }
}

TEST_CASE("degenerate but valid input") {
    SUBCASE("obstacles touching along an edge and at a vertex") {
        const Workspace ws = make_ws(paper_bounds(), {box(0, 0, 1, 1), box(1, 0, 2, 1), box(2, 1, 3, 2)});
        check_invariants(ws, hgaplan::decompose(ws), true);
    }
    SUBCASE("a checkerboard: obstacles touching only at vertices") {
        const Workspace ws = make_ws(paper_bounds(), {box(0, 0, 1, 1), box(1, 1, 2, 2), box(0, 2, 1, 3), box(2, 0, 3, 1),
                                                      box(2, 2, 3, 3), box(3, 3, 4, 4)});
        const Decomposition d = hgaplan::decompose(ws);
        check_invariants(ws, d, true);
        CHECK(components(d) == 1);
        CHECK(d.locate({1.5, 0.5}) != d.locate({1.5, 2.5}));
    }
    SUBCASE("overlapping obstacles are merged") {
        const Workspace ws = make_ws(paper_bounds(), {box(0, 0, 2, 2), box(1, 1, 3, 3), {{1.5, -0.5}, {2.5, 0.5}, {0.5, 0.5}}});
        const Decomposition d = hgaplan::decompose(ws);
        check_invariants(ws, d, false);
        for (const auto& l : d.free_links) {
            CHECK_FALSE(deep_in_obstacle(ws, 0.5 * (l.a + l.b), 1e-9));
        }
    }
    SUBCASE("obstacle touching the walls, and one filling a corner") {
        const Workspace ws = make_ws(paper_bounds(), {box(0, -1, 1, 0), box(6, 5, 7, 7), {{-7, 2}, {-6, 3}, {-7, 4}}});
        check_invariants(ws, hgaplan::decompose(ws), true);
    }
    SUBCASE("an obstacle crossing a wall is clipped (raw input the validator would reject)") {
        const Workspace ws = make_ws(paper_bounds(), {{{-8, 2}, {-5, 2.5}, {-6, 4}}, box(6.5, 6.5, 9, 9)});
        const Decomposition d = hgaplan::decompose(ws);
        check_invariants(ws, d, false);
        double sum = 0.0;
        for (const auto& poly : d.regions) sum += area(poly);
        // Only the parts inside count: the box's 0.5 x 0.5 corner and part of the triangle (area 2.5).
        CHECK(sum < 14.0 * 8.0 - 0.25 - 1.0);
        CHECK(sum > 14.0 * 8.0 - 0.25 - 2.5);
    }
    SUBCASE("exactly aligned vertices") {
        const Workspace ws = make_ws(paper_bounds(), {box(-4, 0, -3, 1), box(-1, 0, 0, 1), box(2, 0, 3, 1), box(-1, 3, 0, 4)});
        check_invariants(ws, hgaplan::decompose(ws), true);
    }
    SUBCASE("a vertex exactly on another obstacle's perpendicular to a wall") {
        const Workspace ws = make_ws(paper_bounds(), {box(0, 0, 1, 1), box(0, 3, 1, 4), box(-3, 5, 0, 6)});
        check_invariants(ws, hgaplan::decompose(ws), true);
    }
    SUBCASE("a tiny obstacle far from the origin still gets its links") {
        const Workspace ws = make_ws(Bounds{0, 0, 1000, 1000}, {box(500, 500, 500 + 1e-9, 500 + 1e-9), box(1, 1, 2, 2)});
        hgaplan::DecompositionStats stats;
        const Decomposition d = hgaplan::decompose(ws, stats);
        CHECK(stats.reflex_corners == 8);
        CHECK(stats.unresolved_corners == 0);
        CHECK(d.free_links.size() >= 4);  // a link can serve a corner at each end
        check_invariants(ws, d, true, 7, 200);
    }
    SUBCASE("clockwise input and repeated vertices") {
        const Workspace ws = make_ws(paper_bounds(), {{{0, 0}, {0, 1}, {0, 1}, {1, 1}, {1, 0}, {0, 0}}});
        check_invariants(ws, hgaplan::decompose(ws), true);
    }
}

TEST_CASE("disconnected free space gives a disconnected graph and no route") {
    SUBCASE("a barrier from wall to wall") {
        const Workspace ws = make_ws(paper_bounds(), {box(-7, 3, 7, 3.5), box(-2, 0, -1, 1)});
        const Decomposition d = hgaplan::decompose(ws);
        check_invariants(ws, d, true);
        CHECK(components(d) == 2);
        CHECK_FALSE(hgaplan::find_route(d, {0, 0}, {0, 5}, RouteKind::midpoint).has_value());
        const auto p = hgaplan::plan_global_path(ws, {0, 0}, {0, 5}, RouteKind::midpoint, 0.5);
        CHECK_FALSE(p.found());
        CHECK(p.start_region >= 0);
        CHECK(p.goal_region >= 0);
        CHECK(p.intermediate_goals.empty());
    }
    SUBCASE("an enclosed pocket made by overlapping bars") {
        const Workspace ws =
            make_ws(paper_bounds(), {box(-3, 0, 3, 1), box(-3, 4, 3, 5), box(-3, 0, -2, 5), box(2, 0, 3, 5)});
        const Decomposition d = hgaplan::decompose(ws);
        check_invariants(ws, d, false);
        CHECK(components(d) == 2);
        CHECK_FALSE(hgaplan::find_route(d, {0, 2.5}, {5, 6}, RouteKind::optimised).has_value());
        CHECK(hgaplan::find_route(d, {-1.5, 1.5}, {1.5, 3.5}, RouteKind::optimised).has_value());
        double sum = 0.0;
        for (const auto& poly : d.regions) sum += area(poly);
        CHECK(sum == doctest::Approx(14.0 * 8.0 - (6 * 5 - 4 * 3)).epsilon(1e-12));
    }
    SUBCASE("start or goal in an obstacle") {
        const Workspace ws = paper_scene();
        const Decomposition d = hgaplan::decompose(ws);
        CHECK_FALSE(hgaplan::find_route(d, {-4, 3}, {0, 0}, RouteKind::midpoint).has_value());
        CHECK_FALSE(hgaplan::find_route(d, {0, 0}, {3, 2}, RouteKind::midpoint).has_value());
        CHECK_FALSE(hgaplan::find_route(d, {0, 0}, {30, 2}, RouteKind::midpoint).has_value());
        CHECK_FALSE(hgaplan::plan_global_path(ws, {0, 0}, {3, 2}, RouteKind::midpoint, 1.0).found());
    }
}

TEST_CASE("seeded random scenes keep every invariant") {
    for (unsigned seed = 1; seed <= 30; ++seed) {
        CAPTURE(seed);
        const bool overlap = seed % 2 == 0;
        const Workspace ws = random_scene(seed, 4 + static_cast<int>(seed % 12), overlap);
        const Decomposition d = hgaplan::decompose(ws);
        check_invariants(ws, d, !overlap, seed, 1500);
        std::mt19937_64 rng(seed * 7919);
        std::uniform_real_distribution<double> ux(0, 10), uy(0, 8);
        for (int q = 0; q < 5; ++q) {
            const Vec2 s(ux(rng), uy(rng)), g(ux(rng), uy(rng));
            if (ws.point_in_obstacle(s) || ws.point_in_obstacle(g)) continue;
            const auto mid = hgaplan::find_route(d, s, g, RouteKind::midpoint);
            const auto opt = hgaplan::find_route(d, s, g, RouteKind::optimised);
            REQUIRE(mid.has_value() == opt.has_value());
            if (!mid) continue;
            check_route(ws, d, *mid, s, g);
            check_route(ws, d, *opt, s, g);
            CHECK(opt->links == mid->links);
            CHECK(opt->length <= mid->length);
        }
    }
}

TEST_CASE("locate through the region grid answers as the scan of every region does") {
    // The reference: the same decomposition without its grid (locate then tests every region in
    // index order). Points on shared links and vertices have more than one region and must get the
    // lowest index; points on the grid's cell edges and outside the bounds are included.
    for (unsigned seed = 1; seed <= 12; ++seed) {
        CAPTURE(seed);
        const Workspace ws = random_scene(seed, 4 + static_cast<int>(seed % 12), seed % 2 == 0);
        const Decomposition d = hgaplan::decompose(ws);
        REQUIRE(d.grid.nx > 0);
        REQUIRE(d.grid.ny > 0);
        REQUIRE(d.grid.nx * d.grid.ny > 1);
        Decomposition scan = d;
        scan.grid = Decomposition::LocateGrid{};
        std::vector<Vec2> points;
        std::mt19937_64 rng(seed * 104729);
        std::uniform_real_distribution<double> ux(-1, 11), uy(-1, 9);
        for (int i = 0; i < 2000; ++i) points.emplace_back(ux(rng), uy(rng));
        for (const auto& poly : d.regions)
            for (const Vec2& v : poly) points.push_back(v);
        for (const auto& l : d.free_links) {
            points.push_back(l.a);
            points.push_back(l.b);
            points.push_back(0.5 * (l.a + l.b));
        }
        for (int i = 0; i <= d.grid.nx; ++i)
            for (int j = 0; j <= d.grid.ny; ++j)
                points.emplace_back(d.grid.area.xmin + i / d.grid.sx, d.grid.area.ymin + j / d.grid.sy);
        int shared = 0;
        for (const Vec2& p : points) {
            const int r = d.locate(p);
            CHECK(r == scan.locate(p));
            if (r >= 0) {
                int holders = 0;
                for (std::size_t k = 0; k < d.regions.size(); ++k) {
                    bool inside = true;
                    const auto& poly = d.regions[k];
                    for (std::size_t i = 0; i < poly.size() && inside; ++i)
                        inside = cross(poly[i], poly[(i + 1) % poly.size()], p) >= 0;
                    holders += inside ? 1 : 0;
                }
                shared += holders > 1 ? 1 : 0;
            }
        }
        CHECK(shared > 0);  // the lowest-index rule was exercised
    }
}

TEST_CASE("taut lengths through a portal table are those computed afresh, bit for bit") {
    // Channels of polylines along routes between random free points, each measured to its end twice over: by taut_path, each portal worked
    // out again (the reference) and from the table, warm after the first channels (both sides of
    // a link are met: the polylines wander back and forth).
    for (unsigned seed = 1; seed <= 8; ++seed) {
        CAPTURE(seed);
        const Workspace ws = random_scene(seed, 6 + static_cast<int>(seed % 8), seed % 2 == 0);
        const Decomposition d = hgaplan::decompose(ws);
        for (double margin : {0.0, 0.1}) {
            hgaplan::detail::PortalTable table(d, margin);
            hgaplan::detail::FunnelScratch tabled;
            std::mt19937_64 rng(seed * 15485863ULL);
            std::uniform_real_distribution<double> ux(0, 10), uy(0, 8);
            auto free_point = [&] {
                for (;;) {
                    const Vec2 p(ux(rng), uy(rng));
                    if (!ws.point_in_obstacle(p) && d.locate(p) >= 0) return p;
                }
            };
            int crossed = 0;
            for (int trial = 0; trial < 60; ++trial) {
                // Through three free points along routes (in free space), back and forth.
                std::vector<Vec2> points{free_point()};
                for (int leg = 0; leg < 2; ++leg) {
                    const auto r = hgaplan::find_route(d, points.back(), free_point(), RouteKind::midpoint);
                    if (r) points.insert(points.end(), r->points.begin() + 1, r->points.end());
                }
                const std::optional<hgaplan::Channel> c = hgaplan::channel_of_polyline(d, points);
                if (!c) continue;
                crossed += static_cast<int>(c->links.size());
                const double a = hgaplan::path_length(hgaplan::taut_path(d, *c, points.front(), points.back(), margin));
                const double b = hgaplan::detail::taut_length(*c, points.front(), points.back(), table, tabled);
                CHECK(a == b);
                CHECK(hgaplan::detail::taut_length(*c, points.front(), points.back(), table, tabled) == a);
            }
            CHECK(crossed > 50);
        }
    }
}

TEST_CASE("dense random scenes with many overlaps") {
    for (unsigned seed = 100; seed < 160; ++seed) {
        CAPTURE(seed);
        const bool overlap = seed % 3 != 0;
        const Workspace ws = random_scene(seed, 10 + static_cast<int>(seed % 30), overlap, 0.6 + (seed % 5) * 0.3);
        hgaplan::DecompositionStats stats;
        const Decomposition d = hgaplan::decompose(ws, stats);
        check_invariants(ws, d, !overlap, seed, 600);
        CHECK(stats.unresolved_corners == 0);
        CHECK(stats.paper_links + stats.repair_links == d.free_links.size());
        CHECK(stats.reflex_corners <= stats.corners);
        CHECK(stats.reflex_corners <= 2 * d.free_links.size());  // each has a link, a link has two ends
    }
}

TEST_CASE("the optimised route is the exact optimum over the crossing points") {
    // Corridor of links: compare with a brute-force search over each crossing (two links).
    const Workspace ws = make_ws(paper_bounds(), {box(-2, 1, 2, 6)});
    const Decomposition d = hgaplan::decompose(ws);
    const Vec2 s(-5, 5), g(5, 5);
    const auto opt = hgaplan::find_route(d, s, g, RouteKind::optimised, 0.0);
    REQUIRE(opt);
    check_route(ws, d, *opt, s, g);
    // The shortest path around the box passes its bottom (or top) corners, unless the walls cut in:
    // with margin 0 the route is at least as short as any polyline through the same links' points.
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int trial = 0; trial < 2000; ++trial) {
        std::vector<Vec2> pts{s};
        for (int l : opt->links) {
            const auto& fl = d.free_links[l];
            pts.push_back(fl.a + u(rng) * (fl.b - fl.a));
        }
        pts.push_back(g);
        double len = 0.0;
        for (std::size_t i = 1; i < pts.size(); ++i) len += (pts[i] - pts[i - 1]).norm();
        CHECK(opt->length <= len + 1e-12);
    }
    CHECK_THROWS_AS(hgaplan::find_route(d, s, g, RouteKind::optimised, 0.5), hgaplan::ScenarioError);
    // With margin 0 the optimum is the geodesic: taut around the box's corners on its side.
    double y = 0.0;
    for (const Vec2& p : opt->points) y += p.y() / static_cast<double>(opt->points.size());
    const double over = 2.0 * std::hypot(3.0, 1.0) + 4.0, under = 2.0 * std::hypot(3.0, 4.0) + 4.0;
    CHECK(opt->length == doctest::Approx(y > 3.5 ? over : under).epsilon(1e-12));
}

TEST_CASE("an optimised route with a clear line of sight is the straight segment") {
    const Workspace ws = make_ws(paper_bounds(), {box(-6, 5, -5, 6), box(5, -0.5, 6, 0.5), box(-1, 5.5, 1, 6.5)});
    const Decomposition d = hgaplan::decompose(ws);
    const Vec2 s(-6.5, 0.0), g(6.5, 4.0);
    const auto opt = hgaplan::find_route(d, s, g, RouteKind::optimised, 0.0);
    const auto mid = hgaplan::find_route(d, s, g, RouteKind::midpoint);
    REQUIRE(opt);
    if (!opt->links.empty()) CHECK(mid->length > opt->length);
    // Exact up to rounding, unless the link sequence of the midpoint route bends around something.
    CHECK(opt->length <= mid->length);
    CHECK(opt->length >= (g - s).norm() * (1 - 1e-12));
    bool straight_possible = true;
    for (int l : opt->links) {
        const auto& fl = d.free_links[l];
        const double c1 = cross(s, g, fl.a), c2 = cross(s, g, fl.b);
        straight_possible = straight_possible && ((c1 <= 0 && c2 >= 0) || (c1 >= 0 && c2 <= 0));
    }
    REQUIRE(straight_possible);  // in this scene the midpoint route's links all cross the segment
    CHECK(opt->length == doctest::Approx((g - s).norm()).epsilon(1e-12));
}

TEST_CASE("start and goal in one region: the straight segment") {
    const Decomposition d = hgaplan::decompose(make_ws(paper_bounds(), {}));
    const auto r = hgaplan::find_route(d, {0, 0}, {3, 4}, RouteKind::optimised);
    REQUIRE(r);
    CHECK(r->links.empty());
    CHECK(r->points.size() == 2);
    CHECK(r->length == doctest::Approx(5.0));
}

TEST_CASE("intermediate goals") {
    Route r;
    r.points = {{0, 0}, {3, 0}, {3, 4}};
    r.length = 7;
    const auto igs = hgaplan::intermediate_goals(r, 1.0);
    REQUIRE(igs.size() == 7);
    CHECK(igs.back() == Vec2(3, 4));
    CHECK((igs[0] - Vec2(1, 0)).norm() < 1e-12);
    CHECK((igs[3] - Vec2(3, 1)).norm() < 1e-12);
    const auto coarse = hgaplan::intermediate_goals(r, 2.5);  // ceil(7 / 2.5) = 3 equal steps
    REQUIRE(coarse.size() == 3);
    CHECK(coarse.back() == Vec2(3, 4));
    CHECK(hgaplan::intermediate_goals(r, 100.0).size() == 1);
    CHECK(hgaplan::intermediate_goals(Route{}, 1.0).empty());
    CHECK_THROWS_AS(hgaplan::intermediate_goals(r, 0.0), hgaplan::ScenarioError);
    CHECK_THROWS_AS(hgaplan::intermediate_goals(r, -1.0), hgaplan::ScenarioError);
    CHECK_THROWS_AS(hgaplan::intermediate_goals(r, std::nan("")), hgaplan::ScenarioError);
    CHECK_THROWS_AS(hgaplan::intermediate_goals(r, 1e-9), hgaplan::ScenarioError);

    const Workspace ws = paper_scene();
    const auto p = hgaplan::plan_global_path(ws, {0.3, 0.1}, {-3.5, 4.5}, RouteKind::optimised, 0.4);
    REQUIRE(p.found());
    CHECK(p.intermediate_goals.back() == Vec2(-3.5, 4.5));
    Vec2 prev = p.route.points.front();
    for (const Vec2& ig : p.intermediate_goals) {
        CHECK(p.decomposition.locate(ig) >= 0);
        CHECK_FALSE(deep_in_obstacle(ws, ig, 1e-9));
        CHECK((ig - prev).norm() <= 0.4 + 1e-9);
        prev = ig;
    }
    CHECK_THROWS_AS(hgaplan::plan_global_path(ws, {0, 0}, {1, 1}, RouteKind::midpoint, 0.0), hgaplan::ScenarioError);
}

TEST_CASE("bad obstacles are rejected with the obstacle named") {
    CHECK_THROWS_WITH_AS(hgaplan::decompose(make_ws(paper_bounds(), {{{0, 0}, {1, 1}}})),
                         doctest::Contains("obstacles[0]"), hgaplan::ScenarioError);
    CHECK_THROWS_WITH_AS(hgaplan::decompose(make_ws(paper_bounds(), {box(0, 0, 1, 1), {{0, 0}, {1, 1}, {1, 0}, {0, 1}}})),
                         doctest::Contains("obstacles[1]"), hgaplan::ScenarioError);
    CHECK_THROWS_WITH_AS(hgaplan::decompose(make_ws(paper_bounds(), {{{0, 0}, {1, 1}, {2, 2}}})),
                         doctest::Contains("zero area"), hgaplan::ScenarioError);
}

TEST_CASE("the decomposition does not depend on the scene's scale") {
    // Scaling by powers of two is exact, so exact predicates must give the same links.
    const Workspace base = random_scene(21, 14, true);
    const Decomposition d0 = hgaplan::decompose(base);
    for (double k : {std::ldexp(1.0, -20), std::ldexp(1.0, -7), std::ldexp(1.0, 12), std::ldexp(1.0, 30)}) {
        CAPTURE(k);
        Workspace ws = base;
        ws.bounds = Bounds{base.bounds.xmin * k, base.bounds.ymin * k, base.bounds.xmax * k, base.bounds.ymax * k};
        for (auto& o : ws.obstacles)
            for (auto& v : o.vertices) v *= k;
        const Decomposition d = hgaplan::decompose(ws);
        REQUIRE(d.free_links.size() == d0.free_links.size());
        CHECK(d.regions.size() == d0.regions.size());
        for (std::size_t i = 0; i < d.free_links.size(); ++i) {
            CHECK(d.free_links[i].a == d0.free_links[i].a * k);
            CHECK(d.free_links[i].b == d0.free_links[i].b * k);
        }
        check_invariants(ws, d, false, 3, 300);
    }
    // And a decimal scale (inexact), checked by the invariants alone.
    Workspace ws = base;
    ws.bounds = Bounds{0, 0, 10e-3, 8e-3};
    for (auto& o : ws.obstacles)
        for (auto& v : o.vertices) v *= 1e-3;
    check_invariants(ws, hgaplan::decompose(ws), false, 4, 300);
}

TEST_CASE("same input gives the same decomposition") {
    const Workspace ws = random_scene(11, 12, true);
    const Decomposition a = hgaplan::decompose(ws), b = hgaplan::decompose(ws);
    REQUIRE(a.free_links.size() == b.free_links.size());
    for (std::size_t i = 0; i < a.free_links.size(); ++i) {
        CHECK(a.free_links[i].a == b.free_links[i].a);
        CHECK(a.free_links[i].b == b.free_links[i].b);
    }
    CHECK(a.regions.size() == b.regions.size());
}

// Correctness at size only: the time is benchmarks/bench_decompose.py's to track (1 s target),
// not a ctest assertion that a loaded machine could fail.
TEST_CASE("1000 obstacle vertices decompose into a valid decomposition") {
    std::mt19937_64 rng(5);
    std::vector<std::vector<Vec2>> obstacles;
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int total = 0;
    while (total < 1000) {
        const Vec2 c(1 + 98 * u(rng), 1 + 98 * u(rng));
        obstacles.push_back(random_polygon(rng, c, 0.5 + u(rng), u(rng) < 0.5, 10));
        total += 10;
    }
    const Workspace ws = make_ws(Bounds{0, 0, 100, 100}, obstacles);
    const Decomposition d = hgaplan::decompose(ws);
    MESSAGE("1000 vertices: " << d.free_links.size() << " links, " << d.regions.size() << " regions");
    check_invariants(ws, d, false, 5, 500);
}
