#pragma once
/// @file
/// Plain geometric types shared by every area: points, rectangles, polygons.
#include <Eigen/Core>

#include <cmath>
#include <string>
#include <vector>

namespace hgaplan {

/// A point or vector in the plane, in workspace units.
using Vec2 = Eigen::Vector2d;

/// An axis-aligned rectangle: the walls of the workspace.
struct Bounds {
    double xmin = 0.0;
    double ymin = 0.0;
    double xmax = 1.0;
    double ymax = 1.0;

    double width() const { return xmax - xmin; }
    double height() const { return ymax - ymin; }
    /// Closed containment: a point on a wall is inside.
    bool contains(const Vec2& p) const { return p.x() >= xmin && p.x() <= xmax && p.y() >= ymin && p.y() <= ymax; }
    /// Strict containment: a point on a wall is not inside.
    bool strictly_contains(const Vec2& p) const { return p.x() > xmin && p.x() < xmax && p.y() > ymin && p.y() < ymax; }
    /// The diagonal: the scene's length scale, used to make tolerances relative.
    double diagonal() const { return std::hypot(width(), height()); }
};

/// A simple polygon obstacle, as given: either orientation, convex or not.
struct Polygon {
    std::string name;
    std::vector<Vec2> vertices;
};

/// Twice the signed area (shoelace): positive for counter-clockwise vertex order.
double twice_signed_area(const std::vector<Vec2>& ring);

/// Point in closed polygon (boundary counts as inside), exact on double input.
bool point_in_polygon(const std::vector<Vec2>& ring, const Vec2& p);

}  // namespace hgaplan
