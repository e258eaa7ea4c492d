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

// Arms of more links than this get the modal goal postures and the base-first intermediates
// (issue 22); the small arms' candidates are left as they were.
constexpr std::size_t modal_min_links = 17;
constexpr double two_pi = 6.283185307179586;

// Goal postures of the swing kind (issue 22): q changed by a turn a of the base joint and one
// change c of the shape of the others, (a, c) solved by Gauss-Newton steps so that the end
// effector is on the goal. Two shapes: one bend added to every joint beyond the base (c rad
// each), and the joints' own angles scaled by 1 + c (an arm's bends straightened or deepened
// together: a crumpled arm stretching along a corridor). Two unknowns for two coordinates: from
// each start guess (the base aimed at the goal, the shape changed by several amounts) the steps
// find one of the few postures of the family on the goal. A long arm's body follows such a change
// smoothly, every link turning a little, where a two-joint posture or a projection swings many
// links at once through a post or a wall.
struct ModalPosture {
    std::vector<double> q;
    int family;  // 0: the bend, 1: the scale
};

// The start guesses of modal_postures, and one solve from each (independent: they run on the
// threads side by side).
struct ModalStart {
    bool scale;
    double c;
};

struct ModalSetup {
    double aim = 0.0;  // the base's turn that aims q's tip at the goal
    std::vector<ModalStart> starts;
};

ModalSetup modal_setup(const Robot& robot, const std::vector<double>& q, const Vec2& goal) {
    const std::size_t k = robot.dof();
    ModalSetup out;
    if (k < 2) return out;
    std::vector<double> xy(2 * (k + 1));
    forward_into(robot, q.data(), xy.data());
    const Vec2 base = robot.base;
    const Vec2 tip0(xy[2 * k], xy[2 * k + 1]);
    out.aim = std::remainder(std::atan2(goal.y() - base.y(), goal.x() - base.x()) -
                                 std::atan2(tip0.y() - base.y(), tip0.x() - base.x()),
                             two_pi);
    const double others = static_cast<double>(k - 1);
    double bent = 0.0;  // the sum of |q| beyond the base: how much there is to scale
    for (std::size_t i = 1; i < k; ++i) bent += std::fabs(q[i]);
    for (double bend : {0.0, -1.0, 1.0, -2.0, 2.0}) out.starts.push_back({false, bend / others});
    if (bent > 0.5)
        for (double f : {-0.5, 0.5, -0.9}) out.starts.push_back({true, f});
    return out;
}

std::optional<ModalPosture> modal_solve(const Robot& robot, const std::vector<double>& q, const Vec2& goal,
                                        double tolerance, double aim, const ModalStart& start) {
    const std::size_t k = robot.dof();
    const double others = static_cast<double>(k - 1);
    std::vector<double> xy(2 * (k + 1)), g(k), shape(k, 0.0);
    for (std::size_t i = 1; i < k; ++i) shape[i] = start.scale ? q[i] : 1.0;
    // Each family's change of shape is bounded: a bend of at most 4 rad over the arm, a scale
    // that keeps the bends' signs (c > -1) and at most doubles them.
    const double c_lo = start.scale ? -1.0 : -4.0 / others, c_hi = start.scale ? 1.0 : 4.0 / others;
    const double c_step = start.scale ? 0.25 : 0.5 / others;
    double a = aim, c = start.c;
    bool reached = false;
    for (int it = 0; it < 40; ++it) {
        g[0] = q[0] + a;
        for (std::size_t i = 1; i < k; ++i) g[i] = q[i] + c * shape[i];
        forward_into(robot, g.data(), xy.data());
        const Vec2 tip(xy[2 * k], xy[2 * k + 1]);
        const Vec2 e = goal - tip;
        if (e.norm() <= 0.1 * tolerance) {
            reached = true;
            break;
        }
        // d tip / d a = perp(tip - p0); d tip / d c = the sum over joints 1.. of shape_j perp(tip - pj).
        Vec2 ja(-(tip.y() - xy[1]), tip.x() - xy[0]), jc(0.0, 0.0);
        for (std::size_t j = 1; j < k; ++j) jc += shape[j] * Vec2(-(tip.y() - xy[2 * j + 1]), tip.x() - xy[2 * j]);
        const double det = ja.x() * jc.y() - ja.y() * jc.x();
        if (!(std::fabs(det) > 1e-12)) break;
        const double da = (e.x() * jc.y() - e.y() * jc.x()) / det;
        const double dc = (ja.x() * e.y() - ja.y() * e.x()) / det;
        // Steps of at most 0.5 rad of the base and c_step of the shape.
        const double scale = std::max({1.0, std::fabs(da) / 0.5, std::fabs(dc) / c_step});
        a += da / scale;
        c += dc / scale;
    }
    if (!reached || !(c > c_lo && c < c_hi)) return std::nullopt;
    a = std::remainder(a, two_pi);
    g[0] = q[0] + a;
    for (std::size_t i = 1; i < k; ++i) g[i] = q[i] + c * shape[i];
    if (!robot.within_limits(g.data())) return std::nullopt;
    return ModalPosture{g, start.scale ? 1 : 0};
}

}  // namespace

MotionTester::MotionTester(const CollisionChecker& checker, std::size_t max_queries, std::size_t motion_queries,
                           Clock::time_point deadline, MotionWorkers* workers)
    : checker_(checker), max_queries_(max_queries), motion_queries_(motion_queries), deadline_(deadline),
      workers_(workers ? *workers : own_) {}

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
    const MotionResult r = check_motion(checker_, a, b, o, &workers_.own());
    ++checks_;
    queries_ += std::max<std::size_t>(r.queries, 1);  // a motion certified at once still counts
    return r.free();
}

bool MotionTester::free_in_pieces(const std::vector<double>& a, const std::vector<double>& b, std::size_t levels,
                                  std::vector<std::vector<double>>& between) {
    return pieces(a, b, levels, between, true);
}

bool MotionTester::pieces(const std::vector<double>& a, const std::vector<double>& b, std::size_t levels,
                          std::vector<std::vector<double>>& between, bool top) {
    MotionCheckOptions o;
    o.max_queries = motion_queries_;
    o.max_probes = 16;
    if (spent()) return false;
    // Four quarters, each certified on its own within the one motion's budget (which the re-check
    // gives every motion). A long motion's quarters together cost about what it costs whole (the
    // check's bound on the links' sweep grows with the motion's length), and they are independent.
    const std::size_t k = a.size();
    std::vector<std::vector<double>> cuts(3, std::vector<double>(k));
    for (std::size_t c = 0; c < 3; ++c) {
        const double t = 0.25 * static_cast<double>(c + 1);
        for (std::size_t i = 0; i < k; ++i) cuts[c][i] = a[i] + t * (b[i] - a[i]);
        if (checker_.collides(cuts[c].data())) return false;
    }
    auto from = [&](std::size_t c) -> const std::vector<double>& { return c == 0 ? a : cuts[c - 1]; };
    auto to = [&](std::size_t c) -> const std::vector<double>& { return c == 3 ? b : cuts[c]; };
    // With threads, all four are checked at once (speculatively: those after a failed one are
    // not counted); alone, each when its turn comes.
    MotionResult result[4];
    bool known[4] = {false, false, false, false};
    if (workers_.size() > 1) {
        workers_.for_each(4, [&](std::size_t c, MotionScratch& scratch) {
            result[c] = check_motion(checker_, from(c).data(), to(c).data(), o, &scratch);
        });
        std::fill(known, known + 4, true);
    }
    const std::size_t mark = between.size();
    bool whole = true;  // every quarter certified whole so far
    for (std::size_t c = 0; c < 4; ++c) {
        if (!known[c]) result[c] = check_motion(checker_, from(c).data(), to(c).data(), o, &workers_.own());
        ++checks_;
        queries_ += std::max<std::size_t>(result[c].queries, 1);  // a motion certified at once still counts
        bool ok = result[c].free();
        if (!ok && result[c].status == MotionStatus::budget && levels > 1) {
            // Given up for want of queries (no contact found): this quarter in four again, its
            // ends then rows of the path.
            ok = pieces(from(c), to(c), levels - 1, between, false);
            whole = false;
        }
        if (!ok) {
            between.resize(mark);
            return false;
        }
        if (c < 3) between.push_back(cuts[c]);
    }
    // The motion's four quarters certified whole: it is one row (the re-check certifies it in
    // the same four pieces). Below the top, the rows are the pieces the check certified whole.
    if (top && whole) between.resize(mark);
    return true;
}

std::vector<std::vector<double>> goal_postures_near(const CollisionChecker& checker, const std::vector<double>& q,
                                                    const Vec2& goal, double tolerance, std::size_t most,
                                                    MotionWorkers* workers) {
    const Robot& robot = checker.robot();
    const std::size_t k = robot.dof();
    // Candidates: the postures that turn only two joints (closed form, the L1-nearest kind: a
    // door's links stay still while one joint beyond it swings), then q projected step by step
    // (least squares) with all joints or a tip-side block moving, for when every two-joint posture
    // collides. (The l1 projection's steps are two-joint steps too, at O(k^2) a step: measured on
    // clutter at 25 links, they cost more than the closed form and found nothing it did not.)
    // Each kind, each projection and each swing's start guess is one task for the threads; the
    // candidates are then put in the one order, whatever thread found them.
    const ModalSetup setup = k >= modal_min_links ? modal_setup(robot, q, goal) : ModalSetup{};
    std::vector<std::size_t> firsts{0};
    for (std::size_t f : {k / 4, k / 2, (3 * k) / 4})
        if (f > firsts.back() && f + 1 < k) firsts.push_back(f);
    ProjectionOptions po;
    po.tolerance = 0.25 * tolerance;
    po.norm = ProjectionNorm::l2;
    std::vector<std::vector<double>> two_joint;
    std::vector<std::vector<double>> projected(firsts.size());
    std::vector<std::optional<ModalPosture>> solved(setup.starts.size());
    MotionWorkers alone;
    MotionWorkers& threads = workers ? *workers : alone;
    // The two-joint postures first (one task, the longest: at 200 links most of this call's
    // instructions, 96 joints' pairs solved and sorted), so that it runs beside the others rather
    // than after them; then the swings (a long arm's 40 forward passes each), then the projections.
    const std::size_t swings = setup.starts.size();
    threads.for_each(swings + firsts.size() + 1, [&](std::size_t task, MotionScratch&) {
        if (task == 0) {
            two_joint = two_joint_postures(robot, q, goal, 4 * most);
        } else if (task <= swings) {
            solved[task - 1] = modal_solve(robot, q, goal, tolerance, setup.aim, setup.starts[task - 1]);
        } else {
            ProjectionOptions o = po;
            o.first_joint = firsts[task - 1 - swings];
            std::vector<double> g = q, xy(2 * (k + 1));
            project_to_target(robot, g.data(), goal, o, xy.data());
            projected[task - 1 - swings] = std::move(g);
        }
    });
    std::vector<ModalPosture> modal;
    for (std::optional<ModalPosture>& m : solved)
        if (m) modal.push_back(std::move(*m));
    std::vector<std::vector<double>> candidates;
    for (const ModalPosture& m : modal) candidates.push_back(m.q);
    for (std::vector<double>& g : two_joint) candidates.push_back(std::move(g));
    for (std::vector<double>& g : projected) candidates.push_back(std::move(g));
    const std::size_t first_other = modal.size();
    // Each candidate's distances to the goal and from q, on the threads too (a long arm's
    // forward pass each).
    std::vector<double> off(candidates.size()), from_q(candidates.size());
    threads.for_each(candidates.size(), [&](std::size_t c, MotionScratch&) {
        off[c] = (end_effector(robot, candidates[c].data()) - goal).norm();
        from_q[c] = joint_distance_l1(q.data(), candidates[c].data(), k);
    });
    std::vector<std::pair<double, std::size_t>> order;
    for (std::size_t c = 0; c < candidates.size(); ++c) {
        if (!(off[c] <= 0.5 * tolerance)) continue;
        order.emplace_back(from_q[c], c);
    }
    std::stable_sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<std::vector<double>> out;
    std::vector<int> family;  // of out's postures: a swing family, or -1
    auto family_of = [&](std::size_t c) { return c < first_other ? modal[c].family : -1; };
    for (const auto& [distance, c] : order) {
        if (out.size() >= most) break;
        const std::vector<double>& g = candidates[c];
        bool seen = false;
        for (const auto& other : out) seen = seen || joint_distance_l1(other.data(), g.data(), k) <= 1e-9 * (1.0 + distance);
        if (seen || checker.collides(g.data())) continue;
        out.push_back(g);
        family.push_back(family_of(c));
    }
    // The nearest valid posture of each swing family is always tried, in place of the farthest
    // of the others (a long arm's two-joint postures and projections are many and near in L1).
    for (int f : {0, 1}) {
        if (most == 0 || std::find(family.begin(), family.end(), f) != family.end()) continue;
        for (const auto& [distance, c] : order) {
            if (family_of(c) != f || checker.collides(candidates[c].data())) continue;
            if (out.size() >= most) {
                std::size_t r = out.size();
                while (r-- > 0 && family[r] >= 0) {}
                if (r >= out.size()) break;  // all are swings already
                out.erase(out.begin() + static_cast<std::ptrdiff_t>(r));
                family.erase(family.begin() + static_cast<std::ptrdiff_t>(r));
            }
            out.push_back(candidates[c]);
            family.push_back(f);
            break;
        }
    }
    return out;
}

DirectConnector::DirectConnector(const CollisionChecker& checker, DirectOptions options, MotionWorkers* workers)
    : checker_(checker), options_(options), workers_(workers) {
    if (options_.motion_queries == 0) throw ScenarioError("direct: motion_queries must be > 0");
}

std::optional<Path> DirectConnector::connect(const std::vector<double>& q, const Vec2& goal, double tolerance,
                                             const std::vector<double>* goal_configuration, std::uint64_t attempt,
                                             Clock::time_point deadline) {
    const Robot& robot = checker_.robot();
    const std::size_t k = robot.dof();
    // A long arm's straight motions may be certified in pieces (4, 16, then 64: its check's bound on
    // the links' sweep grows with the motion's length), from a larger budget (piece_queries more).
    const bool long_arm = k >= modal_min_links && options_.piece_levels > 0;
    const std::size_t budget =
        long_arm && options_.max_queries > 0 ? options_.max_queries + options_.piece_queries : options_.max_queries;
    MotionTester tester(checker_, budget, options_.motion_queries, deadline, workers_);
    auto done = [&](std::optional<Path> path) {
        checks_ += tester.checks();
        queries_ += tester.queries();
        return path;
    };
    const std::vector<std::vector<double>> goals =
        goal_configuration ? std::vector<std::vector<double>>{*goal_configuration}
                           : goal_postures_near(checker_, q, goal, tolerance,
                                                std::max(options_.straight_goals, options_.two_piece_goals), workers_);
    for (std::size_t g = 0; g < goals.size() && g < options_.straight_goals && !tester.spent(); ++g) {
        if (!long_arm) {
            if (tester.free(q, goals[g])) return done(Path{q, goals[g]});
            continue;
        }
        std::vector<std::vector<double>> between;
        if (tester.free_in_pieces(q, goals[g], options_.piece_levels, between)) {
            Path path{q};
            for (std::vector<double>& m : between) path.push_back(std::move(m));
            path.push_back(goals[g]);
            return done(std::move(path));
        }
    }

    // Two pieces through one intermediate posture: first the joints of one side to their goal
    // angles, then the others (an arm folds its tip, then swings, or swings, then unfolds), then
    // random postures about the middle of the straight motion.
    Rng rng(derive_seed(options_.seed, direct_stream, attempt));
    std::vector<std::size_t> splits;
    // A long arm also aims its base first, or last (the swing's turn apart from its bend).
    for (std::size_t b : {k / 2, k / 4, (3 * k) / 4, k >= modal_min_links ? std::size_t{1} : std::size_t{0}})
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
            // A block-wise posture equal to q or to the target (the moved joints all on one side
            // of the split, as a two-joint posture's often are) is the straight motion again.
            if (m == q || m == target) continue;
            if (checker_.collides(m.data())) continue;
            if (tester.free(q, m) && tester.free(m, target)) return done(Path{q, m, target});
        }
    }
    return done(std::nullopt);
}

}  // namespace hgaplan
