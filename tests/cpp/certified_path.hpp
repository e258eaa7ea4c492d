#pragma once
// The test suites' one check that a path is what the planner promises: every row valid and every
// motion between rows certified by the motion check (test_refine.cpp, test_walk.cpp).
#include "hgaplan/collision/checker.hpp"
#include "hgaplan/collision/motion.hpp"
#include "hgaplan/path/path.hpp"

namespace hgaplan::testing {

inline bool certified(const CollisionChecker& checker, const Path& path) {
    MotionScratch scratch;
    for (std::size_t r = 0; r < path.size(); ++r)
        if (checker.collides(path[r].data())) return false;
    for (std::size_t r = 1; r < path.size(); ++r)
        if (!check_motion(checker, path[r - 1].data(), path[r].data(), MotionCheckOptions{}, &scratch).free()) return false;
    return true;
}

}  // namespace hgaplan::testing
