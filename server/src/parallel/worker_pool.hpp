// A fixed set of threads that run one job's shares in parallel, kept for
// the life of their owner: a ping's binning is a millisecond or two, and
// starting a thread for each share of each ping cost a tenth of that.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace sonarsim::parallel {

class WorkerPool {
public:
    // `shares` jobs run at once: share 0 on the caller's thread, the others on
    // threads of their own. Threads the system refuses are done without: their
    // shares then run on the caller's thread, after its own.
    explicit WorkerPool(std::size_t shares);
    ~WorkerPool();
    WorkerPool(const WorkerPool&) = delete;
    WorkerPool& operator=(const WorkerPool&) = delete;

    std::size_t shares() const { return shares_; }
    // Runs job(i) for every share i and returns when all have; rethrows the
    // first exception a share threw. One job at a time: not reentrant.
    void run(const std::function<void(std::size_t)>& job);
    // Runs fn(begin, end) over [0, count), cut into one contiguous range a share.
    void forRanges(std::size_t count, const std::function<void(std::size_t, std::size_t)>& fn);

private:
    void serve(std::size_t share);

    std::size_t shares_;
    std::vector<std::thread> threads_;  // thread k serves share k + 1
    std::mutex mutex_;
    std::condition_variable start_, done_;
    const std::function<void(std::size_t)>* job_ = nullptr;
    std::size_t generation_ = 0;
    std::size_t pending_ = 0;
    std::exception_ptr error_;
    bool stop_ = false;
};

}  // namespace sonarsim::parallel
