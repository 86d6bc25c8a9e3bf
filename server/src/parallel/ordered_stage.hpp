// One thread that runs tasks one at a time, in the order they were posted:
// a pipeline's second stage. The render thread hands each rendered ping's
// binning to it and goes on to render the next, and the frames still leave
// in the order they were rendered.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>

namespace sonarsim::parallel {

class OrderedStage {
public:
    OrderedStage();
    // Runs what was posted, then stops.
    ~OrderedStage();
    OrderedStage(const OrderedStage&) = delete;
    OrderedStage& operator=(const OrderedStage&) = delete;

    // Queues `task`, which must not throw, after every task posted before
    // it; returns its ticket, counted from 1.
    std::uint64_t post(std::function<void()> task);
    // Returns once the task of `ticket`, and so every one before it, has
    // run; at once for ticket 0.
    void waitFor(std::uint64_t ticket);
    // Returns once every task posted so far has run.
    void drain();

private:
    void serve();

    std::mutex mutex_;
    std::condition_variable posted_, done_;
    std::deque<std::function<void()>> tasks_;
    std::uint64_t posted_count_ = 0;  // tickets given
    std::uint64_t finished_ = 0;      // tasks run
    bool stop_ = false;
    std::thread thread_;  // last: it starts once the rest exists
};

}  // namespace sonarsim::parallel
