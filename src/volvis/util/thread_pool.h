// Threads that outlive a frame. A thread made for a job starts on its parent's core and
// can wait up to a scheduler tick to move to an idle one, a good part of a short frame;
// a parked worker is woken on its own core and starts far sooner.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace volvis {

class ThreadPool {
  public:
    ThreadPool() = default;
    ~ThreadPool();
    ThreadPool(const ThreadPool&) = delete;
    ThreadPool& operator=(const ThreadPool&) = delete;

    // Calls job(i) for every i in [0, threads) at once, i = 0 on the calling thread and
    // the others on the pool's workers (made the first time that many are asked for),
    // and returns when all have returned. One job runs at a time: a call made while
    // another job runs, or from inside a job, gets threads of its own. `job` must not
    // throw.
    void run(int threads, const std::function<void(int)>& job);

    // The pool render() and the volume set-up share.
    static ThreadPool& shared();

  private:
    void work(int index);

    std::atomic<bool> busy_{false};  // whether a job runs on the workers
    std::mutex mutex_;               // guards what follows
    std::condition_variable wake_, done_;
    std::vector<std::thread> workers_;  // worker w runs job index w + 1
    const std::function<void(int)>* job_ = nullptr;
    int participants_ = 0;          // threads of the current job
    int running_ = 0;               // workers of the current job yet to return
    std::uint64_t generation_ = 0;  // jobs started
    bool stop_ = false;
};

// The threads a job should use by default: one per core.
int default_thread_count();

// Splits [0, count) into default_thread_count() consecutive ranges and calls
// body(begin, end) for each on its own thread of the shared pool.
void parallel_ranges(int count, const std::function<void(int begin, int end)>& body);

}  // namespace volvis
