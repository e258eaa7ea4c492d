// Body-aware global planning: channels (homotopy classes of the body), their taut backbones,
// the tip route the body can follow, and postures fitted along a backbone.
#include "hgaplan/global/backbone.hpp"
#include "hgaplan/global/decomposition_cache.hpp"

#include "funnel.hpp"
#include "hgaplan/kinematics/forward.hpp"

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

namespace {

// Extends channel c along the segment p..q (p in c.region()'s closure): the links it crosses.
// The segment is split until both halves' ends lie in one region (convex, so the piece between
// them does too) or in two regions sharing a link it meets. False when a point is not free.
bool extend_channel(const Decomposition& d, const std::vector<std::vector<int>>& region_links, Channel& c,
                    const Vec2& p, const Vec2& q) {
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
    // Recursive through a plain function pointer's worth of state (a std::function of this
    // lambda allocated on every call, and the body route's search calls this thousands of times).
    auto walk = [&](auto&& self, const Vec2& a, int ra, const Vec2& b, int rb, int depth) -> void {
        if (!ok || ra == rb) return;
        for (int l : region_links[ra]) {
            const RegionEdge& e = d.edges[l];
            if ((e.region_a == rb || e.region_b == rb) && segments_meet(a, b, d.free_links[l].a, d.free_links[l].b)) {
                // a..b leaves convex ra once; the exit is on l, the rest lies in convex rb.
                if (c.region() != ra) bridge(ra);
                if (c.region() == ra) c.cross(d, l);
                return;
            }
        }
        if (depth > 40) {  // a sliver region or a vertex where regions meet
            bridge(rb);
            return;
        }
        const Vec2 m = 0.5 * (a + b);
        const int rm = d.locate(m);
        if (rm < 0) {
            ok = false;
            return;
        }
        self(self, a, ra, m, rm, depth + 1);
        self(self, m, rm, b, rb, depth + 1);
    };
    const int rq = d.locate(q);
    if (rq < 0) return false;
    walk(walk, p, c.region(), q, rq, 0);
    if (ok && c.region() != rq) bridge(rq);
    return ok;
}

}  // namespace

std::optional<Channel> channel_of_polyline(const Decomposition& d, const std::vector<Vec2>& points) {
    if (points.empty()) return std::nullopt;
    Channel c;
    c.first_region = d.locate(points[0]);
    if (c.first_region < 0) return std::nullopt;
    const std::vector<std::vector<int>> region_links = detail::links_of_regions(d);
    for (std::size_t i = 1; i < points.size(); ++i)
        if (!extend_channel(d, region_links, c, points[i - 1], points[i])) return std::nullopt;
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

namespace detail {

double taut_length(const Channel& channel, const Vec2& from, const Vec2& to, PortalTable& table, FunnelScratch& scratch) {
    std::vector<std::pair<Vec2, Vec2>>& portals = scratch.portals;
    portals.clear();
    int region = channel.first_region;
    for (std::size_t i = 0; i < channel.links.size(); ++i) {
        portals.push_back(table.at(channel.links[i], region));
        region = channel.regions[i];
    }
    optimal_crossings(from, to, portals, scratch);
    // path_length of from, the crossings, to: the same sums in the same order.
    double s = 0.0;
    Vec2 last = from;
    for (const Vec2& p : scratch.crossings) {
        s += (p - last).norm();
        last = p;
    }
    return s + (to - last).norm();
}

}  // namespace detail

std::vector<Channel> channels_along(const Decomposition& d, const Channel& body, const Route& route,
                                    const std::vector<Vec2>& goals) {
    // IG j sits at arc length (j + 1) L / n of the route (see intermediate_goals): walk the
    // route's vertices and the IGs in order of arc length, extending the body's channel.
    const std::vector<std::vector<int>> region_links = detail::links_of_regions(d);
    const double length = path_length(route.points);
    const std::size_t n = goals.size();
    std::vector<Channel> out;
    out.reserve(n);
    Channel c = body;
    Vec2 at = route.points.empty() ? Vec2::Zero() : route.points.front();
    double s = 0.0;
    std::size_t next_vertex = 1;
    for (std::size_t j = 0; j < n; ++j) {
        const double sj = length * static_cast<double>(j + 1) / static_cast<double>(n);
        while (next_vertex < route.points.size()) {
            const double seg = (route.points[next_vertex] - route.points[next_vertex - 1]).norm();
            if (s + seg >= sj) break;
            extend_channel(d, region_links, c, at, route.points[next_vertex]);
            at = route.points[next_vertex];
            s += seg;
            ++next_vertex;
        }
        extend_channel(d, region_links, c, at, goals[j]);
        at = goals[j];
        out.push_back(c);
        // The walk goes on from the IG: the rest of its segment is measured from the vertex.
    }
    return out;
}

std::optional<Route> find_body_route(const Decomposition& d, const Vec2& base, const Channel& body, const Vec2& tip,
                                     const Vec2& goal, double reach, std::size_t max_states) {
    return find_body_route(d, d, base, body, tip, goal, reach, max_states);
}

std::optional<Route> find_body_route(const Decomposition& route_d, const Decomposition& body_d, const Vec2& base,
                                     const Channel& body, const Vec2& tip, const Vec2& goal, double reach,
                                     std::size_t max_states, const std::vector<int>& penalised, double penalty) {
    std::vector<char> penalised_link(route_d.free_links.size(), 0);
    for (int l : penalised)
        if (l >= 0 && static_cast<std::size_t>(l) < penalised_link.size()) penalised_link[static_cast<std::size_t>(l)] = 1;
    const int goal_region = route_d.locate(goal);
    const int tip_region = route_d.locate(tip);
    if (goal_region < 0 || tip_region < 0 || body.first_region < 0) return std::nullopt;
    const std::vector<std::vector<int>> route_links = detail::links_of_regions(route_d);
    const std::vector<std::vector<int>> body_links = detail::links_of_regions(body_d);
    struct State {
        Channel channel;  // of the body, in body_d
        int region;       // of the tip, in route_d
        double cost;
        int parent;
        int link;  // of route_d, crossed to get here (-1: the start)
        Vec2 at;   // where the tip is
    };
    std::vector<State> states{{body, tip_region, 0.0, -1, -1, tip}};
    auto key = [](const Channel& c, int region) {
        std::vector<int> k = c.links;
        k.push_back(-1 - region);
        return k;
    };
    std::map<std::vector<int>, std::size_t> seen{{key(body, tip_region), 0}};
    using Item = std::pair<double, long long>;  // cost, state (>= 0) or -(state + 1) for "at the goal"
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
    queue.push({0.0, 0});
    detail::FunnelScratch scratch;  // thousands of taut paths below: one set of buffers
    detail::PortalTable portals(body_d, 0.0);  // the channels' links, seen from their regions, worked out once
    auto need = [&](const Channel& c, const Vec2& p) { return detail::taut_length(c, base, p, portals, scratch); };
    // A body nearly taut has no posture to spare: the tip's path costs up to five times more
    // where its backbone needs over 80% of the reach, and a goal reached taut costs the reach.
    auto tightness = [&](double n) { return std::max(0.0, n / reach - 0.8) / 0.2; };
    std::size_t expanded = 0;
    while (!queue.empty()) {
        const auto [cost, item] = queue.top();
        queue.pop();
        if (item < 0) {  // the cheapest route to the goal: rebuild it
            std::vector<std::size_t> chain;
            for (long long s = -(item + 1); s >= 0; s = states[static_cast<std::size_t>(s)].parent)
                chain.push_back(static_cast<std::size_t>(s));
            std::reverse(chain.begin(), chain.end());
            Route route;
            route.regions.push_back(tip_region);
            route.points.push_back(tip);
            for (std::size_t i = 1; i < chain.size(); ++i) {
                const State& st = states[chain[i]];
                route.links.push_back(st.link);
                route.regions.push_back(st.region);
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
        if (here.region == goal_region) {
            Channel at_goal = here.channel;
            const double n = extend_channel(body_d, body_links, at_goal, here.at, goal)
                                 ? need(at_goal, goal)
                                 : std::numeric_limits<double>::infinity();
            if (n <= reach) {
                const double t = tightness(n);
                queue.push({here.cost + (goal - here.at).norm() * (1.0 + 4.0 * t) + reach * t, -static_cast<long long>(u) - 1});
            }
        }
        Channel next, candidate;
        for (int l : route_links[here.region]) {
            if (l == here.link) continue;  // straight back over the link just crossed
            const RegionEdge& e = route_d.edges[l];
            const int region = e.region_a == here.region ? e.region_b : e.region_a;
            // Where the tip crosses: of five points (0.1 to 0.9 of the link), the one the body
            // needs the least reach for (a long link's midpoint can be out of reach where its end
            // is not; and slack for the body is what the local planner needs most: measured, it
            // planned more of the scene suite than the point keeping the tip's path shortest).
            Vec2 m = Vec2::Zero();
            double least = std::numeric_limits<double>::infinity();
            for (double t : {0.5, 0.3, 0.7, 0.1, 0.9}) {
                const Vec2 p = route_d.free_links[l].a + t * (route_d.free_links[l].b - route_d.free_links[l].a);
                candidate = here.channel;  // copy-assigned: reuses the buffers
                if (!extend_channel(body_d, body_links, candidate, here.at, p)) continue;
                const double n = need(candidate, p);
                if (n < least) {
                    least = n;
                    std::swap(next, candidate);
                    m = p;
                }
            }
            if (!(least <= reach)) continue;
            const double c = here.cost + (m - here.at).norm() * (1.0 + 4.0 * tightness(least)) +
                             (penalised_link[static_cast<std::size_t>(l)] ? penalty : 0.0);
            const std::vector<int> k = key(next, region);
            const auto found = seen.find(k);
            if (found != seen.end() && states[found->second].cost <= c) continue;
            if (found != seen.end()) {
                states[found->second] = {std::move(next), region, c, static_cast<int>(u), l, m};
                queue.push({c, static_cast<long long>(found->second)});
            } else {
                seen.emplace(k, states.size());
                queue.push({c, static_cast<long long>(states.size())});
                states.push_back({std::move(next), region, c, static_cast<int>(u), l, m});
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

namespace {

// Walking a polyline piece from `near_end` to `far_end` away from c: the farthest point of the
// piece at distance l from c, or std::nullopt when the far end is still within l (or the piece
// never gets to l). Solves |near_end + t (far_end - near_end) - c| = l for the largest t.
std::optional<Vec2> chord_end(const Vec2& near_end, const Vec2& far_end, const Vec2& c, double l) {
    if ((far_end - c).norm() < l) return std::nullopt;
    const Vec2 e = far_end - near_end, w = near_end - c;
    const double A = e.squaredNorm(), B = 2.0 * e.dot(w), C = w.squaredNorm() - l * l;
    const double disc = B * B - 4.0 * A * C;
    if (A <= 0.0 || disc < 0.0) return std::nullopt;
    return near_end + std::clamp((-B + std::sqrt(disc)) / (2.0 * A), 0.0, 1.0) * e;
}

}  // namespace

void fit_backbone(const Robot& robot, const std::vector<Vec2>& backbone, double* q, const double* previous, Slack slack) {
    const bool flip = slack == Slack::arc_flipped;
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
            if (const std::optional<Vec2> p = chord_end(backbone[seg], backbone[seg - 1], c, l)) {
                joints[placed - 1] = *p;
                found = true;
                break;
            }
        }
        if (!found) break;
        --placed;
    }
    // The links left over join the base to joints[placed] along a circular arc of their length
    // (a smooth bulge, as a hyper-redundant arm's slack is), bent to the side the previous
    // posture's links there turn to.
    if (placed > 0 && slack == Slack::keep && previous) {
        // The links left over keep the previous posture's angles; the rest follow the backbone's
        // directions from wherever they end.
        double heading = 0.0;
        for (std::size_t j = 0; j < k; ++j) {
            if (j < placed) {
                q[j] = previous[j];
            } else {
                const Vec2 d = joints[j + 1] - joints[j];
                const double absolute = d.squaredNorm() > 0.0 ? std::atan2(d.y(), d.x()) : heading;
                q[j] = std::clamp(std::remainder(absolute - heading, 2.0 * 3.14159265358979323846), robot.limits[j].lo,
                                  robot.limits[j].hi);
            }
            heading += q[j];
        }
        return;
    }
    if (placed > 1 && slack == Slack::shrink && previous) {
        // The previous posture's body from the base to its joint nearest joints[placed] (where
        // it entered the backbone), scaled about the base to the length of the links left over:
        // a loop of slack shrinks in the free space it lay in (a coiled arm unrolling into a
        // corridor) instead of being laid anew across the obstacles round the base.
        std::vector<double> xy(2 * (k + 1));
        forward_into(robot, previous, xy.data());
        std::size_t m = 1;
        double nearest = std::numeric_limits<double>::infinity();
        for (std::size_t j = 1; j <= k; ++j) {
            const double dist = (Vec2(xy[2 * j], xy[2 * j + 1]) - joints[placed]).norm();
            if (dist < nearest) nearest = dist, m = j;
        }
        double rest = 0.0, had = 0.0;
        for (std::size_t j = 0; j < placed; ++j) rest += robot.links[j];
        for (std::size_t j = 0; j < m; ++j) had += robot.links[j];
        if (m > placed && had > 0.0) {
            const double scale = rest / had;
            std::vector<Vec2> curve;
            for (std::size_t j = 0; j <= m; ++j)
                curve.push_back(robot.base + scale * (Vec2(xy[2 * j], xy[2 * j + 1]) - robot.base));
            // Walk the scaled curve from the base: each joint the first point on it one link
            // length on from the joint before (the curve's end when it runs out).
            std::size_t piece = 1;
            for (std::size_t j = 0; j + 1 < placed; ++j) {
                const Vec2 c = joints[j];
                const double l = robot.links[j];
                Vec2 next = curve.back();
                for (; piece < curve.size(); ++piece)
                    if (const std::optional<Vec2> p = chord_end(curve[piece - 1], curve[piece], c, l)) {
                        next = *p;
                        break;
                    }
                joints[j + 1] = next;
            }
            placed = 0;  // every joint is set: the angles follow below
        }
    }
    if (placed > 0 && slack == Slack::zigzag) {
        // A zig-zag about the straight line to joints[placed]: each joint where the normal
        // through its share of the line meets its link's circle, on alternate sides.
        const Vec2 end = joints[placed];
        double rest = 0.0;
        for (std::size_t j = 0; j < placed; ++j) rest += robot.links[j];
        const Vec2 line = end - robot.base;
        const double dist = line.norm();
        const Vec2 u = dist > 0.0 ? Vec2(line / dist) : Vec2(1.0, 0.0);
        const Vec2 normal(-u.y(), u.x());
        double along = 0.0;
        for (std::size_t j = 0; j + 1 < placed; ++j) {
            const double l = robot.links[j];
            along += l;
            const Vec2 target = robot.base + (dist * along / rest) * u;
            const Vec2 w = target - joints[j];
            const double wn = w.dot(normal);
            const double disc = wn * wn - w.squaredNorm() + l * l;
            joints[j + 1] = disc >= 0.0 ? Vec2(target + (-wn + ((j % 2 == 0) ? 1.0 : -1.0) * std::sqrt(disc)) * normal)
                                        : Vec2(joints[j] + l * w.normalized());
        }
    } else if (placed > 0) {
        const Vec2 end = joints[placed];
        double rest = 0.0, turn = 0.0;
        for (std::size_t j = 0; j < placed; ++j) {
            rest += robot.links[j];
            if (previous && j > 0) turn += previous[j];
        }
        const Vec2 chord = end - robot.base;
        const double dist = chord.norm();
        const Vec2 u = dist > 0.0 ? Vec2(chord / dist) : Vec2(1.0, 0.0);
        const Vec2 normal(-u.y(), u.x());
        double side = turn < 0.0 ? 1.0 : -1.0;  // a left-turning arm bulges to the right of its chord
        if (flip) side = -side;
        // The circle through base and end on which the links, as chords, walk exactly from one to
        // the other: radius r with 2 r sin(T(r) / 2) = dist, T(r) = sum_j 2 asin(l_j / 2r) the
        // angle the chords subtend (below 2 pi). 2 r sin(T / 2) rises from about 0 (T near 2 pi)
        // to rest (r large), so bisection finds it.
        constexpr double two_pi = 2.0 * 3.14159265358979323846;
        double longest = 0.0;
        for (std::size_t j = 0; j < placed; ++j) longest = std::max(longest, robot.links[j]);
        auto subtended = [&](double r) {
            double t = 0.0;
            for (std::size_t j = 0; j < placed; ++j) t += 2.0 * std::asin(std::min(1.0, robot.links[j] / (2.0 * r)));
            return t;
        };
        double r = 0.0;
        if (dist > 1e-12 && rest > dist * (1.0 + 1e-9)) {
            double lo = 0.5 * longest, hi = 1e6 * rest;
            // Each bisection stops where its midpoint no longer moves: one end was just set to it,
            // so every later iteration would set that end to it again. The result is that of the
            // full 200 iterations, in far fewer (the fits are a sixth of a small arm's plan).
            if (subtended(lo) >= two_pi) {  // the smallest radius whose chords still leave a gap
                double a = lo, b = hi;
                for (int it = 0; it < 200; ++it) {
                    const double mid = 0.5 * (a + b);
                    (subtended(mid) >= two_pi ? a : b) = mid;
                    if (0.5 * (a + b) == mid) break;
                }
                lo = b;
            }
            for (int it = 0; it < 200; ++it) {
                const double mid = 0.5 * (lo + hi);
                (2.0 * mid * std::sin(0.5 * subtended(mid)) < dist ? lo : hi) = mid;
                if (0.5 * (lo + hi) == mid) break;
            }
            r = 0.5 * (lo + hi);
        }
        if (r <= 0.0) {
            double along = 0.0;
            for (std::size_t j = 0; j + 1 < placed; ++j) {
                along += robot.links[j];
                joints[j + 1] = robot.base + (dist * along / rest) * u;
            }
        } else {
            const double theta = subtended(r);
            const double h = r * std::cos(0.5 * theta);  // centre's offset from the chord's middle
            const Vec2 centre = robot.base + 0.5 * chord - side * h * normal;
            const Vec2 from = robot.base - centre;
            double a = 0.0;
            for (std::size_t j = 0; j + 1 < placed; ++j) {
                a -= side * 2.0 * std::asin(std::min(1.0, robot.links[j] / (2.0 * r)));  // sweep toward end
                const double c = std::cos(a), sn = std::sin(a);
                joints[j + 1] = centre + Vec2(c * from.x() - sn * from.y(), sn * from.x() + c * from.y());
            }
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

namespace {

// A 24-gon of radius r around c, clipped to the bounds (Sutherland-Hodgman).
Polygon disc(const Vec2& c, double r, const Bounds& bounds) {
    std::vector<Vec2> poly;
    for (int i = 0; i < 24; ++i) {
        const double a = 2.0 * 3.14159265358979323846 * i / 24.0;
        poly.emplace_back(c.x() + r * std::cos(a), c.y() + r * std::sin(a));
    }
    auto clip = [&](auto inside, auto cut) {
        std::vector<Vec2> out;
        for (std::size_t i = 0; i < poly.size(); ++i) {
            const Vec2& p = poly[i];
            const Vec2& q = poly[(i + 1) % poly.size()];
            if (inside(p)) out.push_back(p);
            if (inside(p) != inside(q)) out.push_back(cut(p, q));
        }
        poly = std::move(out);
    };
    auto on_x = [](double x) {
        return [x](const Vec2& p, const Vec2& q) { return Vec2(x, p.y() + (q.y() - p.y()) * (x - p.x()) / (q.x() - p.x())); };
    };
    auto on_y = [](double y) {
        return [y](const Vec2& p, const Vec2& q) { return Vec2(p.x() + (q.x() - p.x()) * (y - p.y()) / (q.y() - p.y()), y); };
    };
    clip([&](const Vec2& p) { return p.x() >= bounds.xmin; }, on_x(bounds.xmin));
    clip([&](const Vec2& p) { return p.x() <= bounds.xmax; }, on_x(bounds.xmax));
    clip([&](const Vec2& p) { return p.y() >= bounds.ymin; }, on_y(bounds.ymin));
    clip([&](const Vec2& p) { return p.y() <= bounds.ymax; }, on_y(bounds.ymax));
    Polygon out;
    out.name = "reach-core";
    out.vertices = std::move(poly);
    return out;
}

}  // namespace

namespace {

// The base joint's cut (see guide_body): a slit of half-width 1e-3 of the reach from
// 0.35 of the first link out of the base, through the wall, along the middle of the directions
// the first link never points in. std::nullopt when the base joint's range exceeds one turn.
std::optional<Polygon> base_cut(const Robot& robot, const Bounds& bounds) {
    constexpr double two_pi = 2.0 * 3.14159265358979323846;
    if (robot.limits.empty() || robot.links.empty()) return std::nullopt;
    const JointLimit& limit = robot.limits.front();
    const double range = limit.hi - limit.lo;
    if (!(range <= two_pi * (1.0 + 1e-12))) return std::nullopt;
    const double angle = limit.hi + 0.5 * (two_pi - range);
    const Vec2 u(std::cos(angle), std::sin(angle));
    const Vec2 n(-u.y(), u.x());
    const Vec2& b = robot.base;
    // Distance along u to the wall (the base is inside the bounds), then as far again as the
    // slit is wide, so that it cuts the wall and leaves no sliver of free space at its end.
    double far = std::numeric_limits<double>::infinity();
    if (u.x() > 1e-12) far = std::min(far, (bounds.xmax - b.x()) / u.x());
    if (u.x() < -1e-12) far = std::min(far, (bounds.xmin - b.x()) / u.x());
    if (u.y() > 1e-12) far = std::min(far, (bounds.ymax - b.y()) / u.y());
    if (u.y() < -1e-12) far = std::min(far, (bounds.ymin - b.y()) / u.y());
    const double half = 1e-3 * robot.reach(), near = 0.35 * robot.links.front();
    far += 2.0 * half;
    if (!(far > near)) return std::nullopt;
    Polygon slit;
    slit.name = "base-cut";
    slit.vertices = {b + near * u - half * n, b + far * u - half * n, b + far * u + half * n, b + near * u + half * n};
    return slit;
}

// guide_body, and with `tried` its alternative: the links those routes crossed (in the
// decomposition searched) cost half the reach more, and a route ending in one of their classes
// is no alternative (std::nullopt, `global` untouched).
std::optional<BodyGuide> guide_body_impl(GlobalPath& global, const Workspace& workspace, const Robot& robot,
                                         const std::vector<Vec2>& joints, RouteKind kind, double spacing,
                                         bool cut_base, const std::vector<BodyGuide>* tried, DecompositionCache* cache) {
    BodyGuide guide;
    if (!global.found() || joints.size() < 2) return tried ? std::nullopt : std::optional<BodyGuide>(guide);
    const Decomposition& d = global.decomposition;
    const std::optional<Channel> body = channel_of_polyline(d, joints);
    if (!body) return tried ? std::nullopt : std::optional<BodyGuide>(guide);
    const Vec2 base = joints.front(), tip = joints.back();
    const Vec2 goal = global.route.points.back();
    const double reach = robot.reach();
    // The searches, in order, until one finds a route: with the base joint's cut (when asked
    // for and the start's body clears it), then without; each first round a disc about the base
    // (a quarter of the reach, less where the start's tip or the goal is nearer), then without
    // it. The disc has the tip go round the base instead of folding the arm up through it,
    // which a long arm cannot do among obstacles. The cut keeps the tip from sweeping round
    // the base past the one direction the first link cannot turn through.
    struct Search {
        bool round_disc = false;  // the tip's decomposition also has the disc (made when searched)
        bool cut = false;
        const Decomposition* body_d = nullptr;
        Channel body;  // the start's body in body_d
    };
    std::shared_ptr<const Decomposition> cut_d;
    std::optional<Polygon> slit;  // the cut, when searched with it
    // A decomposition of the workspace with `extra` obstacles: the cache's, or made here.
    auto decomposed = [&](const std::vector<Polygon>& extra) -> std::shared_ptr<const Decomposition> {
        if (cache) return cache->get(workspace, extra);
        Workspace with = workspace;
        with.obstacles.insert(with.obstacles.end(), extra.begin(), extra.end());
        return std::make_shared<const Decomposition>(decompose(with));
    };
    std::vector<Search> searches;
    const double core = std::min({0.25 * reach, 0.7 * (tip - base).norm(), 0.7 * (goal - base).norm()});
    auto add_searches = [&](bool cut, const Decomposition& body_d, const Channel& on) {
        if (core >= 0.5 * robot.mean_link()) searches.push_back({true, cut, &body_d, on});
        searches.push_back({false, cut, &body_d, on});
    };
    if (cut_base) {
        if ((slit = base_cut(robot, workspace.bounds))) {
            try {
                cut_d = decomposed({*slit});
                if (const std::optional<Channel> on = channel_of_polyline(*cut_d, joints)) add_searches(true, *cut_d, *on);
            } catch (const std::exception&) {
                cut_d.reset();  // a degenerate cut: plan without it
            }
        }
    }
    add_searches(false, d, *body);
    // Links of the tried routes, per search: those of the tried routes searched the same way
    // (the same decomposition, whose link indices they are).
    std::vector<std::vector<int>> steer_off(searches.size());
    if (tried)
        for (std::size_t i = 0; i < searches.size(); ++i)
            for (const BodyGuide& t : *tried)
                if (t.cut == searches[i].cut && t.round_disc == searches[i].round_disc)
                    steer_off[i].insert(steer_off[i].end(), t.searched_links.begin(), t.searched_links.end());
    const double penalty = tried ? 0.5 * reach : 0.0;
    std::optional<Route> route;
    std::size_t found = searches.size();
    for (std::size_t i = 0; i < searches.size() && !route; ++i) {
        const Search& s = searches[i];
        if (s.round_disc) {
            std::vector<Polygon> extra;
            if (s.cut) extra.push_back(*slit);
            extra.push_back(disc(base, core, workspace.bounds));
            try {
                const std::shared_ptr<const Decomposition> around = decomposed(extra);
                route = find_body_route(*around, *s.body_d, base, s.body, tip, goal, reach, 20000, steer_off[i], penalty);
            } catch (const std::exception&) {
                route.reset();  // a degenerate clipped disc: the next search
            }
        } else {
            route = find_body_route(*s.body_d, *s.body_d, base, s.body, tip, goal, reach, 20000, steer_off[i], penalty);
        }
        if (route) found = i;
    }
    if (!route && tried) return std::nullopt;
    // The body's channels and backbones are those of the decomposition the route's body was
    // searched on: with the cut, a backbone does not cross it either.
    const Decomposition& body_d = route ? *searches[found].body_d : d;
    const Channel start_body = route ? searches[found].body : *body;
    Route guide_route = global.route;
    std::optional<Channel> end;
    if (route) {
        guide.searched_links = route->links;
        guide.cut = searches[found].cut;
        guide.round_disc = searches[found].round_disc;
        // Its links are those of d only when found on d itself.
        if (kind == RouteKind::optimised && !guide.cut && !guide.round_disc)
            detail::optimise_crossings(d, *route, kDefaultRouteMargin);
        guide_route = *route;
        // Links and regions of the decomposition the plan reports (the route may have been
        // found on another one): the crossings of its polyline, back-and-forth cancelled. The
        // guide's route gets those of body_d the same way.
        auto relink = [](const Decomposition& on, Route& r) {
            if (const std::optional<Channel> crossed = channel_of_polyline(on, r.points)) {
                r.links = crossed->links;
                r.regions = {crossed->first_region};
                r.regions.insert(r.regions.end(), crossed->regions.begin(), crossed->regions.end());
            }
        };
        relink(d, *route);
        relink(body_d, guide_route);
        guide.body_route = true;
        // Its class with the tip on the goal, on d: the body's channel followed by the route
        // (what tells it from tried routes, and the goal class when the channels are not d's).
        if (tried || guide.cut) {
            std::vector<Vec2> whole = joints;
            whole.insert(whole.end(), route->points.begin() + 1, route->points.end());
            end = channel_of_polyline(d, whole);
        }
        if (tried) {
            if (!end) return std::nullopt;
            for (const BodyGuide& t : *tried)
                if (t.goal_class == *end) return std::nullopt;
        }
        global.route = std::move(*route);
        global.intermediate_goals = intermediate_goals(global.route, spacing);
        guide_route.points = global.route.points;
    }
    const std::vector<Channel> channels = channels_along(body_d, start_body, guide_route, global.intermediate_goals);
    if (&body_d == &d)
        guide.goal_class = channels.empty() ? *body : channels.back();
    else
        guide.goal_class = end ? *end : *body;
    const std::size_t n = channels.size();
    for (std::size_t j = 0; j < n; ++j) {
        const Vec2& ig = global.intermediate_goals[j];
        const double needed = path_length(taut_path(body_d, channels[j], base, ig, 0.0));
        guide.needed_reach.push_back(needed);
        if (needed > reach * (1.0 + 1e-12) && guide.unreachable.empty()) {
            std::ostringstream s;
            s.precision(4);
            s << "unreachable: IG " << j + 1 << " of " << n << " is out of reach for the arm's body: following the "
              << "route, the shortest way to it from the base around the obstacles is " << needed
              << " long and the links reach " << reach;
            guide.unreachable = s.str();
        }
        guide.backbones.push_back(taut_path(body_d, channels[j], base, ig, kDefaultRouteMargin));
    }
    return guide;
}

}  // namespace

std::vector<std::vector<Vec2>> route_backbones(const GlobalPath& global, const std::vector<Vec2>& joints) {
    std::vector<std::vector<Vec2>> out;
    if (!global.found() || joints.empty()) return out;
    const Decomposition& d = global.decomposition;
    const std::optional<Channel> body = channel_of_polyline(d, joints);
    if (!body) return out;
    const std::vector<Channel> channels = channels_along(d, *body, global.route, global.intermediate_goals);
    for (std::size_t j = 0; j < channels.size(); ++j)
        out.push_back(taut_path(d, channels[j], joints.front(), global.intermediate_goals[j], kDefaultRouteMargin));
    return out;
}

BodyGuide guide_body(GlobalPath& global, const Workspace& workspace, const Robot& robot,
                     const std::vector<Vec2>& joints, RouteKind kind, double spacing, bool cut_base,
                     DecompositionCache* cache) {
    return *guide_body_impl(global, workspace, robot, joints, kind, spacing, cut_base, nullptr, cache);
}

std::optional<BodyGuide> alternative_body_guide(GlobalPath& global, const Workspace& workspace, const Robot& robot,
                                                const std::vector<Vec2>& joints, RouteKind kind, double spacing,
                                                const std::vector<BodyGuide>& tried, bool cut_base,
                                                DecompositionCache* cache) {
    return guide_body_impl(global, workspace, robot, joints, kind, spacing, cut_base, &tried, cache);
}

}  // namespace hgaplan
