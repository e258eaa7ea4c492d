#pragma once
/// @file
/// The plain reference for benchmarks: every link against every convex piece with Box2D's
/// b2TestOverlap, no broadphase and no early exit. Box2D adds a skin of b2_polygonRadius (0.01)
/// to each polygon and edge, so near misses under about 0.02 units count as hits: this is a
/// yardstick for speed, not the checker hgaplan uses.
#include "hgaplan/collision/checker.hpp"

#include <memory>

namespace hgaplan {

class Box2DReferenceChecker {
public:
    /// Builds b2PolygonShapes from the checker's convex pieces.
    /// @throws ScenarioError when a piece has an edge shorter than Box2D can weld (0.005).
    explicit Box2DReferenceChecker(const CollisionChecker& checker);
    ~Box2DReferenceChecker();
    Box2DReferenceChecker(const Box2DReferenceChecker&) = delete;
    Box2DReferenceChecker& operator=(const Box2DReferenceChecker&) = delete;

    /// Limits, walls, all link-piece pairs, all non-adjacent link pairs (self-collision on).
    bool collides(const double* q) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace hgaplan
