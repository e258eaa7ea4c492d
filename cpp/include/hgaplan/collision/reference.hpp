#pragma once
/// @file
/// The configuration and motion checks as they were before the long-arm work (issue 11), kept
/// beside the fast paths so that benchmarks compare old and new in one run and tests check that
/// configuration answers are unchanged. Not meant for planning: they are slower, not different.
#include "hgaplan/collision/motion.hpp"

namespace hgaplan {

/// The previous CollisionChecker::collides_positions: every link against the walls, then the
/// obstacles (broadphase per link), then every non-adjacent pair (box test, then exact).
bool collides_positions_reference(const CollisionChecker& checker, const double* xy);

/// collides_positions with the self-collision test before the obstacles (walls still first):
/// the other early-out order, for the benchmark that chose the order. Same answers.
bool collides_positions_self_first(const CollisionChecker& checker, const double* xy);

/// The previous CollisionChecker::collides (limits, forward kinematics, then as above).
bool collides_reference(const CollisionChecker& checker, const double* q);

/// collides()'s fast path alone (filter.hpp), for tests: 0 when it proves the configuration free,
/// 1 when it proves a collision, 2 when it leaves the answer to the exact check, 3 when the
/// scene does not use it (bars; arms under 12 links among more than 8 pieces). Limits not checked.
int collides_filter_verdict(const CollisionChecker& checker, const double* q);
/// The filter's bound on the distance between its joint positions and forward_into's.
double filter_position_error(const CollisionChecker& checker);

/// The previous CollisionChecker::link_clearance and link_pair_distance (the same values; they
/// visited pieces in tree order and took square roots per edge pair).
double link_clearance_reference(const CollisionChecker& checker, const double* xy, std::size_t link);
double link_pair_distance_reference(const CollisionChecker& checker, const double* xy, std::size_t a, std::size_t b);

/// The previous check_motion (same certificate family, all constraints listed per motion).
MotionResult check_motion_reference(const CollisionChecker& checker, const double* q0, const double* q1,
                                    const MotionCheckOptions& options = {}, MotionScratch* scratch = nullptr,
                                    const MotionStart* start = nullptr);

}  // namespace hgaplan
