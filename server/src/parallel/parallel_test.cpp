// The parallel room: the worker pool that shares a ping's binning, and the
// ordered stage that bins one ping while the render thread renders the next.
#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "parallel/ordered_stage.hpp"
#include "parallel/worker_pool.hpp"

TEST(WorkerPool, RunsEveryShareOnceAndRethrows) {
    sonarsim::parallel::WorkerPool pool(3);
    std::vector<int> ran(3, 0);
    for (int round = 0; round < 50; ++round) pool.run([&](std::size_t s) { ++ran[s]; });
    EXPECT_EQ(ran, (std::vector<int>{50, 50, 50}));
    std::vector<int> covered(10, 0);
    pool.forRanges(10, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) ++covered[i];
    });
    EXPECT_EQ(covered, std::vector<int>(10, 1));
    EXPECT_THROW(pool.run([](std::size_t s) {
        if (s == 2) throw std::runtime_error("share 2");
    }),
                 std::runtime_error);
    pool.run([&](std::size_t s) { ++ran[s]; });  // still serves after a failure
    EXPECT_EQ(ran, (std::vector<int>{51, 51, 51}));
}

TEST(OrderedStage, RunsTasksOneAtATimeInTheOrderPosted) {
    sonarsim::parallel::OrderedStage stage;
    std::vector<int> order;  // written by the stage's thread alone
    std::atomic<int> running{0}, overlapped{0};
    std::uint64_t last = 0;
    for (int i = 0; i < 200; ++i)
        last = stage.post([&, i] {
            if (running.fetch_add(1) != 0) ++overlapped;
            if (i % 50 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
            order.push_back(i);
            running.fetch_sub(1);
        });
    EXPECT_EQ(last, 200u);  // tickets count from 1
    stage.waitFor(last);
    ASSERT_EQ(order.size(), 200u);
    for (int i = 0; i < 200; ++i) EXPECT_EQ(order[size_t(i)], i);
    EXPECT_EQ(overlapped.load(), 0);
}

TEST(OrderedStage, WaitForReturnsOnceThatTaskHasRunAndNotBefore) {
    sonarsim::parallel::OrderedStage stage;
    stage.waitFor(0);  // nothing to wait for
    std::atomic<bool> release{false}, firstDone{false}, secondDone{false};
    const std::uint64_t first = stage.post([&] {
        while (!release) std::this_thread::yield();
        firstDone = true;
    });
    const std::uint64_t second = stage.post([&] { secondDone = true; });
    std::thread waiter([&] {
        stage.waitFor(first);
        EXPECT_TRUE(firstDone.load());
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    EXPECT_FALSE(firstDone.load());  // held back, so the waiter still waits
    release = true;
    waiter.join();
    stage.waitFor(second);
    EXPECT_TRUE(secondDone.load());
    stage.drain();
}

TEST(OrderedStage, ItsEndRunsWhatWasPosted) {
    std::atomic<int> ran{0};
    {
        sonarsim::parallel::OrderedStage stage;
        for (int i = 0; i < 20; ++i)
            stage.post([&] {
                std::this_thread::sleep_for(std::chrono::microseconds(200));
                ++ran;
            });
    }
    EXPECT_EQ(ran.load(), 20);
}
