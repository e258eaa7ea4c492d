// Intermediate goals along the route, and the whole global planning query.
#include "hgaplan/errors.hpp"
#include "hgaplan/global/decomposition_cache.hpp"
#include "hgaplan/global/global_planner.hpp"

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace hgaplan {
namespace {

/// More intermediate goals than this means the spacing is absurdly small for the route.
constexpr double kMaxIntermediateGoals = 1e6;

void check_spacing(double spacing) {
    if (!(spacing > 0.0) || !std::isfinite(spacing)) {
        std::ostringstream msg;
        msg << "planner.ig_spacing must be a finite number > 0, while a value of " << spacing << " was detected";
        throw ScenarioError(msg.str());
    }
}

}  // namespace

std::vector<Vec2> intermediate_goals(const Route& route, double spacing) {
    check_spacing(spacing);
    const auto& pts = route.points;
    if (pts.empty()) return {};
    std::vector<double> cum(pts.size(), 0.0);
    for (std::size_t i = 1; i < pts.size(); ++i) cum[i] = cum[i - 1] + (pts[i] - pts[i - 1]).norm();
    const double total = cum.back();
    // n equal steps of at most `spacing` (the tiny slack keeps an exact multiple from gaining a step).
    const double steps = std::ceil(total / spacing * (1.0 - 1e-12));
    if (steps > kMaxIntermediateGoals) {
        std::ostringstream msg;
        msg << "planner.ig_spacing " << spacing << " would place " << steps
            << " intermediate goals on a route of length " << total << " (at most 1e6)";
        throw ScenarioError(msg.str());
    }
    const std::size_t n = steps < 1.0 ? 1 : static_cast<std::size_t>(steps);
    std::vector<Vec2> out;
    out.reserve(n);
    std::size_t seg = 1;
    for (std::size_t j = 1; j < n; ++j) {
        const double s = total * static_cast<double>(j) / static_cast<double>(n);
        while (seg + 1 < pts.size() && cum[seg] < s) ++seg;
        const double len = cum[seg] - cum[seg - 1];
        const double f = len > 0.0 ? std::min(1.0, std::max(0.0, (s - cum[seg - 1]) / len)) : 1.0;
        out.push_back(pts[seg - 1] + f * (pts[seg] - pts[seg - 1]));
    }
    out.push_back(pts.back());  // IG_n is the goal itself, exactly
    return out;
}

GlobalPath plan_global_path(const Workspace& workspace, const Vec2& start, const Vec2& goal, RouteKind kind,
                            double spacing, DecompositionCache* cache) {
    check_spacing(spacing);
    GlobalPath path;
    path.decomposition = cache ? *cache->get(workspace) : decompose(workspace);
    path.start_region = path.decomposition.locate(start);
    path.goal_region = path.decomposition.locate(goal);
    if (path.start_region < 0 || path.goal_region < 0) return path;
    if (auto route = find_route(path.decomposition, start, goal, kind)) {
        path.route = std::move(*route);
        path.intermediate_goals = intermediate_goals(path.route, spacing);
    }
    return path;
}

}  // namespace hgaplan
