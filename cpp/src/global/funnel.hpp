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

/// portal(d, link, from_region, margin) for one decomposition and margin, each worked out once
/// and kept (the same numbers, bit for bit): a taut length in the body route's search walks the
/// whole channel from the base, and its portals are the same few links again and again.
/// One per thread; it keeps a reference to `d`, which must outlive it.
class PortalTable {
public:
    PortalTable(const Decomposition& d, double margin)
        : d_(d), margin_(margin), known_(2 * d.edges.size(), 0), portals_(2 * d.edges.size()) {}
    std::pair<Vec2, Vec2> at(int link, int from_region) {
        const RegionEdge& e = d_.edges[static_cast<std::size_t>(link)];
        if (from_region != e.region_a && from_region != e.region_b) return portal(d_, link, from_region, margin_);
        const std::size_t k = 2 * static_cast<std::size_t>(link) + (from_region == e.region_a ? 0 : 1);
        if (!known_[k]) {
            portals_[k] = portal(d_, link, from_region, margin_);
            known_[k] = 1;
        }
        return portals_[k];
    }
    const Decomposition& decomposition() const { return d_; }
    double margin() const { return margin_; }

private:
    const Decomposition& d_;
    double margin_;
    std::vector<char> known_;
    std::vector<std::pair<Vec2, Vec2>> portals_;
};

/// path_length(taut_path(d, channel, from, to, margin)) for the table's decomposition and margin
/// (the same number, bit for bit), computed in `scratch` with the portals taken from `table`.
double taut_length(const Channel& channel, const Vec2& from, const Vec2& to, PortalTable& table, FunnelScratch& scratch);

/// For each region, the links that bound it and lead to another region.
std::vector<std::vector<int>> links_of_regions(const Decomposition& d);

/// Moves route's crossings (its links seen from its regions, margin of each link's length from
/// its ends) to where the polyline is shortest; keeps the route when that is not shorter.
void optimise_crossings(const Decomposition& d, Route& route, double margin);

}  // namespace hgaplan::detail
