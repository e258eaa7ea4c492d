#pragma once
/// @file
/// The workspace: a rectangle with polygon obstacles.
#include "hgaplan/geometry/types.hpp"

#include <string>
#include <vector>

namespace hgaplan {

/// The rectangle the arm must stay inside and the obstacles in it. Obstacles may touch the walls
/// or each other and may overlap (they then act as their union).
struct Workspace {
    Bounds bounds;
    std::vector<Polygon> obstacles;

    /// "obstacles[2] (\"B\")": how error messages name an obstacle.
    std::string obstacle_label(std::size_t index) const;
    /// True when p lies in the closed region of some obstacle.
    bool point_in_obstacle(const Vec2& p) const;
};

}  // namespace hgaplan
