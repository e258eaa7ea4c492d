// Forward kinematics: equation (3) of the paper with relative joint angles.
#include "hgaplan/errors.hpp"
#include "hgaplan/kinematics/forward.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <random>

using namespace hgaplan;

namespace {
Robot arm(std::vector<double> links) {
    Robot r;
    r.base = Vec2(0.5, -0.25);
    r.links = std::move(links);
    r.limits.assign(r.links.size(), JointLimit{});
    return r;
}
}  // namespace

TEST_CASE("a straight arm along +x ends at base + reach") {
    const Robot r = arm({1.0, 2.0, 0.5});
    const JointPositions p = forward(r, Eigen::Vector3d::Zero());
    CHECK(p.rows() == 4);
    CHECK(p(3, 0) == doctest::Approx(4.0));
    CHECK(p(3, 1) == doctest::Approx(-0.25));
}

TEST_CASE("relative angles accumulate: two quarter turns point the last link along -x") {
    const Robot r = arm({1.0, 1.0, 1.0});
    const JointPositions p = forward(r, Eigen::Vector3d(M_PI / 2, M_PI / 2, 0.0));
    CHECK(p(1, 0) == doctest::Approx(0.5));
    CHECK(p(1, 1) == doctest::Approx(0.75));
    CHECK(p(3, 0) == doctest::Approx(-1.5));
    CHECK(p(3, 1) == doctest::Approx(0.75));
}

TEST_CASE("batch, single and end-effector forms agree on random configurations") {
    const Robot r = arm({0.3, 1.1, 0.7, 0.9, 0.2});
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> angle(-M_PI, M_PI);
    ConfigurationBatch Q(50, 5);
    for (Eigen::Index i = 0; i < Q.size(); ++i) Q.data()[i] = angle(rng);
    const auto flat = forward_batch(r, Q);
    for (Eigen::Index n = 0; n < Q.rows(); ++n) {
        const Eigen::VectorXd q = Q.row(n).transpose();
        const JointPositions p = forward(r, q);
        for (Eigen::Index j = 0; j < p.rows(); ++j) {
            CHECK(flat(n, 2 * j) == doctest::Approx(p(j, 0)).epsilon(1e-14));
            CHECK(flat(n, 2 * j + 1) == doctest::Approx(p(j, 1)).epsilon(1e-14));
            if (j > 0) CHECK((p.row(j) - p.row(j - 1)).norm() == doctest::Approx(r.links[j - 1]));
        }
        const Vec2 ee = end_effector(r, q.data());
        CHECK(ee.x() == doctest::Approx(p(5, 0)));
        CHECK(ee.y() == doctest::Approx(p(5, 1)));
    }
}

TEST_CASE("a configuration of the wrong size is an error, not a crash") {
    const Robot r = arm({1.0, 1.0});
    CHECK_THROWS_AS(forward(r, Eigen::Vector3d::Zero()), ScenarioError);
    CHECK_THROWS_AS(forward_batch(r, ConfigurationBatch::Zero(2, 3)), ScenarioError);
}
