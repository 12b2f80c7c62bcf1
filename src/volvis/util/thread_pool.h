// Threads that outlive a frame. A thread made for a job starts on its parent's core and
// can wait up to a scheduler tick to move to an idle one, a good part of a short frame;
// a parked worker is woken on its own core and starts far sooner.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <future>
#include <mutex>
#include <thread>
#include <type_traits>
#include <utility>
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
    // another job runs, from inside a job, or from background work
    // (start_in_background()), gets threads of its own. `job` must not throw.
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

// Makes the calling thread background work: it runs at the scheduler's idle priority
// from now on (Linux's SCHED_IDLE, where a thread runs only on a core that no other
// thread wants; elsewhere nothing changes), and so do the threads of the jobs it gives a
// ThreadPool. A thread cannot leave it: call it on threads that end with their work.
void enter_background();

// Runs `task` on a thread of its own as background work (enter_background()), for work
// that must not slow the threads beside it: the viewer reads a volume's full resolution
// so while it renders the coarse level the user drags. The pool's workers, which render,
// never run its jobs and keep their priority.
template <typename Task>
std::future<std::invoke_result_t<Task>> start_in_background(Task task) {
    return std::async(std::launch::async, [task = std::move(task)]() mutable {
        enter_background();
        return task();
    });
}

// The threads a job should use by default: one per core.
int default_thread_count();

// Splits [0, count) into default_thread_count() consecutive ranges and calls
// body(begin, end) for each on its own thread of the shared pool.
void parallel_ranges(int count, const std::function<void(int begin, int end)>& body);

}  // namespace volvis
