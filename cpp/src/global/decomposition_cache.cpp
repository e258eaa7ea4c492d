#include "hgaplan/global/decomposition_cache.hpp"

#include "hgaplan/errors.hpp"

namespace hgaplan {

std::shared_ptr<const Decomposition> DecompositionCache::get(const Workspace& workspace, const std::vector<Polygon>& extra) {
    // The key: the extra obstacles' vertices, each polygon led by its vertex count.
    std::vector<double> key;
    for (const Polygon& p : extra) {
        key.push_back(static_cast<double>(p.vertices.size()));
        for (const Vec2& v : p.vertices) {
            key.push_back(v.x());
            key.push_back(v.y());
        }
    }
    {
        std::lock_guard<std::mutex> lock(mutex_);
        const auto found = entries_.find(key);
        if (found != entries_.end()) {
            ++hits_;
            if (!found->second.error.empty()) throw ScenarioError(found->second.error);
            return found->second.decomposition;
        }
    }
    // Made outside the lock (it takes milliseconds); two threads asking for the same one at once
    // may both make it, and the first kept wins (they are the same).
    Entry entry;
    try {
        if (extra.empty()) {
            entry.decomposition = std::make_shared<const Decomposition>(decompose(workspace));
        } else {
            Workspace with = workspace;
            with.obstacles.insert(with.obstacles.end(), extra.begin(), extra.end());
            entry.decomposition = std::make_shared<const Decomposition>(decompose(with));
        }
    } catch (const std::exception& e) {  // a degenerate added obstacle can fail inside CGAL too
        entry.error = e.what();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    ++made_;
    entry.order = made_;
    if (entries_.size() >= capacity_ && !entries_.count(key)) {
        auto oldest = entries_.begin();
        for (auto it = entries_.begin(); it != entries_.end(); ++it)
            if (it->second.order < oldest->second.order) oldest = it;
        entries_.erase(oldest);
    }
    const Entry& kept = entries_.emplace(std::move(key), std::move(entry)).first->second;
    if (!kept.error.empty()) throw ScenarioError(kept.error);
    return kept.decomposition;
}

std::size_t DecompositionCache::made() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return made_;
}

std::size_t DecompositionCache::hits() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return hits_;
}

}  // namespace hgaplan
