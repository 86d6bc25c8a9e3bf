#include "parallel/worker_pool.hpp"

#include <algorithm>
#include <system_error>

namespace sonarsim::parallel {

WorkerPool::WorkerPool(std::size_t shares) : shares_(std::max<std::size_t>(1, shares)) {
    for (std::size_t s = 1; s < shares_; ++s) {
        try {
            threads_.emplace_back([this, s] { serve(s); });
        } catch (const std::system_error&) {
            break;
        }
    }
}

WorkerPool::~WorkerPool() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stop_ = true;
    }
    start_.notify_all();
    for (auto& t : threads_) t.join();
}

void WorkerPool::run(const std::function<void(std::size_t)>& job) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        job_ = &job;
        pending_ = threads_.size();
        error_ = nullptr;
        ++generation_;
    }
    start_.notify_all();
    std::exception_ptr mine;
    // Share 0, then those of threads that could not be started.
    for (std::size_t s = 0; s < shares_; s = s == 0 ? threads_.size() + 1 : s + 1) {
        try {
            job(s);
        } catch (...) {
            if (!mine) mine = std::current_exception();
        }
    }
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return pending_ == 0; });
    job_ = nullptr;
    if (mine) std::rethrow_exception(mine);
    if (error_) std::rethrow_exception(error_);
}

void WorkerPool::forRanges(std::size_t count, const std::function<void(std::size_t, std::size_t)>& fn) {
    if (shares_ == 1 || count < 2) return fn(0, count);
    run([&](std::size_t share) {
        const std::size_t begin = count * share / shares_, end = count * (share + 1) / shares_;
        if (begin < end) fn(begin, end);
    });
}

void WorkerPool::serve(std::size_t share) {
    std::size_t seen = 0;
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
        start_.wait(lock, [&] { return stop_ || generation_ != seen; });
        if (stop_) return;
        seen = generation_;
        const auto* job = job_;
        lock.unlock();
        std::exception_ptr failed;
        try {
            (*job)(share);
        } catch (...) {
            failed = std::current_exception();
        }
        lock.lock();
        if (failed && !error_) error_ = failed;
        if (--pending_ == 0) done_.notify_one();
    }
}

}  // namespace sonarsim::parallel
