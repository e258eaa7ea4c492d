#include "hgaplan/genetic/thread_pool.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <limits>
#include <mutex>
#include <thread>
#include <vector>

namespace hgaplan {

struct ThreadPool::Impl {
    std::vector<std::thread> workers;
    std::mutex call_mutex;  // serialises parallel_for callers

    // The current job, guarded by `mutex` for hand-over; chunks are claimed with `next`.
    std::mutex mutex;
    std::condition_variable wake;
    std::condition_variable done;
    const std::function<void(std::size_t, std::size_t)>* body = nullptr;
    std::size_t n = 0;
    std::size_t grain = 1;
    std::uint64_t job = 0;   // incremented per job: workers run each job once
    unsigned busy = 0;       // workers still inside the current job
    bool stop = false;
    std::atomic<std::size_t> next{0};
    std::atomic<bool> failed{false};
    std::exception_ptr error;
    std::size_t error_begin = std::numeric_limits<std::size_t>::max();

    void run_chunks() {
        for (;;) {
            const std::size_t begin = next.fetch_add(grain, std::memory_order_relaxed);
            if (begin >= n) return;
            if (failed.load(std::memory_order_relaxed)) continue;  // skip the rest after an error
            const std::size_t end = std::min(n, begin + grain);
            try {
                (*body)(begin, end);
            } catch (...) {
                std::lock_guard<std::mutex> lock(mutex);
                if (begin < error_begin) {
                    error_begin = begin;
                    error = std::current_exception();
                }
                failed.store(true, std::memory_order_relaxed);
            }
        }
    }

    void worker_loop() {
        std::uint64_t seen = 0;
        for (;;) {
            {
                std::unique_lock<std::mutex> lock(mutex);
                wake.wait(lock, [&] { return stop || job != seen; });
                if (stop) return;
                seen = job;
            }
            run_chunks();
            {
                std::lock_guard<std::mutex> lock(mutex);
                if (--busy == 0) done.notify_one();
            }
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
    std::lock_guard<std::mutex> call_lock(p.call_mutex);
    {
        std::lock_guard<std::mutex> lock(p.mutex);
        p.body = &body;
        p.n = n;
        p.grain = grain;
        p.next.store(0, std::memory_order_relaxed);
        p.failed.store(false, std::memory_order_relaxed);
        p.error = nullptr;
        p.error_begin = std::numeric_limits<std::size_t>::max();
        p.busy = static_cast<unsigned>(p.workers.size());
        ++p.job;
    }
    p.wake.notify_all();
    p.run_chunks();
    std::exception_ptr error;
    {
        std::unique_lock<std::mutex> lock(p.mutex);
        p.done.wait(lock, [&] { return p.busy == 0; });
        p.body = nullptr;
        error = p.error;
        p.error = nullptr;
    }
    if (error) std::rethrow_exception(error);
}

}  // namespace hgaplan
