#include "hgaplan/genetic/thread_pool.hpp"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <condition_variable>
#include <exception>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

namespace hgaplan {

// The caller never waits for a worker that has nothing to do: it runs chunks itself until none
// is left and then waits only for the chunks other threads claimed (issue 22: a long arm's
// direct connection makes many small loops of four motion pieces, and waiting for a sleeping
// worker to wake, find the loop done and report back cost more than the pieces it could share).
// Chunks are claimed from one 64-bit ticket, the job's number and the next index, so that a
// worker that wakes late cannot claim a chunk of a later loop with an earlier loop's body.
// Between loops a worker spins briefly before it sleeps, so that loops in quick succession
// find it awake.
struct ThreadPool::Impl {
    std::vector<std::thread> workers;
    std::mutex call_mutex;  // serialises parallel_for callers

    // The current job, written under `mutex` (the workers copy it there when they see a new
    // job number); chunks are claimed from `ticket`, (job << 32) | next index.
    std::mutex mutex;
    std::condition_variable wake;
    std::condition_variable done;
    const std::function<void(std::size_t, std::size_t)>* body = nullptr;
    std::size_t n = 0;
    std::size_t grain = 1;
    std::uint32_t job = 0;
    std::atomic<std::uint32_t> posted{0};  // job, readable without the mutex (the workers' spin)
    std::atomic<std::uint64_t> ticket{0};
    std::atomic<std::size_t> pending{0};   // chunks of the current job not finished
    bool stop = false;
    std::atomic<bool> stopping{false};
    std::atomic<bool> failed{false};
    std::exception_ptr error;
    std::size_t error_begin = std::numeric_limits<std::size_t>::max();

    static constexpr int spin_rounds = 2000;  // about 20-50 us of polling

    // Claims and runs chunks of job `my_job` until none is left (or the job is over).
    void run_chunks(std::uint32_t my_job, const std::function<void(std::size_t, std::size_t)>* my_body,
                    std::size_t my_n, std::size_t my_grain) {
        for (;;) {
            std::uint64_t t = ticket.load(std::memory_order_acquire);
            std::size_t begin;
            for (;;) {
                if (static_cast<std::uint32_t>(t >> 32) != my_job) return;
                begin = static_cast<std::size_t>(t & 0xffffffffULL);
                if (begin >= my_n) return;
                const std::uint64_t claimed = (static_cast<std::uint64_t>(my_job) << 32) |
                                              static_cast<std::uint64_t>(std::min(my_n, begin + my_grain));
                if (ticket.compare_exchange_weak(t, claimed, std::memory_order_acq_rel, std::memory_order_acquire))
                    break;
            }
            const std::size_t end = std::min(my_n, begin + my_grain);
            if (!failed.load(std::memory_order_relaxed)) {  // skip the rest after an error
                try {
                    (*my_body)(begin, end);
                } catch (...) {
                    std::lock_guard<std::mutex> lock(mutex);
                    if (begin < error_begin) {
                        error_begin = begin;
                        error = std::current_exception();
                    }
                    failed.store(true, std::memory_order_relaxed);
                }
            }
            if (pending.fetch_sub(1, std::memory_order_acq_rel) == 1) {
                std::lock_guard<std::mutex> lock(mutex);
                done.notify_one();
            }
        }
    }

    void worker_loop() {
        std::uint32_t seen = 0;
        for (;;) {
            for (int i = 0; i < spin_rounds && posted.load(std::memory_order_acquire) == seen &&
                            !stopping.load(std::memory_order_relaxed);
                 ++i)
                std::this_thread::yield();
            const std::function<void(std::size_t, std::size_t)>* my_body;
            std::size_t my_n, my_grain;
            {
                std::unique_lock<std::mutex> lock(mutex);
                wake.wait(lock, [&] { return stop || job != seen; });
                if (stop) return;
                seen = job;
                my_body = body;
                my_n = n;
                my_grain = grain;
            }
            run_chunks(seen, my_body, my_n, my_grain);
        }
    }
};

ThreadPool::ThreadPool(unsigned threads) : impl_(std::make_unique<Impl>()) {
    if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
    impl_->workers.reserve(threads - 1);
    for (unsigned i = 1; i < threads; ++i) impl_->workers.emplace_back([this] { impl_->worker_loop(); });
}

ThreadPool::~ThreadPool() {
    {
        std::lock_guard<std::mutex> lock(impl_->mutex);
        impl_->stop = true;
        impl_->stopping.store(true, std::memory_order_relaxed);
    }
    impl_->wake.notify_all();
    for (auto& w : impl_->workers) w.join();
}

unsigned ThreadPool::size() const { return static_cast<unsigned>(impl_->workers.size()) + 1; }

void ThreadPool::parallel_for(std::size_t n, std::size_t grain,
                              const std::function<void(std::size_t, std::size_t)>& body) {
    if (n == 0) return;
    grain = std::max<std::size_t>(1, grain);
    Impl& p = *impl_;
    if (p.workers.empty() || n <= grain) {
        // Same chunking as the parallel path, so a body sees the same ranges either way.
        for (std::size_t b = 0; b < n; b += grain) body(b, std::min(n, b + grain));
        return;
    }
    if (n > 0xffffffffULL) throw std::length_error("ThreadPool::parallel_for: more than 2^32 indices");
    std::lock_guard<std::mutex> call_lock(p.call_mutex);
    std::uint32_t job;
    {
        std::lock_guard<std::mutex> lock(p.mutex);
        job = ++p.job;
        p.body = &body;
        p.n = n;
        p.grain = grain;
        p.failed.store(false, std::memory_order_relaxed);
        p.error = nullptr;
        p.error_begin = std::numeric_limits<std::size_t>::max();
        p.pending.store((n + grain - 1) / grain, std::memory_order_relaxed);
        p.ticket.store(static_cast<std::uint64_t>(job) << 32, std::memory_order_release);
        p.posted.store(job, std::memory_order_release);
    }
    p.wake.notify_all();
    p.run_chunks(job, &body, n, grain);
    // Every chunk is claimed now; wait for those other threads are still running.
    for (int i = 0; i < Impl::spin_rounds && p.pending.load(std::memory_order_acquire) != 0; ++i)
        std::this_thread::yield();
    std::exception_ptr error;
    {
        std::unique_lock<std::mutex> lock(p.mutex);
        p.done.wait(lock, [&] { return p.pending.load(std::memory_order_acquire) == 0; });
        p.body = nullptr;
        error = p.error;
        p.error = nullptr;
    }
    if (error) std::rethrow_exception(error);
}

}  // namespace hgaplan
