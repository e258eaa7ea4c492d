#include "hgaplan/refine/refine.hpp"

#include "hgaplan/errors.hpp"
#include "hgaplan/kinematics/forward.hpp"
#include "hgaplan/kinematics/inverse.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace hgaplan {

namespace {

using Clock = std::chrono::steady_clock;

// An edit counts when it shortens the path by more than this share of its L1 length: below it
// the rounding of the sums decides, and a refinement could trade equal lengths forever.
constexpr double min_gain = 1e-9;

// The stream of the refiner, apart from every stream of the GA (which derive from the master
// seed with small first positions).
constexpr std::uint64_t refine_stream = 0x726566696e65ULL;  // "refine"

std::size_t draw(Rng& rng, std::size_t n) { return n <= 1 ? 0 : static_cast<std::size_t>(rng.below(static_cast<std::uint32_t>(n))); }

std::string fmt(double v) {
    std::ostringstream s;
    s.precision(6);
    s << v;
    return s.str();
}

// L1 length of rows first..last of a path (last > first).
double window_length(const Path& path, std::size_t first, std::size_t last) {
    double sum = 0.0;
    for (std::size_t r = first + 1; r <= last; ++r)
        sum += joint_distance_l1(path[r - 1].data(), path[r].data(), path[r].size());
    return sum;
}

}  // namespace

PathRefiner::PathRefiner(const CollisionChecker& checker, RefineOptions options)
    : checker_(checker), options_(std::move(options)), rng_(derive_seed(options_.seed, refine_stream)),
      xy_(2 * (checker.robot().dof() + 1)) {
    if (!options_.max_queries)
        options_.max_queries = std::min(options_.queries_per_link * checker.robot().dof(), options_.queries_cap);
    if (options_.goal && !(options_.goal_tolerance > 0.0))
        throw ScenarioError("refine: goal_tolerance must be > 0 with a point goal, got " + fmt(options_.goal_tolerance));
    if (!(options_.time_limit > 0.0))
        throw ScenarioError("refine: time_limit must be > 0, got " + fmt(options_.time_limit));
    if (options_.motion_queries == 0) throw ScenarioError("refine: motion_queries must be > 0");
    if (!(options_.reroute_step > 0.0) || !std::isfinite(options_.reroute_step))
        throw ScenarioError("refine: reroute_step must be a finite number > 0, got " + fmt(options_.reroute_step));
    if (!(options_.reroute_gate >= 0.0) || !(options_.reroute_min_excess >= 0.0))
        throw ScenarioError("refine: reroute_gate and reroute_min_excess must be >= 0, got " + fmt(options_.reroute_gate) +
                            " and " + fmt(options_.reroute_min_excess));
}

MotionTester& PathRefiner::tester() {
    if (!tester_) tester_.emplace(checker_, *options_.max_queries, options_.motion_queries);
    return *tester_;
}

bool PathRefiner::spent() {
    const bool spent = tester().spent();
    stats_.out_of_budget = tester_->out_of_budget();
    stats_.timed_out = tester_->timed_out();
    return spent;
}

bool PathRefiner::collides(const std::vector<double>& q) {
    tester().charge(1);  // a configuration test counts as a query of the budget
    stats_.queries = tester_->queries();
    return checker_.collides(q.data());
}

bool PathRefiner::rejected_by_samples(const std::vector<double>& a, const std::vector<double>& b) {
    // How far the tip can move (each joint's change times the length beyond it), in shortest
    // links: a motion that sweeps less is left to the certificate's own samples.
    const Robot& robot = checker_.robot();
    const std::size_t k = robot.dof();
    double beyond = 0.0, sweep = 0.0;
    for (std::size_t i = k; i-- > 0;) {
        beyond += robot.links[i];
        sweep += std::abs(b[i] - a[i]) * beyond;
    }
    const double links = sweep / robot.shortest_link();
    const std::size_t samples = links < 1.0 ? 0 : links < 4.0 ? 3 : 7;
    sample_.resize(k);
    for (std::size_t n = 1; n <= samples; ++n) {
        const double t = van_der_corput(n);  // 1/2, 1/4, 3/4, 1/8, ...
        for (std::size_t i = 0; i < k; ++i) sample_[i] = a[i] + t * (b[i] - a[i]);
        if (collides(sample_)) return true;
    }
    return false;
}

bool PathRefiner::motion_free(const std::vector<double>& a, const std::vector<double>& b, bool sampled) {
    // Rows that did not change from one round to the next are offered the same motions again
    // (the farthest span that failed, the goal postures that collided): each is checked once.
    std::vector<double> key(a);
    key.insert(key.end(), b.begin(), b.end());
    const auto known = checked_.find(key);
    if (known != checked_.end()) return known->second;
    const bool free = (sampled || !rejected_by_samples(a, b)) && tester().free(a, b);
    checked_.emplace(std::move(key), free);
    stats_.motion_checks = tester_->checks();
    stats_.queries = tester_->queries();
    return free;
}

bool PathRefiner::window_free(const Path& window) {
    // The cheap tests first, over the whole window: its new inner rows, then samples along each
    // motion. Any of them that fails rejects the window, so the certificates come last, when the
    // window is likely free (checked motion by motion, a collision in the last motion would
    // follow certificates of all the others).
    for (std::size_t m = 1; m + 1 < window.size(); ++m)
        if (collides(window[m])) return false;
    for (std::size_t m = 1; m < window.size(); ++m)
        if (rejected_by_samples(window[m - 1], window[m])) return false;
    for (std::size_t m = 1; m < window.size(); ++m)
        if (spent() || !motion_free(window[m - 1], window[m], true)) return false;
    return true;
}

std::string PathRefiner::validate_path(const Path& path) const {
    const Robot& robot = checker_.robot();
    const std::size_t k = robot.dof();
    if (path.empty()) return "configurations: the path has no configuration";
    for (std::size_t r = 0; r < path.size(); ++r) {
        if (path[r].size() != k)
            return "configurations[" + std::to_string(r) + "]: expected " + std::to_string(k) + " joint angles, got " +
                   std::to_string(path[r].size());
        for (std::size_t i = 0; i < k; ++i)
            if (!std::isfinite(path[r][i]))
                return "configurations[" + std::to_string(r) + "][" + std::to_string(i) + "]: not a finite number";
        const Contact c = checker_.check(path[r].data());
        if (c.collides())
            return "configurations[" + std::to_string(r) + "]: the configuration is not valid: " + checker_.describe(c);
    }
    MotionScratch scratch;
    for (std::size_t r = 1; r < path.size(); ++r) {
        const MotionResult m = check_motion(checker_, path[r - 1].data(), path[r].data(), MotionCheckOptions{}, &scratch);
        if (m.free()) continue;
        std::string why = m.status == MotionStatus::budget ? "the certified check ran out of its budget (a grazing motion)"
                                                            : checker_.describe(m.contact) + " at t = " + fmt(m.t);
        return "configurations[" + std::to_string(r - 1) + "] to [" + std::to_string(r) +
               "]: the motion is not certified collision-free: " + why;
    }
    if (options_.goal) {
        const double d = (end_effector(robot, path.back().data()) - *options_.goal).norm();
        if (d > options_.goal_tolerance)
            return "configurations[" + std::to_string(path.size() - 1) + "]: the end effector is " + fmt(d) +
                   " from the goal, more than the goal tolerance " + fmt(options_.goal_tolerance);
    }
    return {};
}

bool PathRefiner::reduce_vertices(Path& path) {
    if (path.size() < 3) return false;
    // The farthest later row one motion reaches from each kept row, tried far first with halving
    // spans: a greedy string-pulling in joint space. Dropping rows never lengthens the path (the
    // straight motion is the shortest in L1 between its ends). Far spans mostly collide, and
    // motion_free's samples reject most of them for a few configuration tests: on the chain's
    // dense paths this costs less, and leaves shorter paths after the rounds, than first dropping
    // the rows that short motions skip (sweeps of one row at a time, or a gallop of doubling
    // spans, both measured with benchmarks/bench_refine_budget.py).
    const std::size_t n = path.size() - 1;
    Path out{path[0]};
    bool pulled = false;
    for (std::size_t i = 0; i < n;) {
        std::size_t next = i + 1;
        for (std::size_t span = n - i; span >= 2 && !spent(); span /= 2) {
            ++stats_.attempts;
            if (motion_free(path[i], path[i + span])) {
                next = i + span;
                ++stats_.accepted;
                pulled = true;
                break;
            }
        }
        out.push_back(path[next]);
        i = next;
    }
    if (pulled) path = std::move(out);
    return pulled;
}

bool PathRefiner::tighten_corners(Path& path) {
    const std::size_t k = checker_.robot().dof();
    if (path.size() < 3) return false;
    const double scale = std::max(total_joint_change(path), 1e-300);
    bool changed = false;
    std::vector<double> box(k), moved(k);
    for (std::size_t m = 1; m + 1 < path.size() && !spent(); ++m) {
        const std::vector<double>& a = path[m - 1];
        const std::vector<double>& c = path[m + 1];
        std::vector<double>& q = path[m];
        // Inside the box spanned by its neighbours, joint by joint, a row adds nothing to the
        // L1 length: |q - a|_1 + |c - q|_1 = |c - a|_1.
        for (std::size_t i = 0; i < k; ++i) box[i] = std::clamp(q[i], std::min(a[i], c[i]), std::max(a[i], c[i]));
        const double before = joint_distance_l1(a.data(), q.data(), k) + joint_distance_l1(q.data(), c.data(), k);
        for (double f : {1.0, 0.5, 0.25}) {
            for (std::size_t i = 0; i < k; ++i) moved[i] = q[i] + f * (box[i] - q[i]);
            const double after =
                joint_distance_l1(a.data(), moved.data(), k) + joint_distance_l1(moved.data(), c.data(), k);
            if (!(before - after > min_gain * scale)) break;
            ++stats_.attempts;
            if (window_free({a, moved, c})) {
                q = moved;
                ++stats_.accepted;
                changed = true;
                break;
            }
            if (spent()) break;
        }
    }
    return changed;
}

bool PathRefiner::partial_shortcuts(Path& path, std::size_t attempts) {
    const std::size_t k = checker_.robot().dof();
    bool changed = false;
    std::vector<double> fraction;
    Path window;
    for (std::size_t t = 0; t < attempts && path.size() >= 3 && !spent(); ++t) {
        const std::size_t n = path.size() - 1;
        // A window of rows i < j with at least one row inside.
        const std::size_t i = draw(rng_, n - 1);
        const std::size_t j = i + 2 + draw(rng_, n - i - 1);
        // A block of joints [lo, hi): all of them, the tip side, the base side, a sliding window
        // or one joint.
        std::size_t lo = 0, hi = k;
        switch (draw(rng_, 5)) {
            case 0: break;
            case 1: lo = draw(rng_, k); break;
            case 2: hi = 1 + draw(rng_, k); break;
            case 3:
                lo = draw(rng_, k);
                hi = lo + 1 + draw(rng_, std::max<std::size_t>(1, k / 4));
                hi = std::min(hi, k);
                break;
            default:
                lo = draw(rng_, k);
                hi = lo + 1;
                break;
        }
        const bool straight = rng_.bernoulli(0.5);
        // Each block joint moves straight (in proportion to the path's own progress through the
        // window, so the other joints keep their timing) or monotonically (each row clamped
        // between the previous row's new angle and the end: the smallest change that removes the
        // back-and-forth).
        fraction.assign(j - i + 1, 0.0);
        const double total = window_length(path, i, j);
        for (std::size_t m = i + 1; m <= j; ++m)
            fraction[m - i] = fraction[m - i - 1] + joint_distance_l1(path[m - 1].data(), path[m].data(), k);
        for (std::size_t m = 0; m <= j - i; ++m)
            fraction[m] = total > 0.0 ? fraction[m] / total : static_cast<double>(m) / static_cast<double>(j - i);
        window.assign(path.begin() + static_cast<std::ptrdiff_t>(i), path.begin() + static_cast<std::ptrdiff_t>(j) + 1);
        for (std::size_t b = lo; b < hi; ++b) {
            const double from = path[i][b], to = path[j][b];
            double previous = from;
            for (std::size_t m = 1; m + 1 < window.size(); ++m) {
                double& v = window[m][b];
                if (straight) {
                    v = from + fraction[m] * (to - from);
                } else {
                    v = std::clamp(v, std::min(previous, to), std::max(previous, to));
                    previous = v;
                }
            }
        }
        double after = 0.0;
        for (std::size_t m = 1; m < window.size(); ++m)
            after += joint_distance_l1(window[m - 1].data(), window[m].data(), k);
        if (!(total - after > min_gain * std::max(total_joint_change(path), 1e-300))) continue;
        ++stats_.attempts;
        if (!window_free(window)) continue;
        for (std::size_t m = 1; m + 1 < window.size(); ++m) path[i + m] = window[m];
        ++stats_.accepted;
        changed = true;
    }
    return changed;
}

bool PathRefiner::better_goal(Path& path, bool project) {
    if (!options_.goal || path.size() < 2) return false;
    const Robot& robot = checker_.robot();
    const std::size_t k = robot.dof();
    const std::size_t n = path.size() - 1;
    const double length = total_joint_change(path);
    std::vector<double> prefix(path.size(), 0.0);
    for (std::size_t r = 1; r <= n; ++r) prefix[r] = prefix[r - 1] + joint_distance_l1(path[r - 1].data(), path[r].data(), k);

    // Candidates: a posture on the goal near row r (goal_postures_near), reached from row r by
    // one motion; and for the last motion, the last row moved part of the way toward the one
    // before and projected back onto the goal.
    struct Candidate {
        double length;
        std::size_t from;
        std::vector<double> posture;
    };
    std::vector<Candidate> candidates;
    auto consider = [&](std::size_t from, std::vector<double> g) {
        const double total = prefix[from] + joint_distance_l1(path[from].data(), g.data(), k);
        if (length - total > min_gain * length) candidates.push_back({total, from, std::move(g)});
    };
    // Fewer rows for long arms: each projection costs O(k) a step (O(k^2), capped, in l1).
    const std::size_t most = std::clamp<std::size_t>(384 / std::max<std::size_t>(k, 1), 8, 48);
    for (std::size_t r = 0; r < n; ++r) {
        if (n > most && r % ((n + most - 1) / most) != 0 && r + 4 < n) continue;
        // A joint change dq moves the tip at most reach * |dq|_1 (no lever arm is longer), so a
        // row whose tip is d from the goal needs at least d / reach more: skip it when even that
        // cannot beat the path.
        const double d = (end_effector(robot, path[r].data()) - *options_.goal).norm();
        if (!(length - (prefix[r] + d / robot.reach()) > min_gain * length)) continue;
        auto cached = near_goal_.find(path[r]);
        if (cached == near_goal_.end() && !project) {
            // A row the earlier rounds moved: the goal postures found so far, not new projections.
            for (const std::vector<double>& g : goal_pool_) consider(r, g);
            continue;
        }
        if (cached == near_goal_.end()) {
            cached = near_goal_
                         .emplace(path[r], goal_postures_near(checker_, path[r], *options_.goal,
                                                              options_.goal_tolerance, 8))
                         .first;
            goal_pool_.insert(goal_pool_.end(), cached->second.begin(), cached->second.end());
        }
        for (const std::vector<double>& g : cached->second) consider(r, g);
    }
    ProjectionOptions po;
    po.tolerance = 0.25 * options_.goal_tolerance;
    for (double f : {0.5, 0.25}) {
        std::vector<double> g = path[n];
        for (std::size_t i = 0; i < k; ++i) g[i] += f * (path[n - 1][i] - g[i]);
        const double d = project_to_target(robot, g.data(), *options_.goal, po, xy_.data());
        if (d <= 0.5 * options_.goal_tolerance && !checker_.collides(g.data())) consider(n - 1, std::move(g));
    }
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const Candidate& a, const Candidate& b) { return a.length < b.length; });
    // The shortest first; a few dozen checks at most, as most long candidates collide.
    std::size_t checked = 0;
    for (const Candidate& c : candidates) {
        if (spent() || ++checked > 32) break;
        ++stats_.attempts;
        if (!motion_free(path[c.from], c.posture)) continue;
        path.resize(c.from + 1);
        path.push_back(c.posture);
        ++stats_.accepted;
        return true;
    }
    return false;
}

bool PathRefiner::subdivide(Path& path) {
    const std::size_t k = checker_.robot().dof();
    if (path.size() < 2) return false;
    // Halves of a certified motion are certified (the certificate covers every t), so the path
    // and its length stay exactly as they were; every motion is halved while the path stays
    // within 256 rows (or its own size, if larger).
    const std::size_t limit = std::max<std::size_t>(256, path.size());
    Path out{path[0]};
    for (std::size_t r = 1; r < path.size(); ++r) {
        if (out.size() + (path.size() - r) < limit) {
            std::vector<double> mid(k);
            for (std::size_t i = 0; i < k; ++i) mid[i] = 0.5 * (path[r - 1][i] + path[r][i]);
            out.push_back(std::move(mid));
        }
        out.push_back(path[r]);
    }
    const bool changed = out.size() != path.size();
    path = std::move(out);
    return changed;
}

Path PathRefiner::reroute(const Path& path, std::size_t max_queries) {
    const Robot& robot = checker_.robot();
    const std::size_t k = robot.dof();
    if (path.size() < 2) return {};
    // Two trees of certified motions (RRT-Connect): one from the start, one from the ends (the
    // last row, and for a point goal every goal posture better_goal has found). Samples are drawn
    // in the joint limits where |s - q|_1 + |q - g|_1 is below the path's length for some end g
    // (a shorter path passes only there, as in informed sampling); each tree in turn grows one
    // step toward a sample and the other then steps toward the new node until it reaches it or a
    // step is not free.
    const double length = total_joint_change(path);
    Path ends{path.back()};
    if (options_.goal)
        for (const std::vector<double>& g : goal_pool_)
            if (g != path.back()) ends.push_back(g);
    struct Tree {
        Path nodes;
        std::vector<std::size_t> parent;  // npos: a root
        std::vector<bool> dead;           // the motion from its parent is not certified free
    };
    constexpr std::size_t root = static_cast<std::size_t>(-1);
    Tree from_start{{path.front()}, {root}, {false}},
        from_end{ends, std::vector<std::size_t>(ends.size(), root), std::vector<bool>(ends.size(), false)};
    // Certifies the motions from node n to its root not certified yet; false (the first one
    // that is not free marked dead) when one is not free.
    auto certify = [&](Tree& t, std::size_t n) {
        for (; t.parent[n] != root; n = t.parent[n])
            if (!motion_free(t.nodes[t.parent[n]], t.nodes[n], true)) {
                // It and every node grown from it (a child comes after its parent).
                t.dead[n] = true;
                for (std::size_t m = n + 1; m < t.nodes.size(); ++m)
                    if (t.parent[m] != root && t.dead[t.parent[m]]) t.dead[m] = true;
                return false;
            }
        return true;
    };
    const std::size_t first = tester().queries();
    auto out_of_budget = [&] { return spent() || tester_->queries() - first >= max_queries; };
    auto nearest = [&](const Tree& t, const std::vector<double>& q) {
        std::size_t best = 0;
        double d = std::numeric_limits<double>::infinity();
        for (std::size_t n = 0; n < t.nodes.size(); ++n) {
            if (t.dead[n]) continue;
            const double e = joint_distance_l1(t.nodes[n].data(), q.data(), k);
            if (e < d) {
                d = e;
                best = n;
            }
        }
        return best;
    };
    // One step from node n of t toward q (at most reroute_step a joint); the new node's index, or
    // none when the step is not free. `reached`: the step ends on q.
    auto extend = [&](Tree& t, std::size_t n, const std::vector<double>& q, bool& reached) -> std::optional<std::size_t> {
        const std::vector<double>& a = t.nodes[n];
        double most = 0.0;
        for (std::size_t i = 0; i < k; ++i) most = std::max(most, std::abs(q[i] - a[i]));
        reached = most <= options_.reroute_step;
        std::vector<double> b = q;
        if (!reached)
            for (std::size_t i = 0; i < k; ++i) b[i] = a[i] + (options_.reroute_step / most) * (q[i] - a[i]);
        // The cheap tests only; the motions of a joined path are certified then (lazily: most
        // steps are never on one).
        if (collides(b) || rejected_by_samples(a, b)) return std::nullopt;
        t.nodes.push_back(std::move(b));
        t.parent.push_back(n);
        t.dead.push_back(false);
        return t.nodes.size() - 1;
    };
    auto lower_bound = [&](const std::vector<double>& q) {
        double to_end = std::numeric_limits<double>::infinity();
        for (const std::vector<double>& g : ends) to_end = std::min(to_end, joint_distance_l1(q.data(), g.data(), k));
        return joint_distance_l1(path.front().data(), q.data(), k) + to_end;
    };
    std::vector<double> sample(k);
    Tree* grow = &from_start;
    Tree* other = &from_end;
    while (!out_of_budget()) {
        // A sample where a shorter path may pass (a few draws, then any).
        for (int tries = 0; tries < 64; ++tries) {
            for (std::size_t i = 0; i < k; ++i) sample[i] = rng_.uniform(robot.limits[i].lo, robot.limits[i].hi);
            if (lower_bound(sample) < length) break;
        }
        bool reached = false;
        const std::optional<std::size_t> added = extend(*grow, nearest(*grow, sample), sample, reached);
        if (added) {
            const std::vector<double> target = grow->nodes[*added];
            std::size_t at = nearest(*other, target);
            for (;;) {
                if (out_of_budget()) return {};
                const std::optional<std::size_t> step = extend(*other, at, target, reached);
                if (!step) break;
                at = *step;
                if (!reached) continue;
                // Joined: the start's tree to its node, then the end's tree from its node, once
                // every motion on the way is certified (otherwise the trees grow on without it).
                Tree& s = grow == &from_start ? *grow : *other;
                Tree& e = grow == &from_start ? *other : *grow;
                std::size_t sn = grow == &from_start ? *added : at, en = grow == &from_start ? at : *added;
                if (!certify(s, sn) || !certify(e, en)) break;
                Path out;
                for (std::size_t n = sn; n != root; n = s.parent[n]) out.push_back(s.nodes[n]);
                std::reverse(out.begin(), out.end());
                // The join's node is in both trees: once.
                for (std::size_t n = e.parent[en]; n != root; n = e.parent[n]) out.push_back(e.nodes[n]);
                stats_.reroute_nodes = from_start.nodes.size() + from_end.nodes.size();
                return out;
            }
        }
        std::swap(grow, other);
        stats_.reroute_nodes = from_start.nodes.size() + from_end.nodes.size();
    }
    return {};
}

void PathRefiner::rounds(Path& path) {
    // The cheap, large cuts first: one motion from each row to the farthest it reaches, and
    // to a goal posture near an early row.
    reduce_vertices(path);
    better_goal(path);
    bool subdivided = false;
    for (std::size_t round = 0; round < options_.max_rounds && !spent(); ++round) {
        ++stats_.rounds;
        const double start_length = total_joint_change(path);
        bool changed = tighten_corners(path);
        const std::size_t attempts = std::max<std::size_t>(
            8, static_cast<std::size_t>(options_.shortcuts_per_waypoint * static_cast<double>(path.size())));
        changed = partial_shortcuts(path, attempts) || changed;
        changed = reduce_vertices(path) || changed;
        changed = better_goal(path, false) || changed;
        // Rounds that shorten the path by less than round_gain are not worth their checks
        // (after the first three, which do most of the work).
        if (changed && round >= 2 && total_joint_change(path) > (1.0 - options_.round_gain) * start_length) break;
        if (changed) {
            subdivided = false;
            continue;
        }
        // Nothing moved: split the motions once so that corners can be pulled tighter, and
        // stop when that does not help either.
        if (subdivided || !subdivide(path)) break;
        subdivided = true;
    }
    // Rows a subdivision left on straight motions.
    reduce_vertices(path);
}

RefineResult PathRefiner::refine(const Path& input) {
    const Clock::time_point t0 = Clock::now();
    stats_ = RefineStats{};
    near_goal_.clear();
    goal_pool_.clear();
    checked_.clear();
    tester_.emplace(checker_, *options_.max_queries, options_.motion_queries,
                    std::isfinite(options_.time_limit)
                        ? t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options_.time_limit))
                        : Clock::time_point::max());
    const Robot& robot = checker_.robot();
    RefineResult result;
    result.path = input;
    Path& path = result.path;
    stats_.before = path_quality(robot, path);
    if (path.size() >= 2) {
        rounds(path);
        // A second start (beyond the shortcuts' reach: another homotopy class), for few joints.
        const std::size_t k = robot.dof();
        const std::size_t tree_budget = options_.reroute_queries_per_link * k;
        const bool left = *options_.max_queries == 0 || tester().queries() + tree_budget <= *options_.max_queries;
        if (k <= options_.reroute_max_joints && checker_.workspace().obstacles.size() >= options_.reroute_min_obstacles &&
            path.size() >= 3 && left && !spent() &&
            total_joint_change(path) >=
                options_.reroute_min_excess * joint_distance_l1(path.front().data(), path.back().data(), k)) {
            Path other = reroute(path, tree_budget);
            if (!other.empty()) {
                stats_.reroute_found = true;
                reduce_vertices(other);
                better_goal(other, false);
                if (total_joint_change(other) <= options_.reroute_gate * total_joint_change(path)) {
                    rounds(other);
                    if (total_joint_change(other) < total_joint_change(path)) {
                        path = std::move(other);
                        stats_.reroute_kept = true;
                    }
                }
            }
        }
    }
    stats_.after = path_quality(robot, path);
    stats_.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    result.stats = stats_;
    return result;
}

RefineResult refine_path(const CollisionChecker& checker, const Path& path, const RefineOptions& options) {
    PathRefiner refiner(checker, options);
    return refiner.refine(path);
}

}  // namespace hgaplan
