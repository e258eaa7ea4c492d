#include "hgaplan/connect/motion_workers.hpp"

#include <algorithm>
#include <atomic>

namespace hgaplan {

MotionWorkers::MotionWorkers(ThreadPool* pool)
    : pool_(pool && pool->size() > 1 ? pool : nullptr), scratch_(pool_ ? pool_->size() : 1) {}

void MotionWorkers::for_each(std::size_t n, const std::function<void(std::size_t, MotionScratch&)>& task) {
    const std::size_t slots = std::min(size(), n);
    if (slots <= 1) {
        for (std::size_t i = 0; i < n; ++i) task(i, own());
        return;
    }
    // One chunk per slot, each slot with its scratch, taking the tasks in turn: a thread that
    // finds no slot left (the others took them all) does nothing.
    std::atomic<std::size_t> next{0};
    pool_->parallel_for(slots, 1, [&](std::size_t begin, std::size_t end) {
        for (std::size_t slot = begin; slot < end; ++slot)
            for (std::size_t i; (i = next.fetch_add(1, std::memory_order_relaxed)) < n;) task(i, scratch_[slot]);
    });
}

}  // namespace hgaplan
