#pragma once
/// @file
/// Decompositions of one workspace made once and shared (our extension, for many plans in one
/// workspace and for the other routes of one plan): the workspace's own, and with obstacles added
/// (the base joint's cut, a disc about the base), each kept by what was added. A decomposition
/// depends on the geometry alone, so a shared one is exactly what decompose() makes afresh, and
/// plans made with the cache are the plans made without it.
#include "hgaplan/global/global_planner.hpp"

#include <cstddef>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

namespace hgaplan {

/// Thread safety: get() may be called from many threads at once.
class DecompositionCache {
public:
    /// Keeps at most `capacity` decompositions (the oldest made is dropped first: a dropped one
    /// is made again when asked for).
    explicit DecompositionCache(std::size_t capacity = 32) : capacity_(capacity) {}

    /// decompose() of `workspace` with the `extra` obstacles appended: made on the first call with
    /// the same extra obstacles (vertex for vertex) and shared after. Every call must pass the same
    /// workspace (the cache belongs to one; a Problem keeps one for its scenario's).
    /// @throws ScenarioError as decompose() does (again on every call for a workspace that failed).
    std::shared_ptr<const Decomposition> get(const Workspace& workspace, const std::vector<Polygon>& extra = {});

    /// Decompositions made, and calls answered from the cache (for tests and benchmarks).
    std::size_t made() const;
    std::size_t hits() const;

private:
    struct Entry {
        std::shared_ptr<const Decomposition> decomposition;
        std::string error;  // decompose() threw this
        std::size_t order = 0;
    };
    std::size_t capacity_;
    mutable std::mutex mutex_;
    std::map<std::vector<double>, Entry> entries_;
    std::size_t made_ = 0, hits_ = 0;
};

}  // namespace hgaplan
