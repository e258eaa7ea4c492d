// Body-aware global planning: channels (homotopy classes of the body), their taut backbones,
// the tip route the body can follow, and postures fitted along a backbone.
#include "hgaplan/global/backbone.hpp"

#include "funnel.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <queue>
#include <sstream>
#include <utility>

namespace hgaplan {
namespace {

double orient2(const Vec2& o, const Vec2& a, const Vec2& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Closed segments pq and ab meet (touching counts).
bool segments_meet(const Vec2& p, const Vec2& q, const Vec2& a, const Vec2& b) {
    const double d1 = orient2(a, b, p), d2 = orient2(a, b, q), d3 = orient2(p, q, a), d4 = orient2(p, q, b);
    return ((d1 <= 0 && d2 >= 0) || (d1 >= 0 && d2 <= 0)) && ((d3 <= 0 && d4 >= 0) || (d3 >= 0 && d4 <= 0));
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

Vec2 midpoint(const Decomposition& d, int link) { return 0.5 * (d.free_links[link].a + d.free_links[link].b); }

}  // namespace

void Channel::cross(const Decomposition& d, int link) {
    if (!links.empty() && links.back() == link) {
        links.pop_back();
        regions.pop_back();
        return;
    }
    const RegionEdge& e = d.edges[link];
    const int here = region();
    links.push_back(link);
    regions.push_back(e.region_a == here ? e.region_b : e.region_a);
}

std::optional<Channel> channel_of_polyline(const Decomposition& d, const std::vector<Vec2>& points) {
    if (points.empty()) return std::nullopt;
    Channel c;
    c.first_region = d.locate(points[0]);
    if (c.first_region < 0) return std::nullopt;
    const std::vector<std::vector<int>> region_links = links_of_regions(d);
    // Crosses the fewest links from c.region() to `target` (breadth first, at most 4): the way
    // through sliver regions that bisection cannot resolve.
    auto bridge = [&](int target) {
        std::map<int, std::pair<int, int>> parent{{c.region(), {-1, -1}}};  // region -> (from, link)
        std::vector<int> layer{c.region()};
        for (int depth = 0; depth < 4 && !parent.count(target); ++depth) {
            std::vector<int> next;
            for (int r : layer)
                for (int l : region_links[r]) {
                    const int o = d.edges[l].region_a == r ? d.edges[l].region_b : d.edges[l].region_a;
                    if (parent.emplace(o, std::make_pair(r, l)).second) next.push_back(o);
                }
            layer = std::move(next);
        }
        if (!parent.count(target)) return;
        std::vector<int> links;
        for (int r = target; parent[r].first >= 0; r = parent[r].first) links.push_back(parent[r].second);
        for (auto it = links.rbegin(); it != links.rend(); ++it) c.cross(d, *it);
    };
    bool ok = true;
    // Splits p..q until its ends are in one region, or in two that share a link it meets.
    std::function<void(const Vec2&, int, const Vec2&, int, int)> walk = [&](const Vec2& p, int rp, const Vec2& q, int rq,
                                                                             int depth) {
        if (!ok || rp == rq) return;
        for (int l : region_links[rp]) {
            const RegionEdge& e = d.edges[l];
            if ((e.region_a == rq || e.region_b == rq) && segments_meet(p, q, d.free_links[l].a, d.free_links[l].b)) {
                // p..q leaves convex rp once; the exit is on l, the rest lies in convex rq.
                if (c.region() != rp) bridge(rp);
                if (c.region() == rp) c.cross(d, l);
                return;
            }
        }
        if (depth > 40) {  // a sliver region or a vertex where regions meet
            bridge(rq);
            return;
        }
        const Vec2 m = 0.5 * (p + q);
        const int rm = d.locate(m);
        if (rm < 0) {
            ok = false;
            return;
        }
        walk(p, rp, m, rm, depth + 1);
        walk(m, rm, q, rq, depth + 1);
    };
    int r = c.first_region;
    for (std::size_t i = 1; i < points.size() && ok; ++i) {
        const int rq = d.locate(points[i]);
        if (rq < 0) return std::nullopt;
        walk(points[i - 1], r, points[i], rq, 0);
        r = rq;
    }
    if (!ok) return std::nullopt;
    return c;
}

double path_length(const std::vector<Vec2>& points) {
    double s = 0.0;
    for (std::size_t i = 1; i < points.size(); ++i) s += (points[i] - points[i - 1]).norm();
    return s;
}

std::vector<Vec2> taut_path(const Decomposition& d, const Channel& channel, const Vec2& from, const Vec2& to,
                            double margin) {
    std::vector<std::pair<Vec2, Vec2>> portals;
    portals.reserve(channel.links.size());
    int region = channel.first_region;
    for (std::size_t i = 0; i < channel.links.size(); ++i) {
        portals.push_back(detail::portal(d, channel.links[i], region, margin));
        region = channel.regions[i];
    }
    std::vector<Vec2> path{from};
    for (const Vec2& p : detail::optimal_crossings(from, to, portals)) path.push_back(p);
    path.push_back(to);
    return path;
}

std::vector<Channel> channels_along(const Decomposition& d, const Channel& body, const Route& route,
                                    const std::vector<Vec2>& goals) {
    // IG j sits at arc length (j + 1) L / n of the route (see intermediate_goals); crossing i at
    // the arc length of route point i + 1.
    std::vector<double> at(route.links.size());
    double s = 0.0;
    for (std::size_t i = 0; i < route.links.size(); ++i) {
        s += (route.points[i + 1] - route.points[i]).norm();
        at[i] = s;
    }
    const double length = path_length(route.points);
    std::vector<Channel> out;
    out.reserve(goals.size());
    Channel c = body;
    std::size_t crossed = 0;
    const std::size_t n = goals.size();
    for (std::size_t j = 0; j < n; ++j) {
        const double sj = length * static_cast<double>(j + 1) / static_cast<double>(n);
        while (crossed < at.size() && at[crossed] < sj - 1e-12 * length) c.cross(d, route.links[crossed++]);
        out.push_back(c);
    }
    return out;
}

std::optional<Route> find_body_route(const Decomposition& d, const Vec2& base, const Channel& body, const Vec2& tip,
                                     const Vec2& goal, double reach, std::size_t max_states) {
    const int goal_region = d.locate(goal);
    if (goal_region < 0 || body.first_region < 0) return std::nullopt;
    const std::vector<std::vector<int>> region_links = links_of_regions(d);
    struct State {
        Channel channel;
        double cost;
        int parent;
        int link;  // crossed to get here (-1: the start)
        Vec2 at;   // where the tip is
    };
    std::vector<State> states{{body, 0.0, -1, -1, tip}};
    std::map<std::vector<int>, std::size_t> seen{{body.links, 0}};
    using Item = std::pair<double, long long>;  // cost, state (>= 0) or -(state + 1) for "at the goal"
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
    queue.push({0.0, 0});
    auto reachable = [&](const Channel& c, const Vec2& p) { return path_length(taut_path(d, c, base, p, 0.0)) <= reach; };
    std::size_t expanded = 0;
    while (!queue.empty()) {
        const auto [cost, item] = queue.top();
        queue.pop();
        if (item < 0) {  // the cheapest route to the goal: rebuild it
            std::vector<int> chain;
            for (long long s = -(item + 1); s >= 0; s = states[static_cast<std::size_t>(s)].parent)
                chain.push_back(static_cast<int>(s));
            std::reverse(chain.begin(), chain.end());
            Route route;
            route.regions.push_back(body.region());
            route.points.push_back(tip);
            for (std::size_t i = 1; i < chain.size(); ++i) {
                const State& st = states[static_cast<std::size_t>(chain[i])];
                const RegionEdge& e = d.edges[st.link];
                const int here = route.regions.back();
                route.links.push_back(st.link);
                route.regions.push_back(e.region_a == here ? e.region_b : e.region_a);
                route.points.push_back(st.at);
            }
            route.points.push_back(goal);
            route.length = path_length(route.points);
            return route;
        }
        const std::size_t u = static_cast<std::size_t>(item);
        if (cost > states[u].cost) continue;
        if (++expanded > max_states) return std::nullopt;
        const State here = states[u];
        const int region = here.channel.region();
        if (region == goal_region && reachable(here.channel, goal))
            queue.push({here.cost + (goal - here.at).norm(), -static_cast<long long>(u) - 1});
        for (int l : region_links[region]) {
            if (l == here.link) continue;  // straight back over the link just crossed
            Channel next = here.channel;
            next.cross(d, l);
            // The tip crosses where the body needs the least reach (a long link's midpoint can be
            // out of reach where its end is not), 0.1 of the link's length from its ends.
            Vec2 m = midpoint(d, l);
            double need = std::numeric_limits<double>::infinity();
            for (double t : {0.5, 0.3, 0.7, 0.1, 0.9}) {
                const Vec2 p = d.free_links[l].a + t * (d.free_links[l].b - d.free_links[l].a);
                const double n = path_length(taut_path(d, next, base, p, 0.0));
                if (n < need) {
                    need = n;
                    m = p;
                }
            }
            if (need > reach) continue;
            const double c = here.cost + (m - here.at).norm();
            const auto found = seen.find(next.links);
            if (found != seen.end() && states[found->second].cost <= c) continue;
            if (found != seen.end()) {
                states[found->second] = {std::move(next), c, static_cast<int>(u), l, m};
                queue.push({c, static_cast<long long>(found->second)});
            } else {
                seen.emplace(next.links, states.size());
                queue.push({c, static_cast<long long>(states.size())});
                states.push_back({std::move(next), c, static_cast<int>(u), l, m});
            }
        }
    }
    return std::nullopt;
}

double distance_to_polyline(const Vec2& p, const std::vector<Vec2>& polyline) {
    if (polyline.empty()) return std::numeric_limits<double>::infinity();
    double best = (p - polyline[0]).squaredNorm();
    for (std::size_t i = 1; i < polyline.size(); ++i) {
        const Vec2 a = polyline[i - 1], e = polyline[i] - a;
        const double ee = e.squaredNorm();
        const double t = ee > 0.0 ? std::clamp((p - a).dot(e) / ee, 0.0, 1.0) : 0.0;
        best = std::min(best, (p - (a + t * e)).squaredNorm());
    }
    return std::sqrt(best);
}

void fit_backbone(const Robot& robot, const std::vector<Vec2>& backbone, double* q) {
    const std::size_t k = robot.dof();
    std::vector<Vec2> joints(k + 1, robot.base);
    // Follow the leader from the tip: joint j on the backbone one link length before joint j+1,
    // walking back along it, so the links near the tip lie along the corridor.
    std::size_t seg = backbone.size() >= 2 ? backbone.size() - 1 : 0;  // joint j+1 lies on segment seg-1..seg
    std::size_t placed = k;                                             // joints placed: placed..k
    if (!backbone.empty()) joints[k] = backbone.back();
    while (placed > 0 && seg > 0) {
        const Vec2 c = joints[placed];
        const double l = robot.links[placed - 1];
        // The first point going back along the backbone at distance l from c.
        bool found = false;
        for (; seg > 0 && !found; --seg) {
            const Vec2 a = backbone[seg - 1], b = backbone[seg];
            if ((a - c).norm() < l) continue;  // the whole segment's start is still within l
            // Solve |b + t (a - b) - c| = l for the largest t in [0, 1].
            const Vec2 e = a - b, w = b - c;
            const double A = e.squaredNorm(), B = 2.0 * e.dot(w), C = w.squaredNorm() - l * l;
            const double disc = B * B - 4.0 * A * C;
            if (A <= 0.0 || disc < 0.0) continue;
            const double t = std::clamp((-B + std::sqrt(disc)) / (2.0 * A), 0.0, 1.0);
            joints[placed - 1] = b + t * e;
            found = true;
            break;
        }
        if (!found) break;
        --placed;
    }
    // The links left over connect the base to joints[placed]: a zig-zag about the straight line,
    // each joint where the normal through its share of the line meets its link's circle.
    if (placed > 0) {
        const Vec2 end = joints[placed];
        double rest = 0.0;
        for (std::size_t j = 0; j < placed; ++j) rest += robot.links[j];
        const Vec2 line = end - robot.base;
        const double dist = line.norm();
        const Vec2 u = dist > 0.0 ? Vec2(line / dist) : Vec2(1.0, 0.0);
        const Vec2 normal(-u.y(), u.x());
        double along = 0.0;
        for (std::size_t j = 0; j + 1 <= placed; ++j) {
            const double l = robot.links[j];
            along += l;
            if (j + 1 == placed) break;  // joints[placed] is fixed
            const Vec2 target = robot.base + (dist * along / rest) * u;
            const Vec2 w = target - joints[j];
            const double wn = w.dot(normal);
            const double disc = wn * wn - w.squaredNorm() + l * l;
            joints[j + 1] = disc >= 0.0 ? Vec2(target + (-wn + ((j % 2 == 0) ? 1.0 : -1.0) * std::sqrt(disc)) * normal)
                                        : Vec2(joints[j] + l * w.normalized());
        }
    }
    // Angles from the joint directions; the chain with the true link lengths follows them.
    double heading = 0.0;
    for (std::size_t j = 0; j < k; ++j) {
        const Vec2 d = joints[j + 1] - joints[j];
        const double absolute = d.squaredNorm() > 0.0 ? std::atan2(d.y(), d.x()) : heading;
        const double relative = std::remainder(absolute - heading, 2.0 * 3.14159265358979323846);
        q[j] = std::clamp(relative, robot.limits[j].lo, robot.limits[j].hi);
        heading += q[j];
    }
}

}  // namespace hgaplan

namespace hgaplan {

BodyGuide guide_body(GlobalPath& global, const Robot& robot, const std::vector<Vec2>& joints, RouteKind kind,
                     double spacing) {
    BodyGuide guide;
    if (!global.found() || joints.size() < 2) return guide;
    const Decomposition& d = global.decomposition;
    const std::optional<Channel> body = channel_of_polyline(d, joints);
    if (!body) return guide;
    const Vec2 base = joints.front(), tip = joints.back();
    const Vec2 goal = global.route.points.back();
    const double reach = robot.reach();
    if (std::optional<Route> route = find_body_route(d, base, *body, tip, goal, reach)) {
        if (kind == RouteKind::optimised && !route->links.empty()) {
            std::vector<std::pair<Vec2, Vec2>> portals;
            for (std::size_t i = 0; i < route->links.size(); ++i)
                portals.push_back(detail::portal(d, route->links[i], route->regions[i], kDefaultRouteMargin));
            std::vector<Vec2> points{tip};
            for (const Vec2& p : detail::optimal_crossings(tip, goal, portals)) points.push_back(p);
            points.push_back(goal);
            if (path_length(points) <= route->length) {
                route->points = std::move(points);
                route->length = path_length(route->points);
            }
        }
        guide.body_route = true;
        global.route = std::move(*route);
        global.intermediate_goals = intermediate_goals(global.route, spacing);
    }
    const std::vector<Channel> channels = channels_along(d, *body, global.route, global.intermediate_goals);
    const std::size_t n = channels.size();
    for (std::size_t j = 0; j < n; ++j) {
        const Vec2& ig = global.intermediate_goals[j];
        const double needed = path_length(taut_path(d, channels[j], base, ig, 0.0));
        guide.needed_reach.push_back(needed);
        if (needed > reach * (1.0 + 1e-12) && guide.unreachable.empty()) {
            std::ostringstream s;
            s.precision(4);
            s << "unreachable: IG " << j + 1 << " of " << n << " is out of reach for the arm's body: following the "
              << "route, the shortest way to it from the base around the obstacles is " << needed
              << " long and the links reach " << reach;
            guide.unreachable = s.str();
        }
        guide.backbones.push_back(taut_path(d, channels[j], base, ig, kDefaultRouteMargin));
    }
    return guide;
}

}  // namespace hgaplan
