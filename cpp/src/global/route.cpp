// The end-effector route over the free-space graph (the paper's Figures 3 and 4): Dijkstra over
// free-link midpoints, and the optimised crossings of the same link sequence.
#include "hgaplan/errors.hpp"
#include "hgaplan/global/global_planner.hpp"
#include "funnel.hpp"
#include "hgaplan/global/backbone.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <string>
#include <utility>
#include <vector>

namespace hgaplan {
namespace {

double cross(const Vec2& o, const Vec2& a, const Vec2& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

/// The link sequence of the shortest start -> midpoints -> goal path (Dijkstra). A state is a
/// link together with the region entered by crossing it: 2 * link + (entered region_b).
std::optional<std::vector<int>> shortest_link_sequence(const Decomposition& d, int start_region, int goal_region,
                                                       const Vec2& start, const Vec2& goal) {
    const std::size_t m = d.edges.size();
    const std::vector<std::vector<int>> region_links = detail::links_of_regions(d);
    std::vector<Vec2> mid(m);
    for (std::size_t l = 0; l < m; ++l) mid[l] = 0.5 * (d.free_links[l].a + d.free_links[l].b);
    auto region_of = [&](int state) {
        const RegionEdge& e = d.edges[state / 2];
        return (state & 1) ? e.region_b : e.region_a;
    };
    auto state_entering = [&](int link, int from_region) {
        return 2 * link + (d.edges[link].region_a == from_region ? 1 : 0);
    };
    const int goal_state = static_cast<int>(2 * m);
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<double> dist(2 * m + 1, inf);
    std::vector<int> parent(2 * m + 1, -1);
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
    for (int l : region_links[start_region]) {
        const int s = state_entering(l, start_region);
        const double c = (mid[l] - start).norm();
        if (c < dist[s]) {
            dist[s] = c;
            parent[s] = -1;
            queue.push({c, s});
        }
    }
    while (!queue.empty()) {
        const auto [du, u] = queue.top();
        queue.pop();
        if (du > dist[u]) continue;
        if (u == goal_state) break;
        const int link = u / 2;
        const int r = region_of(u);
        if (r == goal_region) {
            const double c = du + (goal - mid[link]).norm();
            if (c < dist[goal_state]) {
                dist[goal_state] = c;
                parent[goal_state] = u;
                queue.push({c, goal_state});
            }
        }
        for (int l : region_links[r]) {
            if (l == link) continue;
            const int s = state_entering(l, r);
            const double c = du + (mid[l] - mid[link]).norm();
            if (c < dist[s]) {
                dist[s] = c;
                parent[s] = u;
                queue.push({c, s});
            }
        }
    }
    if (!(dist[goal_state] < inf)) return std::nullopt;
    std::vector<int> states;
    for (int s = parent[goal_state]; s >= 0; s = parent[s]) states.push_back(s);
    std::reverse(states.begin(), states.end());
    return states;
}

}  // namespace

namespace detail {

/// One crossing point per portal minimising the polyline start -> portals -> goal, portals given
/// as (left, right) endpoints seen in the direction of travel. The funnel (string-pulling)
/// algorithm gives the taut path; coordinate descent on the crossing parameters (a convex problem:
/// each step is an exact one-dimensional minimisation) then polishes it to convergence.
std::vector<Vec2> optimal_crossings(const Vec2& start, const Vec2& goal, const std::vector<std::pair<Vec2, Vec2>>& portals) {
    FunnelScratch scratch;
    optimal_crossings(start, goal, portals, scratch);
    return std::move(scratch.crossings);
}

void optimal_crossings(const Vec2& start, const Vec2& goal, const std::vector<std::pair<Vec2, Vec2>>& portals,
                       FunnelScratch& scratch) {
    const int k = static_cast<int>(portals.size());
    std::vector<std::pair<Vec2, Vec2>>& gates = scratch.gates;
    gates.clear();
    gates.push_back({start, start});
    gates.insert(gates.end(), portals.begin(), portals.end());
    gates.push_back({goal, goal});
    const int n = k + 2;

    // Funnel: corners of the taut path with the index of the gate each one belongs to.
    std::vector<std::pair<Vec2, int>>& corners = scratch.corners;
    corners.clear();
    corners.push_back({start, 0});
    Vec2 apex = start, left = start, right = start;
    int apex_i = 0, left_i = 0, right_i = 0;
    int guard = 0;
    for (int i = 1; i < n && guard < 4 * n * n + 16; ++i, ++guard) {
        const Vec2& l = gates[i].first;
        const Vec2& r = gates[i].second;
        auto restart = [&](const Vec2& p, int idx) {
            apex = p;
            apex_i = idx;
            if (corners.back().first != p) corners.push_back({p, idx});
            left = right = apex;
            left_i = right_i = apex_i;
            i = apex_i;
        };
        if (cross(apex, right, r) >= 0.0) {  // r does not widen the funnel on the right
            if (apex == right || cross(apex, left, r) < 0.0) {
                right = r;
                right_i = i;
            } else {
                restart(left, left_i);
                continue;
            }
        }
        if (cross(apex, left, l) <= 0.0) {  // l does not widen it on the left
            if (apex == left || cross(apex, right, l) > 0.0) {
                left = l;
                left_i = i;
            } else {
                restart(right, right_i);
                continue;
            }
        }
    }
    if (corners.back().first != goal || corners.back().second != n - 1) corners.push_back({goal, n - 1});

    // Crossing parameters t in [0, 1] from left to right along each portal.
    std::vector<double>& t = scratch.t;
    t.assign(static_cast<std::size_t>(k), 0.5);
    std::size_t j = 0;
    for (int i = 1; i <= k; ++i) {
        while (j + 1 < corners.size() && corners[j + 1].second < i) ++j;
        const Vec2& L = gates[i].first;
        const Vec2 e = gates[i].second - L;
        const double ee = e.squaredNorm();
        if (ee == 0.0) continue;
        const Vec2& c0 = corners[j].first;
        const Vec2& c1 = corners[std::min(j + 1, corners.size() - 1)].first;
        const Vec2 dir = c1 - c0;
        const double den = e.x() * dir.y() - e.y() * dir.x();
        double ti = 0.5;
        if (std::abs(den) > 1e-300) {
            const Vec2 w = c0 - L;
            ti = (w.x() * dir.y() - w.y() * dir.x()) / den;
        } else {
            ti = (c0 - L).dot(e) / ee;
        }
        t[i - 1] = std::isfinite(ti) ? std::clamp(ti, 0.0, 1.0) : 0.5;
    }

    auto point = [&](int i) -> Vec2 {  // i over 0..n-1: gate points
        if (i == 0) return start;
        if (i == n - 1) return goal;
        return gates[i].first + t[i - 1] * (gates[i].second - gates[i].first);
    };
    double scale = (goal - start).norm();
    for (const auto& g : portals) scale = std::max(scale, (g.second - g.first).norm());
    const double tol = 1e-15 * std::max(scale, 1e-300);
    auto length = [&] {
        double sum = 0.0;
        for (int i = 1; i < n; ++i) sum += (point(i) - point(i - 1)).norm();
        return sum;
    };
    // Where crossings share a vertex (a fan of links round one obstacle corner) the minimum can
    // be flat along some crossings, and the exact steps then cycle between points of equal
    // length without ever moving less than tol: the descent also ends when a sweep no longer
    // shortens the path (it never lengthens it, each step being an exact minimisation).
    double last = k > 0 ? length() : 0.0;
    for (int sweep = 0; sweep < 20000 && k > 0; ++sweep) {
        double moved = 0.0;
        for (int i = 1; i <= k; ++i) {
            const Vec2 a = point(i - 1), b = point(i + 1);
            const Vec2& L = gates[i].first;
            const Vec2 e = gates[i].second - L;
            const double len = e.norm();
            if (len == 0.0) continue;
            const Vec2 u = e / len;
            const double ua = (a - L).dot(u), ub = (b - L).dot(u);
            double ha = u.x() * (a - L).y() - u.y() * (a - L).x();
            double hb = u.x() * (b - L).y() - u.y() * (b - L).x();
            ha = std::abs(ha);
            hb = std::abs(hb);  // reflecting b when on a's side: the minimiser of |a-p|+|p-b| on the line
            double us;
            if (ha + hb > 0.0) {
                us = ua + (ub - ua) * ha / (ha + hb);
            } else {
                us = std::clamp(t[i - 1] * len, std::min(ua, ub), std::max(ua, ub));
            }
            const double tn = std::clamp(us / len, 0.0, 1.0);
            moved = std::max(moved, std::abs(tn - t[i - 1]) * len);
            t[i - 1] = tn;
        }
        if (moved <= tol) break;
        const double now = length();
        if (!(now < last - 1e-15 * std::max(last, 1e-300) * n)) break;
        last = now;
    }
    std::vector<Vec2>& out = scratch.crossings;
    out.clear();
    for (int i = 1; i <= k; ++i) out.push_back(point(i));
}

std::pair<Vec2, Vec2> portal(const Decomposition& d, int link, int from_region, double margin) {
    const FreeLink& fl = d.free_links[link];
    const RegionEdge& e = d.edges[link];
    auto centre = [&](int region) {
        Vec2 c = Vec2::Zero();
        for (const Vec2& p : d.regions[region]) c += p;
        return Vec2(c / static_cast<double>(d.regions[region].size()));
    };
    // The side of the region left: measured against both regions' centres, so that a sliver
    // region (its centre nearly on the link) cannot flip the portal.
    const int to_region = e.region_a == from_region ? e.region_b : e.region_a;
    double side = cross(fl.a, fl.b, centre(from_region));
    if (to_region >= 0 && to_region != from_region) side -= cross(fl.a, fl.b, centre(to_region));
    Vec2 left = fl.b, right = fl.a;
    if (side < 0.0) std::swap(left, right);
    return {left + margin * (right - left), right + margin * (left - right)};
}

std::vector<std::vector<int>> links_of_regions(const Decomposition& d) {
    std::vector<std::vector<int>> out(d.regions.size());
    for (std::size_t l = 0; l < d.edges.size(); ++l) {
        const RegionEdge& e = d.edges[l];
        if (e.region_a < 0 || e.region_b < 0 || e.region_a == e.region_b) continue;
        out[e.region_a].push_back(static_cast<int>(l));
        out[e.region_b].push_back(static_cast<int>(l));
    }
    return out;
}

void optimise_crossings(const Decomposition& d, Route& route, double margin) {
    if (route.points.size() < 2 || route.links.empty()) return;
    // Portals as seen when leaving region regions[i] across links[i].
    std::vector<std::pair<Vec2, Vec2>> portals;
    portals.reserve(route.links.size());
    for (std::size_t i = 0; i < route.links.size(); ++i) portals.push_back(portal(d, route.links[i], route.regions[i], margin));
    const Vec2 start = route.points.front(), goal = route.points.back();
    std::vector<Vec2> pts;
    pts.reserve(route.links.size() + 2);
    pts.push_back(start);
    for (const Vec2& p : optimal_crossings(start, goal, portals)) pts.push_back(p);
    pts.push_back(goal);
    const double len = path_length(pts);
    if (len <= route.length) {  // the current crossings are feasible, so this holds up to rounding
        route.points = std::move(pts);
        route.length = len;
    }
}

}  // namespace detail

std::optional<Route> find_route(const Decomposition& decomposition, const Vec2& start, const Vec2& goal,
                                RouteKind kind) {
    return find_route(decomposition, start, goal, kind, kDefaultRouteMargin);
}

std::optional<Route> find_route(const Decomposition& d, const Vec2& start, const Vec2& goal, RouteKind kind,
                                double margin) {
    if (!(margin >= 0.0 && margin < 0.5))
        throw ScenarioError("route margin must be in the [0, 0.5) range, while a value of " + std::to_string(margin) +
                            " was detected");
    if (!start.allFinite() || !goal.allFinite()) return std::nullopt;
    const int s = d.locate(start);
    const int g = d.locate(goal);
    if (s < 0 || g < 0) return std::nullopt;
    Route route;
    if (s == g) {  // one convex region: the straight segment
        route.regions = {s};
        route.points = {start, goal};
        route.length = (goal - start).norm();
        return route;
    }
    const auto states = shortest_link_sequence(d, s, g, start, goal);
    if (!states) return std::nullopt;
    route.regions.push_back(s);
    route.points.push_back(start);
    for (int state : *states) {
        const int link = state / 2;
        const RegionEdge& e = d.edges[link];
        route.links.push_back(link);
        route.regions.push_back((state & 1) ? e.region_b : e.region_a);
        route.points.push_back(0.5 * (d.free_links[link].a + d.free_links[link].b));
    }
    route.points.push_back(goal);
    route.length = path_length(route.points);
    if (kind == RouteKind::midpoint) return route;

    detail::optimise_crossings(d, route, margin);
    return route;
}

}  // namespace hgaplan
