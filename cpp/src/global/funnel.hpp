#pragma once
// Shared by the route and the backbones (private to cpp/src/global).
#include "hgaplan/global/global_planner.hpp"

#include <utility>
#include <vector>

namespace hgaplan::detail {

/// One crossing point per portal minimising the polyline start -> portals -> goal, portals given
/// as (left, right) endpoints seen in the direction of travel (funnel, then coordinate descent).
std::vector<Vec2> optimal_crossings(const Vec2& start, const Vec2& goal, const std::vector<std::pair<Vec2, Vec2>>& portals);

/// Free link `link` as a portal (left, right) seen from region `from_region` (convex,
/// counter-clockwise: the link end its boundary reaches second is on the left), each end pulled
/// in by `margin` of the link's length.
std::pair<Vec2, Vec2> portal(const Decomposition& d, int link, int from_region, double margin);

/// For each region, the links that bound it and lead to another region.
std::vector<std::vector<int>> links_of_regions(const Decomposition& d);

/// Moves route's crossings (its links seen from its regions, margin of each link's length from
/// its ends) to where the polyline is shortest; keeps the route when that is not shorter.
void optimise_crossings(const Decomposition& d, Route& route, double margin);

}  // namespace hgaplan::detail
