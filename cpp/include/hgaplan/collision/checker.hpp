#pragma once
/// @file
/// Collision and clearance queries of an arm in a workspace.
///
/// Obstacles are split into convex pieces of at most 8 vertices (CGAL's convex partition); a
/// broadphase keeps the cost in proportion to the pieces near the arm: for configuration checks a
/// uniform grid over the pieces' boxes (a plain box scan for up to 8 pieces) and, on arms of 12
/// or more links, strips of link boxes for self-collision; for distances Box2D's b2DynamicTree.
/// check() keeps the all-pairs order (walls, obstacles, self) so its first contact is unchanged;
/// collides() gives the same answers through the broadphases. The narrow phase is a separating-axis test in double
/// precision on the pieces' own vertices: Box2D 2.4 works in float and adds a 0.01 skin to
/// polygons, which would make answers depend on the scene's scale. Touching counts as collision.
#include "hgaplan/geometry/workspace.hpp"
#include "hgaplan/robot/robot.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace hgaplan {

/// What a configuration hits, if anything.
struct Contact {
    enum class Kind { none, wall, obstacle, self, limits };
    Kind kind = Kind::none;
    /// The (0-based) link that hits; -1 for none. For limits: the joint.
    int link = -1;
    /// The obstacle index (obstacle), the other link (self), or -1.
    int other = -1;

    bool collides() const { return kind != Kind::none; }
};

/// link_clearance with what a directional motion step needs (see link_clearance_directional).
struct LinkClearance {
    /// As link_clearance, but at most the radius asked for; 0 in contact.
    double distance = 0.0;
    /// A lower bound on the distance to the walls and to every piece but the nearest (at most
    /// the radius).
    double others = 0.0;
    /// When has_plane: the nearest piece lies in the half-plane {x : normal . x <= support}
    /// (normal of unit length), and the link beyond it, in {x : normal . x > support}.
    Vec2 normal = Vec2::Zero();
    double support = 0.0;
    bool has_plane = false;
    /// The nearest piece (an index into pieces()), or -1 when nothing but walls is nearer than
    /// the radius.
    int piece = -1;
};

/// Thread safety: every const member may be called from many threads at once.
class CollisionChecker {
public:
    /// Builds the convex pieces and the broadphase. The workspace and robot must be valid
    /// (see validate_scenario); they are copied.
    CollisionChecker(const Workspace& workspace, const Robot& robot);
    ~CollisionChecker();
    CollisionChecker(CollisionChecker&&) noexcept;
    CollisionChecker& operator=(CollisionChecker&&) noexcept;
    CollisionChecker(const CollisionChecker&) = delete;
    CollisionChecker& operator=(const CollisionChecker&) = delete;

    const Workspace& workspace() const;
    const Robot& robot() const;

    /// True when configuration q (k angles) leaves its joint limits, leaves the bounds, touches
    /// an obstacle, or (with self-collision on) crosses a non-adjacent link. Allocation free.
    bool collides(const double* q) const;
    /// collides() for `count` configurations stored one array per joint: joint i of
    /// configuration n is q_soa[i * count + n]; out[n] = 1 when it collides. The forward
    /// kinematics runs over lanes of configurations side by side (issue 11). The same answers as
    /// collides(), bit for bit; one thread (split the columns to use more: each answer depends on
    /// its own configuration only). Allocation free for arms of up to 128 links.
    void collides_batch(const double* q_soa, std::size_t count, std::uint8_t* out) const;
    /// The same test on joint positions from forward_into (2(k+1) doubles); limits not checked.
    bool collides_positions(const double* xy) const;
    /// Like collides(), but says what is hit (the first hit found: limits, walls, obstacles, self).
    Contact check(const double* q) const;
    /// Human-readable form of a contact: "link 3 hits obstacles[1] (\"B\")".
    std::string describe(const Contact& contact) const;

    /// Distance from the arm to the nearest obstacle or wall; 0 when it touches or crosses one.
    /// For bars (width > 0) it is measured from the bar's outline.
    double clearance(const double* q) const;
    /// Distance from link `link` (positions xy as from forward_into) to the nearest obstacle or
    /// wall; 0 in contact. Meant for motion certificates: for link 0 of a segment arm the fixed
    /// base is left out of the wall distance (it never moves; the segment stays inside the bounds
    /// while its far end does), so a base on a wall does not stop every motion. clearance() counts
    /// the base.
    double link_clearance(const double* xy, std::size_t link) const;
    /// link_clearance split for the motion check's directional step (issue 11): the nearest
    /// piece, everything else as one distance, and with `with_plane` the nearest piece's
    /// half-plane. Pieces `radius` or more away are not measured (the caller needs no more).
    LinkClearance link_clearance_directional(const double* xy, std::size_t link, double radius,
                                             bool with_plane = true) const;
    /// Fills in the half-plane of clearance.piece (from link_clearance_directional at the same xy
    /// and link) when it was asked for without: it costs about a third of the query.
    void nearest_half_plane(const double* xy, std::size_t link, LinkClearance& clearance) const;
    /// The walls' part of link_clearance: the distance from link `link` to the workspace bounds
    /// alone, with the same fixed-base exception; 0 on or beyond a wall.
    double link_wall_distance(const double* xy, std::size_t link) const;
    /// Distance between links a and b (positions xy); 0 when they touch.
    double link_pair_distance(const double* xy, std::size_t a, std::size_t b) const;
    /// link_pair_distance for every non-adjacent pair a < b - 1, in the order (0,2), (0,3), ...,
    /// (0,k-1), (1,3), ...: (k-1)(k-2)/2 doubles into out, the same values bit for bit, with each
    /// link's outline built once (the motion start's O(k^2) part, issue 22). Allocation free
    /// for arms of up to 128 links.
    void link_pair_distances(const double* xy, double* out) const;
    /// Whether link `link` (positions xy) leaves the bounds or touches an obstacle: the
    /// configuration check's tests for one link, with the same answers.
    bool link_collides(const double* xy, std::size_t link) const;
    /// Whether links a and b (positions xy) touch or cross: the self-collision test of the
    /// configuration check for one pair (it does not look at adjacency).
    bool links_cross(const double* xy, std::size_t a, std::size_t b) const;

    /// Number of convex pieces the obstacles were split into.
    std::size_t piece_count() const;
    /// The convex pieces (counter-clockwise), and for each the obstacle it came from.
    const std::vector<std::vector<Vec2>>& pieces() const;
    const std::vector<int>& piece_owner() const;
    /// Absolute tolerance used for "touching": 1e-12 of the scene's diagonal.
    double tolerance() const;

private:
    friend bool collides_positions_reference(const CollisionChecker& checker, const double* xy);
    friend int collides_filter_verdict(const CollisionChecker& checker, const double* q);
    friend double filter_position_error(const CollisionChecker& checker);
    friend bool collides_positions_self_first(const CollisionChecker& checker, const double* xy);
    friend double link_clearance_reference(const CollisionChecker& checker, const double* xy, std::size_t link);
    friend double link_pair_distance_reference(const CollisionChecker& checker, const double* xy, std::size_t a,
                                               std::size_t b);
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace hgaplan
