#include "volvis/util/thread_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <set>
#include <thread>
#include <vector>

namespace volvis {
namespace {

// Waits until `count` reaches `target` or a second passed; whether it got there.
bool wait_for(const std::atomic<int>& count, int target) {
    auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    // Yielding lets the threads still to arrive run where the waiting ones outnumber
    // the cores.
    while (count.load() < target) {
        if (std::chrono::steady_clock::now() > deadline) return false;
        std::this_thread::yield();
    }
    return true;
}

TEST(ThreadPool, RunsEveryIndexOnceAndAllAtOnce) {
    ThreadPool pool;
    constexpr int kThreads = 4;
    std::atomic<int> arrived{0};
    std::vector<int> calls(kThreads, 0);
    std::atomic<bool> all_met{true};
    pool.run(kThreads, [&](int i) {
        ++calls[std::size_t(i)];
        ++arrived;
        // Every index waits for all the others: run one after another, none would see
        // them.
        if (!wait_for(arrived, kThreads)) all_met = false;
    });
    EXPECT_EQ(calls, std::vector<int>(kThreads, 1));
    EXPECT_TRUE(all_met);
}

TEST(ThreadPool, IndexZeroRunsOnTheCallerAndWorkersAreKept) {
    ThreadPool pool;
    auto ids_of_a_run = [&pool] {
        std::vector<std::thread::id> ids(3);
        pool.run(3, [&](int i) { ids[std::size_t(i)] = std::this_thread::get_id(); });
        return ids;
    };
    std::vector<std::thread::id> first = ids_of_a_run(), second = ids_of_a_run();
    EXPECT_EQ(first[0], std::this_thread::get_id());
    EXPECT_EQ(std::set<std::thread::id>(first.begin(), first.end()).size(), 3u);
    EXPECT_EQ(first, second);
}

TEST(ThreadPool, AJobMayRunJobsOfItsOwn) {
    ThreadPool pool;
    std::atomic<int> inner{0};
    pool.run(2, [&](int) { pool.run(3, [&](int) { ++inner; }); });
    EXPECT_EQ(inner.load(), 6);
}

TEST(ThreadPool, ASingleThreadRunsOnTheCaller) {
    ThreadPool pool;
    std::thread::id id;
    pool.run(1, [&](int i) {
        EXPECT_EQ(i, 0);
        id = std::this_thread::get_id();
    });
    EXPECT_EQ(id, std::this_thread::get_id());
}

TEST(ParallelRanges, CoverTheRangeOnceInOrderedPieces) {
    for (int count : {0, 1, 7, 1000}) {
        std::vector<std::atomic<int>> hits(static_cast<std::size_t>(count));
        parallel_ranges(count, [&](int begin, int end) {
            EXPECT_LE(begin, end);
            for (int i = begin; i < end; ++i) ++hits[std::size_t(i)];
        });
        for (int i = 0; i < count; ++i) EXPECT_EQ(hits[std::size_t(i)].load(), 1) << i;
    }
}

}  // namespace
}  // namespace volvis
