#pragma once
/// @file
/// Certified check of a straight joint-space motion q(t) = q0 + t (q1 - q0), t in [0, 1].
///
/// Not sampling: conservative advancement. For a joint change dq, no point of link j moves
/// farther than B_j = sum_{i<=j} R_ij |dq_i|, where R_ij (the chain length from joint i to the far
/// end of link j, plus half the bar width) bounds the distance of any point of link j from joint i
/// in every configuration. The distance from link j to the obstacles and walls is 1-Lipschitz in
/// the link's points, so if it is c at time t, link j cannot touch anything before t + c / B_j.
/// Links a < b (non-adjacent) are treated alike in link a's frame, where only joints a+1..b move
/// link b: B_ab = sum_{i=a+1..b} R_ib |dq_i|. Each of these constraints keeps its own horizon and
/// is re-measured only when the motion reaches it. Two more safe steps are taken when longer:
/// - (up to 128 links) from the current distances r_ij(t) from joint i to link j, which grow at
///   most at rate G_ij = sum_{i<m<=j} R_mj |dq_m|: over a step h no point moves more than
///   sum_i |dq_i| (r_ij h + G_ij h^2 / 2);
/// - (links against obstacles and walls) from the link's actual velocity along the motion, the
///   vector sum v(t) = sum_{l<=j} i L_l dH_l e^{i H_l(t)} (dH_l = dq_0 + ... + dq_l) at its two
///   joints, and its acceleration, at most A_j = sum_{l<=j} L_l dH_l^2 at every t: over h no
///   point moves more than |v| h + A_j h^2 / 2. On a coordinated motion (a damped-least-squares
///   step) the terms of v cancel and this step is several times the others.
/// - (links against obstacles, issue 11) from the nearest piece's half-plane {n . x <= s}: every
///   vertex e of the link keeps n . e(t + h) >= n . e(t) + h n . e'(t) - A_j h^2 / 2, so a link
///   that moves away from or along its nearest piece is held back only by its acceleration; the
///   walls and the other pieces take the step above from their own distance.
/// So a thin obstacle cannot slip between two samples: the certificate covers every t in [0, 1],
/// up to floating-point rounding of the distances and positions (below the checker's tolerance,
/// which is why a clearance at or below it counts as contact).
///
/// Cost (issue 11): the bounds are O(1) per constraint from prefix sums; a constraint whose
/// distance at t = 0 is at least its bound is certified at once, and with a prepared start whole
/// blocks of 16 and 4 link pairs are so certified with one comparison; a motion with no
/// constraint left is free without any query. Otherwise a few configurations (2 by default) are
/// tested first, on the constraints left only (a hit is a real contact, found cheaply), and the
/// arm along the motion is computed from q0's link directions, link by link as far as needed.
#include "hgaplan/collision/checker.hpp"

#include <cstddef>
#include <memory>
#include <utility>
#include <vector>

namespace hgaplan {

enum class MotionStatus {
    free,     ///< certified collision-free for every t in [0, 1]
    contact,  ///< a configuration of the motion touches, crosses or leaves something (see contact)
    budget,   ///< the distance-query budget ran out first (a grazing motion); treat as invalid
};

struct MotionCheckOptions {
    /// Most distance queries (link clearances and link-pair distances) spent on one motion.
    /// Each query costs about what one collision test costs.
    std::size_t max_queries = 20000;
    /// Long arms: a certified motion needs more queries (a simple swing about 10 a link), so the
    /// planner gives its motions at least this many a link, the direct connections' and the
    /// re-check's alike: the re-check never refuses, for want of queries, a motion a stage
    /// certified with the same check.
    static constexpr std::size_t min_queries_per_link = 20;
    /// Most configurations tested before the certificate (fast rejection; see check_motion).
    /// 0 skips them: the certificate alone finds every contact too. Measured on one-IG-step
    /// motions (benchmarks/bench_collision.py), more than 2 no longer pay for themselves.
    std::size_t max_probes = 2;
    /// Links against obstacles step from the nearest piece's half-plane and the approach speed
    /// toward it, not the speed (issue 11; see check_motion). false: the step before it, for
    /// comparison. Either way the motion is proven free.
    bool directional = true;
};

/// Outcome of check_motion.
struct MotionResult {
    MotionStatus status = MotionStatus::free;
    /// Motion parameter of the contact (contact), or where the budget ran out (budget); 1 if free.
    double t = 1.0;
    /// What is touched at t: from CollisionChecker::check, or, when the clearance is merely at or
    /// below the tolerance, the constraint that hit it (link vs obstacles/walls, or link pair).
    Contact contact;
    /// Distance queries made.
    std::size_t queries = 0;

    bool free() const { return status == MotionStatus::free; }
};

/// The non-adjacent link pairs of a k-link arm, (0,2), (0,3), ..., (1,3), ...: pair p is
/// (a[p], b[p]); offset[a] is the index of (a, a + 2). The same for every scratch of one k, so
/// one table is made per k and shared (issue 22: a scratch that wrote its own, 9 MB at 1500
/// links, was most of what a second thread's first motion cost).
struct MotionPairs {
    std::unique_ptr<int[]> a, b;
    std::size_t count = 0;
    std::vector<std::size_t> offset;
};

/// Reusable buffers, so that hot loops do not allocate. One per thread.
struct MotionScratch {
    /// `bound` holds the k links' bounds only: a pair's is computed when needed (O(1)), so that
    /// no buffer of a scratch grows with the number of pairs.
    std::vector<double> q, xy, bound, dq, cum, suffix, tail;
    std::shared_ptr<const MotionPairs> pairs;
    std::vector<std::pair<double, std::size_t>> heap;
    // Used by the fast check (issue 11): prefix sums of |dq|, bounds of the constraints that are
    // not certified at once, and which rows of `tail` are computed.
    std::vector<double> prefix_a, prefix_c, vel, sharp_acc, sharp_margin, rate_up;
    std::vector<double> heading_rate, heading_cos, heading_sin, link_box, group_box;
    std::vector<char> tail_done;
};

/// The distances at a motion's start configuration, shared by every motion that starts there
/// (the GA checks a whole population of motions from the previous IG's configuration).
struct MotionStart {
    std::vector<double> q;
    /// Per constraint: link clearances, then non-adjacent link-pair distances (pairs in order
    /// (0,2), (0,3), ..., (1,3), ...).
    std::vector<double> distance;
    /// For each link a, the smallest of its pair distances over each block of
    /// `pair_block` consecutive far links b (b = a + 2, a + 3, ...): lets check_motion certify a
    /// whole block of pairs with one comparison. Left empty, each pair is compared alone.
    std::vector<double> pair_block_min;
    /// The same over blocks of `pair_quad` far links, for the blocks that fail as a whole.
    std::vector<double> pair_quad_min;
    static constexpr std::size_t pair_quad = 4;
    /// Per link, link_clearance_directional at q (the nearest piece's half-plane, for the
    /// directional step from t = 0); may be left empty.
    std::vector<LinkClearance> planes;
    /// q's joint positions (as from forward_into); may be left empty.
    std::vector<double> xy;
    /// cos and sin of q's link headings (the running sums of q); may be left empty.
    std::vector<double> heading_cos, heading_sin;
    static constexpr std::size_t pair_block = 16;
};

/// Measures the constraints at q0 once.
MotionStart prepare_motion_start(const CollisionChecker& checker, const double* q0);

/// Checks the straight motion from q0 to q1 (k angles each). Both ends must be within the joint
/// limits (the segment between them then is too); an end outside them is a `limits` contact.
/// `start`, when given, must come from prepare_motion_start(checker, q0).
/// Thread safety: as CollisionChecker (const); `scratch` must not be shared between threads.
MotionResult check_motion(const CollisionChecker& checker, const double* q0, const double* q1,
                          const MotionCheckOptions& options = {}, MotionScratch* scratch = nullptr,
                          const MotionStart* start = nullptr);

/// The n-th point (n >= 1) of the van der Corput sequence in base 2: 1/2, 1/4, 3/4, 1/8, 3/8, ...
/// Where a motion is sampled before it is certified (check_motion's fast rejection): coarse to
/// fine, so that the first samples are far apart.
inline double van_der_corput(std::size_t n) {
    double t = 0.0, f = 0.5;
    for (; n; n >>= 1, f *= 0.5)
        if (n & 1) t += f;
    return t;
}

/// Convenience: check_motion(...).free().
bool motion_free(const CollisionChecker& checker, const double* q0, const double* q1,
                 MotionScratch* scratch = nullptr);

}  // namespace hgaplan
