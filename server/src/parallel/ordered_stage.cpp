#include "parallel/ordered_stage.hpp"

namespace sonarsim::parallel {

OrderedStage::OrderedStage() : thread_([this] { serve(); }) {}

OrderedStage::~OrderedStage() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stop_ = true;
    }
    posted_.notify_all();
    thread_.join();
}

std::uint64_t OrderedStage::post(std::function<void()> task) {
    std::uint64_t ticket = 0;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        tasks_.push_back(std::move(task));
        ticket = ++posted_count_;
    }
    posted_.notify_all();
    return ticket;
}

void OrderedStage::waitFor(std::uint64_t ticket) {
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [&] { return finished_ >= ticket; });
}

void OrderedStage::drain() {
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [&] { return finished_ >= posted_count_; });
}

void OrderedStage::serve() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
        posted_.wait(lock, [&] { return stop_ || !tasks_.empty(); });
        if (tasks_.empty()) return;  // stopped, and nothing is left to run
        std::function<void()> task = std::move(tasks_.front());
        tasks_.pop_front();
        lock.unlock();
        task();
        lock.lock();
        ++finished_;
        done_.notify_all();
    }
}

}  // namespace sonarsim::parallel
