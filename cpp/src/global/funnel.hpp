#pragma once
// Shared by the route and the backbones (private to cpp/src/global).
#include "hgaplan/global/backbone.hpp"
#include "hgaplan/global/global_planner.hpp"

#include <utility>
#include <vector>

namespace hgaplan::detail {

/// Buffers optimal_crossings and taut paths work in, kept between calls so that the body route's
/// search (thousands of taut paths a plan) does not allocate for each: their capacity only grows.
/// One per thread (not shared: the calls write into it).
struct FunnelScratch {
    std::vector<std::pair<Vec2, Vec2>> portals;  // taut paths' portals
    std::vector<std::pair<Vec2, Vec2>> gates;    // start, portals, goal
    std::vector<std::pair<Vec2, int>> corners;   // the funnel's corners and their gates
    std::vector<double> t;                       // crossing parameters
    std::vector<Vec2> crossings;                 // the result
};

/// One crossing point per portal minimising the polyline start -> portals -> goal, portals given
/// as (left, right) endpoints seen in the direction of travel (funnel, then coordinate descent).
std::vector<Vec2> optimal_crossings(const Vec2& start, const Vec2& goal, const std::vector<std::pair<Vec2, Vec2>>& portals);
/// The same, computed in `scratch` without allocating once its buffers are large enough: the
/// crossings are left in scratch.crossings (the same numbers, bit for bit). `portals` may be
/// scratch.portals.
void optimal_crossings(const Vec2& start, const Vec2& goal, const std::vector<std::pair<Vec2, Vec2>>& portals,
                       FunnelScratch& scratch);

/// Free link `link` as a portal (left, right) seen from region `from_region` (convex,
/// counter-clockwise: the link end its boundary reaches second is on the left), each end pulled
/// in by `margin` of the link's length.
std::pair<Vec2, Vec2> portal(const Decomposition& d, int link, int from_region, double margin);

/// The length of taut_path(d, channel, from, to, margin) (the same number, bit for bit),
/// computed in `scratch`.
double taut_length(const Decomposition& d, const Channel& channel, const Vec2& from, const Vec2& to, double margin,
                   FunnelScratch& scratch);

/// For each region, the links that bound it and lead to another region.
std::vector<std::vector<int>> links_of_regions(const Decomposition& d);

/// Moves route's crossings (its links seen from its regions, margin of each link's length from
/// its ends) to where the polyline is shortest; keeps the route when that is not shorter.
void optimise_crossings(const Decomposition& d, Route& route, double margin);

}  // namespace hgaplan::detail
