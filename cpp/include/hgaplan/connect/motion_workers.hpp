#pragma once
/// @file
/// Threads for independent certified motion checks (issue 22: a long arm's direct connection and
/// its re-check are one or two long motions, checked in pieces on both threads), each thread with
/// a MotionScratch kept from call to call (a scratch's buffers grow with the arm, O(k); the
/// link-pair table they share is made once per arm size, see MotionPairs).
#include "hgaplan/collision/motion.hpp"
#include "hgaplan/genetic/thread_pool.hpp"

#include <cstddef>
#include <functional>
#include <vector>

namespace hgaplan {

/// Thread safety: one for_each at a time, from the thread that owns it (the pool must not be
/// running a loop of that thread's); own() belongs to that thread between calls.
class MotionWorkers {
public:
    /// `pool` none or of one thread: everything runs on the calling thread.
    explicit MotionWorkers(ThreadPool* pool = nullptr);

    /// Threads that run tasks, >= 1.
    std::size_t size() const { return scratch_.size(); }
    /// Calls task(i, scratch) once for each i in [0, n), spread over the threads, the lower i
    /// first; no two calls running at once get the same scratch. Which thread runs which i is
    /// unspecified, so a task must write only to its own results.
    void for_each(std::size_t n, const std::function<void(std::size_t, MotionScratch&)>& task);
    /// The calling thread's scratch (one of for_each's), for its checks between calls.
    MotionScratch& own() { return scratch_.front(); }

private:
    ThreadPool* pool_;
    std::vector<MotionScratch> scratch_;  // one per thread
};

}  // namespace hgaplan
