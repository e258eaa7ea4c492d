#include "hgaplan/connect/direct.hpp"

#include "hgaplan/errors.hpp"
#include "hgaplan/kinematics/forward.hpp"
#include "hgaplan/kinematics/inverse.hpp"

#include <algorithm>
#include <cmath>

namespace hgaplan {

namespace {

using Clock = std::chrono::steady_clock;

// Streams of the intermediate postures, apart from the GA's and the refiner's.
constexpr std::uint64_t direct_stream = 0x646972656374ULL;  // "direct"

}  // namespace

MotionTester::MotionTester(const CollisionChecker& checker, std::size_t max_queries, std::size_t motion_queries,
                           Clock::time_point deadline)
    : checker_(checker), max_queries_(max_queries), motion_queries_(motion_queries), deadline_(deadline) {}

bool MotionTester::spent() {
    if (max_queries_ > 0 && queries_ >= max_queries_) out_of_budget_ = true;
    if (!out_of_budget_ && deadline_ != Clock::time_point::max() && Clock::now() >= deadline_) timed_out_ = true;
    return out_of_budget_ || timed_out_;
}

bool MotionTester::free(const double* a, const double* b) {
    MotionCheckOptions o;
    o.max_queries = motion_queries_;
    // Candidate motions are often long: more samples before the certificate reject a colliding
    // one for a few configuration tests (check_motion takes as many as the sweep needs, up to this).
    o.max_probes = 16;
    const MotionResult r = check_motion(checker_, a, b, o, &scratch_);
    ++checks_;
    queries_ += std::max<std::size_t>(r.queries, 1);  // a motion certified at once still counts
    return r.free();
}

std::vector<std::vector<double>> goal_postures_near(const CollisionChecker& checker, const std::vector<double>& q,
                                                    const Vec2& goal, double tolerance, std::size_t most) {
    const Robot& robot = checker.robot();
    const std::size_t k = robot.dof();
    std::vector<double> xy(2 * (k + 1));
    // Candidates: the postures that turn only two joints (closed form, the L1-nearest kind: a
    // door's links stay still while one joint beyond it swings), then q projected step by step
    // (least squares) with all joints or a tip-side block moving, for when every two-joint posture
    // collides. (The l1 projection's steps are two-joint steps too, at O(k^2) a step: measured on
    // clutter at 25 links, they cost more than the closed form and found nothing it did not.)
    std::vector<std::vector<double>> candidates = two_joint_postures(robot, q, goal, 4 * most);
    std::vector<std::size_t> firsts{0};
    for (std::size_t f : {k / 4, k / 2, (3 * k) / 4})
        if (f > firsts.back() && f + 1 < k) firsts.push_back(f);
    ProjectionOptions po;
    po.tolerance = 0.25 * tolerance;
    po.norm = ProjectionNorm::l2;
    for (std::size_t f : firsts) {
        po.first_joint = f;
        std::vector<double> g = q;
        project_to_target(robot, g.data(), goal, po, xy.data());
        candidates.push_back(std::move(g));
    }
    std::vector<std::pair<double, std::size_t>> order;
    for (std::size_t c = 0; c < candidates.size(); ++c) {
        if (!((end_effector(robot, candidates[c].data()) - goal).norm() <= 0.5 * tolerance)) continue;
        order.emplace_back(joint_distance_l1(q.data(), candidates[c].data(), k), c);
    }
    std::stable_sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<std::vector<double>> out;
    for (const auto& [distance, c] : order) {
        if (out.size() >= most) break;
        const std::vector<double>& g = candidates[c];
        bool seen = false;
        for (const auto& other : out) seen = seen || joint_distance_l1(other.data(), g.data(), k) <= 1e-9 * (1.0 + distance);
        if (seen || checker.collides(g.data())) continue;
        out.push_back(g);
    }
    return out;
}

DirectConnector::DirectConnector(const CollisionChecker& checker, DirectOptions options)
    : checker_(checker), options_(options) {
    if (options_.motion_queries == 0) throw ScenarioError("direct: motion_queries must be > 0");
}

std::optional<Path> DirectConnector::connect(const std::vector<double>& q, const Vec2& goal, double tolerance,
                                             const std::vector<double>* goal_configuration, std::uint64_t attempt,
                                             Clock::time_point deadline) {
    const Robot& robot = checker_.robot();
    const std::size_t k = robot.dof();
    MotionTester tester(checker_, options_.max_queries, options_.motion_queries, deadline);
    auto done = [&](std::optional<Path> path) {
        checks_ += tester.checks();
        queries_ += tester.queries();
        return path;
    };
    const std::vector<std::vector<double>> goals =
        goal_configuration ? std::vector<std::vector<double>>{*goal_configuration}
                           : goal_postures_near(checker_, q, goal, tolerance,
                                                std::max(options_.straight_goals, options_.two_piece_goals));
    for (std::size_t g = 0; g < goals.size() && g < options_.straight_goals && !tester.spent(); ++g)
        if (tester.free(q, goals[g])) return done(Path{q, goals[g]});

    // Two pieces through one intermediate posture: first the joints of one side to their goal
    // angles, then the others (an arm folds its tip, then swings, or swings, then unfolds), then
    // random postures about the middle of the straight motion.
    Rng rng(derive_seed(options_.seed, direct_stream, attempt));
    std::vector<std::size_t> splits;
    for (std::size_t b : {k / 2, k / 4, (3 * k) / 4})
        if (b > 0 && b < k && std::find(splits.begin(), splits.end(), b) == splits.end()) splits.push_back(b);
    std::vector<double> m(k);
    for (std::size_t g = 0; g < goals.size() && g < options_.two_piece_goals && !tester.spent(); ++g) {
        const std::vector<double>& target = goals[g];
        double spread = 0.0;
        for (std::size_t i = 0; i < k; ++i) spread = std::max(spread, std::fabs(target[i] - q[i]));
        for (std::size_t c = 0; c < options_.intermediates && !tester.spent(); ++c) {
            const std::size_t blockwise = 2 * splits.size();
            if (c < blockwise) {
                const std::size_t b = splits[c / 2];
                const bool tip_first = c % 2 == 0;
                for (std::size_t i = 0; i < k; ++i) m[i] = (i >= b) == tip_first ? target[i] : q[i];
            } else {
                const double u = rng.uniform(0.25, 0.75);
                const double sigma = 0.5 * spread / std::sqrt(static_cast<double>(k));
                for (std::size_t i = 0; i < k; ++i)
                    m[i] = std::clamp(q[i] + u * (target[i] - q[i]) + sigma * rng.normal(), robot.limits[i].lo,
                                      robot.limits[i].hi);
            }
            if (checker_.collides(m.data())) continue;
            if (tester.free(q, m) && tester.free(m, target)) return done(Path{q, m, target});
        }
    }
    return done(std::nullopt);
}

}  // namespace hgaplan
