#include "hgaplan/collision/box2d_reference.hpp"

#include "hgaplan/errors.hpp"
#include "hgaplan/kinematics/forward.hpp"

#include <box2d/b2_collision.h>
#include <box2d/b2_edge_shape.h>
#include <box2d/b2_polygon_shape.h>

#include <vector>

namespace hgaplan {

struct Box2DReferenceChecker::Impl {
    Robot robot;
    Bounds bounds;
    std::vector<b2PolygonShape> pieces;
};

Box2DReferenceChecker::Box2DReferenceChecker(const CollisionChecker& checker) : impl_(std::make_unique<Impl>()) {
    impl_->robot = checker.robot();
    impl_->bounds = checker.workspace().bounds;
    for (std::size_t p = 0; p < checker.pieces().size(); ++p) {
        const auto& ring = checker.pieces()[p];
        std::vector<b2Vec2> points;
        for (std::size_t i = 0; i < ring.size(); ++i) {
            // Box2D asserts (aborts) on points it would weld: refuse such pieces instead.
            if ((ring[i] - ring[(i + 1) % ring.size()]).norm() < 2 * b2_linearSlop) {
                throw ScenarioError("convex piece " + std::to_string(p) + " has an edge too short for Box2D's reference check");
            }
            points.emplace_back(static_cast<float>(ring[i].x()), static_cast<float>(ring[i].y()));
        }
        b2PolygonShape shape;
        shape.Set(points.data(), static_cast<int32>(points.size()));
        impl_->pieces.push_back(shape);
    }
}

Box2DReferenceChecker::~Box2DReferenceChecker() = default;

bool Box2DReferenceChecker::collides(const double* q) const {
    const Robot& robot = impl_->robot;
    const std::size_t k = robot.dof();
    if (!robot.within_limits(q)) return true;
    thread_local std::vector<double> xy;
    thread_local std::vector<b2EdgeShape> edges;
    xy.resize(2 * (k + 1));
    edges.resize(k);
    forward_into(robot, q, xy.data());
    for (std::size_t j = 0; j <= k; ++j) {
        if (!impl_->bounds.contains(Vec2(xy[2 * j], xy[2 * j + 1]))) return true;
    }
    for (std::size_t i = 0; i < k; ++i) {
        edges[i].SetTwoSided(b2Vec2(static_cast<float>(xy[2 * i]), static_cast<float>(xy[2 * i + 1])),
                             b2Vec2(static_cast<float>(xy[2 * i + 2]), static_cast<float>(xy[2 * i + 3])));
    }
    b2Transform identity;
    identity.SetIdentity();
    bool hit = false;
    // Deliberately exhaustive: every pair is tested, as a plain loop would.
    for (std::size_t i = 0; i < k; ++i) {
        for (const b2PolygonShape& piece : impl_->pieces) hit |= b2TestOverlap(&edges[i], 0, &piece, 0, identity, identity);
    }
    if (robot.self_collision) {
        for (std::size_t i = 0; i + 2 < k; ++i) {
            for (std::size_t j = i + 2; j < k; ++j) hit |= b2TestOverlap(&edges[i], 0, &edges[j], 0, identity, identity);
        }
    }
    return hit;
}

}  // namespace hgaplan
