#pragma once
/// @file
/// Exact polygon operations on double input (CGAL's exact predicates behind this header).
#include "hgaplan/geometry/types.hpp"

#include <optional>
#include <utility>
#include <vector>

namespace hgaplan {

/// The ring without repeated consecutive vertices and without vertices collinear with their
/// neighbours (exact test), in its original orientation. May return fewer than 3 vertices.
std::vector<Vec2> clean_ring(const std::vector<Vec2>& ring);

/// The first pair of edges (i, j), i < j, that cross or overlap, where edge i joins vertex i to
/// vertex i+1; adjacent edges count only when they fold back onto each other.
/// std::nullopt when the ring is simple. Exact. O(n^2) edge pairs with bounding-box rejection.
std::optional<std::pair<std::size_t, std::size_t>> find_edge_crossing(const std::vector<Vec2>& ring);

/// Splits a simple polygon (either orientation, cleaned) into convex pieces of at most
/// `max_vertices` (>= 3) vertices each, counter-clockwise. Uses CGAL's Hertel-Mehlhorn
/// approximate convex partition; a piece with more vertices is fanned into smaller ones.
std::vector<std::vector<Vec2>> convex_partition(const std::vector<Vec2>& ring, std::size_t max_vertices = 8);

}  // namespace hgaplan
