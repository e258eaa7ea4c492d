#pragma once
/// @file
/// Body-aware global planning (our extension, beyond the paper, whose global planner routes the
/// end effector alone): where the whole arm can be, not only its tip.
///
/// The arm's body is a path from the fixed base to the tip through free space. Certified motions
/// never let it jump over an obstacle, so while the tip follows a route, the body stays in one
/// homotopy class: that of the start posture's body followed by the route so far. A class is a
/// Channel, the free links such a path crosses with back-and-forth crossings cancelled (the
/// regions are convex and every free link ends on an obstacle or a wall, so paths with the same
/// reduced sequence are homotopic). The shortest path of a class from the base (taut_path) is
/// the backbone the body can lie along; its length is the reach the class needs: a point whose
/// backbone is longer than the arm cannot be reached in that class, whatever the posture.
#include "hgaplan/global/global_planner.hpp"
#include "hgaplan/robot/robot.hpp"

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace hgaplan {

/// A homotopy class of paths from a fixed point of free space, as the free links they cross.
struct Channel {
    /// Region of the fixed start point.
    int first_region = -1;
    /// Free links crossed in order, reduced: never the same link twice in a row.
    std::vector<int> links;
    /// regions[i]: the region entered by crossing links[i].
    std::vector<int> regions;

    /// The region the class ends in.
    int region() const { return regions.empty() ? first_region : regions.back(); }
    /// Crosses `link`, a link of region(): appends it, or, when it is the link crossed last,
    /// cancels that crossing (going back the way one came).
    void cross(const Decomposition& d, int link);
    bool operator==(const Channel& o) const { return first_region == o.first_region && links == o.links; }
};

/// The channel of a polyline in free space (say, an arm's joint positions, base first): the
/// links its segments cross, in order, reduced. A segment is split until both halves' ends lie
/// in one region (convex, so the piece between them does too) or in two regions that share a
/// link. std::nullopt when a point is not in free space.
std::optional<Channel> channel_of_polyline(const Decomposition& d, const std::vector<Vec2>& points);

/// The shortest path from `from` (in channel.first_region) to `to` (in channel.region()) in the
/// channel's class, crossing each link at least `margin` (a fraction of its length, 0 <= margin
/// < 0.5) from its ends. With margin 0 its length is the class's geodesic distance.
std::vector<Vec2> taut_path(const Decomposition& d, const Channel& channel, const Vec2& from, const Vec2& to,
                            double margin);

/// Length of a polyline.
double path_length(const std::vector<Vec2>& points);

/// The channel of the body at every IG when the tip follows `route` from a start posture whose
/// body has channel `body` (ending in the route's first region): `body` followed by the route's
/// links crossed before each IG.
std::vector<Channel> channels_along(const Decomposition& d, const Channel& body, const Route& route,
                                    const std::vector<Vec2>& goals);

/// A route for the tip that the body can follow: Dijkstra over channels of the body (one state
/// per class), the tip's path length as the cost, keeping only the states whose backbone to the
/// tip (taut_path, margin 0) is at most `reach`. The tip crosses each link at one of five points
/// (0.1 to 0.9 of its length): the one that keeps its path shortest among those the body
/// reaches with 5% to spare, else the one needing the least reach. The tip starts at
/// `tip` with the body in `body`; the route ends at `goal`. std::nullopt when none is found
/// within `max_states` expanded states.
std::optional<Route> find_body_route(const Decomposition& d, const Vec2& base, const Channel& body, const Vec2& tip,
                                     const Vec2& goal, double reach, std::size_t max_states = 20000);

/// As above with the tip routed over the regions of `route_d` while the body's channels and
/// backbones are those of `body_d` (the same free space, or less of it: route_d may hold extra
/// obstacles the tip keeps out of). A state is a body channel with the tip's region. Each
/// crossing of a link of route_d listed in `penalised` costs `penalty` more (steering the search
/// off routes already tried).
std::optional<Route> find_body_route(const Decomposition& route_d, const Decomposition& body_d, const Vec2& base,
                                     const Channel& body, const Vec2& tip, const Vec2& goal, double reach,
                                     std::size_t max_states = 20000, const std::vector<int>& penalised = {},
                                     double penalty = 0.0);

/// A posture along a backbone (base first, the tip's target last), follow-the-leader from the
/// tip: the tip on the backbone's end, each joint before it on the backbone one link length
/// back, until the backbone is used up; the links left over join the base to the last joint
/// placed along a circular arc of their length (the slack of a backbone shorter than the arm is
/// taken up near the base, as a smooth bulge), bent to the side the `previous` posture's links
/// there turn to (null: to the right of the chord; Slack::arc_flipped: to the other side), or
/// (Slack::keep) keep the previous posture's angles, the backbone's part then starting where
/// they end, or (Slack::zigzag) zig-zag about the straight line from the base, or
/// (Slack::shrink) lie along the previous posture's body from the base to its joint nearest the
/// backbone's part, scaled about the base to their length (the arc when that joint is not past
/// them: no loop to shrink). The arc is the
/// circle on which the links, as chords, reach the last joint placed exactly. Angles relative,
/// clamped into the limits; `q` gets dof().
enum class Slack {
    arc,          ///< a circular arc bulging to the side the previous posture turns to
    arc_flipped,  ///< the same arc bulging to the other side
    keep,         ///< the previous posture's angles kept for the links left over
    zigzag,       ///< a zig-zag about the straight line from the base
    /// the previous posture's body from the base to its joint nearest the backbone's part,
    /// scaled about the base to the links left over (a loop of slack shrinks where it lay)
    shrink,
};
void fit_backbone(const Robot& robot, const std::vector<Vec2>& backbone, double* q, const double* previous = nullptr,
                  Slack slack = Slack::arc);

/// Distance from point p to a polyline.
double distance_to_polyline(const Vec2& p, const std::vector<Vec2>& polyline);

}  // namespace hgaplan

namespace hgaplan {

/// What the body-aware global planner adds to a GlobalPath.
struct BodyGuide {
    /// Per IG: the taut backbone of its body's channel from the base to the IG, crossing links
    /// kDefaultRouteMargin from their ends (the body's corridor). Empty when no guidance applies.
    std::vector<std::vector<Vec2>> backbones;
    /// Per IG: the geodesic length the arm needs in that class (the margin-0 backbone's length).
    std::vector<double> needed_reach;
    /// The route was replaced by find_body_route's.
    bool body_route = false;
    /// Empty, or why the plan cannot succeed: the first IG no posture of its class reaches.
    std::string unreachable;
    /// The body's class with the tip on the goal: what tells two routes apart.
    Channel goal_class;
    /// The links the route crossed in the decomposition it was searched on (with the disc about
    /// the base when round_disc, with the base joint's cut when cut): what
    /// alternative_body_guide steers off.
    std::vector<int> searched_links;
    bool round_disc = false;
    /// The route, the body's channels and the backbones keep off the base joint's cut
    /// (guide_body's cut_base).
    bool cut = false;
};

/// Makes `global` (planned on `workspace`) body-aware for an arm starting at joint positions
/// `joints` (base first, as forward_into gives them): replaces its route by find_body_route's
/// when one is found and resamples the IGs at `spacing`, then fills the guide. The route is
/// searched first on the free space less a disc about the base (a quarter of the reach, less
/// where the start's tip or the goal is nearer), so that the tip goes round the base instead of
/// folding the arm up through it; without that disc when it finds none. Its crossings are
/// optimised (kind optimised) only when it was found on `global`'s decomposition itself.
/// Leaves `global` as it is when the start's body is not in free space or no body route is
/// found (the guide then still checks the tip route's IGs).
///
/// With `cut_base` (PlannerOptions::base_cut), when the base joint's range is at most one turn,
/// those searches are first made with the base joint's cut added as an obstacle, for the tip
/// and for the body: a thin slit from near the base out through the wall, along the middle of
/// the directions the first link can never point in ([-pi, pi]: along -x). The first link
/// cannot turn through that direction, so a tip swept round the base across it leaves the body
/// wound round the base by that much more, which an arm much longer than its first link cannot
/// be; a route that keeps off the cut has the base turn the other way. It is a preference, not
/// a constraint: the searches without the cut follow when those with it find no route (or the
/// start's body lies across the cut), and the GA's postures may still cross it.
///
/// `cache`, when given, supplies the decompositions with the cut and the disc (made once for the
/// workspace; see hgaplan/global/decomposition_cache.hpp): the guide is the same.
BodyGuide guide_body(GlobalPath& global, const Workspace& workspace, const Robot& robot,
                     const std::vector<Vec2>& joints, RouteKind kind, double spacing, bool cut_base = true,
                     class DecompositionCache* cache = nullptr);

/// The backbones of `global`'s own route, without guide_body's searches (no body route, no cut,
/// no disc): per IG, the taut path from the base to the IG in the class of the start's body
/// (`joints`, base first) followed by the route so far, crossing links kDefaultRouteMargin from
/// their ends. Empty when the start's body is not in free space or there is no route. What the
/// route walk fits its postures to (hgaplan/connect/walk.hpp).
std::vector<std::vector<Vec2>> route_backbones(const GlobalPath& global, const std::vector<Vec2>& joints);

/// Another body route than those of `tried` (guides from guide_body or from this function; our
/// extension, PlannerOptions::routes): the same search, with every link their routes crossed
/// costing half the reach more, so that it leaves their homotopy classes where another class
/// reaches the goal. Fills `global` and returns the guide as guide_body does, or std::nullopt
/// (leaving `global` as it was) when no body route is found or the one found ends in a class a
/// tried route ends in.
std::optional<BodyGuide> alternative_body_guide(GlobalPath& global, const Workspace& workspace, const Robot& robot,
                                                const std::vector<Vec2>& joints, RouteKind kind, double spacing,
                                                const std::vector<BodyGuide>& tried, bool cut_base = true,
                                                class DecompositionCache* cache = nullptr);

}  // namespace hgaplan
