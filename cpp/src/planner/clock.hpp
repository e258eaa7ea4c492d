#pragma once
// Private to the planner's sources: the clock its stages are timed by, and the number format of
// its failure reasons.
#include <chrono>
#include <sstream>
#include <string>

namespace hgaplan::detail {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

// A number in a reason: 4 significant digits ("time limit of 2.5 s").
inline std::string fmt(double v, int precision = 4) {
    std::ostringstream s;
    s.precision(precision);
    s << v;
    return s.str();
}

}  // namespace hgaplan::detail
