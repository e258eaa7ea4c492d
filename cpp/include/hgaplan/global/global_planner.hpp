#pragma once
/// @file
/// The global path planner (GPP, the paper's section 2): MAKLINK free-link decomposition of the
/// workspace into convex free regions, the free-space graph, the end-effector route from the
/// start's region to the goal's, and its intermediate goals.
#include "hgaplan/geometry/workspace.hpp"
#include "hgaplan/global/options.hpp"

#include <optional>
#include <string>
#include <vector>

namespace hgaplan {

/// A free link: a segment in free space joining two obstacle vertices, or a vertex and a wall.
struct FreeLink {
    Vec2 a;
    Vec2 b;
};

/// One edge of the free-space graph G: the free link shared by two regions.
struct RegionEdge {
    int region_a = -1;
    int region_b = -1;
    int link = -1;
};

/// The free space cut into convex regions by free links (the paper's Figures 2 and 3).
struct Decomposition {
    std::vector<FreeLink> free_links;
    /// Convex regions, vertices counter-clockwise. Graph vertices.
    std::vector<std::vector<Vec2>> regions;
    /// Graph edges: one per free link.
    std::vector<RegionEdge> edges;
    /// Per region, its vertices' bounding box (decompose fills it; when its size is not that of
    /// regions, locate tests every region): the body route's search locates thousands of points.
    std::vector<Bounds> region_boxes;
    /// A uniform grid over the regions' boxes, for locate (index_regions fills it): cell c lists,
    /// in index order, the regions whose box meets it (items[start[c]] .. items[start[c + 1]]).
    /// A point's cell is found by the same rounding as a box's, so every region whose box holds
    /// the point is listed in its cell, and locate gives the answer the linear scan gives.
    struct LocateGrid {
        Bounds area;              // the union of the regions' boxes
        int nx = 0, ny = 0;       // cells across and up; 0: no grid (locate scans every region)
        double sx = 0.0, sy = 0.0;  // cells per unit of x and of y
        std::size_t regions = 0;  // regions.size() when it was made (another size: not used)
        std::vector<int> start;   // nx * ny + 1 offsets into items
        std::vector<int> items;
    } grid;

    /// Fills region_boxes and grid from regions (decompose calls it).
    void index_regions();

    /// The region whose closed area holds p (the lowest index if p is on a shared link), or -1
    /// when p is in an obstacle or outside the bounds.
    int locate(const Vec2& p) const;
};

/// The end-effector route (the paper's Figure 4).
struct Route {
    /// Regions visited, start region first.
    std::vector<int> regions;
    /// Free links crossed, in order (indices into Decomposition::free_links).
    std::vector<int> links;
    /// The polyline: start point, one crossing point per link, goal point.
    std::vector<Vec2> points;
    /// Length of the polyline.
    double length = 0.0;
};

/// Everything the GPP produces for one query.
struct GlobalPath {
    Decomposition decomposition;
    int start_region = -1;
    int goal_region = -1;
    /// Empty (no points) when the goal's region is not connected to the start's.
    Route route;
    /// IG_1..IG_n along the route; IG_n is the goal itself.
    std::vector<Vec2> intermediate_goals;
    bool found() const { return !route.points.empty(); }
};

/// Cuts the free space of a (valid) workspace into convex regions with MAKLINK free links.
/// Overlapping or touching obstacles are merged first (exact Boolean operations); obstacles may
/// reach the walls. Each convex obstacle corner (a free-space angle over 180 degrees) gets the
/// paper's links: the shortest valid one, then the shortest ones dividing any angle still over
/// 180 degrees; links join vertices of the free space or a vertex and its perpendicular foot on a
/// wall, lie strictly in free space and never cross. Every region is convex, counter-clockwise;
/// regions of different free components share no link. Orientation and intersection decisions
/// are exact; union vertices where obstacle edges cross are rounded to double once.
/// Deterministic; thread-safe (no shared state). About 20 ms for 1000 obstacle vertices.
/// @throws ScenarioError naming the obstacle when one has fewer than 3 distinct vertices, zero
/// area or crossing edges, or when the bounds are not a proper rectangle.
Decomposition decompose(const Workspace& workspace);

/// What decompose() did, for tests and benchmarks.
struct DecompositionStats {
    /// Corners of the free-space boundary (a vertex where the boundary touches itself counts once
    /// per free wedge) and those over 180 degrees, which need links.
    std::size_t corners = 0;
    std::size_t reflex_corners = 0;
    /// Links added by the paper's rule, and by the repair step for corners it left unresolved.
    std::size_t paper_links = 0;
    std::size_t repair_links = 0;
    /// Corners still over 180 degrees at the end: always 0 unless rounding broke the input.
    std::size_t unresolved_corners = 0;
};

/// As decompose(workspace), also filling `stats`.
Decomposition decompose(const Workspace& workspace, DecompositionStats& stats);

/// Shortest route from start to goal through free links (midpoints, or optimised crossings).
/// midpoint: Dijkstra over the links' midpoints (start -> midpoints of the start region's links
/// -> midpoints of links bounding a common region -> goal). optimised: the same links, crossed
/// where the polyline is shortest, kDefaultRouteMargin of each link's length from its ends.
/// Start and goal in one region: the straight segment, no links.
/// std::nullopt when the regions are not connected or a point is not in free space.
std::optional<Route> find_route(const Decomposition& decomposition, const Vec2& start, const Vec2& goal,
                                RouteKind kind);

/// Default margin of optimised crossings: this fraction of each link's length is kept clear at
/// both of its ends.
inline constexpr double kDefaultRouteMargin = 0.1;

/// As above, with the optimised route's crossing on each link kept `margin` (a fraction of the
/// link's length, 0 <= margin < 0.5) away from the link's ends. The link sequence is the midpoint
/// route's; the optimised polyline is never longer than the midpoint one.
/// @throws ScenarioError when margin is out of range.
std::optional<Route> find_route(const Decomposition& decomposition, const Vec2& start, const Vec2& goal,
                                RouteKind kind, double margin);

/// The route resampled every `spacing` units of arc length; the last point is the route's end.
/// The route's length L is cut into ceil(L / spacing) equal steps (so each step is at most
/// spacing), IG_1 one step from the start; the start itself is not included. Every IG lies on
/// the route, hence in free space. Empty for a route without points.
/// @throws ScenarioError when spacing is not a finite number > 0, or would give over 1e6 IGs.
std::vector<Vec2> intermediate_goals(const Route& route, double spacing);

/// Runs decomposition, location, route and resampling. `spacing` as for intermediate_goals.
/// No route (a point outside free space, or regions not connected) is a GlobalPath whose
/// found() is false, not an exception.
/// @throws ScenarioError for a bad spacing or obstacle (see decompose).
/// `cache`, when given, supplies the decomposition (made once for its workspace; see
/// hgaplan/global/decomposition_cache.hpp): the result is the same.
GlobalPath plan_global_path(const Workspace& workspace, const Vec2& start, const Vec2& goal, RouteKind kind,
                            double spacing, class DecompositionCache* cache = nullptr);

}  // namespace hgaplan
