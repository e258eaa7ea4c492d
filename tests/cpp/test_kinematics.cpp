// Forward kinematics: equation (3) of the paper with relative joint angles.
#include "hgaplan/errors.hpp"
#include "hgaplan/kinematics/forward.hpp"
#include "hgaplan/kinematics/inverse.hpp"

#include <Eigen/Cholesky>

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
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

// approach_target: the damped-least-squares prediction that carries an inherited chromosome to
// the next intermediate goal.
namespace {
// The numerical 2 x 4 Jacobian of a 4-link arm's end effector, by central differences. Fixed sizes:
// the dynamic-size products and decompositions of Eigen cost this file most of its compile time.
using Jacobian = Eigen::Matrix<double, 2, 4>;
Jacobian numeric_jacobian(const Robot& r, Eigen::Vector4d q) {
    Jacobian J;
    for (Eigen::Index j = 0; j < 4; ++j) {
        const double h = 1e-6;
        q[j] += h;
        const Vec2 plus = end_effector(r, q.data());
        q[j] -= 2 * h;
        const Vec2 minus = end_effector(r, q.data());
        q[j] += h;
        J.col(j) = (plus - minus) / (2 * h);
    }
    return J;
}
}  // namespace

TEST_CASE("approach_target puts the end effector on a nearby reachable target") {
    const Robot r = arm({0.3, 1.1, 0.7, 0.9, 0.2});
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> angle(-2.5, 2.5), offset(-0.4, 0.4);
    std::vector<double> xy(2 * (r.dof() + 1));
    ApproachOptions o;
    o.tolerance = 1e-4;
    for (int trial = 0; trial < 200; ++trial) {
        Eigen::VectorXd q(5);
        for (Eigen::Index j = 0; j < 5; ++j) q[j] = angle(rng);
        const Vec2 from = end_effector(r, q.data());
        const Vec2 target = from + Vec2(offset(rng), offset(rng));
        // Only targets comfortably inside the reach, away from the base, are certain to be
        // reachable by small steps.
        if ((target - r.base).norm() > 2.8 || (target - r.base).norm() < 0.8) continue;
        const double before = (target - from).norm();
        const double d = approach_target(r, q.data(), target, o, xy.data());
        CAPTURE(trial);
        CHECK(d == doctest::Approx((end_effector(r, q.data()) - target).norm()));
        CHECK(d <= before);
        // From 0.4 away the damped steps converge within six iterations on all but near-singular
        // starts; the damping (5% of the reach) only slows the last steps.
        CHECK(d < 0.05 * before + 1e-4);
    }
}

TEST_CASE("approach_target's first step is the damped minimum-norm joint change") {
    const Robot r = arm({1.0, 0.8, 0.6, 0.4});
    Eigen::Vector4d q(0.4, -0.3, 0.5, 0.2);
    const Vec2 from = end_effector(r, q.data());
    const Vec2 target = from + Vec2(0.01, -0.02);
    ApproachOptions o;
    o.iterations = 1;
    Eigen::Vector4d moved = q;
    std::vector<double> xy(2 * (r.dof() + 1));
    approach_target(r, moved.data(), target, o, xy.data());
    const Jacobian J = numeric_jacobian(r, q);
    const double lambda = o.damping * r.reach();
    const Eigen::Matrix2d A = J * J.transpose() + lambda * lambda * Eigen::Matrix2d::Identity();
    const Eigen::Vector4d expected = J.transpose() * A.ldlt().solve(target - from);
    for (Eigen::Index j = 0; j < 4; ++j) CHECK(moved[j] - q[j] == doctest::Approx(expected[j]).epsilon(1e-6));
    // Undamped, it is the pseudo-inverse step: no other joint change removes the residual to
    // first order with a smaller norm. J has full row rank here, so its Moore-Penrose inverse is
    // J^T (J J^T)^-1 (a complete orthogonal decomposition gives the same, at twice this file's
    // compile time).
    o.damping = 0.0;
    moved = q;
    approach_target(r, moved.data(), target, o, xy.data());
    const Eigen::Matrix2d gram = J * J.transpose();
    REQUIRE(gram(0, 0) * gram(1, 1) - gram(0, 1) * gram(1, 0) > 1e-3);
    const Eigen::Vector4d pinv = J.transpose() * gram.ldlt().solve(target - from);
    for (Eigen::Index j = 0; j < 4; ++j) CHECK(moved[j] - q[j] == doctest::Approx(pinv[j]).epsilon(1e-5));
}

TEST_CASE("approach_target keeps the joint limits, caps its steps and never moves away") {
    Robot r = arm({1.0, 1.0, 1.0});
    r.limits.assign(3, JointLimit{-0.5, 0.5});
    std::vector<double> q{0.4, 0.4, 0.4};
    std::vector<double> xy(8);
    ApproachOptions o;
    o.iterations = 20;
    o.max_joint_step = 0.1;
    // Straight up: out of reach within these limits.
    const Vec2 target(0.5, 2.75);
    const double before = (end_effector(r, q.data()) - target).norm();
    std::vector<double> previous = q;
    o.iterations = 1;
    for (int it = 0; it < 20; ++it) {
        const double d = approach_target(r, q.data(), target, o, xy.data());
        CHECK(d <= before);
        for (std::size_t j = 0; j < 3; ++j) {
            CHECK(q[j] >= -0.5);
            CHECK(q[j] <= 0.5);
            CHECK(std::fabs(q[j] - previous[j]) <= 0.1 + 1e-12);
        }
        previous = q;
    }
    // Beyond the reach: the distance shrinks toward the reach boundary (slowly: the stretched
    // arm is singular, which is what the damping is for) and never past it.
    const Robot free_arm = arm({1.0, 1.0, 1.0});
    std::vector<double> p{0.3, 0.2, 0.1};
    o.iterations = 50;
    o.max_joint_step = 0.5;
    const Vec2 far(10.0, -0.25);
    const double initial = (end_effector(free_arm, p.data()) - far).norm();
    const double d = approach_target(free_arm, p.data(), far, o, xy.data());
    CHECK(d < initial - 0.1);
    CHECK(d >= far.x() - 0.5 - 3.0 - 1e-12);
}

TEST_CASE("forward_update recomputes the tip side only and gives forward_into's positions bit for bit") {
    std::mt19937_64 gen(22);
    std::uniform_real_distribution<double> angle(-3.0, 3.0), length(0.05, 1.5);
    for (const std::size_t k : {std::size_t{1}, std::size_t{2}, std::size_t{9}, std::size_t{100}, std::size_t{1500}}) {
        std::vector<double> links(k);
        for (double& l : links) l = length(gen);
        const Robot r = arm(links);
        std::vector<double> q(k), xy(2 * (k + 1)), heading(k), fresh(2 * (k + 1)), fresh_heading(k);
        for (double& a : q) a = angle(gen);
        forward_into(r, q.data(), xy.data(), heading.data());
        forward_into(r, q.data(), fresh.data());
        REQUIRE(std::memcmp(xy.data(), fresh.data(), xy.size() * sizeof(double)) == 0);
        // A chain of changes, each to the joints from `first` on (as a mutation of the tip side),
        // some from joint 0, some touching nothing (first = k).
        std::uniform_int_distribution<std::size_t> first_of(0, k);
        for (int step = 0; step < 40; ++step) {
            const std::size_t first = step % 7 == 0 ? 0 : first_of(gen);
            for (std::size_t i = first; i < k; ++i)
                if (gen() % 3 == 0) q[i] = angle(gen);
            forward_update(r, q.data(), first, xy.data(), heading.data());
            forward_into(r, q.data(), fresh.data(), fresh_heading.data());
            REQUIRE(std::memcmp(xy.data(), fresh.data(), xy.size() * sizeof(double)) == 0);
            REQUIRE(std::memcmp(heading.data(), fresh_heading.data(), heading.size() * sizeof(double)) == 0);
        }
    }
}
