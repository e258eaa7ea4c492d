#pragma once
/// @file
/// A fixed pool of worker threads for data-parallel loops (fitness evaluation). It is created
/// once and lives as long as its owner (the Planner), not one pool per generation.
#include <cstddef>
#include <functional>
#include <memory>

namespace hgaplan {

/// Thread safety: parallel_for may be called from one thread at a time (the owner's planning
/// thread); concurrent calls are serialised by an internal mutex. The workers never call back
/// into anything but the loop body.
class ThreadPool {
public:
    /// `threads` = total threads that run loop bodies, including the caller; 0 = all cores
    /// (std::thread::hardware_concurrency). threads - 1 workers are started.
    explicit ThreadPool(unsigned threads = 1);
    ~ThreadPool();
    ThreadPool(const ThreadPool&) = delete;
    ThreadPool& operator=(const ThreadPool&) = delete;

    /// Threads that run loop bodies (workers + the caller), >= 1.
    unsigned size() const;

    /// Calls body(begin, end) on disjoint chunks covering [0, n), at most `grain` indices each,
    /// spread over the workers and the calling thread; returns when all are done (the caller
    /// runs chunks until none is left and then waits only for chunks other threads are running,
    /// never for a worker that claimed none; workers poll briefly between loops). Which thread
    /// runs which chunk is unspecified, so a body must write only to its own indices.
    /// The first exception thrown by a body (lowest chunk start) is rethrown here, after every
    /// chunk has finished or been skipped.
    void parallel_for(std::size_t n, std::size_t grain,
                      const std::function<void(std::size_t begin, std::size_t end)>& body);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace hgaplan
